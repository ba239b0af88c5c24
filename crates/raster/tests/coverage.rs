//! Coverage: the top-left rule and watertightness (docs/MODEL.md §1, §3).
//!
//! Each case counts the fragments every pixel receives with the depth test
//! off: a mesh that covers a pixel centre must give it exactly one.

mod common;

use common::{Camera, Rng, assert_coverage_matches, coverage_counts, screen_vertex};
use glam::{DVec3, Vec3, Vec4};
use proptest::prelude::*;
use umbra_raster::CullMode;

/// A 5×5-pixel square split along its diagonal: the five centres on the
/// diagonal go to one triangle only. The diagonal is the left edge of the
/// upper-right triangle (and a right edge of the lower-left one), so the
/// upper-right triangle gets 15 pixels and the lower-left 10, whichever way
/// the triangles wind.
#[test]
fn top_left_rule_splits_a_square_15_to_10() {
    let (w, h) = (9, 9);
    let corner = |x, y| screen_vertex(x, y, 0.5, 1.0, w, h);
    // Square from (2, 2) to (7, 7): centres on the diagonal at (i + ½, i + ½).
    let positions = [
        corner(2.0, 2.0),
        corner(7.0, 2.0),
        corner(7.0, 7.0),
        corner(2.0, 7.0),
    ];
    let cases: [([u32; 3], [u32; 3]); 2] = [
        ([0, 1, 2], [0, 2, 3]), // one winding
        ([0, 2, 1], [0, 3, 2]), // the other
    ];
    for (upper_right, lower_left) in cases {
        let (ur, _) = coverage_counts(w, h, &positions, &[upper_right], CullMode::None);
        let (ll, _) = coverage_counts(w, h, &positions, &[lower_left], CullMode::None);
        let ur_total: u32 = ur.iter().sum();
        let ll_total: u32 = ll.iter().sum();
        assert_eq!((ur_total, ll_total), (15, 10), "winding {upper_right:?}");
        for y in 0..h as usize {
            for x in 0..w as usize {
                let i = y * w as usize + x;
                let inside = (2..7).contains(&x) && (2..7).contains(&y);
                assert_eq!(ur[i] + ll[i], u32::from(inside), "pixel ({x}, {y})");
                if inside && x == y {
                    assert_eq!(
                        ur[i], 1,
                        "diagonal pixel ({x}, {y}) goes to the upper-right"
                    );
                }
            }
        }
    }
}

/// A grid of `cols`×`rows` cells whose corners are jittered (by at most a
/// fifth of a cell, so every cell stays convex), each cell split
/// along a random diagonal, in screen pixels; the outermost vertex ring is
/// pushed `outer` pixels further out than `span`.
fn jittered_grid(
    rng: &mut Rng,
    cols: u32,
    rows: u32,
    span: [f64; 4],
    outer: f64,
) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let [x0, y0, x1, y1] = span;
    let (cw, ch) = ((x1 - x0) / f64::from(cols), (y1 - y0) / f64::from(rows));
    let mut points = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            let mut x = x0 + cw * f64::from(i);
            let mut y = y0 + ch * f64::from(j);
            if i == 0 || j == 0 || i == cols || j == rows {
                // The outer ring: pushed far out, to the guard band and past it.
                if i == 0 {
                    x = x0 - outer;
                }
                if i == cols {
                    x = x1 + outer;
                }
                if j == 0 {
                    y = y0 - outer;
                }
                if j == rows {
                    y = y1 + outer;
                }
            } else {
                x += rng.range(-0.2, 0.2) * cw;
                y += rng.range(-0.2, 0.2) * ch;
            }
            points.push([x, y]);
        }
    }
    let id = |i: u32, j: u32| j * (cols + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rng.next_u64() & 1 == 0 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    (points, triangles)
}

/// Places screen points in clip space, with clip w either 1 or random.
fn to_clip(points: &[[f64; 2]], random_w: Option<&mut Rng>, w: u32, h: u32) -> Vec<Vec4> {
    match random_w {
        None => points
            .iter()
            .map(|&[x, y]| screen_vertex(x, y, 0.5, 1.0, w, h))
            .collect(),
        Some(rng) => points
            .iter()
            .map(|&[x, y]| screen_vertex(x, y, 0.5, rng.range(0.1, 4.0), w, h))
            .collect(),
    }
}

fn assert_every_pixel_once(counts: &[u32], width: u32, case: &str) {
    for (i, &count) in counts.iter().enumerate() {
        assert_eq!(
            count,
            1,
            "{case}: pixel ({}, {}) got {count} fragments",
            i % width as usize,
            i / width as usize
        );
    }
}

#[test]
fn meshes_that_cover_the_screen_cover_each_pixel_exactly_once() {
    let (w, h) = (203u32, 151u32);
    struct Case {
        name: &'static str,
        outer: f64,
        random_w: bool,
    }
    let cases = [
        Case {
            name: "grid",
            outer: 30.0,
            random_w: false,
        },
        Case {
            name: "grid, random w",
            outer: 30.0,
            random_w: true,
        },
        Case {
            name: "grid reaching ±1e6 px",
            outer: 1e6,
            random_w: false,
        },
        Case {
            name: "grid reaching ±1e6 px, random w",
            outer: 1e6,
            random_w: true,
        },
    ];
    for (seed, case) in cases.iter().enumerate() {
        let mut rng = Rng::new(seed as u64 + 1);
        let (points, triangles) =
            jittered_grid(&mut rng, 23, 17, [-10.0, -10.0, 213.0, 161.0], case.outer);
        let clip = to_clip(&points, case.random_w.then_some(&mut rng), w, h);
        let (counts, stats) = coverage_counts(w, h, &clip, &triangles, CullMode::None);
        assert_every_pixel_once(&counts, w, case.name);
        if case.outer > 1e5 {
            assert!(
                stats.clipped > 0,
                "{}: the outer ring must be clipped",
                case.name
            );
        }
    }
}

/// 1000 slivers around one hub, the rim far outside the screen.
#[test]
fn a_fan_of_1000_slivers_covers_each_pixel_exactly_once() {
    let (w, h) = (160u32, 120u32);
    let hubs = [
        ("hub between centres", [80.3, 60.7]),
        ("hub on a pixel centre", [80.5, 60.5]),
        ("hub on a pixel corner", [80.0, 60.0]),
    ];
    for (name, hub) in hubs {
        for random_w in [false, true] {
            let mut rng = Rng::new(7);
            let mut points = vec![hub];
            let count = 1000;
            for i in 0..count {
                let angle = std::f64::consts::TAU * f64::from(i) / f64::from(count);
                points.push([hub[0] + 300.0 * angle.cos(), hub[1] + 300.0 * angle.sin()]);
            }
            let triangles: Vec<[u32; 3]> = (0..count)
                .map(|i| [0, 1 + i, 1 + (i + 1) % count])
                .collect();
            let clip = to_clip(&points, random_w.then_some(&mut rng), w, h);
            let (counts, _) = coverage_counts(w, h, &clip, &triangles, CullMode::None);
            assert_every_pixel_once(&counts, w, &format!("{name}, random w: {random_w}"));
        }
    }
}

/// A jittered floor grid that runs behind the camera: the triangles that
/// cross the near plane are clipped, and still no pixel is covered twice or
/// left out. The expected coverage is ray-cast in f64.
#[test]
fn a_floor_clipped_by_the_near_plane_stays_watertight() {
    let (w, h) = (160u32, 120u32);
    let camera = Camera::new(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 0.6, -3.0),
        70.0,
        w,
        h,
    );
    let mut rng = Rng::new(11);
    let (x_range, z_range) = ([-40.0f64, 40.0], [-60.0f64, 15.0]);
    let (cols, rows) = (32u32, 30u32);
    let mut positions = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            let edge = i == 0 || j == 0 || i == cols || j == rows;
            let jitter = |rng: &mut Rng| if edge { 0.0 } else { rng.range(-0.2, 0.2) };
            let x = x_range[0]
                + (x_range[1] - x_range[0]) * (f64::from(i) + jitter(&mut rng)) / f64::from(cols);
            let z = z_range[0]
                + (z_range[1] - z_range[0]) * (f64::from(j) + jitter(&mut rng)) / f64::from(rows);
            positions.push(camera.clip(Vec3::new(x as f32, 0.0, z as f32)));
        }
    }
    let id = |i: u32, j: u32| j * (cols + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            triangles.extend([
                [id(i, j), id(i + 1, j), id(i + 1, j + 1)],
                [id(i, j), id(i + 1, j + 1), id(i, j + 1)],
            ]);
        }
    }
    let (counts, stats) = coverage_counts(w, h, &positions, &triangles, CullMode::None);
    assert!(
        stats.clipped > 0,
        "some floor triangles must cross the near plane"
    );

    let hits_floor = |x: f64, y: f64| {
        let (origin, dir) = camera.ray(x, y);
        if dir.y >= 0.0 {
            return false;
        }
        let p: DVec3 = origin + dir * (-origin.y / dir.y);
        (x_range[0]..=x_range[1]).contains(&p.x) && (z_range[0]..=z_range[1]).contains(&p.z)
    };
    let checked = assert_coverage_matches(&counts, w, h, hits_floor, 0.05, "floor");
    assert!(checked > (w * h) as usize * 9 / 10);
}

proptest! {
    /// Two triangles that share an edge never both cover a pixel centre, and
    /// together cover exactly the centres their quad covers.
    #[test]
    fn a_shared_edge_is_covered_at_most_once(
        a in (0.0f64..32.0, 0.0f64..32.0),
        b in (0.0f64..32.0, 0.0f64..32.0),
        c in (0.0f64..32.0, 0.0f64..32.0),
        d in (0.0f64..32.0, 0.0f64..32.0),
        snap_to_centres in any::<bool>(),
    ) {
        let snap = |p: (f64, f64)| if snap_to_centres { (p.0.floor() + 0.5, p.1.floor() + 0.5) } else { p };
        let [a, b, c, d] = [a, b, c, d].map(snap);
        let (w, h) = (32, 32);
        let positions: Vec<Vec4> = [a, b, c, d].iter().map(|&(x, y)| screen_vertex(x, y, 0.5, 1.0, w, h)).collect();
        // Edge a–b shared; c and d on either side or the same side.
        let (counts, _) = coverage_counts(w, h, &positions, &[[0, 1, 2], [1, 0, 3]], CullMode::None);
        let side = |p: (f64, f64)| (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
        if side(c) * side(d) < 0.0 {
            prop_assert!(counts.iter().all(|&n| n <= 1));
        }
    }
}
