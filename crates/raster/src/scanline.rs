//! Row-by-row traversal of one tile (docs/MODEL.md §3): for each pixel row, the
//! covered span is found exactly from the edges, then walked left to right
//! with the depth test, attribute interpolation and the fragment shader.

use crate::assembly::Chunked;
use crate::depth::{DepthCompare, DepthOp};
use crate::dispatch_lanes;
use crate::framebuffer::{TILE_SIZE, TileMut};
use crate::lanes::{Lanes, Mask, Select, Simd, SimdBase, SimdFrom, SimdMask, i32x8, load, splat};
use crate::setup::{SUBPIXEL_ONE, Triangle};
use glam::Vec4;

use crate::shader::{AttrPlanes, Fragment, FragmentBatch, FragmentShader, LANES};

/// Fragment counts of one tile.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct TileCounts {
    /// Pixel centres covered (before the depth test).
    pub covered: u64,
    /// Fragments that passed the depth test and were shaded.
    pub shaded: u64,
}

impl std::ops::Add for TileCounts {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self {
            covered: self.covered + other.covered,
            shaded: self.shaded + other.shaded,
        }
    }
}

/// Everything a tile needs from its draw call.
pub(crate) struct DrawInputs<'a, const N: usize, S> {
    pub triangles: Chunked<'a, Triangle>,
    /// Three attribute vectors per triangle, stored as the triangles are.
    pub attrs: Chunked<'a, [[f32; N]; 3]>,
    pub shader: &'a S,
}

/// Rasterizes the triangles listed in `bin` into `tile`, in list order.
///
/// `D` is the depth comparison, `WRITE` whether depth is written and
/// `PERSPECTIVE` whether attributes are interpolated perspective-correctly:
/// all fixed per draw, so they are compile-time parameters here.
pub(crate) fn raster_tile<
    const N: usize,
    S: FragmentShader<N>,
    D: DepthCompare,
    const WRITE: bool,
    const PERSPECTIVE: bool,
>(
    mut tile: TileMut<'_>,
    bin: &[u32],
    inputs: &DrawInputs<'_, N, S>,
) -> TileCounts {
    let mut counts = TileCounts::default();
    for &index in bin {
        let tri = inputs.triangles.get(index);
        let attrs = inputs.attrs.get(index);
        counts = counts
            + raster_triangle::<N, S, D, WRITE, PERSPECTIVE>(&mut tile, tri, attrs, inputs.shader);
    }
    counts
}

/// Rasterizes one triangle into `tile`.
///
/// For a [`FragmentShader::BATCHED`] shader, fragments that pass the
/// depth test are gathered into batches of [`LANES`] and shaded a batch at
/// a time; a batch is written out before the next triangle, so later
/// triangles blend over (and depth-test against) finished pixels exactly
/// as if each fragment were shaded on its own. Other shaders shade each
/// fragment as it passes (no batching cost for a shader that only looks a
/// colour up).
#[inline]
fn raster_triangle<
    const N: usize,
    S: FragmentShader<N>,
    D: DepthCompare,
    const WRITE: bool,
    const PERSPECTIVE: bool,
>(
    tile: &mut TileMut<'_>,
    tri: &Triangle,
    attrs: &[[f32; N]; 3],
    shader: &S,
) -> TileCounts {
    if N == 0
        && let Some(color) = shader.triangle_color(tri.primitive)
    {
        return fill_triangle::<N, S, D, WRITE>(tile, tri, color, shader);
    }
    let mut counts = TileCounts::default();
    let depth_dx = tri.depth_dx as f32;
    let edge_step: [f64; 3] = std::array::from_fn(|k| (tri.a(k) * SUBPIXEL_ONE) as f64);
    let rect = (tile.x0, tile.y0, tile.x1, tile.y1);
    let mut batch = FragmentBatch::<N>::new(tri.primitive);
    // A shader that interpolates on lanes gets the weights as planes; the
    // others get each fragment's attributes from the exact weights.
    let on_lanes = S::BATCHED && N > 0 && shader.interpolates_on_lanes();
    let exact = N > 0 && !on_lanes;
    if on_lanes {
        batch.planes = Some(attr_planes::<N, PERSPECTIVE>(tri, attrs));
    }
    // Where in the tile's colour plane each lane of `batch` goes.
    let mut slots = [0usize; LANES];
    for_each_span::<false>(tri, rect, |row, first, last| {
        counts.covered += u64::from(last - first + 1);
        let row_start = ((row - tile.y0) * TILE_SIZE + (first - tile.x0)) as usize;
        let span_len = (last - first + 1) as usize;
        let depth_row = &mut tile.depth[row_start..row_start + span_len];
        let depth_first = depth_at(tri, first, row);
        // Integer edge values held in f64 and stepped by integers: exact,
        // so no drift along the span, and exact weights at vertices that
        // sit on pixel centres.
        let mut edges = if exact {
            tri.edge_values(first, row)
        } else {
            [0.0; 3]
        };
        // The weights at the span's first pixel, for the planes.
        let span_weights = if on_lanes {
            tri.edge_values(first, row)
                .map(|e| (e * tri.inv_area) as f32)
        } else {
            [0.0; 3]
        };

        for (k, stored_depth) in depth_row.iter_mut().enumerate() {
            let depth = depth_first + depth_dx * k as f32;
            if D::passes(depth, *stored_depth) {
                if WRITE {
                    *stored_depth = depth;
                }
                let x = first + k as u32;
                if on_lanes {
                    slots[batch.len] = row_start + k;
                    if batch.push_on_span((x, row, depth), span_weights, k as f32) {
                        shade_batch(&mut *tile.color, &mut batch, &slots, shader);
                    }
                    counts.shaded += 1;
                    continue;
                }
                let attrs = if exact {
                    interpolate::<N, PERSPECTIVE>(tri, &edges, attrs)
                } else {
                    [0.0; N]
                };
                let fragment = Fragment {
                    x,
                    y: row,
                    depth,
                    primitive: tri.primitive,
                    attrs,
                };
                if S::BATCHED {
                    slots[batch.len] = row_start + k;
                    if batch.push(&fragment) {
                        shade_batch(&mut *tile.color, &mut batch, &slots, shader);
                    }
                } else if let Some(stored) = tile.color.get_mut(row_start + k) {
                    *stored = shader.blend(*stored, shader.shade(&fragment));
                }
                counts.shaded += 1;
            }
            if exact {
                for (e, step) in edges.iter_mut().zip(edge_step) {
                    *e += step;
                }
            }
        }
    });
    if S::BATCHED && batch.len > 0 {
        shade_batch(&mut *tile.color, &mut batch, &slots, shader);
    }
    counts
}

/// Fills one triangle of one colour, `color` (its shader's
/// [`FragmentShader::triangle_color`]), into `tile`: per pixel of each
/// span the depth test, the depth write and the blend of
/// [`raster_triangle`], eight pixels at a time on SIMD lanes at the best
/// level of this CPU ([`fill_span_scalar`] where there is none, and for
/// a span's last pixels).
#[inline(always)]
fn fill_triangle<const N: usize, S: FragmentShader<N>, D: DepthCompare, const WRITE: bool>(
    tile: &mut TileMut<'_>,
    tri: &Triangle,
    color: Vec4,
    shader: &S,
) -> TileCounts {
    let blend = |dst: Vec4| shader.blend(dst, color);
    dispatch_lanes!(
        simd => fill_spans(tile, tri, |depths, colors, depth_first, depth_dx| {
            fill_span_lanes::<_, D, WRITE>(simd, depths, colors, (depth_first, depth_dx), &blend)
        }),
        else => fill_spans(tile, tri, |depths, colors, depth_first, depth_dx| {
            fill_span_scalar::<D, WRITE>(depths, colors, (depth_first, depth_dx), 0, &blend)
        })
    )
}

/// Calls `fill(depths, colors, depth_first, depth_dx)` for each span of
/// `tri` in `tile` (its pixels' depths and colours, the depth at its
/// first pixel and the step along it), which returns how many of its
/// fragments passed the depth test.
#[inline(always)]
fn fill_spans(
    tile: &mut TileMut<'_>,
    tri: &Triangle,
    mut fill: impl FnMut(&mut [f32], &mut [Vec4], f32, f32) -> u64,
) -> TileCounts {
    let mut counts = TileCounts::default();
    let depth_dx = tri.depth_dx as f32;
    let rect = (tile.x0, tile.y0, tile.x1, tile.y1);
    for_each_span::<false>(tri, rect, |row, first, last| {
        counts.covered += u64::from(last - first + 1);
        let start = ((row - tile.y0) * TILE_SIZE + (first - tile.x0)) as usize;
        let end = start + (last - first + 1) as usize;
        let depth_first = depth_at(tri, first, row);
        if let (Some(depths), Some(colors)) = (
            tile.depth.get_mut(start..end),
            tile.color.get_mut(start..end),
        ) {
            counts.shaded += fill(depths, colors, depth_first, depth_dx);
        }
    });
    counts
}

/// The scalar reference of a span of one colour: pixel `k` of `depths`
/// and `colors` (the span's pixel `k0 + k`) at depth `depth_first +
/// depth_dx · (k0 + k)`, as [`raster_triangle`] computes it, depth-tested
/// (and written, with `WRITE`) and blended with `blend` where it passes.
/// Returns how many passed.
#[inline(always)]
fn fill_span_scalar<D: DepthCompare, const WRITE: bool>(
    depths: &mut [f32],
    colors: &mut [Vec4],
    (depth_first, depth_dx): (f32, f32),
    k0: usize,
    blend: &impl Fn(Vec4) -> Vec4,
) -> u64 {
    let mut passed = 0;
    for (k, (stored_depth, stored_color)) in depths.iter_mut().zip(colors).enumerate() {
        let depth = depth_first + depth_dx * (k0 + k) as f32;
        if D::passes(depth, *stored_depth) {
            if WRITE {
                *stored_depth = depth;
            }
            *stored_color = blend(*stored_color);
            passed += 1;
        }
    }
    passed
}

/// [`fill_span_scalar`] on SIMD lanes, eight pixels at a time: the same
/// depths (a multiply and an add per pixel, no fused multiply-add), the
/// same comparisons, the same bits.
#[inline(always)]
fn fill_span_lanes<S: Simd, D: DepthCompare, const WRITE: bool>(
    simd: S,
    depths: &mut [f32],
    colors: &mut [Vec4],
    (depth_first, depth_dx): (f32, f32),
    blend: &impl Fn(Vec4) -> Vec4,
) -> u64 {
    let whole = depths.len() / LANES;
    let mut depth_chunks = depths.chunks_exact_mut(LANES);
    let mut color_chunks = colors.chunks_exact_mut(LANES);
    let lane = load(simd, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    let (first, dx) = (splat(simd, depth_first), splat(simd, depth_dx));
    let mut passed = 0;
    let chunks = depth_chunks.by_ref().zip(color_chunks.by_ref());
    for (c, (stored_depths, stored_colors)) in chunks.enumerate() {
        let Ok(stored_depths) = <&mut [f32; LANES]>::try_from(stored_depths) else {
            continue; // a whole chunk: never
        };
        // Whole numbers below 2²⁴: exact, as the scalar `k as f32`.
        let k = lane + splat(simd, (c * LANES) as f32);
        let depth = first + dx * k;
        let stored = load(simd, *stored_depths);
        let pass = passes_lanes::<S, D>(simd, depth, stored);
        if WRITE {
            *stored_depths = pass.select(depth, stored).into();
        }
        // Lane i passed where bit i is set; a span of a nearer layer
        // passes whole.
        let bits = pass.to_bitmask();
        passed += u64::from(bits.count_ones());
        if bits == (1 << LANES) - 1 {
            for color in stored_colors.iter_mut() {
                *color = blend(*color);
            }
        } else if bits != 0 {
            for (i, color) in stored_colors.iter_mut().enumerate() {
                if bits >> i & 1 != 0 {
                    *color = blend(*color);
                }
            }
        }
    }
    let (depth_rest, color_rest) = (depth_chunks.into_remainder(), color_chunks.into_remainder());
    let rest = fill_span_scalar::<D, WRITE>(
        depth_rest,
        color_rest,
        (depth_first, depth_dx),
        whole * LANES,
        blend,
    );
    passed + rest
}

/// [`DepthCompare::passes`] per lane: where `incoming` passes `D`'s test
/// against `stored`.
#[inline(always)]
fn passes_lanes<S: Simd, D: DepthCompare>(
    simd: S,
    incoming: Lanes<S>,
    stored: Lanes<S>,
) -> Mask<S> {
    match D::OP {
        DepthOp::Always => i32x8::splat(simd, 0).simd_eq(0),
        DepthOp::Less => incoming.simd_lt(stored),
        DepthOp::LessEqual => incoming.simd_le(stored),
        DepthOp::Greater => incoming.simd_gt(stored),
        DepthOp::GreaterEqual => incoming.simd_ge(stored),
    }
}

/// Shades `batch`, blends each fragment into `color` at its slot, and
/// empties the batch.
#[inline(always)]
fn shade_batch<const N: usize, S: FragmentShader<N>>(
    color: &mut [Vec4],
    batch: &mut FragmentBatch<N>,
    slots: &[usize; LANES],
    shader: &S,
) {
    batch.pad();
    let mut shaded = [Vec4::ZERO; LANES];
    shader.shade_batch(batch, &mut shaded);
    for (&slot, &src) in slots.iter().zip(&shaded).take(batch.len) {
        if let Some(dst) = color.get_mut(slot) {
            *dst = shader.blend(*dst, src);
        }
    }
    batch.len = 0;
}

/// Rasterizes the triangles listed in `bin` into one tile of a depth-only
/// target, in list order: depth test and depth write, nothing else.
/// `depth` is the tile (row-major inside it, row stride [`TILE_SIZE`]);
/// the tile is columns `x0..x1` and rows `y0..y1` (exclusive ends).
///
/// The depth at a pixel is computed exactly as [`raster_tile`] computes
/// it, so a depth-only draw keeps the very fragments a full draw keeps.
/// On SIMD lanes, narrow triangles (most of a tessellated caster's in a
/// shadow map) take [`narrow_depth_rows`]; the others, and every triangle
/// without SIMD, their exact spans.
pub(crate) fn raster_depth_tile<D: DepthCompare>(
    depth: &mut [f32],
    rect: (u32, u32, u32, u32),
    bin: &[u32],
    triangles: Chunked<'_, Triangle>,
) -> TileCounts {
    dispatch_lanes!(
        simd => {
            let mut counts = TileCounts::default();
            for &index in bin {
                let tri = triangles.get(index);
                counts = counts + match narrow_depth_rows::<_, D>(simd, depth, rect, tri) {
                    Some(narrow) => narrow,
                    None => depth_spans::<D>(depth, rect, tri),
                };
            }
            counts
        },
        else => {
            let mut counts = TileCounts::default();
            for &index in bin {
                counts = counts + depth_spans::<D>(depth, rect, triangles.get(index));
            }
            counts
        }
    )
}

/// One triangle of [`raster_depth_tile`] span by span.
#[inline(always)]
fn depth_spans<D: DepthCompare>(
    depth: &mut [f32],
    (x0, y0, x1, y1): (u32, u32, u32, u32),
    tri: &Triangle,
) -> TileCounts {
    let mut counts = TileCounts::default();
    let depth_dx = tri.depth_dx as f32;
    for_each_span::<true>(tri, (x0, y0, x1, y1), |row, first, last| {
        counts.covered += u64::from(last - first + 1);
        let start = ((row - y0) * TILE_SIZE + (first - x0)) as usize;
        let row_depths = &mut depth[start..=start + (last - first) as usize];
        let depth_first = depth_at(tri, first, row);
        let mut passed = 0;
        for (k, stored) in row_depths.iter_mut().enumerate() {
            let depth = depth_first + depth_dx * k as f32;
            let pass = D::passes(depth, *stored);
            *stored = if pass { depth } else { *stored };
            passed += u64::from(pass);
        }
        counts.shaded += passed;
    });
    counts
}

/// One triangle of [`raster_depth_tile`] whose pixels in the tile lie
/// within sixteen columns ([`Triangle::narrow_edges`]), a row at a time
/// on one or two rows of SIMD lanes: the three edge values of each lane's
/// pixel centre, the depths of the covered ones as the span path computes
/// them (from the row's first covered pixel, a multiply and an add per
/// pixel), and the depth test — the same pixels, depths and counts, bit
/// for bit, without the divisions that find a span's ends. `None` for a
/// wider triangle.
#[inline(always)]
fn narrow_depth_rows<S: Simd, D: DepthCompare>(
    simd: S,
    depth: &mut [f32],
    rect: (u32, u32, u32, u32),
    tri: &Triangle,
) -> Option<TileCounts> {
    let (x0, y0, x1, y1) = rect;
    let (px_min, px_max) = (tri.px_min(), tri.px_max());
    let rows = (px_min[1].max(y0), px_max[1].min(y1 - 1));
    let columns = (px_min[0].max(x0), px_max[0].min(x1 - 1));
    if rows.0 > rows.1 || columns.0 > columns.1 {
        return Some(TileCounts::default());
    }
    match columns.1 - columns.0 {
        w if w < LANES as u32 => narrow_rows::<S, D, false>(simd, depth, rect, tri, rows, columns),
        w if w < 2 * LANES as u32 => {
            narrow_rows::<S, D, true>(simd, depth, rect, tri, rows, columns)
        }
        _ => None,
    }
}

/// One row of lanes of [`narrow_rows`]: the edges at its pixel centres
/// (`at` in the row's first lane's column, `along` their steps to each
/// lane) and `in_box`, which lanes lie in the triangle's box.
struct LaneRow<S: Simd> {
    along: [i32x8<S>; 3],
    in_box: Mask<S>,
}

impl<S: Simd> LaneRow<S> {
    /// The row of lanes `offset` columns right of the first, for edges
    /// stepping `per_column` and the box's columns `lo..=hi` (from the
    /// first lane's column).
    #[inline(always)]
    fn new(simd: S, offset: i32, per_column: [i32; 3], (lo, hi): (i32, i32)) -> Self {
        let lane = i32x8::simd_from(simd, [0, 1, 2, 3, 4, 5, 6, 7]) + i32x8::splat(simd, offset);
        Self {
            along: [
                lane * i32x8::splat(simd, per_column[0]),
                lane * i32x8::splat(simd, per_column[1]),
                lane * i32x8::splat(simd, per_column[2]),
            ],
            in_box: lane.simd_ge(lo) & lane.simd_le(hi),
        }
    }

    /// The lanes whose centres the triangle covers, for the edge values
    /// `at` in the first lane's column.
    #[inline(always)]
    fn inside(&self, simd: S, at: [i32; 3]) -> Mask<S> {
        let e0 = i32x8::splat(simd, at[0]) + self.along[0];
        let e1 = i32x8::splat(simd, at[1]) + self.along[1];
        let e2 = i32x8::splat(simd, at[2]) + self.along[2];
        e0.simd_ge(0) & e1.simd_ge(0) & e2.simd_ge(0) & self.in_box
    }
}

/// The depth test and write of the `inside` lanes of eight stored depths,
/// lane i at `depth_first + depth_dx · k_i` (`k`: each lane's whole
/// number of pixels from the span's first); returns how many passed.
#[inline(always)]
fn depth_lanes<S: Simd, D: DepthCompare>(
    simd: S,
    stored: &mut [f32; LANES],
    inside: Mask<S>,
    (depth_first, depth_dx, k): (Lanes<S>, Lanes<S>, Lanes<S>),
) -> u64 {
    let incoming = depth_first + depth_dx * k;
    let previous = load(simd, *stored);
    let write = passes_lanes::<S, D>(simd, incoming, previous) & inside;
    let passed = write.to_bitmask();
    if passed != 0 {
        *stored = write.select(incoming, previous).into();
    }
    u64::from(passed.count_ones())
}

/// [`narrow_depth_rows`] on one row of lanes, or two side by side
/// (`TWO`), for the tile's rows `row_first..=row_last` and columns
/// `col_lo..=col_hi` that the triangle's box holds.
#[inline(always)]
fn narrow_rows<S: Simd, D: DepthCompare, const TWO: bool>(
    simd: S,
    depth: &mut [f32],
    (x0, y0, _, _): (u32, u32, u32, u32),
    tri: &Triangle,
    (row_first, row_last): (u32, u32),
    (col_lo, col_hi): (u32, u32),
) -> Option<TileCounts> {
    let mut counts = TileCounts::default();
    let width = if TWO { 2 * LANES } else { LANES };
    // The lanes' first column: the tile's rows hold TILE_SIZE values, so
    // `width` columns from here stay in the row.
    const _: () = assert!(TILE_SIZE as usize >= 2 * LANES);
    let c0 = col_lo.min(x0 + TILE_SIZE - width as u32);
    let edges = tri.narrow_edges(c0, row_first)?;
    let in_box = ((col_lo - c0) as i32, (col_hi - c0) as i32);
    let left = LaneRow::new(simd, 0, edges.per_column, in_box);
    let right = LaneRow::new(simd, LANES as i32, edges.per_column, in_box);
    let lane_f = load(simd, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    let dx = splat(simd, tri.depth_dx as f32);
    let mut at = edges.at;
    for row in row_first..=row_last {
        let inside_left = left.inside(simd, at);
        let inside_right = if TWO {
            right.inside(simd, at)
        } else {
            simd.splat_mask32x8(false)
        };
        for (value, step) in at.iter_mut().zip(edges.per_row) {
            *value += step;
        }
        let (bits_left, bits_right) = (inside_left.to_bitmask(), inside_right.to_bitmask());
        let covered = bits_left | bits_right << LANES;
        if covered == 0 {
            continue;
        }
        counts.covered += u64::from(covered.count_ones());
        let first = covered.trailing_zeros();
        // Pixel k of the span at `depth_first + depth_dx · k`, k a whole
        // number below 16: exact in f32, as the span path's `k as f32`.
        let depth_first = splat(simd, depth_at(tri, c0 + first, row));
        let k = lane_f - splat(simd, first as f32);
        let start = ((row - y0) * TILE_SIZE + (c0 - x0)) as usize;
        let Some(stored) = depth.get_mut(start..start + width) else {
            continue; // within the tile: never
        };
        let (stored_left, stored_right) = stored.split_at_mut(LANES);
        if bits_left != 0
            && let Ok(stored) = <&mut [f32; LANES]>::try_from(stored_left)
        {
            counts.shaded += depth_lanes::<S, D>(simd, stored, inside_left, (depth_first, dx, k));
        }
        if TWO
            && bits_right != 0
            && let Ok(stored) = <&mut [f32; LANES]>::try_from(stored_right)
        {
            let k = k + splat(simd, LANES as f32);
            counts.shaded += depth_lanes::<S, D>(simd, stored, inside_right, (depth_first, dx, k));
        }
    }
    Some(counts)
}

/// Calls `f(row, first, last)` for every row of the tile rectangle
/// `(x0, y0, x1, y1)` (exclusive ends) where `tri` covers pixel centres
/// `first..=last`, top to bottom: the exact spans of docs/MODEL.md §3,
/// shared by the full and the depth-only traversal.
///
/// With `WALK`, spans over more than two rows are stepped without a
/// division per row ([`Triangle::spans_from`]): the depth-only pass of a
/// shadow map, whose many small triangles are mostly rows and divisions,
/// runs 10 % fewer instructions so. The full traversal does not: there the
/// spans are a small part of a fragment's work, and the walk measured
/// 3 % more instructions in it than a division per row.
#[inline(always)]
fn for_each_span<const WALK: bool>(
    tri: &Triangle,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
    mut f: impl FnMut(u32, u32, u32),
) {
    let (px_min, px_max) = (tri.px_min(), tri.px_max());
    let row_first = px_min[1].max(y0);
    let row_last = px_max[1].min(y1 - 1);
    let col_lo = px_min[0].max(x0);
    let col_hi = px_max[0].min(x1 - 1);
    if row_first > row_last || col_lo > col_hi {
        return;
    }
    // Inside a tile the triangle covers entirely (common for large
    // triangles), every row's span is the whole tile row.
    let covers_all = tri.covers_all(col_lo, row_first, col_hi, row_last);
    // Rows stepped without a division per row, for triangles over more
    // than a few rows here; the walk's set-up costs two rows' divisions.
    if WALK && !covers_all && row_last - row_first >= 2 {
        let mut spans = tri.spans_from(row_first, col_lo, col_hi);
        for row in row_first..=row_last {
            if let Some((first, last)) = spans.next_span() {
                f(row, first, last);
            }
        }
        return;
    }
    for row in row_first..=row_last {
        let span = if covers_all {
            Some((col_lo, col_hi))
        } else {
            tri.row_span(row, col_lo, col_hi)
        };
        if let Some((first, last)) = span {
            f(row, first, last);
        }
    }
}

/// The depth at the centre of pixel (`col`, `row`), from the depth plane
/// in f64: where a span starts (along it, depth steps by `depth_dx`).
#[inline(always)]
fn depth_at(tri: &Triangle, col: u32, row: u32) -> f32 {
    (tri.depth_origin + tri.depth_dx * f64::from(col) + tri.depth_dy * f64::from(row)) as f32
}

/// The vertex weights at a pixel with edge values `edges`: screen-space
/// barycentrics `λ_k = E_k / area`, or, in perspective mode,
/// `μ_k = (λ_k / w_k) / Σ_j (λ_j / w_j)`, where the area cancels. Computed in
/// `f64` so that a weight of exactly 0 or 1 comes out exactly in `f32`.
#[inline(always)]
pub(crate) fn weights<const PERSPECTIVE: bool>(tri: &Triangle, edges: &[f64; 3]) -> [f32; 3] {
    if PERSPECTIVE {
        let q = [
            edges[0] * f64::from(tri.inv_w[0]),
            edges[1] * f64::from(tri.inv_w[1]),
            edges[2] * f64::from(tri.inv_w[2]),
        ];
        let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
        q.map(|q| (q * inv_sum) as f32)
    } else {
        edges.map(|e| (e * tri.inv_area) as f32)
    }
}

/// The [`AttrPlanes`] of `tri` and its vertices' `attrs`: the weights'
/// slopes per pixel along a row from the exact edge slopes, in `f64` and
/// rounded once.
#[inline(always)]
fn attr_planes<const N: usize, const PERSPECTIVE: bool>(
    tri: &Triangle,
    attrs: &[[f32; N]; 3],
) -> AttrPlanes<N> {
    let per_pixel = SUBPIXEL_ONE as f64 * tri.inv_area;
    AttrPlanes {
        per_x: std::array::from_fn(|k| (tri.a(k) as f64 * per_pixel) as f32),
        inv_w: PERSPECTIVE.then_some(tri.inv_w),
        vertex_attrs: *attrs,
    }
}

#[inline(always)]
fn interpolate<const N: usize, const PERSPECTIVE: bool>(
    tri: &Triangle,
    edges: &[f64; 3],
    attrs: &[[f32; N]; 3],
) -> [f32; N] {
    let w = weights::<PERSPECTIVE>(tri, edges);
    std::array::from_fn(|c| attrs[0][c] * w[0] + attrs[1][c] * w[1] + attrs[2][c] * w[2])
}
