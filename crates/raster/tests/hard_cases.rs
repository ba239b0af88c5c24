//! Hard cases that must stay numerically stable: vertices behind the eye or
//! exactly on the eye plane (w = 0), vertices a million pixels off screen,
//! slivers, and degenerate or non-finite input.

mod common;

use common::{
    Camera, CountFragments, Rng, assert_coverage_matches, counting_state, coverage_counts,
    ray_triangle, screen_vertex,
};
use glam::{DVec2, DVec3, Vec3, Vec4};
use umbra_raster::{ClipVertex, CullMode, DrawState, Framebuffer, Rasterizer};

/// 3D triangles around a perspective camera, with vertices in front of,
/// behind and exactly beside the eye (on the eye plane, where w = 0): the
/// covered pixels are those whose view ray hits the triangle beyond the near
/// plane, ray-cast in f64.
#[test]
fn triangles_crossing_the_eye_plane_cover_what_a_ray_caster_sees() {
    let (w, h) = (96u32, 72u32);
    let camera = Camera::new(Vec3::ZERO, Vec3::NEG_Z, 75.0, w, h);
    // View space is world space here: the camera sits at the origin looking
    // down −z, so a vertex with z = 0 lies on the eye plane (w = 0).
    let mut cases: Vec<(String, [Vec3; 3])> = vec![
        (
            "one vertex behind".into(),
            [
                Vec3::new(-1.0, -0.5, -2.0),
                Vec3::new(1.0, -0.6, -2.5),
                Vec3::new(0.2, 0.4, 3.0),
            ],
        ),
        (
            "two vertices behind".into(),
            [
                Vec3::new(-0.3, -0.5, -2.0),
                Vec3::new(1.0, -0.6, 2.5),
                Vec3::new(-1.2, 0.4, 3.0),
            ],
        ),
        (
            "vertex on the eye plane (w = 0)".into(),
            [
                Vec3::new(-1.0, -0.5, -2.0),
                Vec3::new(1.0, -0.6, -2.5),
                Vec3::new(0.5, 0.5, 0.0),
            ],
        ),
        (
            "two vertices on the eye plane".into(),
            [
                Vec3::new(0.2, -0.5, -2.0),
                Vec3::new(1.0, -1.0, 0.0),
                Vec3::new(-1.0, 1.0, 0.0),
            ],
        ),
        (
            "vertex at the eye".into(),
            [
                Vec3::new(-1.0, -0.5, -2.0),
                Vec3::new(1.0, -0.6, -2.5),
                Vec3::ZERO,
            ],
        ),
        (
            "all behind".into(),
            [
                Vec3::new(-1.0, -0.5, 2.0),
                Vec3::new(1.0, -0.6, 2.5),
                Vec3::new(0.0, 0.5, 1.0),
            ],
        ),
        (
            "straddling the near plane".into(),
            [
                Vec3::new(-1.0, -0.3, -0.05),
                Vec3::new(1.0, -0.3, -0.15),
                Vec3::new(0.0, 0.6, -0.12),
            ],
        ),
    ];
    let mut rng = Rng::new(3);
    for i in 0..40 {
        let mut p = || {
            Vec3::new(
                rng.range(-3.0, 3.0) as f32,
                rng.range(-3.0, 3.0) as f32,
                rng.range(-4.0, 2.0) as f32,
            )
        };
        let tri = [p(), p(), p()];
        cases.push((format!("random {i}"), tri));
    }
    for (name, tri) in &cases {
        let positions: Vec<Vec4> = tri.iter().map(|&p| camera.clip(p)).collect();
        let (counts, _) = coverage_counts(w, h, &positions, &[[0, 1, 2]], CullMode::None);
        let world = tri.map(|p| p.as_dvec3());
        let near = f64::from(camera.near);
        let expected = |x: f64, y: f64| {
            let (origin, dir) = camera.ray(x, y);
            ray_triangle(origin, dir, world).is_some_and(|(t, _)| {
                let hit: DVec3 = origin + dir * t;
                -hit.z >= near
            })
        };
        let checked = assert_coverage_matches(&counts, w, h, expected, 0.02, name);
        assert!(
            checked > (w * h) as usize * 8 / 10,
            "{name}: only {checked} pixels unambiguous"
        );
    }
}

/// Point-in-triangle in f64 screen space, either winding.
fn inside_2d(tri: [DVec2; 3], p: DVec2) -> bool {
    let e = |a: DVec2, b: DVec2| (b - a).perp_dot(p - a);
    let (e0, e1, e2) = (e(tri[0], tri[1]), e(tri[1], tri[2]), e(tri[2], tri[0]));
    (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0)
}

/// Vertices up to 1e6 pixels off screen go through the guard band and still
/// cover exactly the right pixels.
#[test]
fn vertices_a_million_pixels_away_cover_exactly_the_right_pixels() {
    let (w, h) = (80u32, 60u32);
    let cases: [(&str, [[f64; 2]; 3]); 5] = [
        ("one far vertex", [[10.0, 10.0], [70.0, 20.0], [1e6, 1e6]]),
        (
            "two far vertices",
            [[40.0, 30.0], [-1e6, 3e5], [-1e6, -7e5]],
        ),
        (
            "all far, covering the screen",
            [[-1e6, -1e6], [1e6, -1e6], [0.0, 1e6]],
        ),
        (
            "all far, missing the screen",
            [[-1e6, -1e6], [1e6, -1e6], [1e6, -1e5]],
        ),
        ("thin and far", [[-1e6, 30.2], [1e6, 30.4], [1e6, 31.9]]),
    ];
    for (name, tri) in cases {
        for depth_w in [1.0, 0.25, 3.0] {
            let positions: Vec<Vec4> = tri
                .iter()
                .map(|&[x, y]| screen_vertex(x, y, 0.5, depth_w, w, h))
                .collect();
            let (counts, _) = coverage_counts(w, h, &positions, &[[0, 1, 2]], CullMode::None);
            let screen = tri.map(|[x, y]| DVec2::new(x, y));
            assert_coverage_matches(
                &counts,
                w,
                h,
                |x, y| inside_2d(screen, DVec2::new(x, y)),
                0.02,
                name,
            );
        }
    }
}

/// Slivers (a few thousandths of a pixel wide, hundreds long) produce no
/// fragment whose centre lies farther from them than the snapping error.
#[test]
fn slivers_produce_no_fragments_outside_themselves() {
    let (w, h) = (128u32, 128u32);
    let mut rng = Rng::new(5);
    for i in 0..200 {
        let a = DVec2::new(rng.range(-50.0, 178.0), rng.range(-50.0, 178.0));
        let b = DVec2::new(rng.range(-50.0, 178.0), rng.range(-50.0, 178.0));
        let t = rng.range(0.0, 1.0);
        let offset = rng.range(-0.02, 0.02);
        let normal = (b - a).perp().normalize_or_zero();
        let c = a + (b - a) * t + normal * offset;
        let tri = [a, b, c];
        let positions: Vec<Vec4> = tri
            .iter()
            .map(|p| screen_vertex(p.x, p.y, 0.5, 1.0, w, h))
            .collect();
        let (counts, stats) = coverage_counts(w, h, &positions, &[[0, 1, 2]], CullMode::None);
        // Snapping moves each vertex by at most half a fixed-point step.
        let tolerance = 1.0 / 256.0;
        for (index, &count) in counts.iter().enumerate() {
            if count == 0 {
                continue;
            }
            assert_eq!(count, 1);
            let p = DVec2::new(
                (index as u32 % w) as f64 + 0.5,
                (index as u32 / w) as f64 + 0.5,
            );
            let distance = distance_to_triangle(tri, p);
            assert!(
                distance <= tolerance,
                "sliver {i}: fragment at {p} is {distance} px outside"
            );
        }
        assert!(stats.fragments_covered <= 2 * 300, "sliver {i}");
    }
}

fn distance_to_triangle(tri: [DVec2; 3], p: DVec2) -> f64 {
    if inside_2d(tri, p) {
        return 0.0;
    }
    (0..3)
        .map(|k| {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t).distance(p)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Degenerate and non-finite triangles: never a panic, never a NaN in the
/// depth buffer, and no fragments where there is no area.
#[test]
fn degenerate_and_non_finite_triangles_are_dropped_cleanly() {
    let (w, h) = (32u32, 32u32);
    let v = |x: f64, y: f64| screen_vertex(x, y, 0.5, 1.0, w, h);
    struct Case {
        name: &'static str,
        positions: [Vec4; 3],
        /// Expected counter: 'r' rejected, 'e' empty, 'o' outside.
        dropped_as: char,
    }
    let nan = f32::NAN;
    let inf = f32::INFINITY;
    let cases = [
        Case {
            name: "all three the same",
            positions: [v(5.0, 5.0), v(5.0, 5.0), v(5.0, 5.0)],
            dropped_as: 'e',
        },
        Case {
            name: "two the same",
            positions: [v(5.0, 5.0), v(5.0, 5.0), v(20.0, 9.0)],
            dropped_as: 'e',
        },
        Case {
            name: "collinear",
            positions: [v(1.0, 1.0), v(31.0, 31.0), v(16.0, 16.0)],
            dropped_as: 'e',
        },
        Case {
            name: "collinear on pixel centres",
            positions: [v(0.5, 3.5), v(30.5, 3.5), v(10.5, 3.5)],
            dropped_as: 'e',
        },
        Case {
            name: "NaN x",
            positions: [Vec4::new(nan, 0.0, 0.5, 1.0), v(1.0, 1.0), v(20.0, 3.0)],
            dropped_as: 'r',
        },
        Case {
            name: "NaN w",
            positions: [Vec4::new(0.0, 0.0, 0.5, nan), v(1.0, 1.0), v(20.0, 3.0)],
            dropped_as: 'r',
        },
        Case {
            name: "infinite y",
            positions: [Vec4::new(0.0, inf, 0.5, 1.0), v(1.0, 1.0), v(20.0, 3.0)],
            dropped_as: 'r',
        },
        Case {
            name: "infinite w",
            positions: [Vec4::new(0.0, 0.0, 0.5, -inf), v(1.0, 1.0), v(20.0, 3.0)],
            dropped_as: 'r',
        },
        Case {
            name: "all at w = 0",
            positions: [
                Vec4::new(1.0, 0.0, 0.0, 0.0),
                Vec4::new(0.0, 1.0, 0.0, 0.0),
                Vec4::new(-1.0, -1.0, 0.0, 0.0),
            ],
            dropped_as: 'o',
        },
        Case {
            name: "all zero",
            positions: [Vec4::ZERO; 3],
            dropped_as: 'o',
        },
        Case {
            name: "smaller than a sub-pixel",
            positions: [v(5.0, 5.0), v(5.001, 5.0), v(5.0, 5.001)],
            dropped_as: 'e',
        },
        Case {
            name: "between pixel centres",
            positions: [v(5.6, 5.6), v(6.4, 5.6), v(5.6, 6.4)],
            dropped_as: 'e',
        },
    ];
    for case in &cases {
        let (counts, stats) = coverage_counts(w, h, &case.positions, &[[0, 1, 2]], CullMode::None);
        assert_eq!(counts.iter().sum::<u32>(), 0, "{}", case.name);
        let counter = match case.dropped_as {
            'r' => stats.rejected,
            'e' => stats.empty,
            _ => stats.outside,
        };
        assert_eq!(counter, 1, "{}: {stats:?}", case.name);
    }
}

/// Finite but enormous clip coordinates (up to f32::MAX): no panic, no NaN
/// or infinity written, no pixel covered twice.
#[test]
fn enormous_finite_coordinates_write_no_nan() {
    let (w, h) = (48u32, 48u32);
    let big = f32::MAX;
    let cases: [[Vec4; 3]; 5] = [
        [
            Vec4::new(-big, -big, 0.5, 1.0),
            Vec4::new(big, -big, 0.5, 1.0),
            Vec4::new(0.0, big, 0.5, 1.0),
        ],
        [
            Vec4::new(-1e30, -1e30, 0.5, 1e30),
            Vec4::new(1e30, -1e30, 0.5, 1e30),
            Vec4::new(0.0, 1e30, 0.5, 1e30),
        ],
        [
            Vec4::new(-1.0, -1.0, 0.5, 1e-30),
            Vec4::new(1.0, -1.0, 0.5, 1.0),
            Vec4::new(0.0, 1.0, 0.5, 1.0),
        ],
        [
            Vec4::new(-1.0, -1.0, big, big),
            Vec4::new(1.0, -1.0, 0.5, 1.0),
            Vec4::new(0.0, 1.0, -big, big),
        ],
        [
            Vec4::new(big, big, big, big),
            Vec4::new(-big, big, 0.0, big),
            Vec4::new(0.0, -big, big, big),
        ],
    ];
    for (i, positions) in cases.iter().enumerate() {
        let vertices: Vec<ClipVertex<1>> = positions
            .iter()
            .map(|&p| ClipVertex::new(p, [1.0]))
            .collect();
        let mut fb = Framebuffer::new(w, h).unwrap();
        let state = DrawState {
            cull: CullMode::None,
            ..DrawState::default()
        };
        Rasterizer::default()
            .draw(
                &mut fb,
                &vertices,
                &[[0, 1, 2]],
                &state,
                &common::AttributesAsColor,
            )
            .unwrap();
        assert!(
            fb.depth_rows().iter().all(|d| d.is_finite()),
            "case {i}: depth"
        );
        assert!(
            fb.color_rows().iter().all(|c| c.is_finite()),
            "case {i}: colour"
        );
        let (counts, _) = coverage_counts(w, h, positions, &[[0, 1, 2]], CullMode::None);
        assert!(counts.iter().all(|&c| c <= 1), "case {i}");
    }
}

#[test]
fn out_of_range_indices_are_an_error_and_draw_nothing() {
    let vertices = [ClipVertex::new(Vec4::new(0.0, 0.0, 0.5, 1.0), []); 3];
    let mut fb = Framebuffer::new(8, 8).unwrap();
    let result = Rasterizer::default().draw(
        &mut fb,
        &vertices,
        &[[0, 1, 2], [0, 1, 3]],
        &counting_state(),
        &CountFragments,
    );
    assert_eq!(
        result,
        Err(umbra_raster::DrawError::IndexOutOfRange {
            triangle: 1,
            index: 3,
            vertex_count: 3
        })
    );
}

/// Orthographic projections (w = 1 everywhere), in the standard and the
/// reversed depth convention, cover what the 2D projection of the triangle
/// covers, and clip at their near and far planes.
#[test]
fn orthographic_projections_cover_and_clip_correctly() {
    let (w, h) = (64u32, 48u32);
    let view = glam::Mat4::look_at_rh(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
    let (near, far) = (1.0f32, 9.0f32);
    let projections = [
        (
            "standard",
            glam::Mat4::orthographic_rh(-4.0, 4.0, -3.0, 3.0, near, far),
        ),
        (
            "reversed",
            glam::Mat4::orthographic_rh(-4.0, 4.0, -3.0, 3.0, far, near),
        ),
    ];
    // World units to pixels: 8 units over 64 px.
    let to_screen =
        |p: Vec3| DVec2::new((f64::from(p.x) + 4.0) * 8.0, (3.0 - f64::from(p.y)) * 8.0);
    let tris: [(&str, [Vec3; 3], bool); 3] = [
        (
            "inside the depth range",
            [
                Vec3::new(-3.0, -2.0, 0.0),
                Vec3::new(3.5, -1.0, 2.0),
                Vec3::new(0.5, 2.5, -1.0),
            ],
            true,
        ),
        (
            "beyond the far plane",
            [
                Vec3::new(-3.0, -2.0, -5.0),
                Vec3::new(3.5, -1.0, -6.0),
                Vec3::new(0.5, 2.5, -7.0),
            ],
            false,
        ),
        (
            "in front of the near plane",
            [
                Vec3::new(-3.0, -2.0, 4.5),
                Vec3::new(3.5, -1.0, 4.2),
                Vec3::new(0.5, 2.5, 4.9),
            ],
            false,
        ),
    ];
    for (projection_name, projection) in projections {
        for (name, tri, visible) in tris {
            let positions: Vec<Vec4> = tri
                .iter()
                .map(|&p| projection * view * p.extend(1.0))
                .collect();
            let (counts, _) = coverage_counts(w, h, &positions, &[[0, 1, 2]], CullMode::None);
            let screen = tri.map(to_screen);
            let case = format!("{projection_name}: {name}");
            assert_coverage_matches(
                &counts,
                w,
                h,
                |x, y| visible && inside_2d(screen, DVec2::new(x, y)),
                0.02,
                &case,
            );
        }
    }
}
