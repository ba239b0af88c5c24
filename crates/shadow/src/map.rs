//! One light's shadow map and its lookups (docs/MODEL.md §8, phase 2).

use glam::{Mat4, Vec3};

use crate::bias::ShadowBias;
use crate::cache::MapKey;
use crate::filter::ShadowFilter;
use crate::fitting::{MapProjection, cube_face};
use crate::pyramid::{DepthPyramid, NO_OWNER};
use crate::taps::{Footprint, TexelPlane};
use crate::texels::FaceTexels;

/// Widest PCSS filter, in texels either side of the receiver.
pub const MAX_PCSS_TEXELS: f32 = 24.0;

/// The PCSS filter's width as a fraction of the penumbra's (docs/MODEL.md
/// §8.6): a box filter of width `b` ramps linearly, from 10 % to 90 % over
/// `0.8 b`, where a sphere light cut off by a straight edge goes from 10 %
/// to 90 % of its disk over `0.687 w` of the penumbra's width `w` (the
/// disk's chord at which a tenth of its area lies beyond); a box of
/// `0.687 / 0.8 · w` has the sphere light's 10–90 % width.
pub const PCSS_BOX_FRACTION: f32 = 0.687 / 0.8;

/// Widest PCSS blocker search, in texels either side of the receiver.
pub(crate) const MAX_SEARCH_TEXELS: f32 = 16.0;

/// The room [`ShadowMap::pcss_filter_within_search`] leaves for the
/// rounding of the blocker mean.
pub(crate) const ETA: f32 = 1e-3;

/// Most taps per side of the PCSS blocker search: one per texel of the
/// widest search.
const MAX_SEARCH_TAPS: u32 = 32;

/// The distances from one light to its casters, per texel, and how to look
/// them up.
#[derive(Debug, Clone)]
pub struct ShadowMap {
    pub(crate) projection: MapProjection,
    pub(crate) size: u32,
    /// The distances of every face: +∞ where no caster was drawn, stored
    /// only within each face's window of drawn tiles.
    pub(crate) texels: FaceTexels,
    /// The smallest stored distance (the nearest caster), for the PCSS
    /// search and the filters' "beyond every caster" early-out; −∞ in a
    /// map for the hard tap, which keeps no summaries (then nothing is
    /// beyond it).
    pub(crate) nearest: f32,
    /// Nearest and farthest distance per block, for early-outs.
    pub(crate) pyramid: DepthPyramid,
    pub(crate) filter: ShadowFilter,
    pub(crate) bias: ShadowBias,
    pub(crate) key: MapKey,
}

/// The object a lookup is for, where its lookups may pass over the
/// texels it drew itself (docs/MODEL.md §8.8): a convex object, on the
/// side of its surface that faces the light (either side, when flat).
/// [`ShadowMaps::convex_receiver`](crate::ShadowMaps::convex_receiver)
/// gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConvexReceiver {
    pub(crate) id: u32,
    pub(crate) two_sided: bool,
}

/// A receiver point prepared for the taps: offset along its normal, its
/// distance, its texel size, and the tangent plane it extends to each tap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Receiver {
    pub pos: Vec3,
    pub depth: f32,
    pub texel: f32,
    pub e1: Vec3,
    pub e2: Vec3,
    /// Depth change of the receiver's tangent plane per texel along e1, e2.
    pub g1: f32,
    pub g2: f32,
    pub bias: f32,
    /// The id of the convex object the point lies on, where the lookup
    /// may pass over its texels (on its side facing the light); else
    /// [`NO_OWNER`].
    pub own: u32,
}

/// What is known of a lookup's taps before taking them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Occlusion {
    /// No tap can be occluded.
    None,
    /// Every tap is occluded.
    All,
    /// Unknown: the taps must be taken.
    Some,
}

/// Where a lookup stands: its visibility is known, or `taps`² taps over
/// ±`half` texels must be taken (one at the receiver when `taps` is 1);
/// `covered` when its tangent plane covers them
/// ([`TexelPlane::covers`]), so that they can be stepped on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Step {
    Done(f32),
    Taps { half: f32, taps: u32, covered: bool },
}

/// The lit fraction of `taps`² taps of which `occluded` are occluded.
#[inline(always)]
pub(crate) fn lit_fraction(occluded: u32, taps: u32) -> f32 {
    1.0 - occluded as f32 / (taps * taps) as f32
}

/// A lookup's visibility as it leaves the filter: in [0, 1], 1 where the
/// arithmetic gave no number.
#[inline(always)]
pub(crate) fn settle(v: f32) -> f32 {
    if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// How the taps of one lookup find their texels.
#[derive(Debug, Clone, Copy)]
pub(crate) enum TapPath {
    /// Each tap through the map's projection (and, for a cube map, its
    /// face selection): the reference.
    Exact,
    /// Through the receiver's tangent plane in texel space (`taps.rs`),
    /// falling back to `Exact` for taps that leave a cube face.
    Plane(TexelPlane),
}

impl ShadowMap {
    /// Texels per side.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// Number of faces: 6 for a cube map, else 1.
    pub fn faces(&self) -> usize {
        self.projection.faces()
    }

    /// The stored distance of `face`'s texel (`x`, `y`) (+∞ where no caster
    /// was drawn), or `None` outside the map.
    pub fn texel(&self, face: usize, x: u32, y: u32) -> Option<f32> {
        if face >= self.faces() || x >= self.size || y >= self.size {
            return None;
        }
        Some(self.texels.get(face, x, y))
    }

    /// The world size of one texel of this map at `pos_world` (the unit of
    /// [`ShadowBias`]), or `None` where no texel sees it.
    pub fn texel_size(&self, pos_world: Vec3) -> Option<f32> {
        let (_, depth) = self.ray(pos_world)?;
        Some(self.texel_world(depth))
    }

    /// The filter lookups use.
    pub fn filter(&self) -> ShadowFilter {
        self.filter
    }

    /// How much of the light reaches `pos_world` on a surface with normal
    /// `normal_world`: 1 = lit, 0 = in shadow, in between in a filtered
    /// edge or penumbra. Always in [0, 1]; 1 outside the map.
    pub fn visibility(&self, pos_world: Vec3, normal_world: Vec3) -> f32 {
        self.lookup(pos_world, normal_world, None, false)
    }

    /// [`Self::visibility`] of a point on `receiver`: lit, without
    /// taking taps, where the point's side of it faces the light and
    /// every texel the taps could read was drawn by `receiver` or lies
    /// beyond the taps (a convex surface cannot shadow itself;
    /// docs/MODEL.md §8.8).
    pub fn visibility_on(
        &self,
        pos_world: Vec3,
        normal_world: Vec3,
        receiver: Option<ConvexReceiver>,
    ) -> f32 {
        self.lookup(pos_world, normal_world, receiver, false)
    }

    /// [`Self::visibility`] with every tap projected through the map's
    /// matrix and, for a cube map, its own face selection: the slow
    /// reference the fast lookup is tested and benchmarked against. The
    /// two agree up to rounding (a tap within rounding error of a texel
    /// edge may land on the neighbouring texel).
    pub fn visibility_reference(&self, pos_world: Vec3, normal_world: Vec3) -> f32 {
        self.lookup(pos_world, normal_world, None, true)
    }

    #[inline(always)]
    fn lookup(
        &self,
        pos_world: Vec3,
        normal_world: Vec3,
        convex: Option<ConvexReceiver>,
        reference: bool,
    ) -> f32 {
        match self.receiver(pos_world, normal_world, convex) {
            Some(receiver) => self.filtered(&receiver, reference),
            None => 1.0,
        }
    }

    /// The visibility at a prepared receiver, through the map's filter.
    #[inline(always)]
    pub(crate) fn filtered(&self, receiver: &Receiver, reference: bool) -> f32 {
        let receiver = *receiver;
        // One tap needs no plane: building it costs more than the tap.
        let path = if reference || self.filter == ShadowFilter::Hard {
            TapPath::Exact
        } else {
            TapPath::Plane(self.texel_plane(&receiver))
        };
        let v = match self.filter {
            ShadowFilter::Hard => self.pcf(&receiver, &path, 0.0, 1),
            ShadowFilter::Pcf { kernel } => {
                self.pcf(&receiver, &path, 0.5 * kernel as f32, kernel.max(1))
            }
            ShadowFilter::Pcss { radius, taps } => self.pcss(&receiver, &path, radius, taps),
        };
        settle(v)
    }

    /// The receiver's tangent plane in the texel space of the map (for a
    /// cube map, of the face that sees the receiver).
    pub(crate) fn texel_plane(&self, r: &Receiver) -> TexelPlane {
        let (view_projection, face, cube) = match self.projection {
            MapProjection::Ortho {
                view_projection, ..
            }
            | MapProjection::Perspective {
                view_projection, ..
            } => (view_projection, 0, false),
            MapProjection::Cube {
                faces, position, ..
            } => {
                let face = cube_face(r.pos - position);
                (faces[face], face, true)
            }
        };
        TexelPlane::new(
            view_projection,
            face,
            self.texels.window(face),
            cube,
            self.size,
            r.pos,
            r.e1 * r.texel,
            r.e2 * r.texel,
        )
    }

    /// The direction light travels at `pos` and the stored-distance
    /// measure of `pos`.
    #[inline(always)]
    pub(crate) fn ray(&self, pos: Vec3) -> Option<(Vec3, f32)> {
        match self.projection {
            MapProjection::Ortho { direction, .. } => Some((direction, pos.dot(direction))),
            MapProjection::Perspective { position, .. } | MapProjection::Cube { position, .. } => {
                let v = pos - position;
                let d = v.length();
                (d > 1e-12 && d.is_finite()).then(|| (v / d, d))
            }
        }
    }

    /// World size of one texel at stored distance `depth`.
    #[inline(always)]
    fn texel_world(&self, depth: f32) -> f32 {
        let size = self.size as f32;
        match self.projection {
            MapProjection::Ortho { texel_world, .. } => texel_world,
            MapProjection::Perspective { tan_half_fov, .. } => 2.0 * tan_half_fov * depth / size,
            MapProjection::Cube { .. } => 2.0 * depth / size,
        }
    }

    pub(crate) fn receiver(
        &self,
        pos_world: Vec3,
        normal_world: Vec3,
        convex: Option<ConvexReceiver>,
    ) -> Option<Receiver> {
        if !pos_world.is_finite() {
            return None;
        }
        let (w, depth) = self.ray(pos_world)?;
        let mut n = normal_world.normalize_or_zero();
        let known = n != Vec3::ZERO && n.is_finite();
        if !known {
            n = -w;
        }
        // The side §8.8 exempts: the front, facing the light, or either
        // side of a flat object.
        let own = match convex {
            Some(c) if known && (c.two_sided || n.dot(w) < 0.0) => c.id,
            _ => NO_OWNER,
        };
        // Light from behind: judge the side that faces the light.
        if n.dot(w) > 0.0 {
            n = -n;
        }
        let cos = (-n.dot(w)).clamp(1e-6, 1.0);
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let tan = (sin / cos).min(ShadowBias::MAX_SLOPE);
        let texel = self.texel_world(depth);
        let pos = pos_world + n * (self.bias.normal_offset_texels * texel * sin);
        let (w, depth) = self.ray(pos)?;
        let texel = self.texel_world(depth);
        let (e1, e2) = match self.projection {
            MapProjection::Ortho { right, up, .. } => (right, up),
            _ => w.any_orthonormal_pair(),
        };
        let n_dot_w = n.dot(w).min(-1e-6);
        let slope = |e: Vec3| {
            (-n.dot(e) / n_dot_w).clamp(-ShadowBias::MAX_SLOPE, ShadowBias::MAX_SLOPE) * texel
        };
        Some(Receiver {
            pos,
            depth,
            texel,
            e1,
            e2,
            g1: slope(e1),
            g2: slope(e2),
            bias: texel * (self.bias.depth_texels + self.bias.slope_texels * tan),
            own,
        })
    }

    /// The stored distance of the texel that sees `pos`, or `None` when no
    /// texel does (outside a directional or spot map).
    #[inline(always)]
    fn sample(&self, pos: Vec3) -> Option<f32> {
        match self.projection {
            MapProjection::Ortho {
                view_projection, ..
            }
            | MapProjection::Perspective {
                view_projection, ..
            } => self.sample_face(view_projection, 0, pos, false),
            MapProjection::Cube {
                faces, position, ..
            } => {
                let face = cube_face(pos - position);
                self.sample_face(faces[face], face, pos, true)
            }
        }
    }

    #[inline(always)]
    fn sample_face(
        &self,
        view_projection: Mat4,
        face: usize,
        pos: Vec3,
        clamp: bool,
    ) -> Option<f32> {
        let clip = view_projection * pos.extend(1.0);
        // Behind the light (or NaN): no texel sees it.
        if clip.w.is_nan() || clip.w <= 0.0 {
            return None;
        }
        let size = self.size as f32;
        // The raster core's viewport: NDC y up, rows down.
        let mut fx = (clip.x / clip.w * 0.5 + 0.5) * size;
        let mut fy = (0.5 - clip.y / clip.w * 0.5) * size;
        if clamp {
            fx = fx.clamp(0.0, size - 1.0);
            fy = fy.clamp(0.0, size - 1.0);
        } else if !(fx >= 0.0 && fx < size && fy >= 0.0 && fy < size) {
            return None;
        }
        Some(self.texels.get(face, fx as u32, fy as u32))
    }

    /// The stored distance at the tap `(o1, o2)` texels from the receiver,
    /// if that tap is occluded.
    #[inline(always)]
    fn blocker(&self, r: &Receiver, o1: f32, o2: f32) -> Option<f32> {
        let tap = r.pos + (o1 * r.e1 + o2 * r.e2) * r.texel;
        let expected = r.depth + o1 * r.g1 + o2 * r.g2;
        let stored = self.sample(tap)?;
        (expected - r.bias > stored).then_some(stored)
    }

    /// Calls `occluded(stored)` for each occluded tap of `taps`² taps
    /// spread evenly over ±`half` texels (one tap at the receiver for
    /// `taps` ≤ 1).
    #[inline(always)]
    fn for_each_blocker(
        &self,
        r: &Receiver,
        path: &TapPath,
        half: f32,
        taps: u32,
        mut occluded: impl FnMut(f32),
    ) {
        let (half, taps) = if taps <= 1 { (0.0, 1) } else { (half, taps) };
        let step = 2.0 * half / taps as f32;
        let offset = |i: u32| -half + (i as f32 + 0.5) * step;
        match path {
            TapPath::Plane(plane) if plane.covers(half) => {
                for j in 0..taps {
                    let o2 = offset(j);
                    let row = plane.row(o2);
                    for i in 0..taps {
                        let o1 = offset(i);
                        let Some(stored) = plane.texel_index(row, o1).map(|t| self.texels.at(t))
                        else {
                            continue;
                        };
                        if (r.depth + o1 * r.g1 + o2 * r.g2) - r.bias > stored {
                            occluded(stored);
                        }
                    }
                }
            }
            _ => {
                for j in 0..taps {
                    for i in 0..taps {
                        if let Some(stored) = self.blocker(r, offset(i), offset(j)) {
                            occluded(stored);
                        }
                    }
                }
            }
        }
    }

    /// What can be told of the taps within ±`half` texels without taking
    /// them, and whether the receiver's plane covers them (on the plane
    /// path; [`TexelPlane::covers`]). A tap is occluded when its expected
    /// distance minus the bias exceeds the stored one; the expected
    /// distances lie within `half · (|g1| + |g2|)` of the receiver's, and
    /// the stored ones within the map's nearest distance or, on the plane
    /// path, the depth pyramid's bounds over the texels the taps read.
    /// Only `None` and `All` are promises, and both are exact: taking the
    /// taps would give 1 and 0 — except that `None` is also the answer,
    /// by docs/MODEL.md §8.8, where the receiver lies on the convex caster
    /// nearest the light in those texels and every other caster there
    /// lies beyond its farthest tap.
    pub(crate) fn occlusion(&self, r: &Receiver, path: &TapPath, half: f32) -> (Occlusion, bool) {
        let reach = TapReach::of(r.depth, r.g1, r.g2, r.bias, half);
        if reach.beyond_every_caster(self.nearest) {
            return (Occlusion::None, false);
        }
        let TapPath::Plane(plane) = path else {
            return (Occlusion::Some, false);
        };
        self.occlusion_in(&reach, r.own, plane.face(), plane.footprint(half))
    }

    /// The end of [`Self::occlusion`] on the plane path, once the taps'
    /// `reach` lies nearer than the nearest caster and their `footprint`
    /// is known: the pyramid's bounds over the footprint's rectangle.
    #[inline(always)]
    pub(crate) fn occlusion_in(
        &self,
        reach: &TapReach,
        own: u32,
        face: usize,
        footprint: Footprint,
    ) -> (Occlusion, bool) {
        let Some(([x0, y0, x1, y1], inside)) = footprint.rect else {
            return (Occlusion::Some, footprint.covered);
        };
        let (stored_min, stored_max, owner) = self.pyramid.summary(face, x0, y0, x1, y1);
        let TapReach {
            farthest,
            nearest,
            margin,
        } = *reach;
        // §8.8: the receiver's own texels and texels beyond its taps.
        let occlusion = if farthest + margin <= stored_min
            || (own != NO_OWNER && owner.owner == own && farthest + margin <= owner.other)
        {
            Occlusion::None
        } else if inside && nearest - margin > stored_max {
            Occlusion::All
        } else {
            Occlusion::Some
        };
        (occlusion, footprint.covered)
    }

    /// The lit fraction of `taps`² taps spread evenly over ±`half` texels.
    fn pcf(&self, r: &Receiver, path: &TapPath, half: f32, taps: u32) -> f32 {
        match self.pcf_step(r, path, half, taps) {
            Step::Done(v) => v,
            Step::Taps { half, taps, .. } => lit_fraction(self.take(r, path, half, taps).0, taps),
        }
    }

    /// The first step of [`Self::pcf`]: its value where the pyramid knows
    /// it, else the taps to take (one at the receiver for `taps` ≤ 1).
    pub(crate) fn pcf_step(&self, r: &Receiver, path: &TapPath, half: f32, taps: u32) -> Step {
        let (half, taps) = pcf_kernel(half, taps);
        pcf_decision(self.occlusion(r, path, half), half, taps)
    }

    /// The number of occluded taps of `taps`² taps over ±`half` texels
    /// and the sum of their stored distances (in tap order).
    #[inline(always)]
    pub(crate) fn take(&self, r: &Receiver, path: &TapPath, half: f32, taps: u32) -> (u32, f32) {
        let (mut count, mut sum) = (0u32, 0.0f32);
        self.for_each_blocker(r, path, half, taps, |stored| {
            sum += stored;
            count += 1;
        });
        (count, sum)
    }

    /// Percentage-closer soft shadows: the mean blocker distance d_b over
    /// a search region, the penumbra width `w = 2 · radius · (d_r − d_b) /
    /// d_b` (directional: `2 · radius · (d_r − d_b)`) from similar
    /// triangles — `radius` is the light's radius, so 2 · radius its
    /// diameter — then PCF over `w`.
    fn pcss(&self, r: &Receiver, path: &TapPath, radius: f32, budget: u32) -> f32 {
        let (half, taps) = match self.pcss_search(r, path, radius, budget) {
            Step::Done(v) => return v,
            Step::Taps { half, taps, .. } => (half, taps),
        };
        let (count, sum) = self.take(r, path, half, taps);
        match self.pcss_filter(r, path, radius, budget, count, sum) {
            Step::Done(v) => v,
            Step::Taps { half, taps, .. } => lit_fraction(self.take(r, path, half, taps).0, taps),
        }
    }

    /// The blocker search of [`Self::pcss`]: lit where the pyramid shows
    /// that no tap of the search can be occluded, in umbra where it shows
    /// that every tap is and the filter cannot reach past the search
    /// ([`Self::pcss_filter_within_search`]), else its taps.
    pub(crate) fn pcss_search(
        &self,
        r: &Receiver,
        path: &TapPath,
        radius: f32,
        budget: u32,
    ) -> Step {
        let search = self.pcss_search_half(r.depth, r.texel, radius);
        let first = self.occlusion(r, path, search);
        let umbra = first.0 == Occlusion::All
            && self.pcss_filter_within_search(r.depth, r.texel, radius, search);
        search_decision(first, search, budget, umbra)
    }

    /// The half width in texels of the PCSS blocker search of a receiver
    /// at `depth` with texels of world size `texel`: the penumbra the
    /// nearest caster would throw, within [1, MAX_SEARCH_TEXELS].
    #[inline(always)]
    pub(crate) fn pcss_search_half(&self, depth: f32, texel: f32, radius: f32) -> f32 {
        self.pcss_search_texels(depth, texel, radius)
            .clamp(1.0, MAX_SEARCH_TEXELS)
    }

    /// [`Self::pcss_search_half`] before its clamp: `radius · gap`
    /// (directional) or `radius · gap / nearest` in texels, where `gap`
    /// is the receiver's distance past the map's nearest caster.
    #[inline(always)]
    fn pcss_search_texels(&self, depth: f32, texel: f32, radius: f32) -> f32 {
        let directional = matches!(self.projection, MapProjection::Ortho { .. });
        let gap = (depth - self.nearest).max(0.0);
        let search_world = if directional {
            radius * gap
        } else {
            radius * gap / self.nearest.max(1e-6)
        };
        search_world / texel
    }

    /// Whether every filter that a blocker search over ±`search` texels
    /// (of [`Self::pcss_search_half`]) can lead to lies within the search,
    /// so that a search the pyramid shows fully occluded is umbra without
    /// a tap taken: each filter tap then reads a texel of the search's
    /// rectangle at an expected distance within the search's reach, so it
    /// is occluded too (docs/MODEL.md §8.9).
    ///
    /// No blocker lies nearer than the map's nearest caster, so the
    /// filter's half width [`Self::pcss_kernel`] is at most
    /// `PCSS_BOX_FRACTION` of the unclamped search; `ETA` covers the
    /// rounding of the blocker mean (a sum of at most `MAX_SEARCH_TAPS`²
    /// distances, each relative error below 2⁻²⁴: far below 10⁻³).
    #[inline(always)]
    pub(crate) fn pcss_filter_within_search(
        &self,
        depth: f32,
        texel: f32,
        radius: f32,
        search: f32,
    ) -> bool {
        let directional = matches!(self.projection, MapProjection::Ortho { .. });
        // The gap grows by at most ETA · nearest when the mean rounds low;
        // a cone's division by the mean shrinks by at most (1 − ETA).
        let slack = radius * ETA * if directional { self.nearest.abs() } else { 1.0 } / texel;
        let widest = PCSS_BOX_FRACTION * (self.pcss_search_texels(depth, texel, radius) + slack);
        widest <= search * (1.0 - ETA)
    }

    /// The filter of [`Self::pcss`] after a search that found `count`
    /// blockers whose stored distances sum to `sum`: lit without
    /// blockers, else the PCF over the penumbra, with at most `budget`
    /// taps per side.
    pub(crate) fn pcss_filter(
        &self,
        r: &Receiver,
        path: &TapPath,
        radius: f32,
        budget: u32,
        count: u32,
        sum: f32,
    ) -> Step {
        match self.pcss_kernel(r.depth, r.texel, radius, budget, count, sum) {
            None => Step::Done(1.0),
            Some((half, taps)) => pcf_decision(self.occlusion(r, path, half), half, taps),
        }
    }

    /// The PCF kernel `(half, taps)` of [`Self::pcss_filter`] for a
    /// receiver at `depth` with texels of world size `texel` (normalized
    /// as [`pcf_kernel`] gives it) of at most `budget` taps per side, or
    /// `None` (lit) without blockers.
    #[inline(always)]
    pub(crate) fn pcss_kernel(
        &self,
        depth: f32,
        texel: f32,
        radius: f32,
        budget: u32,
        count: u32,
        sum: f32,
    ) -> Option<(f32, u32)> {
        if count == 0 {
            return None;
        }
        let directional = matches!(self.projection, MapProjection::Ortho { .. });
        let blocker = sum / count as f32;
        let gap = (depth - blocker).max(0.0);
        // The full width of the penumbra: the light's diameter 2R seen
        // past the blocker's edge (similar triangles).
        let penumbra_world = if directional {
            2.0 * radius * gap
        } else {
            2.0 * radius * gap / blocker.max(1e-6)
        };
        let half = (0.5 * PCSS_BOX_FRACTION * penumbra_world / texel).min(MAX_PCSS_TEXELS);
        // A wide penumbra is sampled more sparsely within the budget.
        let taps = ((2.0 * half).ceil() as u32).clamp(1, budget.max(1));
        Some(if half < 0.5 {
            pcf_kernel(0.0, 1)
        } else {
            pcf_kernel(half, taps)
        })
    }
}

/// How far a lookup's taps reach in stored distance, less the bias: the
/// expected distances of taps within ±`half` texels lie within `half ·
/// (|g1| + |g2|)` of the receiver's, and `margin` covers the rounding of
/// the per-tap expected distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TapReach {
    pub farthest: f32,
    pub nearest: f32,
    pub margin: f32,
}

impl TapReach {
    /// The reach of taps within ±`half` texels of a receiver at `depth`
    /// with slopes `g1`, `g2` and `bias`.
    #[inline(always)]
    pub fn of(depth: f32, g1: f32, g2: f32, bias: f32, half: f32) -> Self {
        let spread = half * (g1.abs() + g2.abs());
        Self {
            farthest: depth + spread - bias,
            nearest: depth - spread - bias,
            margin: 1e-5 * (depth.abs() + spread + bias.abs()),
        }
    }

    /// Whether every tap lies nearer the light than `nearest_caster`, so
    /// that none can be occluded.
    #[inline(always)]
    pub fn beyond_every_caster(&self, nearest_caster: f32) -> bool {
        self.farthest + self.margin <= nearest_caster
    }
}

/// A PCF kernel of `taps`² taps over ±`half` texels as a step takes it:
/// at least one tap, and a single tap at the receiver.
#[inline(always)]
pub(crate) fn pcf_kernel(half: f32, taps: u32) -> (f32, u32) {
    let taps = taps.max(1);
    (if taps == 1 { 0.0 } else { half }, taps)
}

/// The step of a PCF kernel (normalized by [`pcf_kernel`]) from what
/// the pyramid tells of its taps.
#[inline(always)]
pub(crate) fn pcf_decision((occlusion, covered): (Occlusion, bool), half: f32, taps: u32) -> Step {
    match occlusion {
        Occlusion::None => Step::Done(1.0),
        Occlusion::All => Step::Done(0.0),
        Occlusion::Some => Step::Taps {
            half,
            taps,
            covered,
        },
    }
}

/// The step of a PCSS blocker search over ±`search` texels from what the
/// pyramid tells of its taps: lit where none can be occluded, umbra
/// where `umbra` (every tap occluded, and the filter within the search),
/// else the search's taps.
#[inline(always)]
pub(crate) fn search_decision(
    (occlusion, covered): (Occlusion, bool),
    search: f32,
    budget: u32,
    umbra: bool,
) -> Step {
    match occlusion {
        Occlusion::None => Step::Done(1.0),
        _ if umbra => Step::Done(0.0),
        _ => Step::Taps {
            half: search,
            taps: search_taps(budget),
            covered,
        },
    }
}

/// Taps per side of the blocker search of a PCSS filter of at most
/// `budget` taps per side: ⌈2 · budget / 3⌉ (6 for the default 9), at
/// least 2 and at most one per texel of the widest search
/// (docs/MODEL.md §8.6).
#[inline(always)]
fn search_taps(budget: u32) -> u32 {
    (2 * budget).div_ceil(3).clamp(2, MAX_SEARCH_TAPS)
}
