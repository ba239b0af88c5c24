//! The plane-path taps of a batch of lookups on SIMD lanes (docs/MODEL.md
//! §8, phase 2): tap `(i, j)` of every lane at once.
//!
//! Each lane steps its own receiver's tangent plane (`taps.rs`) with its
//! own extent and tap count, and every operation is the scalar loop's
//! (`ShadowMap::for_each_blocker`, plane arm) lane by lane, in the same
//! order: the offsets, the homogeneous texel coordinates, the divide, the
//! clamp or the bounds check, the expected distance and the running sum.
//! So each lane counts the occluded taps and sums their stored distances
//! exactly as the scalar loop does, bit for bit. Only the texel reads are
//! per lane: there is no gather in the SIMD vocabulary, and the reads are
//! not where the time goes.

use umbra_raster::lanes::{
    LANES, Lanes, Mask, Select, Simd, SimdBase, SimdCvtTruncate, SimdFrom, Vec3Lanes, i32x8, load,
    splat,
};
use umbra_raster::texel_blocks::{BLOCK_SIDE, BLOCK_TEXELS};

use crate::taps::TexelPlane;

/// One lane's taps: `taps`² taps over ±`half` texels (`taps` ≥ 2, or
/// `taps` = 1 with `half` = 0) on `plane`, each occluded where the
/// receiver's expected distance `depth + o1 · g1 + o2 · g2`, less `bias`,
/// exceeds the stored one. The plane must cover the taps
/// ([`TexelPlane::covers`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneTaps {
    pub plane: TexelPlane,
    pub depth: f32,
    pub g1: f32,
    pub g2: f32,
    pub bias: f32,
    pub half: f32,
    pub taps: u32,
}

/// The scalar fields of a batch's [`PlaneTaps`], one array per field.
struct Fields {
    h: [[[f32; LANES]; 3]; 3],
    depth: [f32; LANES],
    g1: [f32; LANES],
    g2: [f32; LANES],
    bias: [f32; LANES],
    half: [f32; LANES],
    taps: [f32; LANES],
    /// Each lane's face window: start, first column and row, width and
    /// height.
    window: [[i32; LANES]; 5],
    most_taps: u32,
}

impl Fields {
    /// Idle lanes (`None`) take one tap that reads nothing: `w` = 0 is
    /// behind the light.
    #[inline(always)]
    fn of(jobs: &[Option<PlaneTaps>; LANES]) -> Self {
        let mut f = Fields {
            h: [[[0.0; LANES]; 3]; 3],
            depth: [0.0; LANES],
            g1: [0.0; LANES],
            g2: [0.0; LANES],
            bias: [0.0; LANES],
            half: [0.0; LANES],
            taps: [1.0; LANES],
            window: [[0; LANES]; 5],
            most_taps: 0,
        };
        for (l, job) in jobs.iter().enumerate() {
            let Some(job) = job else { continue };
            for (k, h) in job.plane.coordinates().into_iter().enumerate() {
                f.h[k][0][l] = h.x;
                f.h[k][1][l] = h.y;
                f.h[k][2][l] = h.z;
            }
            f.depth[l] = job.depth;
            f.g1[l] = job.g1;
            f.g2[l] = job.g2;
            f.bias[l] = job.bias;
            f.half[l] = job.half;
            f.taps[l] = job.taps as f32;
            // The caller checked that the map's indices fit an i32 (and
            // the face's sides are far smaller).
            for (field, v) in f.window.iter_mut().zip(job.plane.window().lane_fields()) {
                field[l] = v;
            }
            f.most_taps = f.most_taps.max(job.taps);
        }
        f
    }
}

/// Whether a map of `texel_count` texels can be indexed on i32 lanes.
pub(crate) fn indexable(texel_count: usize) -> bool {
    texel_count < i32::MAX as usize
}

/// For each lane with a job, the number of occluded taps and the sum of
/// their stored distances (in tap order), on a map of `size`² texels per
/// face (`cube`: faces clamp their taps) whose stored texels are `texels`
/// ([`indexable`]; each lane's window says where its face is stored, and
/// a tap outside it reads +∞); zero for idle lanes.
#[inline(always)]
pub(crate) fn take_on_planes<S: Simd>(
    simd: S,
    texels: &[f32],
    size: u32,
    cube: bool,
    jobs: &[Option<PlaneTaps>; LANES],
) -> ([u32; LANES], [f32; LANES]) {
    let f = Fields::of(jobs);
    let (h0, h1, h2) = (
        vec3_lanes(simd, &f.h[0]),
        vec3_lanes(simd, &f.h[1]),
        vec3_lanes(simd, &f.h[2]),
    );
    let (depth, g1, g2, bias) = (
        load(simd, f.depth),
        load(simd, f.g1),
        load(simd, f.g2),
        load(simd, f.bias),
    );
    let half = load(simd, f.half);
    let taps = load(simd, f.taps);
    let window = f.window.map(|w| i32x8::simd_from(simd, w));
    let step = half * 2.0 / taps;
    let neg_half = -half;
    let size_f = size as f32;
    let mut blockers = Blockers::new(simd);
    for j in 0..f.most_taps {
        let o2 = neg_half + splat(simd, j as f32 + 0.5) * step;
        let row = Vec3Lanes {
            x: h0.x + o2 * h2.x,
            y: h0.y + o2 * h2.y,
            z: h0.z + o2 * h2.z,
        };
        let row_on = splat(simd, j as f32).simd_lt(taps);
        for i in 0..f.most_taps {
            let o1 = neg_half + splat(simd, i as f32 + 0.5) * step;
            let (hx, hy, hz) = (row.x + o1 * h1.x, row.y + o1 * h1.y, row.z + o1 * h1.z);
            let on = row_on & splat(simd, i as f32).simd_lt(taps);
            // Behind the light (or NaN): no texel sees it.
            let in_front = hz.simd_gt(0.0);
            let inverse_w = splat(simd, 1.0) / hz;
            let (fx, fy) = (hx * inverse_w, hy * inverse_w);
            let (fx, fy, reads) = if cube {
                (
                    clamp_texel(fx, size_f),
                    clamp_texel(fy, size_f),
                    on & in_front,
                )
            } else {
                let inside =
                    fx.simd_ge(0.0) & fx.simd_lt(size_f) & fy.simd_ge(0.0) & fy.simd_lt(size_f);
                (fx, fy, on & in_front & inside)
            };
            let column = i32x8::truncate_from(fx.max(0.0));
            let texel_row = i32x8::truncate_from(fy.max(0.0));
            let stored = load(
                simd,
                read_in_windows(texels, &window, column, texel_row, reads),
            );
            let expected = ((depth + o1 * g1) + o2 * g2) - bias;
            blockers.add(expected.simd_gt(stored), stored);
        }
    }
    blockers.counts_and_sums()
}

/// The occluded taps of each lane so far: how many, and the sum of their
/// stored distances in tap order (as the scalar loop sums them).
pub(crate) struct Blockers<S: Simd> {
    count: Lanes<S>,
    sum: Lanes<S>,
}

impl<S: Simd> Blockers<S> {
    /// None yet.
    #[inline(always)]
    pub fn new(simd: S) -> Self {
        Self {
            count: splat(simd, 0.0),
            sum: splat(simd, 0.0),
        }
    }

    /// Adds the taps `occluded` marks, with their `stored` distances.
    #[inline(always)]
    pub fn add(&mut self, occluded: Mask<S>, stored: Lanes<S>) {
        let simd = stored.simd;
        self.count += occluded.select(splat(simd, 1.0), splat(simd, 0.0));
        self.sum += occluded.select(stored, splat(simd, 0.0));
    }

    /// The count and the sum per lane.
    #[inline(always)]
    pub fn counts_and_sums(self) -> ([u32; LANES], [f32; LANES]) {
        let count: [f32; LANES] = self.count.into();
        let mut counts = [0u32; LANES];
        for (n, c) in counts.iter_mut().zip(count) {
            // Whole numbers up to 48² (the exhaustive soft-shadow budget),
            // exact in f32.
            *n = c as u32;
        }
        (counts, self.sum.into())
    }
}

/// The lanes of three coordinate arrays.
#[inline(always)]
fn vec3_lanes<S: Simd>(simd: S, xyz: &[[f32; LANES]; 3]) -> Vec3Lanes<S> {
    Vec3Lanes {
        x: load(simd, xyz[0]),
        y: load(simd, xyz[1]),
        z: load(simd, xyz[2]),
    }
}

/// The stored distance of face texel (`column`, `row`) of each lane where
/// `reads`, +∞ elsewhere: its offset in the lane's face window `[start,
/// x0, y0, width, height]` ([`Window::lane_fields`](crate::texels::Window::lane_fields)),
/// +∞ outside the window (a texel left of or above it has a negative
/// offset) or past the stored texels — `FaceTexels::get` on lanes, the
/// window stored in blocks.
#[inline(always)]
pub(crate) fn read_in_windows<S: Simd>(
    texels: &[f32],
    [start, x0, y0, width, height]: &[i32x8<S>; 5],
    column: i32x8<S>,
    row: i32x8<S>,
    reads: Mask<S>,
) -> [f32; LANES] {
    let (column, row) = (column - *x0, row - *y0);
    let reads =
        reads & column.simd_ge(0) & column.simd_lt(*width) & row.simd_ge(0) & row.simd_lt(*height);
    // `blocked_index` (umbra_raster::texel_blocks) on lanes, for the
    // lanes that read (the others' garbage is masked below): 4 × 4 blocks
    // of 16 texels, a row of blocks `⌈width / 4⌉ · 16` long.
    const _: () = assert!(BLOCK_SIDE == 4 && BLOCK_TEXELS == 16, "the shifts below");
    let block_row = ((*width + 3) >> 2) << 4;
    let index =
        *start + (row >> 2) * block_row + ((column >> 2) << 4) + ((row & 3) << 2) + (column & 3);
    read_texels(
        texels,
        reads.select(index, i32x8::splat(column.simd, -1)).into(),
    )
}

/// The texel at each index, +∞ (occluding nothing) at a negative index or
/// past the end.
#[inline(always)]
fn read_texels(texels: &[f32], index: [i32; LANES]) -> [f32; LANES] {
    // A negative index, as u32, is 2³¹ or more: past the end of the
    // stored texels, which the lanes index only when they number fewer
    // ([`indexable`]).
    index.map(|i| {
        texels
            .get(i as u32 as usize)
            .copied()
            .unwrap_or(f32::INFINITY)
    })
}

/// A texel coordinate clamped into [0, size − 1] as `f32::clamp` clamps
/// it, a NaN made 0 (as `as usize` makes the scalar code's NaN).
#[inline(always)]
pub(crate) fn clamp_texel<S: Simd>(f: Lanes<S>, size: f32) -> Lanes<S> {
    let c = f.max(0.0).min(size - 1.0);
    f.simd_eq(f).select(c, splat(f.simd, 0.0))
}
