//! The light kinds as the shaders hold them, and what each sends to a
//! point (docs/MODEL.md §4): direction towards the light, attenuation, spot cone.

use glam::Vec3;
use umbra_scene::{Attenuation, SpotCone};

/// Distance below which a point light or spot counts as sitting exactly at
/// the lit point, in world units.
///
/// There the direction towards the light, L, is undefined. Such a light adds
/// neither diffuse nor specular light: along the surface, the light lies in
/// the tangent plane, where `N · L → 0`, so "no light" is the continuous
/// choice (and it can never produce a NaN).
pub const MIN_LIGHT_DISTANCE: f32 = 1e-12;

/// A directional light: L = −L_g everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Directional {
    pub to_light: Vec3,
    pub intensity: Vec3,
    pub shadow: Option<u32>,
}

/// A point light: L towards its position, attenuated with distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    pub pos_world: Vec3,
    pub intensity: Vec3,
    pub attenuation: Attenuation,
    pub shadow: Option<u32>,
}

/// A spot light: a point light limited to a cone around its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Spot {
    pub pos_world: Vec3,
    pub axis: Vec3,
    pub intensity: Vec3,
    pub attenuation: Attenuation,
    pub cos_cutoff: f32,
    pub exponent: f32,
    pub shadow: Option<u32>,
}

#[inline(always)]
pub(crate) fn directional_arriving(
    light: &Directional,
    f: &mut impl FnMut(Vec3, Vec3, Option<u32>),
) {
    f(light.to_light, light.intensity, light.shadow);
}

#[inline(always)]
pub(crate) fn point_arriving(
    light: &Point,
    pos_world: Vec3,
    f: &mut impl FnMut(Vec3, Vec3, Option<u32>),
) {
    if let Some((to_light, r)) = towards(pos_world, light.pos_world) {
        f(
            to_light,
            point_intensity(light.intensity, &light.attenuation, r),
            light.shadow,
        );
    }
}

#[inline(always)]
pub(crate) fn spot_arriving(
    light: &Spot,
    pos_world: Vec3,
    f: &mut impl FnMut(Vec3, Vec3, Option<u32>),
) {
    if let Some((to_light, r)) = towards(pos_world, light.pos_world) {
        // θ is the angle between the axis and the ray from the light to
        // the point, which is −L.
        let cos_theta = -light.axis.dot(to_light);
        let cone = spot_cone_factor(cos_theta, light.cos_cutoff, light.exponent);
        if cone > 0.0 {
            f(
                to_light,
                point_intensity(light.intensity, &light.attenuation, r) * cone,
                light.shadow,
            );
        }
    }
}

/// The intensity of a point light (or spot, before its cone) at distance
/// `r` (docs/MODEL.md §4): `I(r) = I_0 / (C_1 + C_2 · r)`.
#[inline(always)]
pub fn point_intensity(intensity: Vec3, attenuation: &Attenuation, r: f32) -> Vec3 {
    intensity * attenuation.factor(r)
}

/// The cone factor of a spot (docs/MODEL.md §4): `cos(θ)^c` when `θ ≤ α`, else 0,
/// where `cos_theta` is the cosine of the angle between the axis and the
/// ray from the light to the point.
///
/// The cosine is clamped into [0, 1] before the power, so a rounding error
/// above 1 or below 0 cannot give NaN or more than 1. Convention for c = 0:
/// `0^0 = 1`, so an exponent of 0 lights the whole cone evenly, up to and
/// including θ = α = 90°.
#[inline]
pub fn spot_factor(cone: &SpotCone, cos_theta: f32) -> f32 {
    spot_cone_factor(cos_theta, cone.cos_cutoff(), cone.exponent())
}

#[inline(always)]
fn spot_cone_factor(cos_theta: f32, cos_cutoff: f32, exponent: f32) -> f32 {
    // θ ≤ α ⇔ cos θ ≥ cos α; written so that a NaN is outside.
    if cos_theta >= cos_cutoff {
        clamp_cos(cos_theta).powf(exponent)
    } else {
        0.0
    }
}

/// A cosine clamped into [0, 1]; NaN becomes 0. Negative cosines count as 0
/// (docs/MODEL.md §6); values above 1 are rounding errors.
#[inline(always)]
pub(crate) fn clamp_cos(cos: f32) -> f32 {
    if cos > 0.0 { cos.min(1.0) } else { 0.0 }
}

/// The unit vector from `from` towards `to` and the distance, or `None`
/// when they are closer than [`MIN_LIGHT_DISTANCE`] (or the distance is not
/// finite).
#[inline(always)]
fn towards(from: Vec3, to: Vec3) -> Option<(Vec3, f32)> {
    let offset = to - from;
    let r = offset.length();
    (r >= MIN_LIGHT_DISTANCE && r.is_finite()).then(|| (offset / r, r))
}

/// An intensity made safe for lighting: finite and non-negative per channel.
pub(crate) fn intensity(value: Vec3) -> Vec3 {
    Vec3::from_array(
        value
            .to_array()
            .map(|c| if c.is_finite() { c.max(0.0) } else { 0.0 }),
    )
}
