//! Which lights can change an object's pixels: the threshold below which a
//! light's contribution cannot move an 8-bit output value, and the bounds
//! of what a light sends to a bounding sphere (docs/MODEL.md §4, §6).

use glam::Vec3;

use crate::lights::{Point, Spot};
use crate::terms::MaterialTerms;

/// The total linear light that may be left out of any pixel, however
/// dark: a sum of skipped contributions below it changes no 8-bit output
/// value by more than one level ([`skip_budget`] at a floor of 0; a
/// draw whose pixels cannot be that dark gets more).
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

/// The total linear light that may be left out of a pixel whose every
/// channel is at least `floor` without any encoding moving its 8-bit
/// output by more than one level: [`SKIP_BUDGET`] at `floor` = 0.
///
/// The value computed without the skipped light is at least `floor` (a
/// draw's ambient term, which every shading mode adds and every lit
/// point keeps). Both encodings are concave there, so the output moves by
/// at most `ΔC · 255 · slope(floor)`: sRGB's slope is 12.92 on its linear
/// segment and `(1.055 / 2.4) · C^(1/2.4 − 1)` above it (falling with
/// C); linear's is 1; the steeper one counts. A dark material keeps the
/// worst case; a brighter ambient floor buys a larger budget (at
/// `floor` = 0.05 about 5× [`SKIP_BUDGET`]).
pub fn skip_budget(floor: f32) -> f32 {
    let srgb = if floor > 0.003_130_8 && floor.is_finite() {
        1.055 / 2.4 * floor.powf(1.0 / 2.4 - 1.0)
    } else {
        12.92
    };
    0.5 / (255.0 * srgb.max(1.0))
}

/// Which of a list's lights to skip under `budget`: the greedy split.
/// Lights are taken in order of their bound, smallest first (ties by
/// position), and skipped while the sum of the skipped bounds stays below
/// `budget`; the first that does not fit, and all larger, are kept. A
/// NaN or infinite bound is never skipped. Sets `skip[i]` for each
/// position `i` of `bounds` and returns the sum of the skipped bounds;
/// `order` is scratch.
pub(crate) fn skip_smallest(
    bounds: &[f32],
    budget: f32,
    order: &mut Vec<(f32, u32)>,
    skip: &mut Vec<bool>,
) -> f32 {
    skip.clear();
    skip.resize(bounds.len(), false);
    order.clear();
    order.extend(
        bounds
            .iter()
            .enumerate()
            .filter(|(_, b)| b.is_finite())
            .map(|(i, &b)| (b, i as u32)),
    );
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut skipped = 0.0f32;
    for &(bound, i) in order.iter() {
        let total = skipped + bound.max(0.0);
        // Bounds are finite here; a NaN budget skips nothing.
        if total >= budget || budget.is_nan() {
            break;
        }
        skipped = total;
        skip[i as usize] = true;
    }
    skipped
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
        assert_eq!(skip_budget(0.0), SKIP_BUDGET);
        assert_eq!(skip_budget(f32::NAN), SKIP_BUDGET);
        assert!(
            skip_budget(0.05) > 5.0 * SKIP_BUDGET,
            "{}",
            skip_budget(0.05)
        );
    }

    /// The exact sRGB curve (IEC 61966-2-1), in f64.
    fn srgb(c: f64) -> f64 {
        let c = c.clamp(0.0, 1.0);
        if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    }

    /// Above each floor, leaving out the floor's budget moves neither
    /// encoding by more than half a level before rounding, at every value
    /// from the floor up (checked on a fine grid up to past 1).
    #[test]
    fn leaving_out_the_budget_moves_no_output_by_half_a_level() {
        for floor in [0.0f32, 0.001, 0.003_130_8, 0.004, 0.01, 0.05, 0.2, 0.5, 0.9] {
            let budget = f64::from(skip_budget(floor));
            let mut worst = 0.0f64;
            for k in 0..=20_000 {
                let c = f64::from(floor) + f64::from(k) * (1.1 / 20_000.0);
                worst = worst.max(255.0 * (srgb(c + budget) - srgb(c)));
                worst = worst.max(255.0 * (c + budget).min(1.0) - 255.0 * c.min(1.0));
            }
            // The budget is an f32: up to its rounding (3e-8 relative).
            assert!(worst <= 0.5 + 1e-6, "floor {floor}: {worst} levels");
            // And the budget is not wasted: at the floor itself the
            // steeper encoding moves by nearly half a level.
            assert!(worst > 0.45, "floor {floor}: {worst} levels");
        }
    }

    #[test]
    fn the_smallest_bounds_are_skipped_while_their_sum_fits() {
        let (mut order, mut skip) = (Vec::new(), Vec::new());
        let bounds = [5e-5, 1e-4, 2e-5, 1e-3, f32::NAN, 0.0, 2e-5];
        let sum = skip_smallest(&bounds, 1.5e-4, &mut order, &mut skip);
        // 0, 2e-5, 2e-5, 5e-5 fit (9e-5); 1e-4 would make 1.9e-4.
        assert_eq!(skip, [true, false, true, false, false, true, true]);
        assert!((sum - 9e-5).abs() < 1e-9, "{sum}");
        // Nothing fits a zero budget; an infinite bound is kept.
        skip_smallest(&[0.0, f32::INFINITY], 0.0, &mut order, &mut skip);
        assert_eq!(skip, [false, false]);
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
