//! Raster-core benchmark: fill rate and setup rate.
fn main() {}
