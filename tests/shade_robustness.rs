//! Hard cases of the renderer: no NaN or infinity may reach a pixel, the
//! image must not depend on the thread count, and a reused `Renderer` must
//! draw exactly what a fresh one draws.

use glam::{Quat, Vec3};
use umbra::raster::{Framebuffer, Interpolation};
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Material, MaterialParams, Mesh, MeshData,
    PointLight, Projection, Shading, SpotCone, SpotLight, Transform, shapes,
};
use umbra::shade::{RenderOptions, Renderer, View, render};

fn material(shininess: f32) -> Material {
    Material::new(MaterialParams {
        ka: 0.1,
        kd: 0.5,
        ks: 0.4,
        diffuse: Vec3::new(0.9, 0.6, 0.3),
        specular: Vec3::ONE,
        shininess,
    })
    .unwrap()
}

/// The test lens (60°, infinite far plane) from `eye` towards `target`,
/// `up` as given.
fn perspective(eye: Vec3, target: Vec3, up: Vec3) -> Camera {
    let lens = Projection::Perspective { fov_y_deg: 60.0 };
    Camera::new(eye, target, up, lens, 0.05, f32::INFINITY).unwrap()
}

fn default_camera() -> Camera {
    perspective(Vec3::new(0.5, 2.0, 4.0), Vec3::ZERO, Vec3::Y)
}

fn spot(position: Vec3, direction: Vec3, cutoff_deg: f32, exponent: f32) -> SpotLight {
    SpotLight::new(
        position,
        direction,
        Vec3::ONE,
        Attenuation::new(1.0, 0.5).unwrap(),
        SpotCone::new(cutoff_deg, exponent).unwrap(),
    )
    .unwrap()
}

fn point(position: Vec3, intensity: f32) -> PointLight {
    PointLight::new(position, Vec3::splat(intensity), Attenuation::NONE).unwrap()
}

/// A floor and a sphere lit by one light of each kind.
fn base_world(shininess: f32) -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(6.0, 6).unwrap()),
        material(shininess),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        Mesh::new(shapes::sphere(1.0, 24).unwrap()),
        material(shininess),
    ));
    world.spawn((AmbientLight::new(Vec3::splat(0.1)).unwrap(),));
    world.spawn((DirectionalLight::new(Vec3::new(-1.0, -2.0, -0.5), Vec3::ONE).unwrap(),));
    world
}

/// A mesh with a triangle whose corners repeat, a collinear one, a sliver
/// and one good triangle; vertex 5 belongs to degenerate triangles only
/// and so has a zero normal.
fn degenerate_mesh() -> MeshData {
    MeshData::new(
        vec![
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.5, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 1e-7, 0.0),
            Vec3::new(3.0, 3.0, 0.0),
        ],
        None,
        None,
        vec![
            [0, 1, 2],
            [0, 0, 1],
            [0, 1, 3],
            [0, 3, 4],
            [5, 5, 5],
            [2, 5, 5],
        ],
    )
    .unwrap()
}

/// (name, world, camera): scenes built around one hard case each.
fn hard_cases() -> Vec<(&'static str, World, Camera)> {
    let mut cases = Vec::new();

    // The fuzzer's sliver (below), seen from near the origin: it runs past
    // the eye, through the near plane and the guard band.
    cases.push(("a vertex at 2.1e30", huge_vertex().world, default_camera()));

    // Lights exactly at mesh vertices: the sphere's north pole (0, 2, 0),
    // a floor corner-grid vertex (1, 0, 1), the sphere's equator (1, 1, 0).
    let mut world = base_world(32.0);
    world.spawn((point(Vec3::new(0.0, 2.0, 0.0), 2.0),));
    world.spawn((spot(Vec3::new(1.0, 0.0, 1.0), Vec3::Y, 90.0, 0.0),));
    world.spawn((spot(Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Y, 90.0, 10_000.0),));
    cases.push(("lights at vertices", world, default_camera()));

    let mut world = base_world(10_000.0);
    world.spawn((spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 30.0, 10_000.0),));
    cases.push((
        "shininess and spot exponent 10 000",
        world,
        default_camera(),
    ));

    let mut world = base_world(0.0);
    world.spawn((spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 90.0, 0.0),));
    cases.push(("shininess and spot exponent 0", world, default_camera()));

    let mut world = base_world(16.0);
    for scale in [
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.0, 1.0, 1.0),
    ] {
        world.spawn((
            Transform::from_translation(Vec3::new(0.0, 1.5, 1.0)).with_scale(scale),
            Mesh::new(shapes::torus(0.8, 0.3, 16, 8).unwrap()),
            material(16.0),
        ));
    }
    cases.push(("zero-scale transforms", world, default_camera()));

    let mut world = base_world(16.0);
    world.spawn((
        Transform::from_translation(Vec3::new(-1.0, 1.0, 1.0))
            .with_scale(Vec3::new(-1.0, 1.0, 1.0)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        material(16.0),
    ));
    world.spawn((
        Transform {
            translation: Vec3::new(1.0, 1.0, 1.0),
            rotation: Quat::from_rotation_z(0.3),
            scale: Vec3::new(1e-20, 1e20, 1.0),
        },
        Mesh::new(shapes::sphere(1.0, 12).unwrap()),
        material(16.0),
    ));
    cases.push(("mirrored and extreme scales", world, default_camera()));

    let mut world = base_world(16.0);
    world.spawn((
        Transform::from_translation(Vec3::new(-1.0, 0.5, 1.5)),
        Mesh::new(degenerate_mesh()),
        material(16.0),
    ));
    world.spawn((point(
        Vec3::new(3.0, 3.0, 0.0) + Vec3::new(-1.0, 0.5, 1.5),
        1.0,
    ),));
    cases.push(("degenerate triangles", world, default_camera()));

    for up in [Vec3::Y, Vec3::NEG_Y] {
        cases.push((
            "camera looking straight down its up vector",
            base_world(16.0),
            perspective(Vec3::new(0.0, 6.0, 0.0), Vec3::ZERO, up),
        ));
    }
    cases.push((
        "camera inside the sphere",
        base_world(16.0),
        perspective(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0), Vec3::Y),
    ));

    let mut world = base_world(16.0);
    for _ in 0..4 {
        world.spawn((DirectionalLight::new(Vec3::NEG_Y, Vec3::splat(f32::MAX)).unwrap(),));
        world.spawn((point(Vec3::new(0.0, 3.0, 0.0), f32::MAX),));
    }
    cases.push(("intensities that overflow", world, default_camera()));

    let mut world = base_world(16.0);
    let mut animated = point(Vec3::ZERO, 1.0);
    animated.position = Vec3::NAN;
    animated.intensity = Vec3::new(f32::NAN, f32::INFINITY, -1.0);
    world.spawn((animated,));
    let mut turned = DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap();
    turned.direction = Vec3::ZERO;
    world.spawn((turned,));
    cases.push(("lights animated into nonsense", world, default_camera()));

    cases
}

/// Every combination of view, shading and interpolation worth drawing.
fn all_options() -> Vec<RenderOptions> {
    let mut options = Vec::new();
    for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
        for view in View::ALL {
            let shadings: &[Shading] = if view == View::Color {
                &Shading::ALL
            } else {
                &[Shading::Phong]
            };
            for &shading in shadings {
                options.push(RenderOptions {
                    shading: Some(shading),
                    interpolation,
                    view,
                    ..RenderOptions::default()
                });
            }
        }
    }
    options
}

/// Found by umbra-fuzz: concave.obj with one vertex moved to z = 2.1e30,
/// as a bare model (framed whole, the default rig).
fn huge_vertex() -> umbra::assets::LoadedScene {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models/huge_vertex.obj");
    umbra::assets::load(&path, &umbra::assets::LoadOptions::default()).unwrap()
}

#[test]
fn a_vertex_at_2e30_framed_whole_is_clipped_within_the_fixed_point_range() {
    // Clipping against the guard band computed a vertex far outside it
    // (the rounding of 1e30 beside 1), and setup's i64 edge arithmetic
    // overflowed: a panic with overflow checks, garbage without. Framed
    // whole, the sliver is far thinner than a pixel: nothing to draw, and
    // nothing that is not finite.
    let scene = huge_vertex();
    let mut renderer = Renderer::default();
    let mut framebuffer = Framebuffer::new(48, 32).unwrap();
    for options in all_options() {
        renderer.render(&scene.world, &scene.camera, &mut framebuffer, &options);
        assert!(
            framebuffer.color_rows().iter().all(|c| c.is_finite()),
            "{options:?}"
        );
        assert!(
            framebuffer.depth_rows().iter().all(|d| d.is_finite()),
            "{options:?}"
        );
    }
}

#[test]
fn no_nan_or_infinity_reaches_a_pixel() {
    let mut renderer = Renderer::default();
    let mut framebuffer = Framebuffer::new(96, 64).unwrap();
    for (name, world, camera) in hard_cases() {
        let mut drawn = 0;
        for options in all_options() {
            let stats = renderer.render(&world, &camera, &mut framebuffer, &options);
            drawn += stats.fragments_shaded();
            for (i, c) in framebuffer.color_rows().iter().enumerate() {
                assert!(c.is_finite(), "{name}, {options:?}: pixel {i} is {c}");
            }
            for (i, d) in framebuffer.depth_rows().iter().enumerate() {
                assert!(d.is_finite(), "{name}, {options:?}: depth {i} is {d}");
            }
        }
        assert!(drawn > 0, "{name}: nothing was drawn");
    }
}

/// A scene big enough for parallel triangle setup (over 2048 triangles)
/// and several tiles, lit by every kind of light.
fn busy_world() -> World {
    let mut world = base_world(24.0);
    world.spawn((
        Transform::from_translation(Vec3::new(1.5, 0.6, 0.5)),
        Mesh::new(shapes::torus(0.5, 0.2, 64, 32).unwrap()),
        material(24.0),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.5, 1.0, 0.0)),
        Mesh::new(shapes::sphere(0.8, 96).unwrap()),
        material(24.0),
        Shading::Gouraud,
    ));
    world.spawn((point(Vec3::new(1.0, 2.0, 2.0), 2.0),));
    world.spawn((spot(
        Vec3::new(0.0, 4.0, 1.0),
        Vec3::new(0.0, -1.0, -0.2),
        25.0,
        4.0,
    ),));
    world
}

#[test]
fn one_and_two_threads_give_bit_identical_frames() {
    let world = busy_world();
    let camera = default_camera();
    let mut one = Renderer::default();
    let mut two = Renderer::default();
    let mut framebuffer = Framebuffer::new(200, 150).unwrap();
    for options in all_options() {
        let frame = |renderer: &mut Renderer, framebuffer: &mut Framebuffer, threads| {
            let options = RenderOptions {
                threads: Some(threads),
                ..options
            };
            let stats = renderer.render(&world, &camera, framebuffer, &options);
            assert_eq!(stats.threads, threads);
            assert!(stats.raster.submitted > 2048);
            framebuffer
                .color_rows()
                .iter()
                .flat_map(|c| c.to_array().map(f32::to_bits))
                .collect::<Vec<u32>>()
        };
        let single = frame(&mut one, &mut framebuffer, 1);
        let double = frame(&mut two, &mut framebuffer, 2);
        assert!(single == double, "{options:?}: 1 and 2 threads differ");
    }
}

#[test]
fn a_reused_renderer_draws_what_a_fresh_one_draws() {
    let scenes = [busy_world(), base_world(8.0), busy_world()];
    let camera = default_camera();
    let mut renderer = Renderer::default();
    let mut reused = Framebuffer::new(120, 90).unwrap();
    let mut fresh = Framebuffer::new(120, 90).unwrap();
    for options in all_options() {
        for world in &scenes {
            renderer.render(world, &camera, &mut reused, &options);
            render(world, &camera, &mut fresh, &options);
            let bits = |f: &Framebuffer| -> Vec<u32> {
                f.color_rows()
                    .iter()
                    .flat_map(|c| c.to_array().map(f32::to_bits))
                    .collect()
            };
            assert!(bits(&reused) == bits(&fresh), "{options:?}");
        }
    }
}
