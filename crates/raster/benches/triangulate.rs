//! Triangulation benchmark (docs/MODEL.md §2): ours against the `earcut` crate.
//!
//! `earcut` gets its best case: one reused `Earcut` instance and output
//! buffer, and input already in its `[f64; 2]` layout. Ours allocates its
//! working memory and output on every call, as the public API does;
//! `earcut fresh` does the same for earcut (a new instance and output per
//! call), the like-for-like comparison.
//!
//! Run: `cargo bench -p umbra-raster --bench triangulate`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;
use umbra_raster::triangulate_polygon_2d;

/// The polygons of `tests/triangulate.rs`.
#[path = "../tests/common/mod.rs"]
mod common;

use common::polygons::{SplitMix, comb, random_star, regular, spiral};

fn bench_triangulation(c: &mut Criterion) {
    let shapes = [
        ("convex 1000", regular(1000, 1.0, DVec2::ZERO)),
        ("random star 1000", random_star(1000, &mut SplitMix(1))),
        ("random star 10000", random_star(10_000, &mut SplitMix(2))),
        ("comb 250 teeth (1000)", comb(250)),
        ("comb 2500 teeth (10000)", comb(2500)),
        ("spiral 10 turns (2002)", spiral(10.0, 100)),
        ("spiral 20 turns (10002)", spiral(20.0, 250)),
    ];
    for (name, points) in &shapes {
        let mut group = c.benchmark_group(*name);
        group.bench_function("ours", |b| {
            b.iter(|| triangulate_polygon_2d(black_box(points)).expect("valid polygon"))
        });
        let flat: Vec<[f64; 2]> = points.iter().map(|p| p.to_array()).collect();
        let mut earcut = earcut::Earcut::new();
        let mut indices: Vec<u32> = Vec::new();
        group.bench_function("earcut", |b| {
            b.iter(|| {
                earcut.earcut_slice(black_box(&flat), &[], &mut indices);
                indices.len()
            })
        });
        group.bench_function("earcut fresh", |b| {
            b.iter(|| {
                let mut indices: Vec<u32> = Vec::new();
                earcut::Earcut::new().earcut_slice(black_box(&flat), &[], &mut indices);
                indices
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench_triangulation);
criterion_main!(benches);
