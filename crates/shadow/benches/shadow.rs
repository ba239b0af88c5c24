//! The shadow pass: phase 1 (rendering a map) per light kind and map size,
//! and phase 2 (lookups) per filter, each lookup both the fast way
//! (`fast`: taps stepped in texel space) and the reference way
//! (`reference`: every tap through the map's matrix), so the two can be
//! compared within one run.
//!
//! Run briefly: `cargo bench -p umbra-shadow --bench shadow`.

use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::Vec3;
use umbra_raster::Rasterizer;
use umbra_scene::{LightShadows, Transform};
use umbra_shadow::ShadowMaps;

/// The scene, lights, camera and filters of `tests/lookup.rs`.
#[path = "../tests/common/mod.rs"]
mod common;

use common::{ASPECT, FILTERS, KINDS, camera, filtered, one_light, rendered_maps, scene};

/// Sphere and torus segments: a scene of ≈ 7 000 triangles, whose cube is
/// moved a hair each iteration of phase 1 so the map is re-rendered.
const SEGMENTS: u32 = 48;

/// A brief benchmark group: ten samples after a short warm-up.
fn brief_group<'a>(
    c: &'a mut Criterion,
    name: &str,
    measurement: Duration,
) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(measurement);
    group
}

fn phase_one(c: &mut Criterion) {
    let mut group = brief_group(c, "shadow_map_render", Duration::from_secs(2));
    let (world, cube) = scene(SEGMENTS);
    let camera = camera();
    let mut rasterizer = Rasterizer::default();
    for kind in KINDS {
        for size in [512u32, 1024, 2048, 4096] {
            if kind == "point" && size == 4096 {
                continue; // six 4096² faces: 400 MB of map, too slow to sample briefly
            }
            let settings = LightShadows::new(true, 0.0)
                .unwrap()
                .with_map_size(size)
                .unwrap();
            let lights = one_light(kind, settings);
            let mut maps = ShadowMaps::default();
            let mut nudge = 0.0f32;
            group.bench_with_input(BenchmarkId::new(kind, size), &size, |b, _| {
                b.iter(|| {
                    nudge = if nudge == 0.0 { 1e-4 } else { 0.0 };
                    world.get::<&mut Transform>(cube).unwrap().translation.x = 1.2 + nudge;
                    maps.update(&world, &camera, ASPECT, &lights, &mut rasterizer)
                        .len()
                })
            });
        }
    }
    group.finish();
}

fn phase_two(c: &mut Criterion) {
    let mut group = brief_group(c, "shadow_lookup_64x64", Duration::from_secs(1));
    let (world, _) = scene(SEGMENTS);
    let mut rasterizer = Rasterizer::default();
    let points: Vec<Vec3> = (0..64 * 64)
        .map(|i| {
            Vec3::new(
                -2.0 + 4.0 * (i % 64) as f32 / 63.0,
                0.0,
                -2.0 + 4.0 * (i / 64) as f32 / 63.0,
            )
        })
        .collect();
    for kind in KINDS {
        for (name, radius, soft, kernel) in FILTERS {
            let settings = filtered(radius, soft, kernel);
            let maps = rendered_maps(&world, kind, settings, &mut rasterizer);
            let map = maps.map(0).expect("casters are in reach");
            group.bench_function(BenchmarkId::new(kind, format!("{name}/fast")), |b| {
                b.iter(|| {
                    points
                        .iter()
                        .map(|&p| map.visibility(p, Vec3::Y))
                        .sum::<f32>()
                })
            });
            group.bench_function(BenchmarkId::new(kind, format!("{name}/reference")), |b| {
                b.iter(|| {
                    points
                        .iter()
                        .map(|&p| map.visibility_reference(p, Vec3::Y))
                        .sum::<f32>()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, phase_one, phase_two);
criterion_main!(benches);
