//! Triangle setup: perspective divide, viewport, snapping to fixed point,
//! integer edge functions, the top-left rule and back-face culling.
//!
//! Screen space has its origin at the top-left corner of the image, x to the
//! right, y down, in pixels; pixel (i, j) has its centre at (i + ½, j + ½)
//! (docs/MODEL.md §1). Vertices are snapped to a grid of 1/256 pixel
//! ([`SUBPIXEL_BITS`] = 8, docs/MODEL.md §3), and coverage is decided on that grid in
//! exact integer arithmetic, which is what makes shared edges watertight.
//!
//! Range: clipping keeps every vertex inside the guard band, so a
//! fixed-point coordinate has magnitude below 2^24, an edge coefficient below
//! 2^25 and an edge-function value below 2^51: `i64` never overflows.

use crate::clip::{ClipPoint, GUARD_BAND_PX};
use crate::state::CullMode;

/// Fractional bits of snapped screen coordinates.
pub const SUBPIXEL_BITS: u32 = 8;

/// One pixel in fixed-point units.
pub(crate) const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;

/// Half a pixel in fixed-point units: the offset of a pixel centre.
pub(crate) const SUBPIXEL_HALF: i64 = SUBPIXEL_ONE / 2;

/// A vertex after the perspective divide and the viewport transform.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ScreenVertex {
    /// Snapped x, fixed point.
    pub x: i64,
    /// Snapped y, fixed point.
    pub y: i64,
    /// `z_clip / w_clip`.
    pub depth: f64,
    /// `1 / w_clip`.
    pub inv_w: f64,
}

/// Maps clip space to the screen of one viewport.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Viewport {
    pub width: u32,
    pub height: u32,
}

impl Viewport {
    /// Divides by w, maps NDC to pixels (y flipped: NDC y is up) and snaps.
    /// `None` when the result is not finite (clipping guarantees it is for
    /// any finite input; this is the last line of defence).
    #[inline]
    pub fn project<const N: usize>(&self, p: &ClipPoint<N>) -> Option<ScreenVertex> {
        self.project_pos(p.pos)
    }

    /// [`Self::project`] of a clip-space position.
    #[inline]
    pub fn project_pos(&self, pos: glam::DVec4) -> Option<ScreenVertex> {
        let inv_w = 1.0 / pos.w;
        let x_ndc = pos.x * inv_w;
        let y_ndc = pos.y * inv_w;
        let x_px = (x_ndc + 1.0) * 0.5 * f64::from(self.width);
        let y_px = (1.0 - y_ndc) * 0.5 * f64::from(self.height);
        let depth = pos.z * inv_w;
        if !(x_px.is_finite() && y_px.is_finite() && depth.is_finite() && inv_w > 0.0) {
            return None;
        }
        // Clipping puts every vertex inside the guard band, but a vertex
        // it computes between coordinates of very different magnitudes
        // (1e30 beside 1) carries their rounding error, which can be far
        // larger than the band: it belongs on the band's edge, so it is
        // put there, and the fixed-point range (module docs) holds for
        // any input.
        let (half_w, half_h) = (0.5 * f64::from(self.width), 0.5 * f64::from(self.height));
        let x_px = x_px.clamp(half_w - GUARD_BAND_PX, half_w + GUARD_BAND_PX);
        let y_px = y_px.clamp(half_h - GUARD_BAND_PX, half_h + GUARD_BAND_PX);
        let scale = SUBPIXEL_ONE as f64;
        Some(ScreenVertex {
            x: round_to_i64(x_px * scale),
            y: round_to_i64(y_px * scale),
            depth,
            inv_w,
        })
    }
}

/// A triangle ready for traversal: everything the per-pixel loop needs,
/// computed once.
///
/// Edge `k` is the edge opposite vertex `k`, from vertex `k+1` to vertex
/// `k+2`; its edge function `E_k(p) = a_k (p.x − x_{k+1}) + b_k (p.y − y_{k+1})`
/// is positive inside. `E_k / area` is the screen-space barycentric weight
/// of vertex `k`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Triangle {
    // Stored compactly (about 100 bytes, two cache lines): traversal reads
    // triangles in bin order, and for small triangles that first touch is
    // what a draw waits on. Every value is widened to i64/f64 before use.
    /// Snapped vertex x, fixed point (|x| < 2^24).
    x: [i32; 3],
    /// Snapped vertex y, fixed point.
    y: [i32; 3],
    /// ∂E_k/∂x per fixed-point unit (|a| < 2^25).
    a: [i32; 3],
    /// ∂E_k/∂y per fixed-point unit.
    b: [i32; 3],
    /// 1 / (twice the signed area), fixed-point units squared.
    pub inv_area: f64,
    /// Depth at the centre of pixel (0, 0)'s plane, and its per-pixel slopes.
    pub depth_origin: f64,
    /// ∂depth/∂x per pixel.
    pub depth_dx: f64,
    /// ∂depth/∂y per pixel.
    pub depth_dy: f64,
    /// `1/w` per vertex, scaled so the largest is 1 (the perspective weights
    /// are invariant to a common factor; the scaling keeps them far from
    /// underflow and overflow).
    pub inv_w: [f32; 3],
    /// Bounding box of the covered pixel centres, inclusive, clamped to the
    /// framebuffer (whose sides are at most 8192).
    px_min: [u16; 2],
    /// See `px_min`.
    px_max: [u16; 2],
    /// Index of the source triangle in the draw call.
    pub primitive: u32,
}

/// Pixels across that a [`Triangle::narrow_edges`] triangle's vertices
/// may span (its part in a tile must still fit two rows of SIMD lanes).
pub(crate) const NARROW_COLUMNS: i64 = 64;

/// Pixels down that a [`Triangle::narrow_edges`] triangle's vertices may
/// span.
pub(crate) const NARROW_ROWS: i64 = 128;

/// The three edges of a narrow triangle at one pixel centre, with their
/// steps ([`Triangle::narrow_edges`]): inside where every value is ≥ 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NarrowEdges {
    pub at: [i32; 3],
    pub per_column: [i32; 3],
    pub per_row: [i32; 3],
}

/// One edge's bound on the spans of successive rows ([`SpanWalker`]):
/// its value at column 0 of the current row, and that value's quotient
/// and remainder by the edge's step per column.
#[derive(Debug, Clone, Copy)]
struct EdgeWalk {
    /// The sign of the step per column: 1 bounds the first column, −1 the
    /// last, 0 (a horizontal edge) the whole row.
    kind: i64,
    value: i64,
    per_row: i64,
    quotient: i64,
    remainder: i64,
    per_row_quotient: i64,
    per_row_remainder: i64,
    divisor: i64,
}

impl EdgeWalk {
    /// Moves to the next row: the value grows by `per_row`, and the
    /// quotient by its quotient plus the carry of the remainders (both in
    /// `[0, divisor)`), so it stays `floor(value / divisor)`.
    #[inline(always)]
    fn step(&mut self) {
        self.value += self.per_row;
        self.quotient += self.per_row_quotient;
        self.remainder += self.per_row_remainder;
        if self.remainder >= self.divisor {
            self.remainder -= self.divisor;
            self.quotient += 1;
        }
    }
}

/// The covered spans of a triangle's successive rows
/// ([`Triangle::spans_from`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpanWalker {
    edges: [EdgeWalk; 3],
    x_lo: i64,
    x_hi: i64,
}

impl SpanWalker {
    /// The current row's span (as [`Triangle::row_span`] gives it), then
    /// a step to the next row.
    #[inline(always)]
    pub fn next_span(&mut self) -> Option<(u32, u32)> {
        let (mut first, mut last, mut empty) = (self.x_lo, self.x_hi, false);
        for edge in &mut self.edges {
            match edge.kind {
                1 => first = first.max(-edge.quotient),
                -1 => last = last.min(edge.quotient),
                _ => empty |= edge.value < 0,
            }
            edge.step();
        }
        (!empty && first <= last).then_some((first as u32, last as u32))
    }
}

/// What setup made of a triangle.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Setup {
    /// Ready to rasterize; `swapped` tells whether vertices 1 and 2 were
    /// swapped to make the area positive (attributes must follow).
    Ready {
        /// The set-up triangle.
        triangle: Triangle,
        /// Whether vertices 1 and 2 traded places.
        swapped: bool,
    },
    /// Removed by back-face culling.
    Culled,
    /// Zero area after snapping, or it covers no pixel centre.
    Empty,
}

/// Sets up the triangle `v` (in its original order) for a `width`×`height`
/// framebuffer.
pub(crate) fn setup_triangle(
    v: [ScreenVertex; 3],
    cull: CullMode,
    width: u32,
    height: u32,
    primitive: u32,
) -> Setup {
    // Twice the signed area in y-down screen coordinates. Positive means the
    // vertices run clockwise as the viewer sees them; front faces run
    // counter-clockwise (state.rs), so they have negative area here.
    let area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    if area == 0 {
        return Setup::Empty;
    }
    let front = area < 0;
    match cull {
        CullMode::Back if !front => return Setup::Culled,
        CullMode::Front if front => return Setup::Culled,
        _ => {}
    }
    // Traversal wants positive area: swap front faces' last two vertices.
    let swapped = area < 0;
    let v = if swapped { [v[0], v[2], v[1]] } else { v };
    let area = area.abs();

    let x = v.map(|p| p.x);
    let y = v.map(|p| p.y);

    let px_min = [
        pixel_at_or_after(*x.iter().min().expect("three vertices")),
        pixel_at_or_after(*y.iter().min().expect("three vertices")),
    ];
    let px_max = [
        pixel_at_or_before(*x.iter().max().expect("three vertices")),
        pixel_at_or_before(*y.iter().max().expect("three vertices")),
    ];
    let limits = [i64::from(width) - 1, i64::from(height) - 1];
    let px_min = [px_min[0].max(0), px_min[1].max(0)];
    let px_max = [px_max[0].min(limits[0]), px_max[1].min(limits[1])];
    if px_min[0] > px_max[0] || px_min[1] > px_max[1] {
        return Setup::Empty;
    }

    let mut a = [0i64; 3];
    let mut b = [0i64; 3];
    for k in 0..3 {
        let (from, to) = ((k + 1) % 3, (k + 2) % 3);
        a[k] = -(y[to] - y[from]);
        b[k] = x[to] - x[from];
    }

    let inv_area = 1.0 / area as f64;
    // depth(p) = Σ depth_k E_k(p) / area, affine in screen space.
    let depth = v.map(|p| p.depth);
    let one = SUBPIXEL_ONE as f64;
    let mut depth_dx = 0.0;
    let mut depth_dy = 0.0;
    for k in 0..3 {
        depth_dx += depth[k] * a[k] as f64;
        depth_dy += depth[k] * b[k] as f64;
    }
    depth_dx *= inv_area * one;
    depth_dy *= inv_area * one;
    // Plane through vertex 0, evaluated at the pixel-(0, 0) centre.
    let centre = SUBPIXEL_HALF as f64;
    let depth_origin = depth[0]
        + depth_dx * (centre - x[0] as f64) / one
        + depth_dy * (centre - y[0] as f64) / one;

    let max_inv_w = v[0].inv_w.max(v[1].inv_w).max(v[2].inv_w);
    let inv_w = v.map(|p| p.inv_w / max_inv_w);

    // In range by construction: clipping keeps |x|, |y| < 2^24 (clip.rs) and
    // the box is clamped to the framebuffer.
    let narrow = |v: i64| i32::try_from(v).expect("guard band keeps coordinates below 2^24");
    let pixel = |v: i64| u16::try_from(v).expect("framebuffer sides are at most 8192");
    Setup::Ready {
        triangle: Triangle {
            x: x.map(narrow),
            y: y.map(narrow),
            a: a.map(narrow),
            b: b.map(narrow),
            inv_area,
            depth_origin,
            depth_dx,
            depth_dy,
            inv_w: inv_w.map(|w| w as f32),
            px_min: px_min.map(pixel),
            px_max: px_max.map(pixel),
            primitive,
        },
        swapped,
    }
}

/// The first pixel index whose centre lies at or after fixed coordinate `c`.
#[inline]
fn pixel_at_or_after(c: i64) -> i64 {
    ceil_div(c - SUBPIXEL_HALF, SUBPIXEL_ONE)
}

/// The last pixel index whose centre lies at or before fixed coordinate `c`.
#[inline]
fn pixel_at_or_before(c: i64) -> i64 {
    (c - SUBPIXEL_HALF).div_euclid(SUBPIXEL_ONE)
}

/// ⌈n / d⌉ for d > 0.
#[inline]
pub(crate) fn ceil_div(n: i64, d: i64) -> i64 {
    -(-n).div_euclid(d)
}

/// ⌊n / d⌋ for d > 0 and |n| < 2^53, exactly, at the cost of a
/// floating-point division instead of a (several times slower) 64-bit
/// integer one: this runs three times per row of every triangle.
///
/// Both operands convert to `f64` exactly and the quotient is correctly
/// rounded; truncating it lands within two of the floor, and the integer
/// remainder steps it the rest of the way. `q·d` stays within a few `d` of
/// `n`, so it cannot overflow.
#[inline]
pub(crate) fn floor_div(n: i64, d: i64) -> i64 {
    // `as` truncates in one instruction; `f64::floor` is a libm call on
    // baseline x86-64.
    let mut q = (n as f64 / d as f64) as i64;
    let mut r = n - q * d;
    while r < 0 {
        q -= 1;
        r += d;
    }
    while r >= d {
        q += 1;
        r -= d;
    }
    q
}

/// `v` rounded to the nearest integer, halves upward, for |v| < 2^52
/// (without a libm call, see [`floor_div`]).
#[inline]
fn round_to_i64(v: f64) -> i64 {
    let shifted = v + 0.5;
    let t = shifted as i64;
    if (t as f64) > shifted { t - 1 } else { t }
}

impl Triangle {
    /// Snapped x of vertex `k`, fixed point.
    #[inline(always)]
    fn x(&self, k: usize) -> i64 {
        i64::from(self.x[k])
    }

    /// Snapped y of vertex `k`, fixed point.
    #[inline(always)]
    fn y(&self, k: usize) -> i64 {
        i64::from(self.y[k])
    }

    /// ∂E_k/∂x per fixed-point unit.
    #[inline(always)]
    pub fn a(&self, k: usize) -> i64 {
        i64::from(self.a[k])
    }

    /// ∂E_k/∂y per fixed-point unit.
    #[inline(always)]
    fn b(&self, k: usize) -> i64 {
        i64::from(self.b[k])
    }

    /// The top-left rule (docs/MODEL.md §1, §3) as a bias: 0 for a top or left edge,
    /// −1 otherwise, so that `E_k + bias_k ≥ 0` means inside. With positive
    /// area on the y-down screen, edge k runs along (b_k, −a_k): a top edge
    /// is horizontal and runs right (a = 0, b > 0), a left edge runs up
    /// (a > 0).
    #[inline(always)]
    fn bias(&self, k: usize) -> i64 {
        let top = self.a[k] == 0 && self.b[k] > 0;
        let left = self.a(k) > 0;
        if top || left { 0 } else { -1 }
    }

    /// First covered column and row (inclusive bounding box corner).
    #[inline(always)]
    pub fn px_min(&self) -> [u32; 2] {
        self.px_min.map(u32::from)
    }

    /// Last covered column and row (inclusive bounding box corner).
    #[inline(always)]
    pub fn px_max(&self) -> [u32; 2] {
        self.px_max.map(u32::from)
    }

    /// The pixel columns `[first, last]` of row `row` whose centres the
    /// triangle covers, intersected with `[x_lo, x_hi]`; `None` when empty.
    ///
    /// Exact: each edge bounds the span through one integer division, so the
    /// span is the set of centres with `E_k + bias_k ≥ 0` for all three
    /// edges, no more and no less.
    #[inline]
    pub fn row_span(&self, row: u32, x_lo: u32, x_hi: u32) -> Option<(u32, u32)> {
        let py = i64::from(row) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        let mut first = i64::from(x_lo);
        let mut last = i64::from(x_hi);
        for k in 0..3 {
            let from = (k + 1) % 3;
            // Edge value (with bias) at the centre of pixel column 0.
            let at_zero = self.a(k) * (SUBPIXEL_HALF - self.x(from))
                + self.b(k) * (py - self.y(from))
                + self.bias(k);
            let step = self.a(k) * SUBPIXEL_ONE;
            match step.signum() {
                // at_zero + step·i ≥ 0  ⇔  i ≥ ⌈−at_zero / step⌉
                1 => first = first.max(-floor_div(at_zero, step)),
                // ⇔  i ≤ ⌊at_zero / −step⌋
                -1 => last = last.min(floor_div(at_zero, -step)),
                _ => {
                    if at_zero < 0 {
                        return None;
                    }
                }
            }
        }
        (first <= last).then_some((first as u32, last as u32))
    }

    /// The spans of rows `row`, `row + 1`, … clipped to `[x_lo, x_hi]`,
    /// each exactly [`Self::row_span`], without a division per row: each
    /// edge's bound is a quotient kept with its remainder and stepped from
    /// row to row (docs/MODEL.md §3.4).
    #[inline]
    pub fn spans_from(&self, row: u32, x_lo: u32, x_hi: u32) -> SpanWalker {
        let py = i64::from(row) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        let edges = std::array::from_fn(|k| {
            let from = (k + 1) % 3;
            let at_zero = self.a(k) * (SUBPIXEL_HALF - self.x(from))
                + self.b(k) * (py - self.y(from))
                + self.bias(k);
            let step = self.a(k) * SUBPIXEL_ONE;
            let per_row = self.b(k) * SUBPIXEL_ONE;
            // The bound is floor(±at_zero / |step|): for step > 0 the first
            // column is −floor(at_zero / step); for step < 0 the last is
            // floor(at_zero / −step). A horizontal edge keeps its value.
            let divisor = step.abs().max(1);
            let quotient = floor_div(at_zero, divisor);
            let per_row_quotient = floor_div(per_row, divisor);
            EdgeWalk {
                kind: step.signum(),
                value: at_zero,
                per_row,
                quotient,
                remainder: at_zero - quotient * divisor,
                per_row_quotient,
                per_row_remainder: per_row - per_row_quotient * divisor,
                divisor,
            }
        });
        SpanWalker {
            edges,
            x_lo: i64::from(x_lo),
            x_hi: i64::from(x_hi),
        }
    }

    /// The unbiased edge values at the centre of pixel (`col`, `row`), as
    /// `f64`: they are integers below 2^51, so the conversion and any
    /// stepping by whole multiples of `a_k` stay exact.
    #[inline]
    pub fn edge_values(&self, col: u32, row: u32) -> [f64; 3] {
        let px = i64::from(col) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        let py = i64::from(row) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        std::array::from_fn(|k| {
            let from = (k + 1) % 3;
            (self.a(k) * (px - self.x(from)) + self.b(k) * (py - self.y(from))) as f64
        })
    }

    /// Whether some pixel centre of the rectangle `[x0, x1]×[y0, y1]`
    /// (inclusive pixel indices) might be covered: false only when one edge
    /// excludes the whole rectangle.
    #[inline]
    pub fn may_touch(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> bool {
        // An edge function is affine, so its largest value over the
        // rectangle is at the corner its gradient points to.
        (0..3).all(|k| {
            let col = if self.a[k] > 0 { x1 } else { x0 };
            let row = if self.b[k] > 0 { y1 } else { y0 };
            self.biased_edge_at(k, col, row) >= 0
        })
    }

    /// Whether every pixel centre of the rectangle `[x0, x1]×[y0, y1]` is
    /// covered: then traversal can skip the per-row span search.
    #[inline]
    pub fn covers_all(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> bool {
        // The smallest value is at the corner opposite the gradient.
        (0..3).all(|k| {
            let col = if self.a[k] > 0 { x0 } else { x1 };
            let row = if self.b[k] > 0 { y0 } else { y1 };
            self.biased_edge_at(k, col, row) >= 0
        })
    }

    /// The edges of a narrow triangle on `i32`: `E_k + bias_k` at the
    /// centre of pixel (`col`, `row`) and its steps per column and per
    /// row (docs/MODEL.md §3.2), for a triangle whose vertices span at
    /// most [`NARROW_COLUMNS`] pixels across and [`NARROW_ROWS`] down;
    /// `None` for any other.
    ///
    /// Exact where it is used: at a pixel centre within the vertices' box
    /// widened by sixteen columns (two rows of lanes) and one row, `|E_k|
    /// ≤ |a_k| · (W + 2¹² + 2⁷) + |b_k| · (H + 2⁸)` with `|a_k| ≤ H ≤
    /// 2¹⁵` and `|b_k| ≤ W ≤ 2¹⁴` (W, H the box in fixed point): below
    /// 2³⁰ + 2²⁸, so the values and their steps are the `i64` ones.
    #[inline(always)]
    pub fn narrow_edges(&self, col: u32, row: u32) -> Option<NarrowEdges> {
        let extent = |v: &[i32; 3]| {
            i64::from(v[0].max(v[1]).max(v[2])) - i64::from(v[0].min(v[1]).min(v[2]))
        };
        if extent(&self.x) > NARROW_COLUMNS * SUBPIXEL_ONE
            || extent(&self.y) > NARROW_ROWS * SUBPIXEL_ONE
        {
            return None;
        }
        // Within the bounds above: the conversions are exact.
        let edge = |k: usize| self.biased_edge_at(k, col, row) as i32;
        Some(NarrowEdges {
            at: [edge(0), edge(1), edge(2)],
            per_column: self.a.map(|a| a * SUBPIXEL_ONE as i32),
            per_row: self.b.map(|b| b * SUBPIXEL_ONE as i32),
        })
    }

    /// `E_k + bias_k` at the centre of pixel (`col`, `row`).
    #[inline]
    fn biased_edge_at(&self, k: usize, col: u32, row: u32) -> i64 {
        let from = (k + 1) % 3;
        let px = i64::from(col) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        let py = i64::from(row) * SUBPIXEL_ONE + SUBPIXEL_HALF;
        self.a(k) * (px - self.x(from)) + self.b(k) * (py - self.y(from)) + self.bias(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_sends_halves_up_and_matches_round_elsewhere() {
        let cases = [
            (0.0, 0),
            (0.5, 1),
            (-0.5, 0),
            (1.49, 1),
            (-1.5, -1),
            (-1.51, -2),
            (2.5, 3),
            (1e9 + 0.25, 1_000_000_000),
        ];
        for (v, expected) in cases {
            assert_eq!(round_to_i64(v), expected, "{v}");
        }
    }

    #[test]
    fn span_walks_match_row_spans() {
        // A xorshift generator: the triangles are fixed by the seed.
        let mut seed = 0x9e37_79b9_u64;
        let mut next = |range: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % (2 * range as u64 + 1)) as i64 - range
        };
        let (mut rows, mut covered) = (0, 0);
        for case in 0..3000 {
            // Small, large, thin and clipped triangles, snapped anywhere.
            let scale = [40, 300, 6000][case % 3];
            let centre = (next(200) * SUBPIXEL_ONE, next(200) * SUBPIXEL_ONE);
            let v = [0, 1, 2].map(|_| ScreenVertex {
                x: 300 * SUBPIXEL_ONE + centre.0 + next(scale * SUBPIXEL_ONE / 16),
                y: 300 * SUBPIXEL_ONE + centre.1 + next(scale * SUBPIXEL_ONE / 16),
                depth: 0.5,
                inv_w: 1.0,
            });
            let Setup::Ready { triangle, .. } = setup_triangle(v, CullMode::None, 640, 640, 0)
            else {
                continue;
            };
            let (lo, hi) = (triangle.px_min(), triangle.px_max());
            let (x_lo, x_hi) = (lo[0] + (case as u32 % 3), hi[0]);
            let mut walk = triangle.spans_from(lo[1], x_lo, x_hi);
            for row in lo[1]..=hi[1] {
                let span = triangle.row_span(row, x_lo, x_hi);
                assert_eq!(walk.next_span(), span, "case {case}, row {row}");
                rows += 1;
                covered += usize::from(span.is_some());
            }
        }
        assert!(
            rows > 100_000 && covered > 50_000,
            "{rows} rows, {covered} spans"
        );
    }

    #[test]
    fn floor_div_matches_integer_division() {
        let numerators = [
            0i64,
            1,
            -1,
            255,
            256,
            -256,
            -257,
            (1 << 51) - 1,
            -(1 << 51) + 1,
            (1 << 52) + 12345,
            -(1 << 52) - 54321,
            987_654_321_987,
            -987_654_321_987,
        ];
        let denominators = [1i64, 2, 3, 255, 256, 257, 1 << 20, (1 << 33) - 1, 1 << 33];
        for &n in &numerators {
            for &d in &denominators {
                assert_eq!(floor_div(n, d), n.div_euclid(d), "{n} / {d}");
            }
        }
        // Numerators just around multiples of the denominator, where a
        // rounded quotient is most likely to land on the wrong side.
        for d in [3i64, 256 * 1021, (1 << 33) - 7] {
            for m in [1i64, 1 << 10, 1 << 18] {
                for delta in -2..=2 {
                    let n = m * d + delta;
                    assert_eq!(floor_div(n, d), n.div_euclid(d), "{n} / {d}");
                    assert_eq!(floor_div(-n, d), (-n).div_euclid(d), "{} / {d}", -n);
                }
            }
        }
    }
}
