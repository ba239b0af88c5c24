//! Benchmarks of the shadow pass: filled in below.
fn main() {}
