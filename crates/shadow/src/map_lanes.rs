//! One map's lookups for a batch of [`LANES`] points: the receivers — the
//! part of a lookup that is the same work for every filter (the ray to the
//! light, the normal offset, the tangent frame and the bias;
//! docs/MODEL.md §8) — on SIMD lanes, then the filter's first step for
//! every lane at once (the pyramid's early-outs, `steps_lanes.rs`), which
//! settles most batches outright. Where some lane must take taps, its
//! further steps (the PCSS penumbra) run one lane at a time, and the
//! taps of all lanes together, on their tangent planes (`plane_lanes.rs`)
//! or, for taps that leave a cube face, through the map's projection
//! (`take_exact_lanes`).
//!
//! Each operation is the scalar one lane by lane, in the same order, so a
//! lane's receiver is the scalar receiver bit for bit and its filter
//! computes exactly what a scalar lookup computes (a test checks it).

use glam::Vec3;
use umbra_raster::dispatch_lanes;
use umbra_raster::lanes::{
    LANES, Lanes, Mask, Select, Simd, SimdBase, SimdCvtTruncate, SimdFloat, SimdFrom, SimdMask,
    Vec3Batch, Vec3Lanes, flags, i32x8, is_finite, load, splat,
};

use crate::bias::ShadowBias;
use crate::filter::ShadowFilter;
use crate::fitting::MapProjection;
use crate::map::{
    ConvexReceiver, Occlusion, Receiver, ShadowMap, Step, TapPath, lit_fraction, pcf_decision,
    pcf_kernel, search_decision, settle,
};
use crate::plane_lanes::{
    Blockers, PlaneTaps, clamp_texel, indexable, read_in_windows, take_on_planes,
};
use crate::pyramid::NO_OWNER;
use crate::steps_lanes::{ReachLanes, cube_face_lanes};

/// The receivers of a batch: [`Receiver`]'s fields per lane, and which
/// lanes have one (a finite point that a ray from the light reaches).
struct ReceiverLanes<S: Simd> {
    pos: Vec3Lanes<S>,
    depth: Lanes<S>,
    texel: Lanes<S>,
    e1: Vec3Lanes<S>,
    e2: Vec3Lanes<S>,
    g1: Lanes<S>,
    g2: Lanes<S>,
    bias: Lanes<S>,
    valid: Mask<S>,
    /// Where the lanes' side of a convex receiver is exempt
    /// (docs/MODEL.md §8.8).
    exempt: Mask<S>,
    convex: Option<ConvexReceiver>,
}

impl<S: Simd> ReceiverLanes<S> {
    /// Per lane, the convex object whose texels its lookup may pass over
    /// (docs/MODEL.md §8.8), else [`NO_OWNER`].
    #[inline(always)]
    pub fn own(&self) -> [u32; LANES] {
        let exempt = flags(self.depth.simd, self.exempt);
        let id = self.convex.map_or(NO_OWNER, |c| c.id);
        let mut own = [NO_OWNER; LANES];
        for (own, exempt) in own.iter_mut().zip(exempt) {
            if exempt {
                *own = id;
            }
        }
        own
    }

    /// The receiver of lane `i`, if it has one.
    #[inline(always)]
    pub fn lanes(&self) -> [Option<Receiver>; LANES] {
        let valid = flags(self.depth.simd, self.valid);
        let own = self.own();
        let mut receivers = [None; LANES];
        for (i, receiver) in receivers.iter_mut().enumerate() {
            if !valid[i] {
                continue;
            }
            *receiver = Some(Receiver {
                pos: self.pos.lane(i),
                depth: self.depth[i],
                texel: self.texel[i],
                e1: self.e1.lane(i),
                e2: self.e2.lane(i),
                g1: self.g1[i],
                g2: self.g2[i],
                bias: self.bias[i],
                own: own[i],
            });
        }
        receivers
    }
}

impl ShadowMap {
    /// [`Self::visibility_on`] of each lane of a batch where `wanted`, 1
    /// elsewhere, bit for bit: on SIMD lanes at the best level of this CPU
    /// ([`dispatch_lanes!`]), else lane by lane.
    ///
    /// Not inlined into the caller's kernel: the lookup, with every
    /// filter, is compiled here once per SIMD level rather than into every
    /// shader for every light kind (which made the shading crate take a
    /// quarter of an hour to build), at the price of a call per light and
    /// batch.
    #[inline(never)]
    pub fn visibility_lanes(
        &self,
        pos_world: &Vec3Batch,
        normal_world: &Vec3Batch,
        wanted: [bool; LANES],
        receiver: Option<ConvexReceiver>,
    ) -> [f32; LANES] {
        dispatch_lanes!(
            simd => self.visibility_in(
                &Vec3Lanes::from_batch(simd, pos_world),
                &Vec3Lanes::from_batch(simd, normal_world),
                wanted,
                receiver,
            ),
            else => std::array::from_fn(|i| {
                if wanted[i] {
                    self.visibility_on(pos_world.lane(i), normal_world.lane(i), receiver)
                } else {
                    1.0
                }
            })
        )
    }

    /// [`Self::visibility_lanes`] at the SIMD level `S`: the receivers on
    /// lanes, then each wanted lane's filter.
    #[inline(always)]
    fn visibility_in<S: Simd>(
        &self,
        pos_world: &Vec3Lanes<S>,
        normal_world: &Vec3Lanes<S>,
        wanted: [bool; LANES],
        receiver: Option<ConvexReceiver>,
    ) -> [f32; LANES] {
        // The hard tap needs no tangent frame.
        let tangents = self.filter != ShadowFilter::Hard;
        let receivers = self.receiver_lanes(pos_world, normal_world, receiver, tangents);
        self.filtered_lanes(&receivers, wanted)
    }

    /// [`ShadowMap::filtered`] of each wanted lane with a receiver, 1
    /// elsewhere: each lane's steps as the scalar lookup takes them (the
    /// hard tap: one read per lane, [`Self::hard_lanes`]). The
    /// first step — the tangent planes, the reach of the taps and what the
    /// pyramid tells of them (`steps_lanes.rs`) — runs on SIMD lanes for
    /// the whole batch, and where it settles every lane (as it does for
    /// most batches: lit, or in umbra) the visibility is known without
    /// looking at a lane on its own. Otherwise the lanes that must take
    /// taps do: the PCSS blocker mean and penumbra lane by lane through
    /// the scalar functions, and the taps of every lane on a tangent
    /// plane on SIMD lanes together.
    #[inline(always)]
    fn filtered_lanes<S: Simd>(
        &self,
        lanes: &ReceiverLanes<S>,
        wanted: [bool; LANES],
    ) -> [f32; LANES] {
        let simd = lanes.depth.simd;
        let active = load(simd, wanted.map(f32::from)).simd_gt(0.0) & lanes.valid;
        if active.to_bitmask() == 0 {
            return [1.0; LANES];
        }
        // Per lane, the half width of the first test and, for PCF, its
        // kernel.
        let (half, kernel, search_texels) = match self.filter {
            // One tap per lane, all on lanes: no plane, no pyramid. Lanes
            // not wanted or without a receiver are lit: a select on lanes
            // rather than a loop over two arrays of flags.
            ShadowFilter::Hard => {
                return active
                    .select(self.hard_lanes(lanes), splat(simd, 1.0))
                    .into();
            }
            ShadowFilter::Pcf { kernel: k } => {
                let kernel = pcf_kernel(0.5 * k as f32, k.max(1));
                (splat(simd, kernel.0), kernel, splat(simd, 0.0))
            }
            ShadowFilter::Pcss { radius, .. } => {
                let (half, texels) = self.pcss_search_lanes(lanes.depth, lanes.texel, radius);
                (half, (0.0, 1), texels)
            }
        };
        let own = lanes.own();
        let planes = self.texel_planes_lanes(&lanes.pos, &lanes.e1, &lanes.e2, lanes.texel);
        let reach = ReachLanes {
            depth: lanes.depth,
            g1: lanes.g1,
            g2: lanes.g2,
            bias: lanes.bias,
            own,
        };
        let first = self.occlusion_masks(&planes, &reach, half, active);
        // Settled by the first step: lit where no tap can be occluded; in
        // umbra where every tap is (for PCSS, where the filter cannot
        // reach past the search).
        let umbra = match self.filter {
            ShadowFilter::Pcss { radius, .. } => {
                first.all
                    & self.pcss_filter_within_search_lanes(search_texels, lanes.texel, radius, half)
            }
            _ => first.all,
        };
        // (`all` holds only for active lanes, and never with `none`.)
        let taps = active & !first.none & !umbra;
        if taps.to_bitmask() == 0 {
            return umbra.select(splat(simd, 0.0), splat(simd, 1.0)).into();
        }

        let receivers = lanes.lanes();
        let half: [f32; LANES] = half.into();
        let (taps, umbra) = (flags(simd, taps), flags(simd, umbra));
        let covered = flags(simd, first.covered);
        let mut paths = [TapPath::Exact; LANES];
        let mut steps = [Step::Done(1.0); LANES];
        for l in 0..LANES {
            if umbra[l] {
                steps[l] = Step::Done(0.0);
            }
            if !taps[l] {
                continue;
            }
            paths[l] = TapPath::Plane(self.plane_of(&planes, l));
            steps[l] = match self.filter {
                ShadowFilter::Pcss { taps, .. } => {
                    search_decision((Occlusion::Some, covered[l]), half[l], taps, false)
                }
                _ => pcf_decision((Occlusion::Some, covered[l]), kernel.0, kernel.1),
            };
        }
        let (mut count, sum) = self.take_lanes(simd, &receivers, &paths, &steps);
        if let ShadowFilter::Pcss { radius, taps } = self.filter {
            let mut filter = [false; LANES];
            let mut half = [0.0f32; LANES];
            let mut kernels = [(0.0f32, 1u32); LANES];
            for (l, receiver) in receivers.iter().enumerate() {
                let (Step::Taps { .. }, Some(r)) = (steps[l], receiver) else {
                    continue;
                };
                match self.pcss_kernel(r.depth, r.texel, radius, taps, count[l], sum[l]) {
                    None => steps[l] = Step::Done(1.0),
                    Some(k) => {
                        (kernels[l], half[l], filter[l]) = (k, k.0, true);
                    }
                }
            }
            let second = self.occlusion_lanes(&planes, &reach, half, filter);
            for l in 0..LANES {
                if filter[l] {
                    steps[l] = pcf_decision(second[l], kernels[l].0, kernels[l].1);
                }
            }
            (count, _) = self.take_lanes(simd, &receivers, &paths, &steps);
        }
        self.settled(&steps, &count)
    }

    /// Each lane's visibility once its `steps` are done or their taps
    /// counted (`count` occluded).
    #[inline(always)]
    fn settled(&self, steps: &[Step; LANES], count: &[u32; LANES]) -> [f32; LANES] {
        let mut visibility = [1.0; LANES];
        for ((v, step), count) in visibility.iter_mut().zip(steps).zip(count) {
            *v = settle(match *step {
                Step::Done(v) => v,
                Step::Taps { taps, .. } => lit_fraction(*count, taps),
            });
        }
        visibility
    }

    /// [`ShadowMap::take`] for each lane whose step is to take taps: on
    /// each lane's tangent plane where it covers the taps, else through
    /// the map's projection (a cube map's taps that leave the receiver's
    /// face), both on SIMD lanes. Zero for the other lanes.
    #[inline(always)]
    fn take_lanes<S: Simd>(
        &self,
        simd: S,
        receivers: &[Option<Receiver>; LANES],
        paths: &[TapPath; LANES],
        steps: &[Step; LANES],
    ) -> ([u32; LANES], [f32; LANES]) {
        let (mut count, mut sum) = ([0u32; LANES], [0.0f32; LANES]);
        let mut jobs = [None; LANES];
        let mut exact = [None; LANES];
        let on_lanes = indexable(self.texels.stored().len());
        let (mut any, mut any_exact) = (false, false);
        for (l, receiver) in receivers.iter().enumerate() {
            let (
                Step::Taps {
                    half,
                    taps,
                    covered,
                },
                Some(r),
            ) = (steps[l], receiver)
            else {
                continue;
            };
            match paths[l] {
                // A map too large for i32 indices (none the settings
                // allow) steps the plane one lane at a time, as the
                // scalar lookup does.
                TapPath::Plane(_) if covered && !on_lanes => {
                    (count[l], sum[l]) = self.take(r, &paths[l], half, taps);
                }
                TapPath::Plane(plane) if covered => {
                    jobs[l] = Some(PlaneTaps {
                        plane,
                        depth: r.depth,
                        g1: r.g1,
                        g2: r.g2,
                        bias: r.bias,
                        half,
                        taps,
                    });
                    any = true;
                }
                _ => {
                    exact[l] = Some((*r, half, taps));
                    any_exact = true;
                }
            }
        }
        if any_exact {
            let (lane_count, lane_sum) = self.take_exact_lanes(simd, &exact);
            for (l, job) in exact.iter().enumerate() {
                if job.is_some() {
                    (count[l], sum[l]) = (lane_count[l], lane_sum[l]);
                }
            }
        }
        if any {
            let cube = matches!(self.projection, MapProjection::Cube { .. });
            let (lane_count, lane_sum) =
                take_on_planes(simd, self.texels.stored(), self.size, cube, &jobs);
            for (l, job) in jobs.iter().enumerate() {
                if job.is_some() {
                    (count[l], sum[l]) = (lane_count[l], lane_sum[l]);
                }
            }
        }
        (count, sum)
    }

    /// The one-tap (hard) visibility per lane, 1 lit or 0 in shadow: the
    /// scalar one-tap PCF at the receiver. Its one tap lies at offset +0,
    /// so the scalar loop's `pos + (0 · e1 + 0 · e2) · texel` and `depth +
    /// 0 · g1 + 0 · g2` are the receiver's own point and distance exactly
    /// (the tangents, slopes and texel size of a lane with a receiver are
    /// finite), and no tangent frame is needed. Lanes without a receiver
    /// hold garbage.
    #[inline(always)]
    fn hard_lanes<S: Simd>(&self, r: &ReceiverLanes<S>) -> Lanes<S> {
        let simd = r.depth.simd;
        let (stored, found) = self.sample_lanes(&r.pos);
        let occluded = found & (r.depth - r.bias).simd_gt(stored);
        occluded.select(splat(simd, 0.0), splat(simd, 1.0))
    }

    /// The exact path of [`ShadowMap::take`] (each tap through the map's
    /// projection and, for a cube map, its own face: `ShadowMap::blocker`)
    /// for the lanes with a job `(receiver, half, taps)`, `taps`² taps over
    /// ±`half` texels (normalized as [`Step::Taps`] has them), every
    /// operation the scalar one lane by lane.
    #[inline(always)]
    fn take_exact_lanes<S: Simd>(
        &self,
        simd: S,
        jobs: &[Option<(Receiver, f32, u32)>; LANES],
    ) -> ([u32; LANES], [f32; LANES]) {
        // pos, e1, e2 (xyz each), texel, depth, g1, g2, bias, half.
        let mut fields = [[0.0f32; LANES]; 15];
        let mut taps_f = [1.0f32; LANES];
        let mut most_taps = 0;
        for (l, job) in jobs.iter().enumerate() {
            let Some((r, half, taps)) = job else { continue };
            let values = [
                r.pos.x, r.pos.y, r.pos.z, r.e1.x, r.e1.y, r.e1.z, r.e2.x, r.e2.y, r.e2.z, r.texel,
                r.depth, r.g1, r.g2, r.bias, *half,
            ];
            for (field, value) in fields.iter_mut().zip(values) {
                field[l] = value;
            }
            taps_f[l] = *taps as f32;
            most_taps = most_taps.max(*taps);
        }
        let mut busy = [0.0f32; LANES];
        for (busy, job) in busy.iter_mut().zip(jobs) {
            *busy = if job.is_some() { 1.0 } else { 0.0 };
        }
        let busy = load(simd, busy).simd_gt(0.0);
        let mut lanes = [splat(simd, 0.0); 15];
        for (lane, field) in lanes.iter_mut().zip(fields) {
            *lane = load(simd, field);
        }
        let [
            px,
            py,
            pz,
            e1x,
            e1y,
            e1z,
            e2x,
            e2y,
            e2z,
            texel,
            depth,
            g1,
            g2,
            bias,
            half,
        ] = lanes;
        let taps = load(simd, taps_f);
        let step = half * 2.0 / taps;
        let neg_half = -half;
        let mut blockers = Blockers::new(simd);
        for j in 0..most_taps {
            let o2 = neg_half + splat(simd, j as f32 + 0.5) * step;
            let row_on = busy & splat(simd, j as f32).simd_lt(taps);
            for i in 0..most_taps {
                let o1 = neg_half + splat(simd, i as f32 + 0.5) * step;
                let on = row_on & splat(simd, i as f32).simd_lt(taps);
                let tap = Vec3Lanes {
                    x: px + (o1 * e1x + o2 * e2x) * texel,
                    y: py + (o1 * e1y + o2 * e2y) * texel,
                    z: pz + (o1 * e1z + o2 * e2z) * texel,
                };
                let expected = depth + o1 * g1 + o2 * g2;
                let (stored, found) = self.sample_lanes(&tap);
                blockers.add(on & found & (expected - bias).simd_gt(stored), stored);
            }
        }
        blockers.counts_and_sums()
    }

    /// [`ShadowMap::sample`] per lane: the stored distance of the texel
    /// that sees each point, and whether one does.
    #[inline(always)]
    fn sample_lanes<S: Simd>(&self, pos: &Vec3Lanes<S>) -> (Lanes<S>, Mask<S>) {
        let simd = pos.x.simd;
        // By reference: a cube map's six matrices are not copied per call.
        match &self.projection {
            MapProjection::Ortho {
                view_projection, ..
            }
            | MapProjection::Perspective {
                view_projection, ..
            } => {
                let clip = project(view_projection, pos);
                self.sample_face_lanes(clip, i32x8::splat(simd, 0), false)
            }
            MapProjection::Cube {
                faces, position, ..
            } => {
                let face = cube_face_lanes(pos, *position);
                // Each lane has one face; neighbouring points mostly share
                // it, so only the faces some lane has are projected.
                let mut clip = [splat(simd, 0.0); 3];
                for (k, matrix) in faces.iter().enumerate() {
                    let here = face.simd_eq(k as i32);
                    if here.to_bitmask() == 0 {
                        continue;
                    }
                    let face_clip = project(matrix, pos);
                    clip = [
                        here.select(face_clip[0], clip[0]),
                        here.select(face_clip[1], clip[1]),
                        here.select(face_clip[2], clip[2]),
                    ];
                }
                self.sample_face_lanes(clip, face, true)
            }
        }
    }

    /// [`ShadowMap::sample_face`] per lane, from the clip coordinates
    /// `[x, y, w]` on `face`.
    #[inline(always)]
    fn sample_face_lanes<S: Simd>(
        &self,
        [x, y, w]: [Lanes<S>; 3],
        face: i32x8<S>,
        clamp: bool,
    ) -> (Lanes<S>, Mask<S>) {
        let simd = x.simd;
        let size = self.size as f32;
        // Behind the light (or NaN): no texel sees it.
        let in_front = w.simd_gt(0.0);
        let fx = (x / w * 0.5 + 0.5) * size;
        let fy = (0.5 - y / w * 0.5) * size;
        let (fx, fy, inside) = if clamp {
            (
                clamp_texel(fx, size),
                clamp_texel(fy, size),
                simd.splat_mask32x8(true),
            )
        } else {
            let inside = fx.simd_ge(0.0) & fx.simd_lt(size) & fy.simd_ge(0.0) & fy.simd_lt(size);
            (fx, fy, inside)
        };
        let found = in_front & inside;
        // Truncation of values in [0, size): `as u32` of the scalar code.
        let column = i32x8::truncate_from(fx.max(0.0));
        let row = i32x8::truncate_from(fy.max(0.0));
        let stored = if indexable(self.texels.stored().len()) {
            // `FaceTexels::get` on lanes: the texel's offset in its face's
            // window, +∞ outside the window (a negative offset is outside,
            // as the scalar's wrapping one is) or past the stored texels.
            let window = self.window_lanes(simd, face, clamp);
            read_in_windows(self.texels.stored(), &window, column, row, found)
        } else {
            let (column, row, face): ([i32; LANES], [i32; LANES], [i32; LANES]) =
                (column.into(), row.into(), face.into());
            let found_lanes = found.to_bitmask();
            let mut stored = [f32::INFINITY; LANES];
            for (l, stored) in stored.iter_mut().enumerate() {
                if found_lanes & (1 << l) != 0 {
                    *stored = self
                        .texels
                        .get(face[l] as usize, column[l] as u32, row[l] as u32);
                }
            }
            stored
        };
        (load(simd, stored), found)
    }

    /// The window of each lane's face (of a cube map where `cube`, else of
    /// the one face) as i32 lanes: start, first column and row, width and
    /// height. Only for maps whose indices fit an i32 ([`indexable`]).
    #[inline(always)]
    fn window_lanes<S: Simd>(&self, simd: S, face: i32x8<S>, cube: bool) -> [i32x8<S>; 5] {
        // No closures here: their vector operations would be calls.
        if !cube {
            let [start, x0, y0, width, height] = self.texels.window(0).lane_fields();
            return [
                i32x8::splat(simd, start),
                i32x8::splat(simd, x0),
                i32x8::splat(simd, y0),
                i32x8::splat(simd, width),
                i32x8::splat(simd, height),
            ];
        }
        let face: [i32; LANES] = face.into();
        // Neighbouring points mostly share a face: then one window for all.
        if face.iter().all(|&f| f == face[0]) {
            let [start, x0, y0, width, height] = self.texels.window(face[0] as usize).lane_fields();
            return [
                i32x8::splat(simd, start),
                i32x8::splat(simd, x0),
                i32x8::splat(simd, y0),
                i32x8::splat(simd, width),
                i32x8::splat(simd, height),
            ];
        }
        let mut lanes = [[0i32; LANES]; 5];
        for (l, &face) in face.iter().enumerate() {
            let w = self.texels.window(face as usize).lane_fields();
            for (lane, value) in lanes.iter_mut().zip(w) {
                lane[l] = value;
            }
        }
        let [start, x0, y0, width, height] = lanes;
        [
            i32x8::simd_from(simd, start),
            i32x8::simd_from(simd, x0),
            i32x8::simd_from(simd, y0),
            i32x8::simd_from(simd, width),
            i32x8::simd_from(simd, height),
        ]
    }

    /// [`ShadowMap::receiver`] per lane; without `tangents` (a hard
    /// lookup, whose one tap needs none) the tangent frame and the slopes
    /// are left zero.
    #[inline(always)]
    fn receiver_lanes<S: Simd>(
        &self,
        pos_world: &Vec3Lanes<S>,
        normal_world: &Vec3Lanes<S>,
        convex: Option<ConvexReceiver>,
        tangents: bool,
    ) -> ReceiverLanes<S> {
        let simd = pos_world.x.simd;
        let finite_point = is_finite(pos_world.x) & is_finite(pos_world.y) & is_finite(pos_world.z);
        let (w, depth, reached) = self.ray_lanes(pos_world);
        // normalize_or_zero.
        let rcp = splat(simd, 1.0) / normal_world.dot(normal_world).sqrt();
        let scalable = is_finite(rcp) & rcp.simd_gt(0.0);
        let n = Vec3Lanes::select(
            scalable,
            &normal_world.scale(rcp),
            &Vec3Lanes::splat(simd, Vec3::ZERO),
        );
        let unusable = (n.x.simd_eq(0.0) & n.y.simd_eq(0.0) & n.z.simd_eq(0.0))
            | !(is_finite(n.x) & is_finite(n.y) & is_finite(n.z));
        let n = Vec3Lanes::select(unusable, &w.neg(), &n);
        // The side §8.8 exempts: the front, facing the light, or either
        // side of a flat object.
        let exempt = match convex {
            Some(c) if c.two_sided => !unusable,
            Some(_) => !unusable & n.dot(&w).simd_lt(0.0),
            None => simd.splat_mask32x8(false),
        };
        // Light from behind: judge the side that faces the light.
        let n = Vec3Lanes::select(n.dot(&w).simd_gt(0.0), &n.neg(), &n);
        let cos = (-n.dot(&w)).max(1e-6).min(1.0);
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let tan = (sin / cos).min(ShadowBias::MAX_SLOPE);
        let texel = self.texel_lanes(depth);
        let offset = texel * self.bias.normal_offset_texels * sin;
        let pos = Vec3Lanes {
            x: pos_world.x + n.x * offset,
            y: pos_world.y + n.y * offset,
            z: pos_world.z + n.z * offset,
        };
        let (w, depth, reached_offset) = self.ray_lanes(&pos);
        let texel = self.texel_lanes(depth);
        let zero = Vec3Lanes::splat(simd, Vec3::ZERO);
        let (e1, e2) = match self.projection {
            _ if !tangents => (zero, zero),
            MapProjection::Ortho { right, up, .. } => {
                (Vec3Lanes::splat(simd, right), Vec3Lanes::splat(simd, up))
            }
            _ => orthonormal_pair(&w),
        };
        let (g1, g2) = if tangents {
            let n_dot_w = n.dot(&w).min(-1e-6);
            (
                slope(&n, &e1, n_dot_w, texel),
                slope(&n, &e2, n_dot_w, texel),
            )
        } else {
            (zero.x, zero.x)
        };
        let bias = texel * (tan * self.bias.slope_texels + self.bias.depth_texels);
        ReceiverLanes {
            g1,
            g2,
            pos,
            depth,
            texel,
            e1,
            e2,
            bias,
            valid: finite_point & reached & reached_offset,
            exempt,
            convex,
        }
    }

    /// [`ShadowMap::ray`] per lane: the direction light travels, the
    /// stored-distance measure, and whether the ray is defined.
    #[inline(always)]
    fn ray_lanes<S: Simd>(&self, pos: &Vec3Lanes<S>) -> (Vec3Lanes<S>, Lanes<S>, Mask<S>) {
        let simd = pos.x.simd;
        match self.projection {
            MapProjection::Ortho { direction, .. } => (
                Vec3Lanes::splat(simd, direction),
                pos.dot_splat(direction),
                simd.splat_mask32x8(true),
            ),
            MapProjection::Perspective { position, .. } | MapProjection::Cube { position, .. } => {
                let v = pos.offset_from(position);
                let d = v.dot(&v).sqrt();
                let defined = d.simd_gt(1e-12) & is_finite(d);
                let divisor = defined.select(d, splat(simd, 1.0));
                (v.divide(divisor), d, defined)
            }
        }
    }

    /// [`ShadowMap::texel_world`] per lane.
    #[inline(always)]
    fn texel_lanes<S: Simd>(&self, depth: Lanes<S>) -> Lanes<S> {
        let size = self.size as f32;
        match self.projection {
            MapProjection::Ortho { texel_world, .. } => splat(depth.simd, texel_world),
            MapProjection::Perspective { tan_half_fov, .. } => depth * (2.0 * tan_half_fov) / size,
            MapProjection::Cube { .. } => depth * 2.0 / size,
        }
    }
}

/// `view_projection · (pos, 1)` per lane, as glam multiplies (columns
/// accumulated in order x, y, z, w): the clip `[x, y, w]`.
#[inline(always)]
fn project<S: Simd>(view_projection: &glam::Mat4, pos: &Vec3Lanes<S>) -> [Lanes<S>; 3] {
    [
        clip_row(view_projection, 0, pos),
        clip_row(view_projection, 1, pos),
        clip_row(view_projection, 3, pos),
    ]
}

/// Row `c` of `view_projection · (pos, 1)` per lane.
#[inline(always)]
fn clip_row<S: Simd>(view_projection: &glam::Mat4, c: usize, pos: &Vec3Lanes<S>) -> Lanes<S> {
    pos.x * view_projection.x_axis[c]
        + pos.y * view_projection.y_axis[c]
        + pos.z * view_projection.z_axis[c]
        + view_projection.w_axis[c]
}

/// The slope of the receiver's tangent plane along `e`, in depth per
/// texel: `clamp(−(n · e) / (n · w), ±MAX_SLOPE) · texel`.
#[inline(always)]
fn slope<S: Simd>(
    n: &Vec3Lanes<S>,
    e: &Vec3Lanes<S>,
    n_dot_w: Lanes<S>,
    texel: Lanes<S>,
) -> Lanes<S> {
    ((-n.dot(e)) / n_dot_w)
        .max(-ShadowBias::MAX_SLOPE)
        .min(ShadowBias::MAX_SLOPE)
        * texel
}

/// `glam`'s `Vec3::any_orthonormal_pair` per lane (Duff et al., "Building
/// an Orthonormal Basis, Revisited"), operation for operation.
#[inline(always)]
fn orthonormal_pair<S: Simd>(w: &Vec3Lanes<S>) -> (Vec3Lanes<S>, Vec3Lanes<S>) {
    let simd = w.x.simd;
    let sign = splat(simd, 1.0).copysign(w.z);
    let a = splat(simd, -1.0) / (sign + w.z);
    let b = w.x * w.y * a;
    (
        Vec3Lanes {
            x: sign * w.x * w.x * a + 1.0,
            y: sign * b,
            z: -sign * w.x,
        },
        Vec3Lanes {
            x: b,
            y: w.y * w.y * a + sign,
            z: -w.y,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::ShadowLight;
    use crate::maps::tests::every_kind_of_caster;
    use crate::maps::{ShadowLightEntry, ShadowMaps};
    use umbra_raster::Rasterizer;
    use umbra_scene::{
        Attenuation, Camera, DirectionalLight, LightShadows, PointLight, SpotCone, SpotLight,
    };

    /// The first step of every filtered lookup on lanes — the PCSS
    /// search's half width, whether its filter stays within it, and what
    /// the pyramid tells of the taps within ±half (lit, umbra, unknown,
    /// and whether the plane covers them) — is the scalar step's, lane by
    /// lane, for each light kind: on the floor (across the map's edges and
    /// cube faces) and on a sphere, exempt as convex receivers and not, at
    /// half widths from one texel to the widest filter, the same in every
    /// lane of a batch and mixed. The lookups' results cannot show all of
    /// it: a wrong early-out whose taps would agree changes nothing there.
    #[test]
    fn first_steps_on_lanes_are_the_scalar_steps() {
        // The box under the floor makes the floor a caster: points under
        // it are in umbra up to the map's edges, where the taps' square is
        // clamped (and a single-face map's umbra is not promised).
        let (world, floor, sphere) = every_kind_of_caster(8);
        let camera =
            Camera::perspective(Vec3::new(0.0, 3.0, 5.0), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
        let settings = LightShadows::new(true, 0.3)
            .unwrap()
            .with_filter(true, 9)
            .unwrap()
            .with_map_size(256)
            .unwrap();
        let lights = [
            ShadowLight::directional(
                &DirectionalLight::new(Vec3::new(0.5, -1.0, -0.3), Vec3::ONE).unwrap(),
            ),
            ShadowLight::spot(
                &SpotLight::new(
                    Vec3::new(0.5, 3.0, 0.5),
                    Vec3::new(-0.1, -1.0, -0.1),
                    Vec3::ONE,
                    Attenuation::NONE,
                    SpotCone::new(35.0, 2.0).unwrap(),
                )
                .unwrap(),
            ),
            ShadowLight::point(
                &PointLight::new(Vec3::new(0.3, 1.8, 0.2), Vec3::ONE, Attenuation::NONE).unwrap(),
            ),
        ];
        // The floor from edge to edge and just under it, and the sphere's
        // surface.
        let mut points = Vec::new();
        for i in 0..48 * 48 {
            let (x, z) = ((i % 48) as f32 / 47.0, (i / 48) as f32 / 47.0);
            let pos = Vec3::new(-4.0 + 8.0 * x, 0.0, -4.0 + 8.0 * z);
            points.push((pos, Vec3::Y, floor));
            points.push((pos - 0.1 * Vec3::Y, Vec3::Y, floor));
        }
        for i in 0..400 {
            let t = i as f32 * 2.399_963;
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / 400.0;
            let r = (1.0 - y * y).sqrt();
            let normal = Vec3::new(r * t.cos(), y, r * t.sin());
            points.push((Vec3::new(-0.8, 0.6, 0.3) + 0.6 * normal, normal, sphere));
        }
        let mut compared = [0usize; 3];
        for light in lights.map(|light| light.expect("a shadowable light")) {
            let entries = [ShadowLightEntry {
                entity: None,
                light: ShadowLight { settings, ..light },
            }];
            let mut maps = ShadowMaps::default();
            maps.update(&world, &camera, 1.5, &entries, &mut Rasterizer::default());
            let map = maps.map(0).expect("the casters are in reach");
            for exempt in [false, true] {
                for half in [
                    [1.0; LANES],
                    [1.5; LANES],
                    [3.5; LANES],
                    [8.0; LANES],
                    [24.0; LANES],
                ]
                .into_iter()
                .chain([[1.0, 16.0, 2.5, 0.5, 7.0, 24.0, 3.5, 12.0]])
                {
                    for chunk in points.chunks(LANES) {
                        compare_batch(&maps, map, chunk, exempt, half, &mut compared);
                    }
                }
            }
        }
        // Each verdict is met, so that each is compared.
        assert!(compared.iter().all(|&n| n > 500), "{compared:?}");
    }

    /// [`first_steps_on_lanes_are_the_scalar_steps`] for one batch.
    fn compare_batch(
        maps: &ShadowMaps,
        map: &ShadowMap,
        chunk: &[(Vec3, Vec3, hecs::Entity)],
        exempt: bool,
        half: [f32; LANES],
        compared: &mut [usize; 3],
    ) {
        let lane = |l: usize| chunk[l.min(chunk.len() - 1)];
        let convex = exempt
            .then(|| maps.convex_receiver(lane(0).2, false))
            .flatten();
        let pos = Vec3Batch::from_vectors(std::array::from_fn(|l| lane(l).0));
        let normal = Vec3Batch::from_vectors(std::array::from_fn(|l| lane(l).1));
        let radius = 0.3;
        let (lanes, search, within) = dispatch_lanes!(
            simd => {
                let pos = Vec3Lanes::from_batch(simd, &pos);
                let normal = Vec3Lanes::from_batch(simd, &normal);
                let r = map.receiver_lanes(&pos, &normal, convex, true);
                let own = r.own();
                let planes = map.texel_planes_lanes(&r.pos, &r.e1, &r.e2, r.texel);
                let reach = ReachLanes { depth: r.depth, g1: r.g1, g2: r.g2, bias: r.bias, own };
                let steps = map
                    .occlusion_masks(&planes, &reach, load(simd, half), r.valid)
                    .per_lane(simd);
                let (search, texels) = map.pcss_search_lanes(r.depth, r.texel, radius);
                let within = map.pcss_filter_within_search_lanes(texels, r.texel, radius, search);
                let search: [f32; LANES] = search.into();
                (steps, search, flags(simd, within))
            },
            else => panic!("no SIMD level on this machine")
        );
        for l in 0..LANES {
            let (pos, normal, _) = lane(l);
            let Some(r) = map.receiver(pos, normal, convex) else {
                assert_eq!(lanes[l], (Occlusion::Some, false));
                continue;
            };
            let path = TapPath::Plane(map.texel_plane(&r));
            let scalar = map.occlusion(&r, &path, half[l]);
            assert_eq!(
                lanes[l], scalar,
                "lane {l} at {pos} ({normal}), ±{}",
                half[l]
            );
            let scalar_search = map.pcss_search_half(r.depth, r.texel, radius);
            assert_eq!(search[l].to_bits(), scalar_search.to_bits());
            let scalar_within = map.pcss_filter_within_search(r.depth, r.texel, radius, search[l]);
            assert_eq!(within[l], scalar_within);
            compared[match scalar.0 {
                Occlusion::None => 0,
                Occlusion::All => 1,
                Occlusion::Some => 2,
            }] += 1;
        }
    }
}
