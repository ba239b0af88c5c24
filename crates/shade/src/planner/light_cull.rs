//! Which lights can change an object's pixels: the threshold below which a
//! light's contribution cannot move an 8-bit output value, and the bounds
//! of what a light sends to a bounding sphere (docs/MODEL.md §4, §6).

use glam::Vec3;

use crate::lights::{Point, Spot};
use crate::terms::MaterialTerms;

/// The total linear light that may be left out of a pixel: a sum of
/// skipped contributions below it changes no 8-bit output value by more
/// than one level.
///
/// Derivation: the output is `round(255 · encode(clamp(C)))` (docs/MODEL.md §6
/// clamps when writing out). The clamp never increases a difference, and
/// the sRGB curve is steepest at 0, where it is the line `12.92 · C`
/// (the power segment's slope is below that everywhere), so a change ΔC
/// of the linear value moves the unrounded output by at most
/// `12.92 · 255 · ΔC ≈ 3295 · ΔC` levels (linear encoding: `255 · ΔC`).
/// With `ΔC < 0.5 / 3295 ≈ 1.52e-4` the unrounded value moves by less
/// than half a level, so the rounded byte moves by at most one.
pub const SKIP_BUDGET: f32 = 0.5 / (12.92 * 255.0);

/// The budget of one light: [`SKIP_BUDGET`] split evenly over the
/// frame's `light_count` non-ambient lights, so that even if every one of
/// them is skipped for a pixel, the sum stays within the budget.
pub fn light_budget(light_count: usize) -> f32 {
    SKIP_BUDGET / light_count.max(1) as f32
}

/// Whether a light whose contribution is bounded by `bound` must be
/// evaluated under `budget` (a NaN bound is evaluated: nothing is proved).
pub(crate) fn worth_evaluating(bound: f32, budget: f32) -> bool {
    bound >= budget || bound.is_nan()
}

/// A sphere around an object in world space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Its centre.
    pub center: Vec3,
    /// Its radius (≥ 0).
    pub radius: f32,
}

/// The most light of unit intensity a material reflects towards the eye,
/// per channel: `max(k_d · O_d) + max(k_s · O_s)` (docs/MODEL.md §6; both cosines
/// are at most 1).
pub fn reflectance_bound(material: &MaterialTerms) -> f32 {
    material.diffuse.max_element() + material.specular.max_element()
}

/// An upper bound of the diffuse plus specular light a point light sends
/// to any point of `sphere` (docs/MODEL.md §4, §6): `max(I_0) · K / (C_1 + C_2 ·
/// r_min)`, with r_min the distance from the light to the sphere (0
/// inside) and K the [`reflectance_bound`].
pub fn point_bound(light: &Point, sphere: &Sphere, reflectance: f32) -> f32 {
    let r_min = (light.pos_world.distance(sphere.center) - sphere.radius).max(0.0);
    light.intensity.max_element() * reflectance * light.attenuation.factor(r_min)
}

/// [`point_bound`] for a spot (its cone factor is at most 1), or 0 when its
/// cone misses `sphere` entirely: the angle between the axis and the
/// centre minus the sphere's angular radius exceeds the cut-off α
/// (docs/MODEL.md §4: no light outside the cone).
pub fn spot_bound(light: &Spot, sphere: &Sphere, reflectance: f32) -> f32 {
    if cone_misses(light, sphere) {
        return 0.0;
    }
    let r_min = (light.pos_world.distance(sphere.center) - sphere.radius).max(0.0);
    light.intensity.max_element() * reflectance * light.attenuation.factor(r_min)
}

/// Margin on angles, in radians: `acos` and `asin` in `f32` are good to
/// about 1e-6; a cone that misses by less is kept.
const ANGLE_MARGIN_RAD: f32 = 1e-3;

/// Whether no point of `sphere` lies inside the spot's cone.
fn cone_misses(light: &Spot, sphere: &Sphere) -> bool {
    let offset = sphere.center - light.pos_world;
    let distance = offset.length();
    if distance <= sphere.radius || !distance.is_finite() {
        return false;
    }
    let cutoff = light.cos_cutoff.clamp(-1.0, 1.0).acos();
    let to_center = (light.axis.dot(offset) / distance).clamp(-1.0, 1.0).acos();
    let angular_radius = (sphere.radius / distance).clamp(0.0, 1.0).asin();
    to_center - angular_radius > cutoff + ANGLE_MARGIN_RAD
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::Attenuation;

    fn point(pos: Vec3, c2: f32) -> Point {
        Point {
            pos_world: pos,
            intensity: Vec3::ONE,
            attenuation: Attenuation::new(1.0, c2).unwrap(),
            shadow: None,
        }
    }

    fn spot(cutoff_deg: f32) -> Spot {
        Spot {
            pos_world: Vec3::ZERO,
            axis: Vec3::NEG_Y,
            intensity: Vec3::ONE,
            attenuation: Attenuation::NONE,
            cos_cutoff: cutoff_deg.to_radians().cos(),
            exponent: 1.0,
            shadow: None,
        }
    }

    #[test]
    fn the_budget_is_half_a_level_at_the_steepest_srgb_slope() {
        assert!((SKIP_BUDGET - 1.5177e-4).abs() < 1e-7, "{SKIP_BUDGET}");
        assert_eq!(light_budget(0), SKIP_BUDGET);
        assert_eq!(light_budget(4), SKIP_BUDGET / 4.0);
    }

    #[test]
    fn bounds_follow_the_distance_to_the_sphere() {
        let sphere = Sphere {
            center: Vec3::new(10.0, 0.0, 0.0),
            radius: 2.0,
        };
        // r_min = 8: 1 / (1 + 1 · 8) · K.
        let bound = point_bound(&point(Vec3::ZERO, 1.0), &sphere, 0.9);
        assert!((bound - 0.1).abs() < 1e-6, "{bound}");
        // Inside the sphere: r_min = 0.
        let inside = point_bound(&point(Vec3::new(9.0, 0.0, 0.0), 1.0), &sphere, 0.9);
        assert!((inside - 0.9).abs() < 1e-6, "{inside}");
    }

    #[test]
    fn a_cone_that_misses_the_sphere_sends_nothing() {
        // (cut-off, sphere centre, radius, misses)
        let cases = [
            (30.0, Vec3::new(0.0, -5.0, 0.0), 1.0, false), // on the axis
            (30.0, Vec3::new(5.0, 0.0, 0.0), 1.0, true),   // 90° off, small
            (30.0, Vec3::new(5.0, 0.0, 0.0), 4.8, false),  // 90° off, large
            (30.0, Vec3::new(0.0, 5.0, 0.0), 1.0, true),   // behind
            (30.0, Vec3::new(0.0, 0.5, 0.0), 1.0, false),  // light inside
            (100.0, Vec3::new(5.0, 0.0, 0.0), 0.1, false), // wide cone
        ];
        for (cutoff, center, radius, misses) in cases {
            let sphere = Sphere { center, radius };
            let bound = spot_bound(&spot(cutoff), &sphere, 1.0);
            assert_eq!(bound == 0.0, misses, "{cutoff}° {center} {radius}");
        }
    }
}
