//! The width of a PCSS penumbra against a ray cast of a sphere light
//! (docs/MODEL.md §8): a light of radius R at height H over the straight
//! edge of a blocker at height h casts on the floor a penumbra about
//! 2R·h/(H − h) wide.

use glam::Vec3;
use hecs::World;
use umbra_raster::Rasterizer;
use umbra_scene::{
    Attenuation, Camera, LightShadows, Material, Mesh, PointLight, Transform, shapes,
};
use umbra_shadow::{ShadowLight, ShadowLightEntry, ShadowMaps};

/// Light radius, light height, blocker height (world units).
const R: f32 = 0.25;
const H: f32 = 4.0;
const BLOCKER: f32 = 1.0;
/// The blocker is the square x ∈ [−5, 0], z ∈ [−2.5, 2.5] at height h:
/// its edge x = 0 lies right under the light.
const BLOCKER_SIZE: f32 = 5.0;

/// The fraction of a sphere light of radius [`R`] at (0, [`H`], 0) that
/// the floor point (x, 0, 0) sees past the blocker: rays to a dense grid
/// of points on the light's disk (facing the point), each tested against
/// the blocker's plane.
fn ray_cast_visibility(x: f32) -> f32 {
    let p = Vec3::new(x, 0.0, 0.0);
    let light = Vec3::new(0.0, H, 0.0);
    let axis = (light - p).normalize();
    let (u, v) = axis.any_orthonormal_pair();
    let n = 200;
    let (mut seen, mut total) = (0u32, 0u32);
    for i in 0..n {
        for j in 0..n {
            let a = (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
            let b = (j as f32 + 0.5) / n as f32 * 2.0 - 1.0;
            if a * a + b * b > 1.0 {
                continue;
            }
            let q = light + R * (a * u + b * v);
            let t = BLOCKER / q.y;
            let hit = p + t * (q - p);
            let blocked = hit.x < 0.0 && hit.x > -BLOCKER_SIZE && hit.z.abs() < BLOCKER_SIZE / 2.0;
            total += 1;
            seen += u32::from(!blocked);
        }
    }
    seen as f32 / total as f32
}

/// The distance between where `visibility` (sampled at `xs`, rising)
/// first passes 10 % and first passes 90 %.
fn width_10_90(xs: &[f32], visibility: &[f32]) -> f32 {
    let crossing = |level: f32| {
        let k = visibility
            .iter()
            .position(|&v| v >= level)
            .expect("the profile reaches the level");
        assert!(k > 0, "the profile starts above {level}");
        let (v0, v1) = (visibility[k - 1], visibility[k]);
        xs[k - 1] + (level - v0) / (v1 - v0) * (xs[k] - xs[k - 1])
    };
    crossing(0.9) - crossing(0.1)
}

#[test]
fn pcss_penumbra_width_matches_a_ray_cast_sphere_light() {
    let mut world = World::new();
    world.spawn((
        Transform::from_translation(Vec3::ZERO),
        Mesh::new(shapes::plane(10.0, 4).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-BLOCKER_SIZE / 2.0, BLOCKER, 0.0)),
        Mesh::new(shapes::plane(BLOCKER_SIZE, 4).unwrap()),
        Material::default(),
    ));
    let camera = Camera::perspective(
        Vec3::new(0.0, 3.0, 4.0),
        Vec3::new(0.0, 0.0, 0.0),
        45.0,
        0.1,
        100.0,
    )
    .unwrap();
    let mut light = ShadowLight::point(
        &PointLight::new(Vec3::new(0.0, H, 0.0), Vec3::ONE, Attenuation::NONE).unwrap(),
    )
    .unwrap();
    light.settings = LightShadows::new(true, R)
        .unwrap()
        .with_filter(true, 3)
        .unwrap()
        .with_map_size(1024)
        .unwrap();
    let mut maps = ShadowMaps::default();
    maps.update(
        &world,
        &camera,
        4.0 / 3.0,
        &[ShadowLightEntry {
            entity: None,
            light,
        }],
        &mut Rasterizer::default(),
    );

    let xs: Vec<f32> = (0..=240).map(|i| -0.3 + 0.6 * i as f32 / 240.0).collect();
    let reference: Vec<f32> = xs.iter().map(|&x| ray_cast_visibility(x)).collect();
    let pcss: Vec<f32> = xs
        .iter()
        .map(|&x| maps.visibility(0, Vec3::new(x, 0.0, 0.0), Vec3::Y))
        .collect();
    let expected = 2.0 * R * BLOCKER / (H - BLOCKER);
    let reference_width = width_10_90(&xs, &reference);
    let pcss_width = width_10_90(&xs, &pcss);
    // The ray cast's 10–90 % width is that of a disk cut by a moving line:
    // 0.69 of the full penumbra.
    assert!(
        (reference_width / expected - 0.69).abs() < 0.05,
        "ray cast: {reference_width} of a full width {expected}"
    );
    let ratio = pcss_width / reference_width;
    eprintln!(
        "penumbra 10–90 %: ray cast {reference_width:.4}, PCSS {pcss_width:.4} (ratio {ratio:.3}); full width 2R·h/(H − h) = {expected:.4}"
    );
    // The box filter is PCSS_BOX_FRACTION of the full width, so that its
    // linear ramp has the sphere light's 10–90 % width: 1.0 by theory
    // (the blocker estimate adds a little).
    assert!(
        (0.9..=1.15).contains(&ratio),
        "PCSS penumbra {pcss_width} against the ray cast's {reference_width} (ratio {ratio})"
    );
}
