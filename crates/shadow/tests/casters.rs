//! A flat caster with every receiver on the light's side of its plane (a
//! floor under the objects standing on it) shadows nothing, so it is left
//! out of the map; leaving it out changes no lookup on the floor and
//! removes only false blockers on the objects.

mod common;

use common::{FILTERS, KINDS, camera, filtered, one_light, scene};
use glam::Vec3;
use hecs::World;
use umbra_raster::Rasterizer;
use umbra_scene::{Material, Mesh, Transform, shapes};
use umbra_shadow::ShadowMaps;

/// Casters of the one light's map and the map itself.
fn maps_of(world: &World, kind: &str, radius: f32, soft: bool, kernel: u32) -> (usize, ShadowMaps) {
    let settings = filtered(radius, soft, kernel).with_map_size(512).unwrap();
    let mut maps = ShadowMaps::default();
    let reports = maps.update(
        world,
        &camera(),
        common::ASPECT,
        &one_light(kind, settings),
        &mut Rasterizer::default(),
    );
    (reports[0].casters, maps)
}

/// Receivers on the floor (around the objects' contacts) and on the
/// objects, with their normals.
fn receivers() -> Vec<(Vec3, Vec3)> {
    let mut points = Vec::new();
    for i in 0..60 * 60 {
        let (x, z) = ((i % 60) as f32 / 59.0, (i / 60) as f32 / 59.0);
        points.push((Vec3::new(-2.5 + 5.0 * x, 0.0, -2.0 + 4.0 * z), Vec3::Y));
    }
    for i in 0..1500 {
        let t = i as f32 * 2.399_963;
        let y = 1.0 - 2.0 * (i as f32 + 0.5) / 1500.0;
        let r = (1.0 - y * y).sqrt();
        let normal = Vec3::new(r * t.cos(), y, r * t.sin());
        points.push((Vec3::new(-1.3, 0.6, 0.3) + 0.6 * normal, normal));
    }
    points
}

/// The common scene's floor carries a sphere, a torus and a cube that
/// stand on it: it is no caster. A small box hidden under the floor, in
/// reach of the light, makes it one (the floor can shadow that box).
/// Against the map with the floor in it:
/// - on the floor, every lookup is the same (the floor never shadows
///   itself);
/// - on the sphere, a hard or PCF lookup changes only towards lit: a
///   filter's taps follow the receiver's tangent plane, which near the
///   floor, or at the sphere's outline as the light sees it, reaches
///   depths beyond the floor, and there the floor's texels counted as
///   blockers that are not there;
/// - a PCSS lookup on the sphere may change either way, in few places:
///   the floor also moved the map's nearest distance, which sizes the
///   blocker search, and the blocker mean.
///
/// Measured (5 100 receivers, 1 500 on the sphere, every light kind):
/// hard 0 changed; PCF 3×3 up to 4, 7×7 up to 54, all lighter; PCSS up
/// to 26, by at most 0.20.
#[test]
fn a_floor_under_its_objects_is_no_caster_and_leaving_it_out_only_removes_false_blockers() {
    let (world, _) = scene(32);
    let (mut hidden, _) = scene(32);
    hidden.spawn((
        Transform::from_translation(Vec3::new(-0.2, -0.3, 0.1)),
        Mesh::new(shapes::cube(0.2).unwrap()),
        Material::default(),
    ));
    let points = receivers();
    let mut failures = Vec::new();
    for kind in KINDS {
        for (filter, radius, soft, kernel) in FILTERS {
            let (casters, without) = maps_of(&world, kind, radius, soft, kernel);
            let (casters_hidden, with) = maps_of(&hidden, kind, radius, soft, kernel);
            // Sphere, torus and cube; then also the hidden box and the floor.
            assert_eq!((casters, casters_hidden), (3, 5), "{kind} {filter}");
            let (without, with) = (without.map(0).unwrap(), with.map(0).unwrap());
            let (mut changed, mut worst, mut shadowed) = (0usize, 0.0f32, 0usize);
            for &(pos, normal) in &points {
                let (a, b) = (
                    without.visibility(pos, normal),
                    with.visibility(pos, normal),
                );
                shadowed += usize::from(a < 1.0);
                if a == b {
                    continue;
                }
                changed += 1;
                worst = worst.max((a - b).abs());
                let on_floor = pos.y == 0.0;
                if on_floor || (filter != "pcss" && a < b) {
                    failures.push(format!(
                        "{kind} {filter} at {pos}, normal {normal}: {a} without the floor, {b} with it"
                    ));
                }
            }
            let most = match filter {
                "hard" => 0,
                "pcf3" => 4,
                _ => 60,
            };
            if shadowed == 0 || changed > most || (filter == "pcss" && worst > 0.25) {
                failures.push(format!(
                    "{kind} {filter}: {shadowed} shadowed, {changed} of {} changed, by up to {worst}",
                    points.len()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
