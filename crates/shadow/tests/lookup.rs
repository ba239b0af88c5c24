//! The fast lookup (taps stepped in texel space) against the reference
//! (every tap through the map's projection), per light kind and filter.

mod common;

use common::{FILTERS, KINDS, filtered, rendered_maps, scene};
use glam::Vec3;
use hecs::World;
use umbra_raster::Rasterizer;
use umbra_raster::dispatch_lanes;
use umbra_raster::lanes::{LANES, Vec3Batch};
use umbra_scene::Mesh;
use umbra_shadow::{ConvexReceiver, ShadowBias, ShadowMaps};

/// Receivers whose fast and reference lookups may differ in one case.
/// Measured: none of the 8 400, for every light kind and filter. A tap
/// lying on a texel edge may round to the next texel (the reference's doc
/// allows it), so two are let through; a wrong fast path moves hundreds.
const MAX_DIFFERING: usize = 2;

/// Lookups of the 8 400 of [`receivers`] that a convex receiver may turn
/// lit under the default bias, per light kind and filter: its taps found
/// the object's own texels nearer than its tangent plane (a curved
/// surface between texel centres). Measured: 0 to 4, on the wide PCF 7×7
/// and PCSS kernels.
const MAX_SELF_SHADOWED: usize = 4;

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
    let (world, _) = scene(32);
    let mut rasterizer = Rasterizer::default();
    let points = receivers();
    let mut failures = Vec::new();
    for kind in KINDS {
        for (filter, radius, soft, kernel) in FILTERS {
            let settings = filtered(radius, soft, kernel).with_map_size(512).unwrap();
            let maps = rendered_maps(&world, kind, settings, &mut rasterizer);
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
            if shadowed == 0 || differing > MAX_DIFFERING {
                failures.push(format!(
                    "{kind} {filter}: {shadowed} shadowed, {differing} of {} differ, worst {worst}",
                    points.len()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The receivers of [`receivers`] by chunk of [`LANES`]: the floor's
/// chunks on the floor, the sphere's on the sphere (both convex), the
/// rest on none.
fn receiver_of_chunk(world: &World, maps: &ShadowMaps, chunk: usize) -> Option<ConvexReceiver> {
    // The floor is the only flat mesh; the sphere the only convex one
    // that is not flat and has more than the cube's 24 vertices.
    let pick = |flat: bool| {
        let mut query = world.query::<(hecs::Entity, &Mesh)>();
        let entity = query
            .iter()
            .find(|(_, m)| {
                let b = m.bounds().unwrap();
                m.convex() && ((b.max.y == b.min.y) == flat) && m.positions().len() > 24
            })
            .map(|(e, _)| e)
            .unwrap();
        maps.convex_receiver(entity, false)
    };
    match chunk {
        0..800 => pick(true),
        800..1050 => pick(false),
        _ => None,
    }
}

/// [`ShadowMap::visibility_lanes`] of 8 receivers at once against 8
/// scalar lookups: bit for bit, for every light kind and filter, also at
/// hostile receivers (a NaN or infinite point, a zero or NaN normal);
/// lanes not asked for stay 1; on no object and on convex ones
/// (docs/MODEL.md §8.8). Filtered lookups must see penumbrae
/// (visibilities strictly between 0 and 1), so that the taps on lanes ran.
#[test]
fn lane_lookups_are_the_scalar_lookups_bit_for_bit() {
    for on_objects in [false, true] {
        lane_lookups_match(on_objects);
    }
}

fn lane_lookups_match(on_objects: bool) {
    // The lane lookups fall back to the scalar ones on a CPU with no SIMD
    // level: this test is about the lanes.
    dispatch_lanes!(simd => { let _ = simd; }, else => panic!("no SIMD level on this machine"));
    let (world, _) = scene(32);
    let mut rasterizer = Rasterizer::default();
    let mut points = receivers();
    points.extend([
        (Vec3::splat(f32::NAN), Vec3::Y),
        (Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::Y),
        (Vec3::new(0.5, 0.0, 0.5), Vec3::ZERO),
        (Vec3::new(0.5, 0.0, 0.5), Vec3::splat(f32::NAN)),
        (Vec3::new(0.5, 0.0, 0.5), Vec3::new(0.0, 1e-30, 0.0)),
    ]);
    for kind in KINDS {
        for (filter, radius, soft, kernel) in FILTERS {
            let settings = filtered(radius, soft, kernel).with_map_size(512).unwrap();
            let maps = rendered_maps(&world, kind, settings, &mut rasterizer);
            let map = maps.map(0).expect("casters are in reach");
            let mut partial = 0usize;
            for (chunk_index, chunk) in points.chunks(LANES).enumerate() {
                let lane = |i: usize| chunk[i.min(chunk.len() - 1)];
                let receiver = if on_objects {
                    receiver_of_chunk(&world, &maps, chunk_index)
                } else {
                    None
                };
                // Every lane but one (a different one per chunk) is asked for.
                let skipped = chunk_index % LANES;
                let wanted: [bool; LANES] = std::array::from_fn(|i| i != skipped);
                let pos = Vec3Batch::from_vectors(std::array::from_fn(|i| lane(i).0));
                let normal = Vec3Batch::from_vectors(std::array::from_fn(|i| lane(i).1));
                let got = map.visibility_lanes(&pos, &normal, wanted, receiver);
                for i in 0..LANES {
                    let (pos, normal) = lane(i);
                    let want = if wanted[i] {
                        map.visibility_on(pos, normal, receiver)
                    } else {
                        1.0
                    };
                    assert_eq!(
                        got[i].to_bits(),
                        want.to_bits(),
                        "{kind} {filter} ({receiver:?}): lane {i} at {pos} with normal {normal}: \
                         {} against {want}",
                        got[i]
                    );
                    partial += usize::from(want > 0.0 && want < 1.0);
                }
            }
            assert!(
                filter == "hard" || partial >= 100,
                "{kind} {filter}: {partial} lookups in a penumbra"
            );
        }
    }
}

/// docs/MODEL.md §8.8: a lookup on a convex receiver, where only it can
/// have drawn the texels its taps read, is lit — and nowhere else does
/// the receiver change the lookup. With a bias too small for the sphere
/// (negative: every surface shadows itself), the plain lookups on its
/// side facing the light are mostly in shadow; as lookups on the sphere
/// most are lit, and those left are lookups whose taps reach another
/// caster's texels (or that face away), which keep the plain value
/// (measured: 499 → 108 of 798 for the directional PCF 3×3, and 30 to 132
/// left for the others). With the default bias the rule changes almost
/// nothing ([`MAX_SELF_SHADOWED`]): the bias already keeps a surface out
/// of its own shadow, so the rule mostly saves the taps.
#[test]
fn convex_receivers_do_not_shadow_themselves() {
    let (world, _) = scene(32);
    let mut rasterizer = Rasterizer::default();
    let points = receivers();
    let acne = ShadowBias {
        depth_texels: -3.0,
        ..ShadowBias::default()
    };
    for kind in KINDS {
        let to_light = |p: Vec3| match common::light(kind, filtered(0.0, false, 3)).shape {
            umbra_shadow::LightShape::Directional { direction } => -direction,
            umbra_shadow::LightShape::Spot { position, .. }
            | umbra_shadow::LightShape::Point { position } => (position - p).normalize(),
        };
        for (filter, radius, soft, kernel) in FILTERS.into_iter().filter(|f| f.0 != "hard") {
            let settings = filtered(radius, soft, kernel).with_map_size(512).unwrap();
            let mut maps = rendered_maps(&world, kind, settings, &mut rasterizer);
            for bias in [ShadowBias::default(), acne] {
                maps.set_bias(bias);
                let map = maps.map(0).expect("casters are in reach");
                let (mut plain_shadowed, mut own_shadowed, mut facing) = (0, 0, 0);
                let mut changed = 0;
                for (i, &(pos, normal)) in points.iter().enumerate() {
                    let receiver = receiver_of_chunk(&world, &maps, i / LANES);
                    let plain = map.visibility(pos, normal);
                    let own = map.visibility_on(pos, normal, receiver);
                    assert!(
                        own == plain || own == 1.0,
                        "{kind} {filter}: {own} against {plain} at {pos}"
                    );
                    changed += usize::from(own != plain);
                    // The sphere's points that face the light.
                    if i >= 6400 && normal.dot(to_light(pos)) > 0.2 {
                        facing += 1;
                        plain_shadowed += usize::from(plain < 1.0);
                        own_shadowed += usize::from(own < 1.0);
                    }
                }
                if bias == acne {
                    assert!(
                        plain_shadowed > facing / 2 && own_shadowed < plain_shadowed / 3,
                        "{kind} {filter}: of {facing} points facing the light, \
                         {plain_shadowed} shadowed plain, {own_shadowed} on the sphere"
                    );
                } else {
                    assert!(
                        changed <= MAX_SELF_SHADOWED,
                        "{kind} {filter}: {changed} lookups changed with the default bias"
                    );
                }
            }
        }
    }
}
