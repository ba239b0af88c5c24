//! The fast lookup (taps stepped in texel space) against the reference
//! (every tap through the map's projection), per light kind and filter.

use glam::Vec3;
use hecs::World;
use umbra_raster::Rasterizer;
use umbra_scene::{
    Attenuation, Camera, DirectionalLight, LightShadows, Material, Mesh, PointLight, Projection,
    SpotCone, SpotLight, Transform, shapes,
};
use umbra_shadow::{ShadowLight, ShadowLightEntry, ShadowMaps};

fn scene() -> World {
    let mut world = World::new();
    let objects = [
        (Vec3::ZERO, shapes::plane(8.0, 8).unwrap()),
        (Vec3::new(-1.3, 0.6, 0.3), shapes::sphere(0.6, 32).unwrap()),
        (
            Vec3::new(0.0, 0.8, -0.5),
            shapes::torus(0.5, 0.2, 32, 16).unwrap(),
        ),
        (Vec3::new(1.2, 0.5, 0.2), shapes::cube(1.0).unwrap()),
    ];
    for (at, mesh) in objects {
        world.spawn((
            Transform::from_translation(at),
            Mesh::new(mesh),
            Material::default(),
        ));
    }
    world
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

/// Receivers: the floor, and points on a sphere around the light's casters
/// with normals facing every way (for a point light, across cube faces).
fn receivers() -> Vec<(Vec3, Vec3)> {
    let mut points = Vec::new();
    for i in 0..80 * 80 {
        let (x, z) = ((i % 80) as f32 / 79.0, (i / 80) as f32 / 79.0);
        points.push((Vec3::new(-3.0 + 6.0 * x, 0.0, -3.0 + 6.0 * z), Vec3::Y));
    }
    for i in 0..2000 {
        let t = i as f32 * 2.399_963;
        let y = 1.0 - 2.0 * (i as f32 + 0.5) / 2000.0;
        let r = (1.0 - y * y).sqrt();
        let normal = Vec3::new(r * t.cos(), y, r * t.sin());
        points.push((Vec3::new(-1.3, 0.6, 0.3) + 0.6 * normal, normal));
    }
    points
}

#[test]
fn fast_lookups_agree_with_the_reference() {
    let camera = Camera::new(
        Vec3::new(0.0, 3.2, 5.0),
        Vec3::new(0.0, 0.4, 0.0),
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 45.0 },
        0.1,
        100.0,
    )
    .unwrap();
    let world = scene();
    let mut rasterizer = Rasterizer::default();
    let points = receivers();
    let mut failures = Vec::new();
    for kind in ["directional", "spot", "point"] {
        for (filter, radius, soft, kernel) in [
            ("hard", 0.0, false, 1),
            ("pcf3", 0.0, false, 3),
            ("pcf7", 0.0, false, 7),
            ("pcss", 0.15, true, 3),
        ] {
            let settings = LightShadows::new(true, radius)
                .unwrap()
                .with_filter(soft, kernel)
                .unwrap()
                .with_map_size(512)
                .unwrap();
            let lights = [ShadowLightEntry {
                entity: None,
                light: light(kind, settings),
            }];
            let mut maps = ShadowMaps::default();
            maps.update(&world, &camera, 4.0 / 3.0, &lights, &mut rasterizer);
            let map = maps.map(0).expect("casters are in reach");
            let (mut differing, mut worst, mut shadowed) = (0usize, 0.0f32, 0usize);
            for &(pos, normal) in &points {
                let fast = map.visibility(pos, normal);
                let reference = map.visibility_reference(pos, normal);
                assert!((0.0..=1.0).contains(&fast), "{kind} {filter}: {fast}");
                shadowed += usize::from(reference < 1.0);
                let diff = (fast - reference).abs();
                differing += usize::from(diff > 0.0);
                worst = worst.max(diff);
            }
            // Rounding may move a tap lying on a texel edge to the next
            // texel: allowed for one receiver in a thousand (none seen so
            // far).
            if shadowed == 0 || differing * 1000 > points.len() {
                failures.push(format!(
                    "{kind} {filter}: {shadowed} shadowed, {differing} of {} differ, worst {worst}",
                    points.len()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
