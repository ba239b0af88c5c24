//! One map's lookups for a batch of [`LANES`] points: the receivers — the
//! part of a lookup that is the same work for every filter (the ray to the
//! light, the normal offset, the tangent frame and the bias;
//! docs/MODEL.md §8) — on SIMD lanes, then each lane's filter.
//!
//! Each operation is the scalar one lane by lane, in the same order, so a
//! lane's receiver is the scalar receiver bit for bit and the filters that
//! follow (one lane at a time) see exactly what they would see in a scalar
//! lookup (a test checks it).

use glam::Vec3;
use umbra_raster::lanes::{
    LANES, Lanes, Mask, Select, Simd, SimdBase, SimdFloat, Vec3Lanes, flags, is_finite, splat,
};

use crate::bias::ShadowBias;
use crate::fitting::MapProjection;
use crate::map::{Receiver, ShadowMap};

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
}

impl<S: Simd> ReceiverLanes<S> {
    /// The receiver of lane `i`, if it has one.
    #[inline(always)]
    pub fn lanes(&self) -> [Option<Receiver>; LANES] {
        let valid = flags(self.depth.simd, self.valid);
        std::array::from_fn(|i| {
            valid[i].then(|| Receiver {
                pos: self.pos.lane(i),
                depth: self.depth[i],
                texel: self.texel[i],
                e1: self.e1.lane(i),
                e2: self.e2.lane(i),
                g1: self.g1[i],
                g2: self.g2[i],
                bias: self.bias[i],
            })
        })
    }
}

impl ShadowMap {
    /// [`Self::visibility`] of each lane of a batch where `wanted`, 1
    /// elsewhere: the receivers on SIMD lanes, then each wanted lane's
    /// filter. Bit for bit the scalar lookups.
    #[inline(always)]
    pub fn visibility_lanes<S: Simd>(
        &self,
        pos_world: &Vec3Lanes<S>,
        normal_world: &Vec3Lanes<S>,
        wanted: [bool; LANES],
    ) -> [f32; LANES] {
        let receivers = self.receiver_lanes(pos_world, normal_world).lanes();
        let mut visibility = [1.0; LANES];
        for ((v, receiver), wanted) in visibility.iter_mut().zip(&receivers).zip(wanted) {
            if let (true, Some(receiver)) = (wanted, receiver) {
                *v = self.filtered(receiver, false);
            }
        }
        visibility
    }

    /// [`ShadowMap::receiver`] per lane.
    #[inline(always)]
    fn receiver_lanes<S: Simd>(
        &self,
        pos_world: &Vec3Lanes<S>,
        normal_world: &Vec3Lanes<S>,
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
        let n = Vec3Lanes::select(unusable, &negated(&w), &n);
        // Light from behind: judge the side that faces the light.
        let n = Vec3Lanes::select(n.dot(&w).simd_gt(0.0), &negated(&n), &n);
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
        let (e1, e2) = match self.projection {
            MapProjection::Ortho { right, up, .. } => {
                (Vec3Lanes::splat(simd, right), Vec3Lanes::splat(simd, up))
            }
            _ => orthonormal_pair(&w),
        };
        let n_dot_w = n.dot(&w).min(-1e-6);
        let slope = |e: &Vec3Lanes<S>| {
            ((-n.dot(e)) / n_dot_w)
                .max(-ShadowBias::MAX_SLOPE)
                .min(ShadowBias::MAX_SLOPE)
                * texel
        };
        let bias = texel * (tan * self.bias.slope_texels + self.bias.depth_texels);
        ReceiverLanes {
            g1: slope(&e1),
            g2: slope(&e2),
            pos,
            depth,
            texel,
            e1,
            e2,
            bias,
            valid: finite_point & reached & reached_offset,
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
                let v = Vec3Lanes {
                    x: pos.x - position.x,
                    y: pos.y - position.y,
                    z: pos.z - position.z,
                };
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

/// `−v` per lane.
#[inline(always)]
fn negated<S: Simd>(v: &Vec3Lanes<S>) -> Vec3Lanes<S> {
    Vec3Lanes {
        x: -v.x,
        y: -v.y,
        z: -v.z,
    }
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
