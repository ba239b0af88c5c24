//! Triangulation (docs/MODEL.md §2) through the public API: tables of polygons, each
//! with the property it must keep, checked by one assertion helper. The
//! polygon generators live in `common/polygons.rs`, shared with the
//! benchmark.

mod common;

use std::collections::HashMap;
use std::f64::consts::TAU;

use common::polygons::{
    SplitMix, comb, jittered, maze, pts, random_monotone, random_points, random_star, regular,
    reversed, spiral, star, star_polygon, without_straight_runs,
};
use glam::{DQuat, DVec2, DVec3, Vec3};
use proptest::prelude::*;
use umbra_raster::{
    TriangulateError, triangulate_face_3d, triangulate_polygon_2d, triangulate_polygon_3d,
};

// ---------------------------------------------------------------------------
// The assertion helper
// ---------------------------------------------------------------------------

/// Signed area by the shoelace formula, relative to the first point.
fn signed_area(points: &[DVec2]) -> f64 {
    let origin = points[0];
    let n = points.len();
    (0..n)
        .map(|i| (points[i] - origin).perp_dot(points[(i + 1) % n] - origin))
        .sum::<f64>()
        / 2.0
}

fn triangle_area(points: &[DVec2], [a, b, c]: [u32; 3]) -> f64 {
    let (a, b, c) = (points[a as usize], points[b as usize], points[c as usize]);
    (b - a).perp_dot(c - a) / 2.0
}

/// Crossing-number point-in-polygon test.
fn inside_polygon(points: &[DVec2], p: DVec2) -> bool {
    let n = points.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Input indices of the polygon's distinct corners in order: the first of
/// each run of repeats, with a closing repeat of the first point dropped.
fn distinct_corners(points: &[DVec2]) -> Vec<u32> {
    let mut corners: Vec<u32> = vec![];
    for (i, &p) in points.iter().enumerate() {
        if corners
            .last()
            .is_none_or(|&last| points[last as usize] != p)
        {
            corners.push(i as u32);
        }
    }
    while corners.len() > 1
        && points[corners[corners.len() - 1] as usize] == points[corners[0] as usize]
    {
        corners.pop();
    }
    corners
}

/// What a polygon's triangulation must satisfy.
#[derive(Clone, Copy, Debug)]
enum Expect {
    /// A simple polygon: exactly n − 2 triangles (n distinct corners) that
    /// tile it, which is checked combinatorially too: every polygon edge is a
    /// triangle edge with the polygon's direction, every other triangle edge
    /// is shared by two triangles in opposite directions.
    Tiling,
    /// Area, orientation and inside tests only, with this many triangles.
    Covers { triangles: usize },
}

/// The one assertion helper: indices in range, every triangle non-degenerate
/// and wound like the polygon, areas summing to the polygon's area (1e-9
/// relative), centroids inside the polygon, and the expected count.
fn assert_triangulation(name: &str, points: &[DVec2], triangles: &[[u32; 3]], expect: Expect) {
    let corners = distinct_corners(points);
    let area = signed_area(points);
    assert!(area != 0.0, "{name}: test polygon has no area");
    let expected_count = match expect {
        Expect::Tiling => corners.len() - 2,
        Expect::Covers { triangles } => triangles,
    };
    assert_eq!(triangles.len(), expected_count, "{name}: triangle count");

    let mut area_sum = 0.0;
    for &triangle in triangles {
        assert!(
            triangle.iter().all(|&i| (i as usize) < points.len()),
            "{name}: index out of range in {triangle:?}"
        );
        let area_of_triangle = triangle_area(points, triangle);
        assert!(
            area_of_triangle * area.signum() > 0.0,
            "{name}: triangle {triangle:?} has area {area_of_triangle}, polygon {area}"
        );
        area_sum += area_of_triangle;
    }
    let relative_error = (area_sum - area).abs() / area.abs();
    assert!(
        relative_error <= 1e-9,
        "{name}: triangles cover {area_sum}, polygon {area}"
    );

    // Every centroid inside; large polygons check a sample (the test is
    // quadratic), which with the area and edge checks still catches misses.
    let stride = (triangles.len() / 400).max(1);
    for &triangle in triangles.iter().step_by(stride) {
        let centroid = triangle.iter().map(|&i| points[i as usize]).sum::<DVec2>() / 3.0;
        assert!(
            inside_polygon(points, centroid),
            "{name}: centroid of {triangle:?} at {centroid} is outside"
        );
    }

    if let Expect::Tiling = expect {
        let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
        for &[a, b, c] in triangles {
            for edge in [(a, b), (b, c), (c, a)] {
                *edges.entry(edge).or_default() += 1;
            }
        }
        let n = corners.len();
        let boundary: HashMap<(u32, u32), usize> = (0..n)
            .map(|i| ((corners[i], corners[(i + 1) % n]), 1))
            .collect();
        for (&(a, b), &count) in &edges {
            let paired = edges.get(&(b, a)).copied().unwrap_or(0);
            if boundary.contains_key(&(a, b)) {
                assert_eq!((count, paired), (1, 0), "{name}: boundary edge {a}–{b}");
            } else {
                assert_eq!((count, paired), (1, 1), "{name}: interior edge {a}–{b}");
            }
        }
        for edge in boundary.keys() {
            assert!(
                edges.contains_key(edge),
                "{name}: boundary edge {edge:?} not covered"
            );
        }
    }
}

fn check(name: &str, points: &[DVec2], expect: Expect) {
    let triangles = triangulate_polygon_2d(points)
        .unwrap_or_else(|error| panic!("{name}: unexpected error {error}"));
    assert_triangulation(name, points, &triangles, expect);
}

// ---------------------------------------------------------------------------
// 2D tables
// ---------------------------------------------------------------------------

/// Hand-made and generated simple polygons, each in both windings.
fn simple_polygons() -> Vec<(String, Vec<DVec2>, Expect)> {
    let unit_square = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    let l_shape = pts(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ]);
    let u_shape = pts(&[
        (0.0, 0.0),
        (3.0, 0.0),
        (3.0, 3.0),
        (2.0, 3.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ]);
    // A square with three extra points on its bottom edge and one on the left.
    let square_with_runs = pts(&[
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.0),
        (3.0, 0.0),
        (4.0, 0.0),
        (4.0, 4.0),
        (0.0, 4.0),
        (0.0, 2.0),
    ]);
    // A triangle whose every edge is a collinear run; no corner but the
    // three tips is convex, so any fan from a tip would be degenerate.
    let triangle_with_runs: Vec<DVec2> = {
        let tips = [
            DVec2::new(0.0, 0.0),
            DVec2::new(6.0, 0.0),
            DVec2::new(3.0, 5.0),
        ];
        (0..3)
            .flat_map(|side| {
                let (a, b) = (tips[side], tips[(side + 1) % 3]);
                (0..4).map(move |k| a.lerp(b, k as f64 / 4.0))
            })
            .collect()
    };
    // An L-shape with collinear runs along its reflex corner's edges, so the
    // ear clipper must not cut along a diagonal through them.
    let l_with_runs = pts(&[
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.5, 1.0),
        (1.0, 1.0),
        (1.0, 1.5),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.0, 1.0),
    ]);
    // Diagonal collinear runs: exactly collinear only with exact predicates.
    let diamond_with_runs = pts(&[
        (0.0, -3.0),
        (1.0, -2.0),
        (2.0, -1.0),
        (3.0, 0.0),
        (0.0, 3.0),
        (-1.0, 2.0),
        (-3.0, 0.0),
        (-2.0, -1.0),
    ]);
    let staircase: Vec<DVec2> = {
        let mut points = vec![DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0)];
        for step in (0..10).rev() {
            points.push(DVec2::new(step as f64 + 1.0, 10.0 - step as f64));
            points.push(DVec2::new(step as f64, 10.0 - step as f64));
        }
        points
    };
    let far_from_origin: Vec<DVec2> = l_shape.iter().map(|&p| p + DVec2::splat(1e9)).collect();
    let huge: Vec<DVec2> = u_shape.iter().map(|&p| p * 1e150).collect();
    let tiny: Vec<DVec2> = u_shape.iter().map(|&p| p * 1e-150).collect();

    let mut rng = SplitMix(7);
    let maze_points = maze(12, &mut rng);
    let mut cases: Vec<(String, Vec<DVec2>, Expect)> = vec![
        (
            "triangle".into(),
            pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]),
            Expect::Tiling,
        ),
        ("unit square".into(), unit_square.clone(), Expect::Tiling),
        (
            "regular 5-gon".into(),
            regular(5, 1.0, DVec2::ZERO),
            Expect::Tiling,
        ),
        (
            "regular 12-gon".into(),
            regular(12, 3.0, DVec2::new(5.0, -2.0)),
            Expect::Tiling,
        ),
        (
            "regular 1000-gon".into(),
            regular(1000, 1.0, DVec2::ZERO),
            Expect::Tiling,
        ),
        ("L-shape".into(), l_shape.clone(), Expect::Tiling),
        ("U-shape".into(), u_shape.clone(), Expect::Tiling),
        ("star 5".into(), star(5, 1.0, 0.4), Expect::Tiling),
        ("star 50".into(), star(50, 1.0, 0.9), Expect::Tiling),
        ("comb 3".into(), comb(3), Expect::Tiling),
        ("comb 100".into(), comb(100), Expect::Tiling),
        ("spiral 3 turns".into(), spiral(3.0, 16), Expect::Tiling),
        (
            "spiral 6 turns, fine".into(),
            spiral(6.0, 120),
            Expect::Tiling,
        ),
        (
            "square with collinear runs".into(),
            square_with_runs,
            Expect::Tiling,
        ),
        (
            "triangle with collinear runs".into(),
            triangle_with_runs,
            Expect::Tiling,
        ),
        ("L with collinear runs".into(), l_with_runs, Expect::Tiling),
        (
            "diamond with diagonal runs".into(),
            diamond_with_runs,
            Expect::Tiling,
        ),
        ("staircase".into(), staircase, Expect::Tiling),
        ("maze 12".into(), maze_points.clone(), Expect::Tiling),
        (
            "maze 12, corners only".into(),
            without_straight_runs(&maze_points),
            Expect::Tiling,
        ),
        (
            "L-shape far from origin".into(),
            far_from_origin,
            Expect::Tiling,
        ),
        ("U-shape at 1e150".into(), huge, Expect::Tiling),
        ("U-shape at 1e-150".into(), tiny, Expect::Tiling),
        (
            "random star 50".into(),
            random_star(50, &mut rng),
            Expect::Tiling,
        ),
        (
            "random monotone 50".into(),
            random_monotone(50, &mut rng),
            Expect::Tiling,
        ),
        (
            "two squares touching at a corner".into(),
            pts(&[
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (2.0, 1.0),
                (2.0, 2.0),
                (1.0, 2.0),
                (1.0, 1.0),
                (0.0, 1.0),
            ]),
            // Two squares of two triangles each.
            Expect::Covers { triangles: 4 },
        ),
        (
            "square with a keyhole cut to a square hole".into(),
            pts(&[
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 4.0),
                (0.0, 4.0),
                (0.0, 2.0),
                (1.0, 2.0),
                (1.0, 3.0),
                (3.0, 3.0),
                (3.0, 1.0),
                (1.0, 1.0),
                (1.0, 2.0),
                (0.0, 2.0),
            ]),
            // Outer ring and hole have five corners each with the bridge ends:
            // n + 2·holes − 2 = 10.
            Expect::Covers { triangles: 10 },
        ),
    ];
    let mirrored: Vec<_> = cases
        .iter()
        .map(|(name, points, expect)| {
            (
                format!("{name}, clockwise"),
                reversed(points.clone()),
                *expect,
            )
        })
        .collect();
    cases.extend(mirrored);
    cases
}

#[test]
fn simple_polygons_are_tiled() {
    for (name, points, expect) in simple_polygons() {
        check(&name, &points, expect);
    }
}

#[test]
fn convex_polygons_fan_from_the_first_vertex() {
    for n in [3, 4, 5, 17, 1000] {
        for points in [
            regular(n, 2.0, DVec2::new(1.0, 1.0)),
            reversed(regular(n, 2.0, DVec2::ZERO)),
        ] {
            let triangles = triangulate_polygon_2d(&points).expect("convex polygon");
            let fan: Vec<[u32; 3]> = (1..n as u32 - 1).map(|i| [0, i, i + 1]).collect();
            assert_eq!(triangles, fan, "{n}-gon");
        }
    }
    // The first distinct vertex: a repeat of it at the end is not a corner.
    let mut closed = regular(6, 1.0, DVec2::ZERO);
    closed.push(closed[0]);
    let triangles = triangulate_polygon_2d(&closed).expect("convex polygon");
    assert_eq!(triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]);
}

/// Scaling by a power of two changes no orientation, so the triangulation
/// must come out identical, even near the ends of the exponent range where
/// products of coordinates overflow or underflow.
#[test]
fn scaling_by_powers_of_two_changes_nothing() {
    let mut rng = SplitMix(11);
    let shapes = [
        comb(5),
        spiral(2.0, 12),
        random_star(200, &mut rng),
        star(7, 1.0, 0.5),
    ];
    for shape in &shapes {
        let expected = triangulate_polygon_2d(shape).expect("valid polygon");
        for exponent in [1000, 500, -500, -1000] {
            let factor = 2f64.powi(exponent);
            let scaled: Vec<DVec2> = shape.iter().map(|&p| p * factor).collect();
            assert_eq!(
                triangulate_polygon_2d(&scaled),
                Ok(expected.clone()),
                "2^{exponent}"
            );
        }
    }
}

/// Repeated points: consecutive repeats, a closing repeat, both at once.
#[test]
fn repeated_points_are_merged() {
    let l_shape = pts(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ]);
    let variants: Vec<(&str, Vec<usize>)> = vec![
        ("closing repeat", vec![0, 1, 2, 3, 4, 5, 0]),
        ("closing repeat twice", vec![0, 1, 2, 3, 4, 5, 0, 0]),
        ("consecutive repeats", vec![0, 0, 1, 2, 2, 2, 3, 4, 5]),
        (
            "everything repeated",
            vec![0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0],
        ),
        ("repeat at the reflex corner", vec![0, 1, 2, 3, 3, 3, 4, 5]),
    ];
    for (name, order) in variants {
        let points: Vec<DVec2> = order.iter().map(|&i| l_shape[i]).collect();
        check(name, &points, Expect::Tiling);
        check(name, &reversed(points), Expect::Tiling);
    }
}

/// Zero-width spikes enclose nothing: their tips are dropped, the rest tiled.
#[test]
fn spikes_are_dropped() {
    let cases: Vec<(&str, Vec<DVec2>, usize)> = vec![
        (
            "spike out of an edge",
            pts(&[
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, -1.0),
                (1.0, 0.0),
                (2.0, 0.0),
                (2.0, 2.0),
                (0.0, 2.0),
            ]),
            // Corners left: (0,0) (1,0) (2,0) (2,2) (0,2): 3 triangles.
            3,
        ),
        (
            "antenna on an edge",
            pts(&[
                (0.0, 0.0),
                (2.0, 0.0),
                (2.0, 1.0),
                (3.0, 1.0),
                (2.0, 1.0),
                (2.0, 2.0),
                (0.0, 2.0),
            ]),
            // The tip (3, 1) goes, its base merges and stays as a straight corner.
            3,
        ),
    ];
    for (name, points, triangles) in cases {
        check(name, &points, Expect::Covers { triangles });
        check(name, &reversed(points), Expect::Covers { triangles });
    }
}

/// Thousands of vertices: must be correct and fast (no O(n²) blow-up).
#[test]
fn large_polygons_are_tiled() {
    let mut rng = SplitMix(2024);
    let maze_points = maze(50, &mut rng);
    let maze_corners = without_straight_runs(&maze(90, &mut rng));
    let cases: Vec<(&str, Vec<DVec2>)> = vec![
        ("regular 20 000-gon", regular(20_000, 1.0, DVec2::ZERO)),
        ("random star 10 000", random_star(10_000, &mut rng)),
        ("random star 30 000", random_star(30_000, &mut rng)),
        ("random monotone 10 000", random_monotone(10_000, &mut rng)),
        ("maze with runs", maze_points),
        ("maze jittered", jittered(&maze_corners, 0.2, &mut rng)),
        ("comb 3000 teeth", comb(3000)),
        ("spiral 20 turns", spiral(20.0, 500)),
        ("star 5000 tips", star(5000, 1.0, 0.99)),
    ];
    for (name, points) in cases {
        assert!(
            points.len() >= 10_000,
            "{name} has only {} vertices",
            points.len()
        );
        check(name, &points, Expect::Tiling);
        check(
            &format!("{name}, clockwise"),
            &reversed(points),
            Expect::Tiling,
        );
    }
}

#[test]
fn degenerate_inputs_are_errors() {
    let p = DVec2::new(1.0, 2.0);
    let cases: Vec<(&str, Vec<DVec2>, TriangulateError)> = vec![
        (
            "no points",
            vec![],
            TriangulateError::TooFewPoints { distinct: 0 },
        ),
        (
            "one point",
            vec![p],
            TriangulateError::TooFewPoints { distinct: 1 },
        ),
        (
            "two points",
            vec![p, DVec2::ZERO],
            TriangulateError::TooFewPoints { distinct: 2 },
        ),
        (
            "one point, repeated",
            vec![p; 10],
            TriangulateError::TooFewPoints { distinct: 1 },
        ),
        (
            "two points, closed",
            vec![p, DVec2::ZERO, p],
            TriangulateError::TooFewPoints { distinct: 2 },
        ),
        (
            "collinear",
            pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]),
            TriangulateError::ZeroArea,
        ),
        (
            "collinear, back and forth",
            pts(&[(0.0, 0.0), (5.0, 0.0), (2.0, 0.0), (7.0, 0.0), (1.0, 0.0)]),
            TriangulateError::ZeroArea,
        ),
        (
            "collinear, many",
            (0..100)
                .map(|i| DVec2::new(i as f64, 3.0 * i as f64 - 1.0))
                .collect(),
            TriangulateError::ZeroArea,
        ),
        (
            "two points alternating",
            vec![p, DVec2::ZERO, p, DVec2::ZERO],
            TriangulateError::ZeroArea,
        ),
        (
            "NaN",
            pts(&[(0.0, 0.0), (1.0, 0.0), (f64::NAN, 1.0), (0.0, 1.0)]),
            TriangulateError::NonFinite { index: 2 },
        ),
        (
            "infinity",
            pts(&[(f64::INFINITY, 0.0), (1.0, 0.0), (1.0, 1.0)]),
            TriangulateError::NonFinite { index: 0 },
        ),
        (
            "negative infinity",
            pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, f64::NEG_INFINITY)]),
            TriangulateError::NonFinite { index: 3 },
        ),
        (
            "NaN among repeats",
            vec![p, p, DVec2::NAN],
            TriangulateError::NonFinite { index: 2 },
        ),
    ];
    for (name, points, expected) in cases {
        assert_eq!(triangulate_polygon_2d(&points), Err(expected), "{name}");
    }
}

/// Self-intersecting input: no panic, no hang, and whatever comes out is
/// well-formed: indices in range, no degenerate triangle, one winding, at
/// most n − 2 triangles.
#[test]
fn self_intersecting_input_is_survived() {
    let mut rng = SplitMix(99);
    let cases: Vec<(&str, Vec<DVec2>)> = vec![
        (
            "bow tie",
            pts(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]),
        ),
        (
            "lopsided bow tie",
            pts(&[(0.0, 0.0), (3.0, 2.0), (3.0, 0.0), (0.0, 1.0)]),
        ),
        ("pentagram", star_polygon(5, 2)),
        ("star polygon {7/3}", star_polygon(7, 3)),
        (
            "doubly wound square",
            pts(&[
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (0.0, 1.0),
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (0.0, 1.0),
            ]),
        ),
        ("random points 100", random_points(100, &mut rng)),
        ("random points 5000", random_points(5000, &mut rng)),
        ("random points 100 000", random_points(100_000, &mut rng)),
    ];
    for (name, points) in cases {
        for points in [points.clone(), reversed(points)] {
            let Ok(triangles) = triangulate_polygon_2d(&points) else {
                continue;
            };
            assert!(triangles.len() <= points.len() - 2, "{name}");
            let signs: Vec<f64> = triangles
                .iter()
                .map(|&triangle| {
                    assert!(
                        triangle.iter().all(|&i| (i as usize) < points.len()),
                        "{name}"
                    );
                    triangle_area(&points, triangle).signum()
                })
                .collect();
            assert!(
                triangles.iter().all(|&t| triangle_area(&points, t) != 0.0),
                "{name}"
            );
            assert!(
                signs.windows(2).all(|pair| pair[0] == pair[1]),
                "{name}: mixed windings"
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Property tests and the earcut oracle
// ---------------------------------------------------------------------------

/// A random star-shaped polygon: angle steps and radii, scaled and moved.
/// Step `i` is the angle from vertex `i` to the next, the last one closing
/// the turn. No step may reach half a turn, or the polygon would not be
/// star-shaped about its centre (and might not even be simple).
fn star_shaped() -> impl Strategy<Value = Vec<DVec2>> {
    (
        prop::collection::vec((0.01f64..1.0, 0.05f64..1.0), 3..400),
        any::<bool>(),
        -1e3f64..1e3,
        -1e3f64..1e3,
        0.001f64..1000.0,
    )
        .prop_filter("a step of half a turn or more", |(steps, ..)| {
            let total = steps.iter().map(|(step, _)| step).sum::<f64>();
            steps.iter().all(|(step, _)| *step < 0.45 * total)
        })
        .prop_map(|(steps, clockwise, cx, cy, scale)| {
            let total = steps.iter().map(|(step, _)| step).sum::<f64>();
            let mut angle = 0.0;
            let mut points: Vec<DVec2> = steps
                .iter()
                .map(|&(step, radius)| {
                    let theta = TAU * angle / total;
                    angle += step;
                    DVec2::new(cx, cy) + scale * radius * DVec2::new(theta.cos(), theta.sin())
                })
                .collect();
            if clockwise {
                points.reverse();
            }
            points
        })
}

/// Proptest settings: no regression files in the source tree; a failure
/// prints its minimal input instead.
fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::with_cases(cases)
    }
}

proptest! {
    #![proptest_config(proptest_config(256))]

    #[test]
    fn random_star_shaped_polygons_are_tiled(points in star_shaped()) {
        check("random star-shaped", &points, Expect::Tiling);
    }

    /// Inserting repeats and closing the ring must not change the result's
    /// coverage.
    #[test]
    fn repeats_do_not_matter(points in star_shaped(), repeat_every in 1usize..5) {
        let mut with_repeats = vec![];
        for (i, &p) in points.iter().enumerate() {
            with_repeats.push(p);
            if i % repeat_every == 0 {
                with_repeats.push(p);
            }
        }
        with_repeats.push(points[0]);
        check("star-shaped with repeats", &with_repeats, Expect::Tiling);
    }
}

/// Sum of triangle areas (absolute) according to the earcut crate.
fn earcut_area(points: &[DVec2]) -> f64 {
    let mut earcut = earcut::Earcut::new();
    let mut indices: Vec<u32> = vec![];
    earcut.earcut(points.iter().map(|p| [p.x, p.y]), &[], &mut indices);
    indices
        .chunks_exact(3)
        .map(|t| triangle_area(points, [t[0], t[1], t[2]]).abs())
        .sum()
}

fn our_area(points: &[DVec2]) -> f64 {
    triangulate_polygon_2d(points)
        .expect("valid polygon")
        .iter()
        .map(|&t| triangle_area(points, t).abs())
        .sum()
}

/// Differential test: on generated simple polygons, ours and earcut cover
/// the same area (and both match the shoelace area).
#[test]
fn earcut_covers_the_same_area() {
    let mut rng = SplitMix(31337);
    let mut polygons: Vec<(String, Vec<DVec2>)> = vec![
        ("comb 200".into(), comb(200)),
        ("spiral".into(), spiral(8.0, 64)),
        ("star 300".into(), star(300, 2.0, 1.0)),
        ("regular 999".into(), regular(999, 1.0, DVec2::ZERO)),
    ];
    for i in 0..20 {
        polygons.push((
            format!("random star {i}"),
            random_star(10 + 97 * i, &mut rng),
        ));
        polygons.push((
            format!("random monotone {i}"),
            random_monotone(10 + 53 * i, &mut rng),
        ));
        let maze_points = maze(3 + i, &mut rng);
        polygons.push((format!("maze {i}"), maze_points.clone()));
        polygons.push((
            format!("jittered maze {i}"),
            jittered(&without_straight_runs(&maze_points), 0.2, &mut rng),
        ));
    }
    for (name, points) in polygons {
        for points in [points.clone(), reversed(points)] {
            let (ours, theirs) = (our_area(&points), earcut_area(&points));
            let reference = signed_area(&points).abs();
            assert!(
                (ours - theirs).abs() <= 1e-9 * reference,
                "{name}: ours {ours}, earcut {theirs}"
            );
            assert!(
                (ours - reference).abs() <= 1e-9 * reference,
                "{name}: ours {ours}, polygon {reference}"
            );
        }
    }
}

proptest! {
    #![proptest_config(proptest_config(128))]

    #[test]
    fn earcut_agrees_on_random_star_shaped_polygons(points in star_shaped()) {
        let (ours, theirs) = (our_area(&points), earcut_area(&points));
        prop_assert!((ours - theirs).abs() <= 1e-9 * ours.max(theirs), "ours {} earcut {}", ours, theirs);
    }
}

// ---------------------------------------------------------------------------
// 3D
// ---------------------------------------------------------------------------

/// Twice the area vector (Newell) of a 3D polygon, in f64, taken from its
/// first corner (the same vector, without the cancellation far from the
/// origin).
fn newell(points: &[Vec3]) -> DVec3 {
    let n = points.len();
    let origin = points[0].as_dvec3();
    let at = |i: usize| points[i % n].as_dvec3() - origin;
    (0..n).map(|i| at(i).cross(at(i + 1))).sum::<DVec3>()
}

fn triangle_normal(points: &[Vec3], [a, b, c]: [u32; 3]) -> DVec3 {
    let (a, b, c) = (
        points[a as usize].as_dvec3(),
        points[b as usize].as_dvec3(),
        points[c as usize].as_dvec3(),
    );
    (b - a).cross(c - a)
}

/// A face's triangulation: indices in range, `triangles` of them, every
/// normal on the Newell normal's side, the triangles' area vectors summing
/// to the face's (which holds for any tiling of a face, planar or not: the
/// area vector depends only on the boundary), and (for planar faces) their
/// areas summing to the face's area.
fn assert_face(name: &str, points: &[Vec3], triangles: usize, planar: bool) {
    let result = triangulate_polygon_3d(points)
        .unwrap_or_else(|error| panic!("{name}: unexpected error {error}"));
    assert_eq!(result.len(), triangles, "{name}: triangle count");
    let normal = newell(points);
    let vector_sum: DVec3 = result.iter().map(|&t| triangle_normal(points, t)).sum();
    let scale: f64 = result
        .iter()
        .map(|&t| triangle_normal(points, t).length())
        .sum();
    assert!(
        (vector_sum - normal).length() <= 1e-9 * scale,
        "{name}: area vector {vector_sum} vs {normal}"
    );
    let mut area_sum = 0.0;
    for &triangle in &result {
        assert!(
            triangle.iter().all(|&i| (i as usize) < points.len()),
            "{name}"
        );
        let triangle_normal = triangle_normal(points, triangle);
        assert!(
            triangle_normal.dot(normal) > 0.0,
            "{name}: {triangle:?} faces away"
        );
        area_sum += triangle_normal.length();
    }
    if planar {
        let relative_error = (area_sum - normal.length()).abs() / normal.length();
        // f32 corners of a rotated face are planar only to f32 precision.
        assert!(
            relative_error < 1e-5,
            "{name}: area {area_sum} vs {}",
            normal.length()
        );
    }
}

/// A concave hexagon (an arrow head) in the xy plane.
fn concave_hexagon() -> Vec<DVec3> {
    [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 3.0),
        (2.0, 1.0),
        (0.0, 3.0),
        (-1.0, 1.5),
    ]
    .iter()
    .map(|&(x, y)| DVec3::new(x, y, 0.0))
    .collect()
}

#[test]
fn rotated_concave_hexagons_keep_their_winding() {
    let mut rng = SplitMix(5);
    let mut rotations = vec![
        DQuat::IDENTITY,
        DQuat::from_rotation_x(TAU / 4.0),
        DQuat::from_rotation_y(TAU / 4.0),
        DQuat::from_rotation_y(TAU / 2.0),
        DQuat::from_rotation_x(-TAU / 4.0),
    ];
    for _ in 0..50 {
        let axis = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        rotations.push(DQuat::from_axis_angle(
            axis.normalize(),
            rng.range(0.0, TAU),
        ));
    }
    for (i, rotation) in rotations.iter().enumerate() {
        let offset = DVec3::new(
            rng.range(-100.0, 100.0),
            rng.range(-100.0, 100.0),
            rng.range(-100.0, 100.0),
        );
        let face: Vec<Vec3> = concave_hexagon()
            .iter()
            .map(|&p| (*rotation * p + offset).as_vec3())
            .collect();
        assert_face(&format!("hexagon, rotation {i}"), &face, 4, true);
        let mut clockwise = face.clone();
        clockwise.reverse();
        assert_face(
            &format!("hexagon, rotation {i}, reversed"),
            &clockwise,
            4,
            true,
        );
    }
}

#[test]
fn obj_like_faces() {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    // The six faces of a unit cube, counter-clockwise seen from outside.
    let cube_faces: Vec<(&str, Vec<Vec3>)> = vec![
        (
            "cube -z",
            vec![v(0., 0., 0.), v(0., 1., 0.), v(1., 1., 0.), v(1., 0., 0.)],
        ),
        (
            "cube +z",
            vec![v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)],
        ),
        (
            "cube -y",
            vec![v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)],
        ),
        (
            "cube +y",
            vec![v(0., 1., 0.), v(0., 1., 1.), v(1., 1., 1.), v(1., 1., 0.)],
        ),
        (
            "cube -x",
            vec![v(0., 0., 0.), v(0., 0., 1.), v(0., 1., 1.), v(0., 1., 0.)],
        ),
        (
            "cube +x",
            vec![v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.), v(1., 0., 1.)],
        ),
    ];
    let centre = DVec3::splat(0.5);
    for (name, face) in &cube_faces {
        assert_face(name, face, 2, true);
        // Outward: the triangles face away from the cube's centre.
        for triangle in triangulate_polygon_3d(face).expect("cube face") {
            let at = face[triangle[0] as usize].as_dvec3();
            assert!(
                triangle_normal(face, triangle).dot(at - centre) > 0.0,
                "{name}"
            );
        }
    }

    // A cylinder cap, a closed loop with a repeated first corner, a face with
    // a corner in the middle of an edge (kept: no T-junction), an L-shaped
    // wall of an extruded prism.
    let cap: Vec<Vec3> = (0..32)
        .map(|k| {
            let angle = TAU as f32 * k as f32 / 32.0;
            v(angle.cos(), 2.0, -angle.sin())
        })
        .collect();
    let mut closed_cap = cap.clone();
    closed_cap.push(cap[0]);
    let with_edge_midpoint = vec![
        v(0., 0., 0.),
        v(1., 0., 0.),
        v(2., 0., 0.),
        v(2., 0., 1.),
        v(0., 0., 1.),
    ];
    let l_wall = vec![
        v(0., 0., 0.),
        v(0., 2., 0.),
        v(0., 2., 1.),
        v(0., 1., 1.),
        v(0., 1., 2.),
        v(0., 0., 2.),
    ];
    assert_face("cylinder cap", &cap, 30, true);
    assert_face("closed cylinder cap", &closed_cap, 30, true);
    assert_face("quad with an edge midpoint", &with_edge_midpoint, 3, true);
    assert_face("L-shaped wall", &l_wall, 4, true);
}

#[test]
fn non_planar_faces_still_triangulate() {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let twisted_quad = vec![
        v(0., 0., 0.),
        v(1., 0., 0.2),
        v(1., 1., -0.3),
        v(0., 1., 0.4),
    ];
    assert_face("twisted quad", &twisted_quad, 2, false);
    let mut reversed_quad = twisted_quad.clone();
    reversed_quad.reverse();
    assert_face("twisted quad, reversed", &reversed_quad, 2, false);
    // A bent concave hexagon: folded along a line, so no plane holds it.
    let bent: Vec<Vec3> = concave_hexagon()
        .iter()
        .map(|p| DVec3::new(p.x, p.y, 0.3 * p.x.max(2.0)).as_vec3())
        .collect();
    assert_face("bent hexagon", &bent, 4, false);
}

/// Step 10's report: a quad from a public scan, bent so that along its
/// Newell normal's largest axis (x) two of its corners turn the wrong way
/// and the projection crosses itself; one of its two triangles was lost
/// there. Seen along its normal it is a plain quad.
#[test]
// The corners as the file writes them, rounded to f32 as a loader reads them.
#[allow(clippy::excessive_precision)]
fn a_bent_scan_quad_keeps_both_triangles() {
    let quad = vec![
        Vec3::new(11.424191, 227.11412, 46.411819),
        Vec3::new(11.773045, 227.911987, 46.302418),
        Vec3::new(11.707062, 227.626556, 46.342155),
        Vec3::new(11.41707, 226.8853, 46.168762),
    ];
    assert_face("scan quad", &quad, 2, false);
    assert_face("scan quad, reversed", &reversed_3d(&quad), 2, false);
    let face = triangulate_face_3d(&quad).expect("a quad");
    assert_eq!((face.corners, face.missing()), (4, 0));
}

/// A face that crosses itself in its own plane (a pentagon whose two
/// lobes wind against each other) keeps what winds with the face and says
/// how many triangles it lost.
#[test]
fn a_crossed_face_says_what_it_loses() {
    let crossed = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(3.0, 3.0, 0.0),
        Vec3::new(3.0, 1.0, 0.0),
        Vec3::new(3.0, -1.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];
    let face = triangulate_face_3d(&crossed).expect("nonzero area");
    assert_eq!((face.corners, face.facing_away), (5, 0));
    assert!(face.missing() >= 1, "{face:?}");
    assert_eq!(face.triangles.len() + face.missing(), 3);
    let normal = newell(&crossed);
    for &t in &face.triangles {
        assert!(triangle_normal(&crossed, t).dot(normal) > 0.0, "{t:?}");
    }
}

/// A quad from a scan folded so far that it crosses itself seen from
/// every side: each diagonal leaves one triangle facing against the
/// Newell normal. It keeps its surface whole, split along the diagonal
/// whose away-facing triangle turns away least — 0–2 here: along the
/// normal, (0, 1, 2) faces −0.0014 and (0, 2, 3) +0.0149, where (0, 1, 3)
/// faces −0.0027 and (1, 2, 3) +0.0163 (worked out by hand, unnormalized).
#[test]
// The corners as the file writes them, rounded to f32 as a loader reads them.
#[allow(clippy::excessive_precision)]
fn a_quad_folded_past_every_projection_keeps_its_surface() {
    let quad = vec![
        Vec3::new(12.880048, 236.295380, 43.735176),
        Vec3::new(12.819249, 236.278671, 43.792137),
        Vec3::new(12.944972, 236.356552, 42.972511),
        Vec3::new(12.883921, 236.197540, 42.910332),
    ];
    let face = triangulate_face_3d(&quad).expect("a quad");
    assert_eq!(face.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!((face.missing(), face.facing_away), (0, 1));
}

fn reversed_3d(points: &[Vec3]) -> Vec<Vec3> {
    points.iter().rev().copied().collect()
}

/// A convex polygon of `n` corners, bent off its plane, squashed towards
/// a line and turned and moved at random: near-planar, nearly degenerate
/// and non-planar faces, each simple seen along its normal.
///
/// The corners lie on an ellipse of axes 1 and `squash` at angles spread
/// evenly with a jitter of a quarter of their spacing, heights up to
/// `bend` · `squash` (so that the bend stays below what turns a corner:
/// a corner stands about `squash` · (1 − cos(spacing / 2)) off the chord
/// of its neighbours), then scaled, turned and moved up to a hundred times
/// its size (where its f32 corners round by less than 10⁻⁵ of it).
fn bent_convex_face() -> impl Strategy<Value = Vec<Vec3>> {
    (4usize..=12)
        .prop_flat_map(|n| {
            (
                prop::collection::vec((-0.25f64..0.25, -1.0f64..1.0), n),
                1e-3f64..1.0,
                0.0f64..0.1,
                (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, 0.0f64..TAU),
                (-100.0f64..100.0, -100.0f64..100.0, -100.0f64..100.0),
                0.01f64..100.0,
                any::<bool>(),
            )
        })
        .prop_filter("a rotation axis", |(_, _, _, (x, y, z, _), ..)| {
            DVec3::new(*x, *y, *z).length() > 0.1
        })
        .prop_map(
            |(corners, squash, bend, (x, y, z, angle), (ox, oy, oz), scale, clockwise)| {
                let n = corners.len() as f64;
                let rotation = DQuat::from_axis_angle(DVec3::new(x, y, z).normalize(), angle);
                let offset = DVec3::new(ox, oy, oz) * scale;
                let mut face: Vec<Vec3> = corners
                    .iter()
                    .enumerate()
                    .map(|(i, &(jitter, height))| {
                        let theta = TAU * (i as f64 + jitter) / n;
                        let p =
                            DVec3::new(theta.cos(), squash * theta.sin(), bend * squash * height);
                        (rotation * (scale * p) + offset).as_vec3()
                    })
                    .collect();
                if clockwise {
                    face.reverse();
                }
                face
            },
        )
}

proptest! {
    #![proptest_config(proptest_config(512))]

    /// Every such face gives n − 2 triangles, each facing the Newell
    /// normal's way, whose area vectors sum to the face's.
    #[test]
    fn bent_and_squashed_convex_faces_keep_their_area(face in bent_convex_face()) {
        assert_face("bent convex face", &face, face.len() - 2, false);
        let triangulated = triangulate_face_3d(&face).expect("a face");
        prop_assert_eq!(triangulated.missing(), 0);
    }
}

#[test]
fn degenerate_faces_are_errors() {
    let cases: Vec<(&str, Vec<Vec3>, TriangulateError)> = vec![
        (
            "no corners",
            vec![],
            TriangulateError::TooFewPoints { distinct: 0 },
        ),
        (
            "one corner",
            vec![Vec3::ONE],
            TriangulateError::TooFewPoints { distinct: 1 },
        ),
        (
            "two corners",
            vec![Vec3::ONE, Vec3::X],
            TriangulateError::TooFewPoints { distinct: 2 },
        ),
        (
            "repeated corner",
            vec![Vec3::ONE; 4],
            TriangulateError::TooFewPoints { distinct: 1 },
        ),
        (
            "collinear",
            vec![
                Vec3::ZERO,
                Vec3::new(1.0, 2.0, 3.0),
                Vec3::new(2.0, 4.0, 6.0),
                Vec3::new(-1.0, -2.0, -3.0),
            ],
            TriangulateError::ZeroArea,
        ),
        (
            "NaN",
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 0.0, f32::NAN)],
            TriangulateError::NonFinite { index: 3 },
        ),
        (
            "infinity",
            vec![Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::Y],
            TriangulateError::NonFinite { index: 1 },
        ),
    ];
    for (name, points, expected) in cases {
        assert_eq!(triangulate_polygon_3d(&points), Err(expected), "{name}");
    }
}
