//! Attribute and depth interpolation, checked against an f64 ray cast.
//!
//! Vertices are placed on the 1/256-pixel grid with a chosen clip w, so that
//! snapping moves nothing and the exact answer is the ray cast through the
//! pixel centre onto the 3D triangle those vertices unproject to.

mod common;

use common::{AttributesAsColor, PlanesAsColor, Rng, counting_state, ray_triangle, screen_vertex};
use glam::{DVec3, Vec4};
use proptest::prelude::*;
use umbra_raster::{
    ClipVertex, CullMode, DepthTest, DrawState, Framebuffer, Interpolation, Rasterizer,
};

const W: u32 = 120;
const H: u32 = 90;

/// Worst perspective-correct attribute error allowed (relative to the
/// largest vertex value). Measured 1.42e-7 (the README's figure), a little
/// over one `f32` ulp; 4× margin.
const MAX_ATTRIBUTE_ERROR: f64 = 6e-7;

/// Worst depth (`z_clip / w_clip`) error allowed. Measured 1.23e-7; 4×
/// margin.
const MAX_DEPTH_ERROR: f64 = 5e-7;

/// Worst attribute error of the `f32` weight planes (the SIMD kernel's
/// interpolation, docs/MODEL.md §3.6), perspective-correct, relative to
/// the largest vertex value. Measured 9.00e-7 (the exact weights: 1.42e-7);
/// 4× margin.
const MAX_PLANE_ATTRIBUTE_ERROR: f64 = 3.6e-6;

/// How a test draw computes its weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Weights {
    /// Exactly, per fragment, in `f64` (the reference).
    Exact,
    /// From the triangle's weight planes in `f32`, a batch at a time.
    Planes,
}

/// One test triangle: screen positions on the sub-pixel grid, clip w (the
/// view depth), depth z/w and three attributes per vertex.
#[derive(Debug, Clone)]
struct Tri {
    screen: [[f64; 2]; 3],
    w: [f64; 3],
    depth: [f64; 3],
    attrs: [[f32; 3]; 3],
}

impl Tri {
    fn random(rng: &mut Rng, w_range: (f64, f64)) -> Self {
        let snap = |v: f64| (v * 256.0).round() / 256.0;
        let mut p = || [snap(rng.range(-20.0, 140.0)), snap(rng.range(-20.0, 110.0))];
        let screen = [p(), p(), p()];
        let w = [0, 1, 2].map(|_| rng.range(w_range.0, w_range.1));
        let depth = [0, 1, 2].map(|_| rng.range(0.05, 0.95));
        let attrs = [0, 1, 2].map(|_| [0, 1, 2].map(|_| rng.range(-1.0, 1.0) as f32));
        Self {
            screen,
            w,
            depth,
            attrs,
        }
    }

    /// A fresh framebuffer with this triangle drawn in `state`, its
    /// corners taken in the order `winding`, with the exact weights.
    fn draw(&self, state: DrawState, winding: [u32; 3]) -> Framebuffer {
        self.draw_on(state, winding, Weights::Exact)
    }

    /// [`Self::draw`] with the weights of `path`.
    fn draw_on(&self, state: DrawState, winding: [u32; 3], path: Weights) -> Framebuffer {
        let mut fb = Framebuffer::new(W, H).unwrap();
        let (vertices, mut rasterizer) = (self.vertices(), Rasterizer::default());
        match path {
            Weights::Exact => {
                rasterizer.draw(&mut fb, &vertices, &[winding], &state, &AttributesAsColor)
            }
            Weights::Planes => {
                rasterizer.draw(&mut fb, &vertices, &[winding], &state, &PlanesAsColor)
            }
        }
        .unwrap();
        fb
    }

    fn vertices(&self) -> Vec<ClipVertex<3>> {
        (0..3)
            .map(|i| {
                let [x, y] = self.screen[i];
                ClipVertex::new(
                    screen_vertex(x, y, self.depth[i], self.w[i], W, H),
                    self.attrs[i],
                )
            })
            .collect()
    }

    /// The exact weights at screen point (x, y): the ray through it in a
    /// space where a vertex is (x_ndc·w, y_ndc·w, w), intersected with the
    /// triangle.
    fn exact_weights(&self, x: f64, y: f64) -> Option<[f64; 3]> {
        let ndc = |x: f64, y: f64| (2.0 * x / f64::from(W) - 1.0, 1.0 - 2.0 * y / f64::from(H));
        let corner = |i: usize| {
            let (nx, ny) = ndc(self.screen[i][0], self.screen[i][1]);
            DVec3::new(nx * self.w[i], ny * self.w[i], self.w[i])
        };
        let (nx, ny) = ndc(x, y);
        ray_triangle(
            DVec3::ZERO,
            DVec3::new(nx, ny, 1.0),
            [corner(0), corner(1), corner(2)],
        )
        .map(|(_, b)| b)
    }

    /// The exact `z_clip / w_clip` at the point with 3D weights `b`: both
    /// are linear over the triangle in 3D.
    fn exact_depth(&self, b: [f64; 3]) -> f64 {
        let z: f64 = (0..3).map(|v| b[v] * self.w[v] * self.depth[v]).sum();
        let w: f64 = (0..3).map(|v| b[v] * self.w[v]).sum();
        z / w
    }
}

/// The largest error of interpolated attributes (relative to the largest
/// vertex attribute) and of depth, over all fragments of `tri`.
fn interpolation_errors(tri: &Tri, interpolation: Interpolation) -> (f64, f64, usize) {
    interpolation_errors_on(tri, interpolation, Weights::Exact)
}

/// [`interpolation_errors`] with the weights of `path`.
fn interpolation_errors_on(
    tri: &Tri,
    interpolation: Interpolation,
    path: Weights,
) -> (f64, f64, usize) {
    let state = DrawState {
        interpolation,
        ..counting_state()
    };
    let fb = tri.draw_on(state, [0, 1, 2], path);
    let colors = fb.color_rows();
    let depths = fb.depth_rows();
    let scale = tri
        .attrs
        .iter()
        .flatten()
        .fold(0.0f64, |m, a| m.max(f64::from(a.abs())))
        .max(1e-3);
    let (mut attr_err, mut depth_err, mut fragments) = (0.0f64, 0.0f64, 0);
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) as usize;
            // Alpha is the primitive index (0) for written pixels; unwritten
            // ones stay transparent black, so test coverage via the weights.
            let Some(b) = tri.exact_weights(f64::from(x) + 0.5, f64::from(y) + 0.5) else {
                continue;
            };
            if colors[i] == Vec4::ZERO && depths[i] == 0.0 {
                continue; // on an edge the rasterizer excluded
            }
            fragments += 1;
            let got = colors[i].truncate().as_dvec3();
            let want = DVec3::from_array(std::array::from_fn(|c| {
                (0..3)
                    .map(|v| b[v] * f64::from(tri.attrs[v][c]))
                    .sum::<f64>()
            }));
            attr_err = attr_err.max((got - want).abs().max_element() / scale);
            depth_err = depth_err.max((f64::from(depths[i]) - tri.exact_depth(b)).abs());
        }
    }
    (attr_err, depth_err, fragments)
}

fn depth_writing_state() -> DrawState {
    DrawState {
        depth_test: DepthTest::Off,
        depth_write: true,
        cull: CullMode::None,
        interpolation: Interpolation::Perspective,
    }
}

/// Perspective-correct attributes and depth match the f64 ray cast to
/// [`MAX_ATTRIBUTE_ERROR`] (relative) and [`MAX_DEPTH_ERROR`] on random
/// triangles whose vertices lie at depths 0.1 to 4 apart.
#[test]
fn perspective_correct_attributes_match_an_f64_ray_cast() {
    let mut rng = Rng::new(21);
    let mut worst = (0.0f64, 0.0f64);
    let mut total = 0;
    for _ in 0..60 {
        let tri = Tri::random(&mut rng, (0.1, 4.0));
        let (attr_err, _, fragments) = interpolation_errors(&tri, Interpolation::Perspective);
        // Depth needs the depth buffer written: a second pass.
        let fb = tri.draw(depth_writing_state(), [0, 1, 2]);
        let depth_err = max_depth_error(&tri, &fb);
        worst = (worst.0.max(attr_err), worst.1.max(depth_err));
        total += fragments;
    }
    eprintln!(
        "perspective-correct: worst attribute error {:.2e} (relative), depth error {:.2e}, over {total} fragments",
        worst.0, worst.1
    );
    assert!(total > 10_000, "only {total} fragments checked");
    assert!(
        worst.0 < MAX_ATTRIBUTE_ERROR,
        "attribute error {:e}",
        worst.0
    );
    assert!(worst.1 < MAX_DEPTH_ERROR, "depth error {:e}", worst.1);
}

/// The `f32` weight planes of the SIMD kernel (docs/MODEL.md §3.6) match
/// the f64 ray cast to [`MAX_PLANE_ATTRIBUTE_ERROR`] on the triangles of
/// [`perspective_correct_attributes_match_an_f64_ray_cast`], and cover
/// the very pixels the exact path covers.
#[test]
fn weight_planes_match_an_f64_ray_cast() {
    let mut rng = Rng::new(21);
    let (mut worst, mut worst_exact, mut total) = (0.0f64, 0.0f64, 0);
    for _ in 0..60 {
        let tri = Tri::random(&mut rng, (0.1, 4.0));
        let (err, _, fragments) =
            interpolation_errors_on(&tri, Interpolation::Perspective, Weights::Planes);
        let (exact_err, _, exact_fragments) =
            interpolation_errors(&tri, Interpolation::Perspective);
        assert_eq!(fragments, exact_fragments, "coverage differs");
        let state = counting_state();
        let (planes, exact) = (
            tri.draw_on(state, [0, 1, 2], Weights::Planes),
            tri.draw(state, [0, 1, 2]),
        );
        let written = |fb: &Framebuffer| -> Vec<bool> {
            fb.color_rows().iter().map(|c| *c != Vec4::ZERO).collect()
        };
        assert_eq!(written(&planes), written(&exact), "coverage differs");
        worst = worst.max(err);
        worst_exact = worst_exact.max(exact_err);
        total += fragments;
    }
    eprintln!(
        "weight planes: worst attribute error {worst:.2e} (exact weights: {worst_exact:.2e}) over {total} fragments"
    );
    assert!(total > 10_000, "only {total} fragments checked");
    assert!(
        worst < MAX_PLANE_ATTRIBUTE_ERROR,
        "attribute error {worst:e}"
    );
}

fn max_depth_error(tri: &Tri, fb: &Framebuffer) -> f64 {
    let depths = fb.depth_rows();
    let mut err = 0.0f64;
    for y in 0..H {
        for x in 0..W {
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let d = depths[(y * W + x) as usize];
            if d == 0.0 {
                continue;
            }
            let Some(b) = tri.exact_weights(cx, cy) else {
                continue;
            };
            err = err.max((f64::from(d) - tri.exact_depth(b)).abs());
        }
    }
    err
}

/// Affine (screen-space) interpolation is exact when w is the same at all
/// vertices (an orthographic view), and wrong by a measured amount when it
/// is not: the error grows with the ratio of the vertices' depths.
#[test]
fn affine_interpolation_is_exact_only_without_perspective() {
    let mut rng = Rng::new(22);
    // (case, vertex w range, worst error allowed: low, high). With equal w
    // the error is rounding alone: measured 1.32e-7, 4× margin. Otherwise
    // it is affine interpolation's own, fixed by the seeded triangles
    // (rounding moves it by far less than the ±10 % allowed): measured
    // 9.68e-2 and 6.17e-1.
    let cases = [
        ("equal w (orthographic)", (1.0, 1.0), 0.0, 5e-7),
        ("w in [1, 1.25]", (1.0, 1.25), 0.087, 0.107),
        ("w in [0.1, 4]", (0.1, 4.0), 0.555, 0.678),
    ];
    for (name, w_range, min_err, max_err) in cases {
        let mut worst = 0.0f64;
        for _ in 0..30 {
            let tri = Tri::random(&mut rng, w_range);
            let (err, _, _) = interpolation_errors(&tri, Interpolation::Affine);
            worst = worst.max(err);
            // The weight planes compute the same affine weights, rounded
            // differently.
            let (plane_err, _, _) =
                interpolation_errors_on(&tri, Interpolation::Affine, Weights::Planes);
            assert!(
                (plane_err - err).abs() < MAX_PLANE_ATTRIBUTE_ERROR,
                "{name}: planes {plane_err:e}, exact {err:e}"
            );
            let (exact_err, _, _) = interpolation_errors(&tri, Interpolation::Perspective);
            assert!(
                exact_err < MAX_ATTRIBUTE_ERROR,
                "{name}: perspective error {exact_err:e}"
            );
        }
        eprintln!("affine, {name}: worst attribute error {worst:.3e} (relative)");
        assert!(
            (min_err..=max_err).contains(&worst),
            "{name}: worst affine error {worst:e} not in [{min_err:e}, {max_err:e}]"
        );
    }
}

/// A vertex that sits exactly on a pixel centre gives that pixel exactly the
/// vertex's attributes, in both modes and for any w.
#[test]
fn vertices_on_pixel_centres_reproduce_their_attributes_exactly() {
    let mut rng = Rng::new(23);
    let shapes: [[[f64; 2]; 3]; 4] = [
        [[10.5, 10.5], [60.5, 10.5], [14.5, 70.5]],
        [[70.5, 70.5], [20.5, 65.5], [66.5, 8.5]],
        [[5.5, 40.5], [100.5, 3.5], [90.5, 80.5]],
        [[10.5, 45.5], [105.5, 85.5], [95.5, 6.5]],
    ];
    let mut vertex_pixels_seen = 0;
    for screen in shapes {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            for winding in [[0u32, 1, 2], [0, 2, 1]] {
                let w = [0, 1, 2].map(|_| rng.range(0.1, 4.0));
                let attrs = [0, 1, 2].map(|_| [0, 1, 2].map(|_| rng.range(-100.0, 100.0) as f32));
                let tri = Tri {
                    screen,
                    w,
                    depth: [0.5; 3],
                    attrs,
                };
                let state = DrawState {
                    interpolation,
                    ..counting_state()
                };
                let fb = tri.draw(state, winding);
                for (v, [x, y]) in screen.iter().enumerate() {
                    let color = fb.color(*x as u32, *y as u32).unwrap();
                    if color == Vec4::ZERO {
                        continue; // the fill rule gave this corner to a neighbour
                    }
                    vertex_pixels_seen += 1;
                    assert_eq!(
                        color.truncate().to_array(),
                        attrs[v],
                        "vertex {v} of {screen:?}"
                    );
                }
            }
        }
    }
    // Each shape owns one corner: a corner on a horizontal top edge and a
    // left edge, or a leftmost corner between two left edges.
    assert!(vertex_pixels_seen >= 16, "{vertex_pixels_seen}");
}

proptest! {
    /// Interpolating the attributes (1,0,0), (0,1,0), (0,0,1) yields the
    /// weights themselves: each in [0, 1], summing to 1.
    #[test]
    fn weights_lie_in_the_unit_interval_and_sum_to_one(
        seed in any::<u64>(),
        perspective in any::<bool>(),
    ) {
        let mut rng = Rng::new(seed);
        let mut tri = Tri::random(&mut rng, (0.1, 4.0));
        tri.attrs = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let interpolation = if perspective { Interpolation::Perspective } else { Interpolation::Affine };
        let fb = tri.draw(DrawState { interpolation, ..depth_writing_state() }, [0, 1, 2]);
        for (c, d) in fb.color_rows().iter().zip(fb.depth_rows()) {
            if d == 0.0 {
                continue;
            }
            let w = c.truncate();
            prop_assert!(w.min_element() >= 0.0 && w.max_element() <= 1.0 + 1e-6, "{w}");
            prop_assert!((w.element_sum() - 1.0).abs() <= 2e-6, "{w}");
        }
    }
}
