//! Triangulation benchmark: ours against the `earcut` crate.
fn main() {}
