//! The shadow pass: phase 1 (rendering a map) per light kind and map size,
//! and phase 2 (lookups) per filter, each lookup both the fast way
//! (`fast`: taps stepped in texel space) and the reference way
//! (`reference`: every tap through the map's matrix), so the two can be
//! compared within one run.
//!
//! Run briefly: `cargo bench -p umbra-shadow --bench shadow`.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::Vec3;
use hecs::{Entity, World};
use umbra_raster::Rasterizer;
use umbra_scene::{
    Attenuation, Camera, DirectionalLight, LightShadows, Material, Mesh, PointLight, Projection,
    SpotCone, SpotLight, Transform, shapes,
};
use umbra_shadow::{ShadowLight, ShadowLightEntry, ShadowMaps};

/// A floor with a sphere, a cube and a torus (≈ 7 000 triangles), and the
/// cube's entity (moved a hair each iteration so the map is re-rendered).
fn scene() -> (World, Entity) {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, 8).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.3, 0.6, 0.3)),
        Mesh::new(shapes::sphere(0.6, 48).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.8, -0.5)),
        Mesh::new(shapes::torus(0.5, 0.2, 48, 24).unwrap()),
        Material::default(),
    ));
    let cube = world.spawn((
        Transform::from_translation(Vec3::new(1.2, 0.5, 0.2)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        Material::default(),
    ));
    (world, cube)
}

fn camera() -> Camera {
    Camera::new(
        Vec3::new(0.0, 3.2, 5.0),
        Vec3::new(0.0, 0.4, 0.0),
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 45.0 },
        0.1,
        100.0,
    )
    .unwrap()
}

fn light(kind: &str, settings: LightShadows) -> ShadowLight {
    let mut light = match kind {
        "directional" => ShadowLight::directional(
            &DirectionalLight::new(Vec3::new(-0.9, -1.0, 0.1), Vec3::ONE).unwrap(),
        ),
        "spot" => ShadowLight::spot(
            &SpotLight::new(
                Vec3::new(3.0, 5.0, 1.6),
                Vec3::new(-3.3, -5.0, -0.8),
                Vec3::ONE,
                Attenuation::NONE,
                SpotCone::new(40.0, 2.0).unwrap(),
            )
            .unwrap(),
        ),
        _ => ShadowLight::point(
            &PointLight::new(Vec3::new(1.6, 3.4, 1.6), Vec3::ONE, Attenuation::NONE).unwrap(),
        ),
    }
    .expect("valid light");
    light.settings = settings;
    light
}

fn phase_one(c: &mut Criterion) {
    let mut group = c.benchmark_group("shadow_map_render");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    let (world, cube) = scene();
    let camera = camera();
    let mut rasterizer = Rasterizer::default();
    for kind in ["directional", "spot", "point"] {
        for size in [512u32, 1024, 2048, 4096] {
            if kind == "point" && size == 4096 {
                continue; // six 4096² faces: 400 MB of map, too slow to sample briefly
            }
            let settings = LightShadows::new(true, 0.0)
                .unwrap()
                .with_map_size(size)
                .unwrap();
            let lights = [ShadowLightEntry {
                entity: None,
                light: light(kind, settings),
            }];
            let mut maps = ShadowMaps::default();
            let mut nudge = 0.0f32;
            group.bench_with_input(BenchmarkId::new(kind, size), &size, |b, _| {
                b.iter(|| {
                    nudge = if nudge == 0.0 { 1e-4 } else { 0.0 };
                    world.get::<&mut Transform>(cube).unwrap().translation.x = 1.2 + nudge;
                    maps.update(&world, &camera, 4.0 / 3.0, &lights, &mut rasterizer)
                })
            });
        }
    }
    group.finish();
}

fn phase_two(c: &mut Criterion) {
    let mut group = c.benchmark_group("shadow_lookup_64x64");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    let (world, _) = scene();
    let camera = camera();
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
    for kind in ["directional", "spot", "point"] {
        let filters = [
            ("hard", 0.0, false, 1),
            ("pcf3", 0.0, false, 3),
            ("pcf7", 0.0, false, 7),
            ("pcss", 0.15, true, 3),
        ];
        for (name, radius, soft, kernel) in filters {
            let settings = LightShadows::new(true, radius)
                .unwrap()
                .with_filter(soft, kernel)
                .unwrap();
            let lights = [ShadowLightEntry {
                entity: None,
                light: light(kind, settings),
            }];
            let mut maps = ShadowMaps::default();
            maps.update(&world, &camera, 4.0 / 3.0, &lights, &mut rasterizer);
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
