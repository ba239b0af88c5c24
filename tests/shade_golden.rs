//! Golden images of the shading crate: one per shading mode (flat, Gouraud,
//! Phong) and one per light kind (directional, point, spot), each a small
//! scene built in code — a sphere, a torus and a cube on a floor.
//!
//! References live in `tests/golden/<name>.png` (sRGB, 160×120). A render
//! may differ from its reference by at most 1 level per channel (room for
//! `powf` rounding on other platforms; on one machine the output is
//! exact). On a mismatch the test writes `<name>.actual.png` and
//! `<name>.diff.png` beside the reference (git ignores both) and fails.
//!
//! A missing reference is written and the test FAILS, asking for the new
//! image to be looked at. Run with `UMBRA_BLESS=1` to accept new or changed
//! images: the references are (re)written and the test passes.

use crate::common;

use common::golden::check_golden;
use common::kernels::compare_kernels;
use glam::{Quat, Vec3};
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Encoding, Material, MaterialParams, Mesh,
    PointLight, Shading, SpotCone, SpotLight, Transform, shapes,
};
use umbra::shade::{RenderOptions, encode_rgb8, render};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

/// The lights a golden scene is lit by.
#[derive(Debug, Clone, Copy)]
enum Lights {
    /// A directional key light and a dim point fill light.
    KeyAndFill,
    Directional,
    Point,
    Spot,
}

/// (reference name, shading mode, lights, tessellation: coarse shows the
/// facets of flat and Gouraud shading).
const CASES: [(&str, Shading, Lights, bool); 6] = [
    ("shading_flat", Shading::Flat, Lights::KeyAndFill, true),
    (
        "shading_gouraud",
        Shading::Gouraud,
        Lights::KeyAndFill,
        true,
    ),
    ("shading_phong", Shading::Phong, Lights::KeyAndFill, true),
    (
        "light_directional",
        Shading::Phong,
        Lights::Directional,
        false,
    ),
    ("light_point", Shading::Phong, Lights::Point, false),
    ("light_spot", Shading::Phong, Lights::Spot, false),
];

fn material(ka: f32, kd: f32, ks: f32, diffuse: Vec3, shininess: f32) -> Material {
    Material::new(MaterialParams {
        ka,
        kd,
        ks,
        diffuse,
        specular: Vec3::ONE,
        shininess,
    })
    .expect("golden materials are valid")
}

/// A red glossy sphere on the left, a green torus standing in the middle,
/// a blue cube turned 30° on the right, all on a grey floor.
fn scene(lights: Lights, coarse: bool) -> World {
    let mut world = World::new();
    let (sphere_segments, torus_segments, torus_sides, floor_cells) = if coarse {
        (16, 24, 12, 8)
    } else {
        (64, 64, 32, 8)
    };
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, floor_cells).unwrap()),
        material(0.15, 0.75, 0.1, Vec3::splat(0.7), 16.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.5, 0.7, 0.0)),
        Mesh::new(shapes::sphere(0.7, sphere_segments).unwrap()),
        material(0.1, 0.5, 0.4, Vec3::new(0.85, 0.12, 0.1), 40.0),
    ));
    world.spawn((
        Transform {
            translation: Vec3::new(0.0, 0.75, -0.3),
            rotation: Quat::from_rotation_x(70f32.to_radians()),
            scale: Vec3::ONE,
        },
        Mesh::new(shapes::torus(0.5, 0.2, torus_segments, torus_sides).unwrap()),
        material(0.1, 0.7, 0.2, Vec3::new(0.15, 0.7, 0.2), 24.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.5, 0.5, 0.1))
            .with_rotation_deg(Vec3::new(0.0, 30.0, 0.0)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        material(0.1, 0.6, 0.3, Vec3::new(0.15, 0.3, 0.9), 32.0),
    ));
    world.spawn((AmbientLight::new(Vec3::splat(0.15)).unwrap(),));
    let key = || DirectionalLight::new(Vec3::new(1.0, -1.6, -0.8), Vec3::splat(0.9)).unwrap();
    match lights {
        Lights::KeyAndFill => {
            world.spawn((key(),));
            world.spawn((PointLight::new(
                Vec3::new(2.5, 1.5, 2.5),
                Vec3::splat(0.8),
                Attenuation::new(1.0, 0.3).unwrap(),
            )
            .unwrap(),));
        }
        Lights::Directional => {
            world.spawn((key(),));
        }
        Lights::Point => {
            world.spawn((PointLight::new(
                Vec3::new(0.2, 1.8, 1.2),
                Vec3::splat(2.5),
                Attenuation::new(1.0, 0.6).unwrap(),
            )
            .unwrap(),));
        }
        Lights::Spot => {
            // Above and in front of the torus, aimed at the floor before
            // it: the cone's ellipse lies on the floor, catching the
            // torus's foot.
            world.spawn((SpotLight::new(
                Vec3::new(-0.3, 3.5, 2.0),
                Vec3::new(0.1, -3.5, -1.5),
                Vec3::splat(2.0),
                Attenuation::new(1.0, 0.1).unwrap(),
                SpotCone::new(22.0, 8.0).unwrap(),
            )
            .unwrap(),));
        }
    }
    world
}

fn camera() -> Camera {
    let (eye, target) = (Vec3::new(0.0, 2.6, 5.2), Vec3::new(0.0, 0.5, 0.0));
    Camera::perspective(eye, target, 40.0, 0.1, 100.0).unwrap()
}

#[test]
fn golden_images_match_their_references() {
    let mut failures = Vec::new();
    for (name, shading, lights, coarse) in CASES {
        let world = scene(lights, coarse);
        let mut framebuffer = Framebuffer::new(WIDTH, HEIGHT).unwrap();
        let options = RenderOptions {
            shading: Some(shading),
            ..RenderOptions::default()
        };
        let stats = render(&world, &camera(), &mut framebuffer, &options);
        assert!(stats.fragments_shaded() > 0, "{name}: nothing drawn");
        let rgb = encode_rgb8(&framebuffer, Encoding::Srgb);
        failures.extend(check_golden(name, &rgb, WIDTH, HEIGHT));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The SIMD kernel against the scalar reference on every golden scene:
/// no NaN or infinity, at most one level apart.
#[test]
fn simd_and_scalar_kernels_agree_on_every_golden_scene() {
    let mut failures = Vec::new();
    for (name, shading, lights, coarse) in CASES {
        let world = scene(lights, coarse);
        let options = RenderOptions {
            shading: Some(shading),
            ..RenderOptions::default()
        };
        match compare_kernels(
            name,
            &world,
            &camera(),
            &options,
            shading == Shading::Phong,
            (WIDTH, HEIGHT),
        ) {
            Ok(differing) => eprintln!("{name}: {differing} channels one level apart"),
            Err(failure) => failures.push(failure),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
