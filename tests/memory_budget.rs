//! The memory budget's estimate against what rendering really allocates.
//!
//! For real scenes — the showcase, the many-lights scene, a dense sphere
//! under a cube map, sixteen shadowed point lights — the heap a frame
//! allocates (counted by dhat, the global allocator here, from after
//! loading to after the encode; one test, so nothing else runs beside
//! it), plus the meshes the scene already holds, stays under
//! `estimate_memory`, and the estimate is not so loose that it would
//! refuse scenes that fit: the docs quote 1.1–4× on these scenes, and the test allows 5×.

mod common;

use glam::Vec3;
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    Attenuation, Camera, LightShadows, Material, Mesh, PointLight, Transform, shapes,
};
use umbra::shade::{RenderOptions, Renderer, encode_rgba8, estimate_memory};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// The most the estimate may exceed the measured peak by, as a factor: it
/// takes every shadow map whole and every per-tile list at its bound.
const LOOSENESS: f64 = 5.0;

/// A dense sphere over a floor under point lights with cube maps of
/// `map_size`: the peers' sphere_phong when `lights` is 1.
fn spheres_under_point_lights(lights: usize, map_size: u32) -> (World, Camera) {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::sphere(1.0, 256).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, -1.0, 0.0)),
        Mesh::new(shapes::plane(8.0, 4).unwrap()),
        Material::default(),
    ));
    let shadows = LightShadows::new(true, 0.0)
        .unwrap()
        .with_map_size(map_size)
        .unwrap();
    for i in 0..lights {
        let angle = i as f32 / lights as f32 * std::f32::consts::TAU;
        let position = Vec3::new(3.0 * angle.cos(), 3.0, 3.0 * angle.sin());
        let mut light = PointLight::new(
            position,
            Vec3::splat(0.8 / lights as f32),
            Attenuation::default(),
        )
        .unwrap();
        light.shadows = shadows;
        world.spawn((light,));
    }
    let camera =
        Camera::perspective(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, 50.0, 0.1, 50.0).unwrap();
    (world, camera)
}

#[test]
fn the_estimate_bounds_what_a_frame_allocates_and_is_not_far_above_it() {
    let showcase = common::scenes::showcase();
    let many_lights = common::scenes::many_lights();
    let cases: Vec<(&str, World, Camera, (u32, u32))> = vec![
        ("showcase", showcase.world, showcase.camera, (640, 360)),
        (
            "many_lights",
            many_lights.world,
            many_lights.camera,
            (640, 360),
        ),
        {
            let (world, camera) = spheres_under_point_lights(1, 2048);
            ("sphere_phong", world, camera, (800, 600))
        },
        {
            let (world, camera) = spheres_under_point_lights(16, 512);
            ("16 point lights", world, camera, (320, 240))
        },
    ];
    for (name, world, camera, (width, height)) in cases {
        let options = RenderOptions {
            threads: Some(2),
            ..RenderOptions::default()
        };
        let estimate = estimate_memory(&world, width, height, &options);
        let meshes: u64 = estimate
            .items
            .iter()
            .filter(|i| i.what.starts_with("meshes"))
            .map(|i| i.bytes)
            .sum();
        // Counted from here: what the frame allocates, not the loader.
        let profiler = dhat::Profiler::builder().testing().build();
        {
            let mut framebuffer = Framebuffer::new(width, height).unwrap();
            let mut renderer = Renderer::default();
            renderer.render(&world, &camera, &mut framebuffer, &options);
            let rgba = encode_rgba8(&framebuffer, umbra::scene::Encoding::Srgb);
            assert_eq!(rgba.len(), (width * height * 4) as usize);
        }
        let peak = dhat::HeapStats::get().max_bytes as u64 + meshes;
        drop(profiler);
        let total = estimate.total();
        eprintln!(
            "{name}: peak {:.1} MiB, estimate {:.1} MiB ({:.2}×): {:?}",
            peak as f64 / 1048576.0,
            total as f64 / 1048576.0,
            total as f64 / peak as f64,
            estimate.items
        );
        assert!(
            total >= peak,
            "{name}: estimate {total} below the peak {peak}"
        );
        assert!(
            total as f64 <= LOOSENESS * peak as f64,
            "{name}: estimate {total} more than {LOOSENESS}× the peak {peak}"
        );
    }
}
