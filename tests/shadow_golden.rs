//! Golden images of the shadow system: one per light kind (directional,
//! spot, point), each with hard and with soft (PCSS) shadows — a sphere, a
//! cube and a thin pole on a floor, so contact shadows and penumbrae that
//! widen away from the contact are both on show.
//!
//! Same rules as `shade_golden.rs`: references in
//! `tests/golden/<name>.png` (sRGB, 160×120), at most 1 level per channel
//! of difference, `<name>.actual.png` and `<name>.diff.png` on a mismatch,
//! `UMBRA_BLESS=1` to accept new or changed images.

use crate::common;

use common::golden::check_golden;
use common::kernels::compare_kernels;
use glam::Vec3;
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Encoding, LightShadows, Material,
    MaterialParams, Mesh, PointLight, SpotCone, SpotLight, Transform, shapes,
};
use umbra::shade::{RenderOptions, encode_rgb8, render};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

#[derive(Debug, Clone, Copy)]
enum Kind {
    Directional,
    Spot,
    Point,
}

/// (reference name, light kind, soft).
const CASES: [(&str, Kind, bool); 6] = [
    ("shadow_directional_hard", Kind::Directional, false),
    ("shadow_directional_soft", Kind::Directional, true),
    ("shadow_spot_hard", Kind::Spot, false),
    ("shadow_spot_soft", Kind::Spot, true),
    ("shadow_point_hard", Kind::Point, false),
    ("shadow_point_soft", Kind::Point, true),
];

fn material(diffuse: Vec3, ks: f32) -> Material {
    Material::new(MaterialParams {
        ka: 0.2,
        kd: 0.75 - ks,
        ks,
        diffuse,
        specular: Vec3::ONE,
        shininess: 24.0,
    })
    .expect("golden materials are valid")
}

fn scene(kind: Kind, soft: bool) -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, 8).unwrap()),
        material(Vec3::splat(0.75), 0.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.3, 0.6, 0.3)),
        Mesh::new(shapes::sphere(0.6, 48).unwrap()),
        material(Vec3::new(0.85, 0.15, 0.1), 0.25),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.2, 0.5, 0.2))
            .with_rotation_deg(Vec3::new(0.0, 25.0, 0.0)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        material(Vec3::new(0.15, 0.35, 0.9), 0.1),
    ));
    // A thin pole: its shadow shows the penumbra widening with height.
    world.spawn((
        Transform::from_translation(Vec3::new(0.2, 0.9, 1.4))
            .with_scale(Vec3::new(0.12, 1.8, 0.12)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        material(Vec3::new(0.9, 0.8, 0.2), 0.1),
    ));
    world.spawn((AmbientLight::new(Vec3::splat(0.2)).unwrap(),));
    let settings = |radius: f32| {
        let s = LightShadows::new(true, if soft { radius } else { 0.0 }).unwrap();
        if soft {
            s
        } else {
            s.with_filter(false, 1).unwrap()
        }
    };
    match kind {
        Kind::Directional => {
            let mut light =
                DirectionalLight::new(Vec3::new(-0.9, -1.0, 0.1), Vec3::splat(0.9)).unwrap();
            light.shadows = settings(0.1);
            world.spawn((light,));
        }
        Kind::Spot => {
            let position = Vec3::new(3.0, 5.0, 1.6);
            let mut light = SpotLight::new(
                position,
                Vec3::new(-0.3, 0.0, 0.8) - position,
                Vec3::splat(1.6),
                Attenuation::new(1.0, 0.1).unwrap(),
                SpotCone::new(40.0, 2.0).unwrap(),
            )
            .unwrap();
            light.shadows = settings(0.3);
            world.spawn((light,));
        }
        Kind::Point => {
            let mut light = PointLight::new(
                Vec3::new(1.6, 3.4, 1.6),
                Vec3::splat(1.8),
                Attenuation::new(1.0, 0.2).unwrap(),
            )
            .unwrap();
            light.shadows = settings(0.25);
            world.spawn((light,));
        }
    }
    world
}

fn camera() -> Camera {
    let (eye, target) = (Vec3::new(0.0, 3.2, 5.0), Vec3::new(0.0, 0.4, 0.0));
    Camera::perspective(eye, target, 45.0, 0.1, 100.0).unwrap()
}

#[test]
fn shadow_golden_images_match_their_references() {
    let mut failures = Vec::new();
    for (name, kind, soft) in CASES {
        let world = scene(kind, soft);
        let mut framebuffer = Framebuffer::new(WIDTH, HEIGHT).unwrap();
        let stats = render(
            &world,
            &camera(),
            &mut framebuffer,
            &RenderOptions::default(),
        );
        let pass = stats
            .passes
            .iter()
            .find(|p| p.pass.to_string() == "shadow:light[0]")
            .expect("the light has a shadow pass");
        assert_eq!(pass.reason.to_string(), "rendered", "{name}");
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
    for (name, kind, soft) in CASES {
        let world = scene(kind, soft);
        let options = RenderOptions::default();
        match compare_kernels(name, &world, &camera(), &options, true, (WIDTH, HEIGHT)) {
            Ok(differing) => eprintln!("{name}: {differing} channels one level apart"),
            Err(failure) => failures.push(failure),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
