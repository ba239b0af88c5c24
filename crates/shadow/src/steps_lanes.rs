//! The filters' early-out tests for a batch of [`LANES`] lookups on SIMD
//! lanes (docs/MODEL.md §8.9): each lane's tangent plane in texel space
//! (`ShadowMap::texel_plane`), the square its taps read
//! (`TexelPlane::footprint`), what the taps' reach tells against the
//! map's nearest caster and against the pyramid's summary of the square
//! (`DepthPyramid::summary_lanes`: only the blocks' bounds are read lane
//! by lane), and the PCSS search's width, all lanes at once.
//!
//! Every operation is the scalar one lane by lane, in the same order, so
//! each lane's plane, footprint and verdict are the scalar lookup's bit
//! for bit (tests/lookup.rs compares whole batches with scalar lookups).

use glam::{Mat4, Vec3};
use umbra_raster::lanes::{
    LANES, Lanes, Mask, Select, Simd, SimdBase, SimdCvtTruncate, SimdFrom, SimdMask, Vec3Lanes,
    flags, i32x8, load, splat,
};

use crate::fitting::MapProjection;
use crate::map::{ETA, MAX_SEARCH_TEXELS, Occlusion, PCSS_BOX_FRACTION, ShadowMap};
use crate::pyramid::NO_OWNER;
use crate::taps::TexelPlane;

/// The tangent planes of a batch's receivers in the map's texel space:
/// [`TexelPlane`]'s homogeneous coordinates per lane, and each lane's face.
pub(crate) struct PlaneLanes<S: Simd> {
    /// `h0`, `h1`, `h2`, each `(X, Y, W)` per lane.
    h: [Vec3Lanes<S>; 3],
    face: [usize; LANES],
}

/// The receivers' part of a batch's early-out tests, per lane: distance,
/// slopes of the tangent plane (depth per texel along e1, e2), bias.
pub(crate) struct ReachLanes<S: Simd> {
    pub depth: Lanes<S>,
    pub g1: Lanes<S>,
    pub g2: Lanes<S>,
    pub bias: Lanes<S>,
    /// Per lane, the convex object the point lies on where §8.8 exempts
    /// it, else `NO_OWNER`.
    pub own: [u32; LANES],
}

impl ShadowMap {
    /// [`ShadowMap::texel_plane`] per lane: the planes through `pos` with
    /// steps `e1 · texel` and `e2 · texel`.
    #[inline(always)]
    pub(crate) fn texel_planes_lanes<S: Simd>(
        &self,
        pos: &Vec3Lanes<S>,
        e1: &Vec3Lanes<S>,
        e2: &Vec3Lanes<S>,
        texel: Lanes<S>,
    ) -> PlaneLanes<S> {
        let simd = texel.simd;
        let (step1, step2) = (e1.scale(texel), e2.scale(texel));
        match self.projection {
            MapProjection::Ortho {
                view_projection, ..
            }
            | MapProjection::Perspective {
                view_projection, ..
            } => PlaneLanes {
                h: homogeneous_texels(&view_projection, self.size, pos, &step1, &step2),
                face: [0; LANES],
            },
            MapProjection::Cube {
                faces, position, ..
            } => {
                let face = cube_face_lanes(pos, position);
                let zero = Vec3Lanes::splat(simd, Vec3::ZERO);
                let mut h = [zero, zero, zero];
                for (k, matrix) in faces.iter().enumerate() {
                    let here = face.simd_eq(k as i32);
                    if here.to_bitmask() == 0 {
                        continue;
                    }
                    let face_h = homogeneous_texels(matrix, self.size, pos, &step1, &step2);
                    for (h, face_h) in h.iter_mut().zip(&face_h) {
                        *h = Vec3Lanes::select(here, face_h, h);
                    }
                }
                let face: [i32; LANES] = face.into();
                let mut faces = [0usize; LANES];
                for (f, face) in faces.iter_mut().zip(face) {
                    *f = face as usize;
                }
                PlaneLanes { h, face: faces }
            }
        }
    }

    /// Lane `l`'s plane as the scalar lookup builds it.
    #[inline(always)]
    pub(crate) fn plane_of<S: Simd>(&self, planes: &PlaneLanes<S>, l: usize) -> TexelPlane {
        let face = planes.face[l];
        let [h0, h1, h2] = &planes.h;
        TexelPlane::from_coordinates(
            [h0.lane(l), h1.lane(l), h2.lane(l)],
            face,
            self.texels.window(face),
            matches!(self.projection, MapProjection::Cube { .. }),
            self.size,
        )
    }

    /// `ShadowMap::occlusion` on the plane path for each lane where
    /// `active`, the taps of each lane within ±`half` texels of it, bit
    /// for bit, all on lanes: the taps' reach, the square they read
    /// ([`TexelPlane::footprint`]), the pyramid's summary of it
    /// ([`DepthPyramid::summary_lanes`](crate::pyramid::DepthPyramid::summary_lanes))
    /// and the verdict of `ShadowMap::occlusion_in`. Lanes not active are
    /// `Some` (neither mask).
    #[inline(always)]
    pub(crate) fn occlusion_masks<S: Simd>(
        &self,
        planes: &PlaneLanes<S>,
        receivers: &ReachLanes<S>,
        half: Lanes<S>,
        active: Mask<S>,
    ) -> OcclusionLanes<S> {
        let simd = receivers.depth.simd;
        // TapReach::of per lane.
        let spread = half * (receivers.g1.abs() + receivers.g2.abs());
        let farthest = receivers.depth + spread - receivers.bias;
        let nearest = receivers.depth - spread - receivers.bias;
        let margin = splat(simd, 1e-5) * (receivers.depth.abs() + spread + receivers.bias.abs());
        let far = farthest + margin;
        let beyond = active & far.simd_le(self.nearest);
        let rect = self.footprint_lanes(planes, half);
        let looked_up = active & !beyond & rect.known;
        let own = i32x8::simd_from(simd, receivers.own.map(|o| o as i32));
        let owned = own.simd_ne(NO_OWNER as i32);
        let face = i32x8::simd_from(simd, planes.face.map(|f| f as i32));
        let summary = self
            .pyramid
            .summary_lanes(simd, face, rect.edges, looked_up, owned);
        // `occlusion_in`: the receiver's own texels and texels beyond its
        // taps, then every tap beyond the texels.
        let none = far.simd_le(summary.lo)
            | (owned & summary.owner.simd_eq(own) & far.simd_le(summary.other));
        let all = !none & rect.inside & (nearest - margin).simd_gt(summary.hi);
        OcclusionLanes {
            none: beyond | (looked_up & none),
            all: looked_up & all,
            covered: active & !beyond & rect.covered,
        }
    }

    /// [`ShadowMap::pcss_search_half`] per lane, and the search before
    /// its clamp (`pcss_search_texels`).
    #[inline(always)]
    pub(crate) fn pcss_search_lanes<S: Simd>(
        &self,
        depth: Lanes<S>,
        texel: Lanes<S>,
        radius: f32,
    ) -> (Lanes<S>, Lanes<S>) {
        let simd = depth.simd;
        let directional = matches!(self.projection, MapProjection::Ortho { .. });
        // `f32::max` gives 0 for NaN, as `max_precise` does (plain `max`
        // on lanes is the CPU's: NaN on NEON).
        let gap = (depth - splat(simd, self.nearest)).max_precise(0.0);
        let search_world = if directional {
            gap * radius
        } else {
            gap * radius / self.nearest.max(1e-6)
        };
        let texels = search_world / texel;
        // `f32::clamp` keeps a NaN.
        let clamped = texels.max(1.0).min(MAX_SEARCH_TEXELS);
        (texels.simd_eq(texels).select(clamped, texels), texels)
    }

    /// [`ShadowMap::pcss_filter_within_search`] per lane, from the
    /// unclamped search `texels` of [`Self::pcss_search_lanes`].
    #[inline(always)]
    pub(crate) fn pcss_filter_within_search_lanes<S: Simd>(
        &self,
        texels: Lanes<S>,
        texel: Lanes<S>,
        radius: f32,
        search: Lanes<S>,
    ) -> Mask<S> {
        let simd = texel.simd;
        let directional = matches!(self.projection, MapProjection::Ortho { .. });
        let slack = splat(
            simd,
            radius * ETA * if directional { self.nearest.abs() } else { 1.0 },
        ) / texel;
        let widest = (texels + slack) * PCSS_BOX_FRACTION;
        widest.simd_le(search * (1.0 - ETA))
    }

    /// [`Self::occlusion_masks`] as one `(Occlusion, covered)` per lane;
    /// `(Some, false)` where not `active`.
    #[inline(always)]
    pub(crate) fn occlusion_lanes<S: Simd>(
        &self,
        planes: &PlaneLanes<S>,
        receivers: &ReachLanes<S>,
        half: [f32; LANES],
        active: [bool; LANES],
    ) -> [(Occlusion, bool); LANES] {
        let simd = receivers.depth.simd;
        let active_mask = load(simd, active.map(f32::from)).simd_gt(0.0);
        let masks = self.occlusion_masks(planes, receivers, load(simd, half), active_mask);
        masks.per_lane(simd)
    }

    /// [`TexelPlane::footprint`] per lane, each over ±`extent` of its
    /// lane: the four corners of the tap square in the scalar's order of
    /// operations, the extremes over the corners, and the rectangle of
    /// `Footprint::from_extremes`.
    #[inline(always)]
    fn footprint_lanes<S: Simd>(&self, planes: &PlaneLanes<S>, extent: Lanes<S>) -> RectLanes<S> {
        let simd = extent.simd;
        let size = self.size as f32;
        let [h0, h1, h2] = &planes.h;
        let neg_extent = -extent;
        let mut in_front = simd.splat_mask32x8(true);
        let mut in_range = simd.splat_mask32x8(true);
        let mut finite = simd.splat_mask32x8(true);
        let (mut lo_x, mut lo_y) = (splat(simd, f32::INFINITY), splat(simd, f32::INFINITY));
        let (mut hi_x, mut hi_y) = (
            splat(simd, f32::NEG_INFINITY),
            splat(simd, f32::NEG_INFINITY),
        );
        for (a, b) in [(false, false), (true, false), (false, true), (true, true)] {
            let o1 = if a { extent } else { neg_extent };
            let o2 = if b { extent } else { neg_extent };
            let hx = h0.x + o1 * h1.x + o2 * h2.x;
            let hy = h0.y + o1 * h1.y + o2 * h2.y;
            let w = h0.z + o1 * h1.z + o2 * h2.z;
            let (x, y) = (hx / w, hy / w);
            in_front &= w.simd_gt(0.0);
            in_range =
                in_range & x.simd_ge(0.0) & x.simd_le(size) & y.simd_ge(0.0) & y.simd_le(size);
            finite &= below_infinity(x) & below_infinity(y);
            (lo_x, hi_x) = (lo_x.min(x), hi_x.max(x));
            (lo_y, hi_y) = (lo_y.min(y), hi_y.max(y));
        }
        let cube = matches!(self.projection, MapProjection::Cube { .. });
        // `Footprint::from_extremes`: a single-face map's taps are always
        // "covered" (a tap outside reads nothing); a rectangle where the
        // corners are in front, finite and covered, 2 texels wider each
        // way, clamped into the face. The scalar truncates to i64;
        // truncating values first clamped into [−4, size + 4] (where i32
        // holds them) gives the same clamped rectangle and inside test.
        let covered = if cube {
            in_front & in_range
        } else {
            simd.splat_mask32x8(true)
        };
        let known = in_front & finite & covered;
        let last = self.size as i32 - 1;
        let (x0, y0) = (rect_edge(lo_x, size) - 2, rect_edge(lo_y, size) - 2);
        let (x1, y1) = (rect_edge(hi_x, size) + 2, rect_edge(hi_y, size) + 2);
        let inside = if cube {
            simd.splat_mask32x8(true)
        } else {
            x0.simd_ge(0) & y0.simd_ge(0) & x1.simd_le(last) & y1.simd_le(last)
        };
        let clamp = |v: i32x8<S>| v.max(0).min(last.max(0));
        RectLanes {
            edges: [clamp(x0), clamp(y0), clamp(x1), clamp(y1)],
            known,
            inside,
            covered,
        }
    }
}

/// What the pyramid tells of each lane's taps ([`Occlusion`] as masks):
/// none can be occluded, or all are (else some may be), and whether the
/// lane's tangent plane covers them.
pub(crate) struct OcclusionLanes<S: Simd> {
    pub none: Mask<S>,
    pub all: Mask<S>,
    pub covered: Mask<S>,
}

impl<S: Simd> OcclusionLanes<S> {
    /// One `(Occlusion, covered)` per lane.
    #[inline(always)]
    pub fn per_lane(&self, simd: S) -> [(Occlusion, bool); LANES] {
        let (none, all, covered) = (
            flags(simd, self.none),
            flags(simd, self.all),
            flags(simd, self.covered),
        );
        let mut out = [(Occlusion::Some, false); LANES];
        for (l, out) in out.iter_mut().enumerate() {
            let occlusion = if none[l] {
                Occlusion::None
            } else if all[l] {
                Occlusion::All
            } else {
                Occlusion::Some
            };
            *out = (occlusion, covered[l]);
        }
        out
    }
}

/// The rectangles of [`ShadowMap::footprint_lanes`]: `[x0, y0, x1, y1]`
/// (inclusive, within the face) where `known`; `inside` where the
/// widened rectangle needed no clamp (always on a cube map).
struct RectLanes<S: Simd> {
    edges: [i32x8<S>; 4],
    known: Mask<S>,
    inside: Mask<S>,
    covered: Mask<S>,
}

/// `TexelPlane::new`'s `h0`, `h1`, `h2` per lane: the raster core's
/// viewport before the divide, `X = (x + w) · size / 2`, `Y = (w − y) ·
/// size / 2`, of `view_projection` applied to `pos` (a point) and to
/// `step1`, `step2` (vectors), as glam multiplies.
#[inline(always)]
fn homogeneous_texels<S: Simd>(
    view_projection: &Mat4,
    size: u32,
    pos: &Vec3Lanes<S>,
    step1: &Vec3Lanes<S>,
    step2: &Vec3Lanes<S>,
) -> [Vec3Lanes<S>; 3] {
    let half_size = 0.5 * size as f32;
    [
        texel_coordinates(view_projection, pos, 1.0, half_size),
        texel_coordinates(view_projection, step1, 0.0, half_size),
        texel_coordinates(view_projection, step2, 0.0, half_size),
    ]
}

/// `(X, Y, W)` of `view_projection · (v, w)` per lane (see
/// [`homogeneous_texels`]).
#[inline(always)]
fn texel_coordinates<S: Simd>(
    view_projection: &Mat4,
    v: &Vec3Lanes<S>,
    w: f32,
    half_size: f32,
) -> Vec3Lanes<S> {
    let (x, y, clip_w) = (
        clip_row(view_projection, 0, v, w),
        clip_row(view_projection, 1, v, w),
        clip_row(view_projection, 3, v, w),
    );
    Vec3Lanes {
        x: (x + clip_w) * half_size,
        y: (clip_w - y) * half_size,
        z: clip_w,
    }
}

/// Row `c` of `view_projection · (v, w)` per lane, the columns
/// accumulated in glam's order (x, y, z, w).
#[inline(always)]
fn clip_row<S: Simd>(view_projection: &Mat4, c: usize, v: &Vec3Lanes<S>, w: f32) -> Lanes<S> {
    v.x * view_projection.x_axis[c]
        + v.y * view_projection.y_axis[c]
        + v.z * view_projection.z_axis[c]
        + splat(v.x.simd, view_projection.w_axis[c] * w)
}

/// A rectangle edge per lane: truncated toward zero after clamping into
/// [−4, size + 4], where i32 holds it.
#[inline(always)]
fn rect_edge<S: Simd>(v: Lanes<S>, size: f32) -> i32x8<S> {
    i32x8::truncate_from(v.max(-4.0).min(size + 4.0))
}

/// Whether each lane's magnitude is below +∞ (NaN is not).
#[inline(always)]
fn below_infinity<S: Simd>(v: Lanes<S>) -> Mask<S> {
    v.abs().simd_lt(f32::INFINITY)
}

/// `cube_face` per lane of the points `pos` seen from a cube map's
/// `position`: the major axis, then its sign (a NaN falls to z, as in the
/// scalar).
#[inline(always)]
pub(crate) fn cube_face_lanes<S: Simd>(pos: &Vec3Lanes<S>, position: Vec3) -> i32x8<S> {
    let simd = pos.x.simd;
    let v = pos.offset_from(position);
    let (ax, ay, az) = (v.x.abs(), v.y.abs(), v.z.abs());
    let on_x = ax.simd_ge(ay) & ax.simd_ge(az);
    let on_y = !on_x & ay.simd_ge(az);
    on_x.select(
        face_of(simd, 0, v.x.simd_lt(0.0)),
        on_y.select(
            face_of(simd, 2, v.y.simd_lt(0.0)),
            face_of(simd, 4, v.z.simd_lt(0.0)),
        ),
    )
}

/// Cube face `axis` (0 x, 2 y, 4 z), plus one where `negative`.
#[inline(always)]
fn face_of<S: Simd>(simd: S, axis: i32, negative: Mask<S>) -> i32x8<S> {
    negative.select(i32x8::splat(simd, axis + 1), i32x8::splat(simd, axis))
}
