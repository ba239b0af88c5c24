//! Triangulation benchmark (SPEC §2): ours against the `earcut` crate.
//!
//! `earcut` gets its best case: one reused `Earcut` instance and output
//! buffer, and input already in its `[f64; 2]` layout. Ours allocates its
//! working memory and output on every call, as the public API does;
//! `earcut fresh` does the same for earcut (a new instance and output per
//! call), the like-for-like comparison.
//!
//! Run: `cargo bench -p umbra-raster --bench triangulate`.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;
use umbra_raster::triangulate_polygon_2d;

/// SplitMix64, so every run benchmarks the same polygons.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn convex(n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|k| {
            let angle = TAU * k as f64 / n as f64;
            DVec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// Sorted random angles, random radii in [0.2, 1].
fn random_star(n: usize, seed: u64) -> Vec<DVec2> {
    let mut rng = Rng(seed);
    let mut angles: Vec<f64> = (0..n).map(|_| TAU * rng.unit()).collect();
    angles.sort_by(f64::total_cmp);
    angles
        .iter()
        .map(|&angle| (0.2 + 0.8 * rng.unit()) * DVec2::new(angle.cos(), angle.sin()))
        .collect()
}

/// A bar with `teeth` teeth: 4 · teeth vertices.
fn comb(teeth: usize) -> Vec<DVec2> {
    let (tooth_width, gap, base, top) = (1.0, 0.5, 1.0, 10.0);
    let width = teeth as f64 * (tooth_width + gap) - gap;
    let left = |i: usize| i as f64 * (tooth_width + gap);
    let mut points = vec![DVec2::new(0.0, 0.0), DVec2::new(width, 0.0)];
    for i in (0..teeth).rev() {
        points.push(DVec2::new(left(i) + tooth_width, top));
        points.push(DVec2::new(left(i), top));
        if i > 0 {
            points.push(DVec2::new(left(i), base));
            points.push(DVec2::new(left(i - 1) + tooth_width, base));
        }
    }
    points
}

/// A band wound `turns` times: 2 · (turns · segments_per_turn + 1) vertices.
fn spiral(turns: usize, segments_per_turn: usize) -> Vec<DVec2> {
    let steps = turns * segments_per_turn;
    let wall = |k: usize, offset: f64| {
        let angle = TAU * k as f64 / segments_per_turn as f64;
        let radius = 1.0 + angle / TAU + offset;
        radius * DVec2::new(angle.cos(), angle.sin())
    };
    let mut points: Vec<DVec2> = (0..=steps).map(|k| wall(k, 0.25)).collect();
    points.extend((0..=steps).rev().map(|k| wall(k, -0.25)));
    points
}

fn bench_triangulation(c: &mut Criterion) {
    let shapes = [
        ("convex 1000", convex(1000)),
        ("random star 1000", random_star(1000, 1)),
        ("random star 10000", random_star(10_000, 2)),
        ("comb 250 teeth (1000)", comb(250)),
        ("comb 2500 teeth (10000)", comb(2500)),
        ("spiral 10 turns (2002)", spiral(10, 100)),
        ("spiral 20 turns (10002)", spiral(20, 250)),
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
