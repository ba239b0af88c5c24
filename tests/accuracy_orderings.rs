//! The orderings `umbra accuracy` reports, each a test on a small scene
//! measured against the exact reference (docs/MODEL.md §12, the built-in
//! shapes' true surfaces): error falls as tessellation rises; Phong beats
//! Gouraud beats flat; shadow error falls with map size; PCSS penumbrae
//! are as wide as the sphere light's (10–90 %, within 5 %); the planner's default budget stays
//! within a level of exhaustive; affine interpolation is worse than
//! perspective-correct under a wide lens; threads change no pixel.

use std::sync::atomic::AtomicUsize;

use glam::Vec3;
use umbra::raster::{Framebuffer, Interpolation};
use umbra::reference::{
    Geometry, ImageError, ReferenceImage, ReferenceOptions, ReferenceScene, ShadowMode,
};
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Encoding, LightShadows, Material,
    MaterialParams, Mesh, PointLight, ShadowFlags, Shape, Transform,
};
use umbra::shade::{RenderOptions, Renderer, ShadowOverrides, ShadowQuality, View, encode_rgba8};

const BACKGROUND: Vec3 = Vec3::ZERO;

fn shiny() -> Material {
    Material::new(MaterialParams {
        ka: 0.2,
        kd: 0.5,
        ks: 0.3,
        diffuse: Vec3::new(0.8, 0.5, 0.3),
        specular: Vec3::ONE,
        shininess: 20.0,
    })
    .unwrap()
}

/// Spawns `shape` placed by `transform`, its mesh built from it.
fn spawn_shape(world: &mut World, shape: Shape, transform: Transform, material: Material) {
    world.spawn((transform, Mesh::new(shape.mesh().unwrap()), material, shape));
}

fn frame(world: &World, camera: &Camera, size: (u32, u32), options: &RenderOptions) -> Vec<u8> {
    let mut framebuffer = Framebuffer::new(size.0, size.1).unwrap();
    let options = RenderOptions {
        background: BACKGROUND,
        ..*options
    };
    Renderer::default().render(world, camera, &mut framebuffer, &options);
    let encoding = if options.view == View::Color {
        Encoding::Srgb
    } else {
        Encoding::Linear
    };
    encode_rgba8(&framebuffer, encoding)
}

fn exact(world: &World, camera: &Camera, size: (u32, u32), shadows: ShadowMode) -> ReferenceImage {
    let scene = ReferenceScene::new(world, camera, size, BACKGROUND, shadows, Geometry::Analytic);
    umbra::reference::render(&scene, &ReferenceOptions::default(), &AtomicUsize::new(0))
}

fn error(image: &[u8], reference: &ReferenceImage) -> ImageError {
    ImageError::between(image, &reference.encode_rgba8(Encoding::Srgb)).unwrap()
}

/// A sphere of `segments` under a sun and a point light, no shadows.
fn sphere_scene(segments: u32) -> (World, Camera) {
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(0.15)).unwrap(),));
    world.spawn((DirectionalLight::new(Vec3::new(-0.4, -1.0, -0.6), Vec3::splat(0.8)).unwrap(),));
    world.spawn((PointLight::new(
        Vec3::new(2.0, 1.5, 2.5),
        Vec3::splat(0.9),
        Attenuation::new(1.0, 0.1).unwrap(),
    )
    .unwrap(),));
    let sphere = Shape::Sphere {
        radius: 1.0,
        segments,
    };
    spawn_shape(&mut world, sphere, Transform::default(), shiny());
    let camera =
        Camera::perspective(Vec3::new(0.0, 0.8, 3.5), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
    (world, camera)
}

fn shaded(shading: umbra::scene::Shading) -> RenderOptions {
    RenderOptions {
        shading: Some(shading),
        ..RenderOptions::default()
    }
}

#[test]
fn error_falls_as_tessellation_rises_for_gouraud_and_phong() {
    use umbra::scene::Shading;
    let size = (96, 96);
    for shading in [Shading::Gouraud, Shading::Phong] {
        let mut errors = Vec::new();
        for segments in [6, 12, 24, 48, 96] {
            let (world, camera) = sphere_scene(segments);
            let reference = exact(&world, &camera, size, ShadowMode::Off);
            let e = error(&frame(&world, &camera, size, &shaded(shading)), &reference);
            errors.push(e.mean);
        }
        assert!(
            errors.windows(2).all(|w| w[1] < w[0]),
            "{shading:?}: mean errors {errors:?} must fall as segments double"
        );
    }
}

#[test]
fn phong_beats_gouraud_beats_flat_on_a_coarse_sphere() {
    use umbra::scene::Shading;
    let size = (96, 96);
    let (world, camera) = sphere_scene(12);
    let reference = exact(&world, &camera, size, ShadowMode::Off);
    let mean = |shading| error(&frame(&world, &camera, size, &shaded(shading)), &reference).mean;
    let (flat, gouraud, phong) = (
        mean(Shading::Flat),
        mean(Shading::Gouraud),
        mean(Shading::Phong),
    );
    assert!(
        phong < gouraud && gouraud < flat,
        "flat {flat}, Gouraud {gouraud}, Phong {phong}"
    );
}

/// A floor and a cube over it under a point light of radius `radius`,
/// seen from above-front.
fn shadow_scene(radius: f32) -> (World, Camera) {
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(0.1)).unwrap(),));
    let mut light = PointLight::new(
        Vec3::new(0.5, 4.0, 0.3),
        Vec3::splat(1.0),
        Attenuation::NONE,
    )
    .unwrap();
    light.shadows = LightShadows::new(true, radius).unwrap();
    world.spawn((light,));
    spawn_shape(
        &mut world,
        Shape::Plane {
            size: 8.0,
            subdivisions: 1,
        },
        Transform::default(),
        Material::default(),
    );
    spawn_shape(
        &mut world,
        Shape::Cube { size: 1.0 },
        Transform::from_translation(Vec3::new(0.0, 1.2, 0.0))
            .with_rotation_deg(Vec3::new(0.0, 30.0, 0.0)),
        Material::default(),
    );
    let camera =
        Camera::perspective(Vec3::new(0.0, 5.0, 4.0), Vec3::ZERO, 50.0, 0.1, 100.0).unwrap();
    (world, camera)
}

#[test]
fn shadow_error_falls_with_map_size() {
    let size = (128, 96);
    let (world, camera) = shadow_scene(0.0);
    let reference = exact(&world, &camera, size, ShadowMode::Scene);
    let mut errors = Vec::new();
    for map_size in [64, 256, 1024] {
        let options = RenderOptions {
            shadows: ShadowOverrides {
                quality: ShadowQuality::Hard,
                map_size: Some(map_size),
                ..ShadowOverrides::default()
            },
            ..RenderOptions::default()
        };
        let e = error(&frame(&world, &camera, size, &options), &reference);
        errors.push(e.over_one_percent);
    }
    assert!(
        errors.windows(2).all(|w| w[1] < w[0]),
        "% of pixels more than a level off at 64², 256², 1024²: {errors:?}"
    );
}

/// The floor under a half-plane blocker (z < 0, at height 1) and a sphere
/// light of `radius` at height 4 over its edge, seen straight down by an
/// orthographic camera one unit across (its rows run along z): the
/// floor's visibility along the middle row, from Umbra's shadow-mask view and from the reference (the
/// shadowed image over the unshadowed one).
fn penumbra_profiles(radius: f32) -> (Vec<f64>, Vec<f64>) {
    let mut world = World::new();
    let mut light =
        PointLight::new(Vec3::new(0.0, 4.0, 0.0), Vec3::ONE, Attenuation::NONE).unwrap();
    light.shadows = LightShadows::new(true, radius)
        .unwrap()
        .with_filter(true, 3)
        .unwrap()
        .with_map_size(1024)
        .unwrap();
    world.spawn((light,));
    let floor = Shape::Plane {
        size: 20.0,
        subdivisions: 1,
    };
    world.spawn((
        Transform::default(),
        Mesh::new(floor.mesh().unwrap()),
        Material::default(),
        floor,
        ShadowFlags {
            casts: false,
            receives: true,
        },
    ));
    // Facing down, so that the camera above sees the floor past it (both
    // sides of a caster block the light).
    spawn_shape(
        &mut world,
        Shape::Plane {
            size: 10.0,
            subdivisions: 1,
        },
        Transform::from_translation(Vec3::new(0.0, 1.0, -5.0))
            .with_rotation_deg(Vec3::new(180.0, 0.0, 0.0)),
        Material::default(),
    );
    // 256 × 8 pixels over 1 × 1/32 of the floor.
    let size = (256, 8);
    let camera = Camera::orthographic(
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::ZERO,
        size.1 as f32 / size.0 as f32,
        0.1,
        100.0,
    )
    .unwrap();
    let options = RenderOptions {
        view: View::ShadowMask,
        shadows: ShadowOverrides {
            pcss_taps: Some(48),
            ..ShadowOverrides::default()
        },
        ..RenderOptions::default()
    };
    let mask = frame(&world, &camera, size, &options);
    let row = size.1 / 2;
    let umbra: Vec<f64> = (0..size.0)
        .map(|i| f64::from(mask[((row * size.0 + i) * 4) as usize]) / 255.0)
        .collect();
    let soft = exact(&world, &camera, size, ShadowMode::Scene);
    let lit = exact(&world, &camera, size, ShadowMode::Off);
    let reference: Vec<f64> = (0..size.0)
        .map(|i| soft.linear(i, row).unwrap()[0] / lit.linear(i, row).unwrap()[0])
        .collect();
    (umbra, reference)
}

/// Pixels between where a profile that rises from shadow to light first
/// passes 10 % and first passes 90 %, or falls (read it from the other
/// end).
fn width_10_90(profile: &[f64]) -> f64 {
    let rising: Vec<f64> = if profile[0] < profile[profile.len() - 1] {
        profile.to_vec()
    } else {
        profile.iter().rev().copied().collect()
    };
    let crossing = |level: f64| {
        let k = rising
            .iter()
            .position(|&v| v >= level)
            .expect("the profile reaches the level");
        assert!(k > 0, "the profile starts above {level}: {rising:?}");
        let (v0, v1) = (rising[k - 1], rising[k]);
        (k - 1) as f64 + (level - v0) / (v1 - v0)
    };
    crossing(0.9) - crossing(0.1)
}

#[test]
fn pcss_penumbrae_are_as_wide_as_the_sphere_lights() {
    for radius in [0.1, 0.2, 0.3, 0.4, 0.5] {
        let (umbra, reference) = penumbra_profiles(radius);
        let (ours, exact) = (width_10_90(&umbra), width_10_90(&reference));
        eprintln!(
            "R = {radius}: PCSS {ours:.2} px, reference {exact:.2} px ({:+.1} %)",
            100.0 * (ours / exact - 1.0)
        );
        // The full width 2R·h/(H − h) is 2R/3 world units, 256 px a unit;
        // a sphere light's 10–90 % width is 0.69 of it.
        let expected = 0.687 * 2.0 * f64::from(radius) / 3.0 * 256.0;
        assert!(
            (exact / expected - 1.0).abs() < 0.05,
            "R = {radius}: the reference's width {exact} px, by theory {expected}"
        );
        // Measured −2.7 % to +2.1 % (the issue asks for 15 %).
        assert!(
            (ours / exact - 1.0).abs() <= 0.05,
            "R = {radius}: PCSS {ours:.1} px against the reference's {exact:.1} px"
        );
    }
}

#[test]
fn the_default_planner_budget_stays_within_a_level_of_exhaustive() {
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(0.05)).unwrap(),));
    // Sixty-four dim lamps in a ring, most too far from most of the floor
    // to matter: what the planner skips.
    for k in 0..64 {
        let a = k as f32 * std::f32::consts::TAU / 64.0;
        let position = Vec3::new(6.0 * a.cos(), 0.6, 6.0 * a.sin());
        world.spawn((PointLight::new(
            position,
            Vec3::splat(0.4),
            Attenuation::new(1.0, 2.0).unwrap(),
        )
        .unwrap(),));
    }
    spawn_shape(
        &mut world,
        Shape::Plane {
            size: 16.0,
            subdivisions: 8,
        },
        Transform::default(),
        shiny(),
    );
    spawn_shape(
        &mut world,
        Shape::Sphere {
            radius: 1.0,
            segments: 32,
        },
        Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        shiny(),
    );
    let camera =
        Camera::perspective(Vec3::new(0.0, 6.0, 9.0), Vec3::ZERO, 50.0, 0.1, 100.0).unwrap();
    let size = (128, 96);
    let planned = frame(&world, &camera, size, &RenderOptions::default());
    let exhaustive = frame(
        &world,
        &camera,
        size,
        &RenderOptions {
            exhaustive: true,
            ..RenderOptions::default()
        },
    );
    let e = ImageError::between(&planned, &exhaustive).unwrap();
    assert!(e.max <= 1, "planned against exhaustive: {e:?}");
}

#[test]
fn affine_interpolation_is_worse_than_perspective_correct_under_a_wide_lens() {
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(0.1)).unwrap(),));
    world.spawn((PointLight::new(
        Vec3::new(0.5, 1.0, -1.0),
        Vec3::splat(1.0),
        Attenuation::new(1.0, 0.5).unwrap(),
    )
    .unwrap(),));
    // One quad of a floor, so interpolation spans the whole view.
    spawn_shape(
        &mut world,
        Shape::Plane {
            size: 12.0,
            subdivisions: 1,
        },
        Transform::default(),
        shiny(),
    );
    let camera = Camera::perspective(
        Vec3::new(0.0, 1.2, 3.0),
        Vec3::new(0.0, 0.0, -2.0),
        100.0,
        0.1,
        100.0,
    )
    .unwrap();
    let size = (128, 96);
    let reference = exact(&world, &camera, size, ShadowMode::Off);
    let with = |interpolation| {
        let options = RenderOptions {
            shading: Some(umbra::scene::Shading::Phong),
            interpolation,
            ..RenderOptions::default()
        };
        error(&frame(&world, &camera, size, &options), &reference).mean
    };
    let (affine, perspective) = (
        with(Interpolation::Affine),
        with(Interpolation::Perspective),
    );
    assert!(
        affine > 2.0 * perspective + 0.05,
        "affine {affine} against perspective-correct {perspective}"
    );
}

#[test]
fn threads_change_no_pixel() {
    let (world, camera) = shadow_scene(0.2);
    let size = (128, 96);
    let with = |threads| {
        let options = RenderOptions {
            threads: Some(threads),
            ..RenderOptions::default()
        };
        frame(&world, &camera, size, &options)
    };
    assert!(with(1) == with(2), "1 and 2 threads give different images");
}
