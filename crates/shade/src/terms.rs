//! The terms of the illumination of one surface point (docs/MODEL.md §6), in world
//! space: a material's factors, each term's function, and their sum.
//!
//! ```text
//! C     = C_a + Σ_i C_d,i + Σ_i C_s,i
//! C_a   = k_a · I_a · O_d
//! C_d,i = k_d · I_e,i · O_d · cos(L_i, N)
//! C_s,i = k_s · I_e,i · O_s · cos(R_i, A)^O_e,   R_i = 2 (N · L_i) N − L_i
//! ```
//!
//! Everything here is in world coordinates: the perspective projection
//! distorts distances and angles, so attenuation and the cosines would be
//! wrong in screen or clip space (docs/MODEL.md §1).
//!
//! Hard cases, all finite by construction:
//! - a zero normal (a degenerate triangle, a flattened mesh) has `N · L = 0`
//!   for every light: ambient light only;
//! - cosines are clamped into [0, 1] before any power, so a shininess of
//!   10 000 with a cosine a rounding error above 1 gives 1, not infinity;
//! - `x^0 = 1` for every x, including 0: a shininess of 0 gives a constant
//!   highlight `k_s · I_e · O_s` wherever the light reaches the front side;
//! - a light at the point itself sends nothing (see
//!   [`MIN_LIGHT_DISTANCE`](crate::MIN_LIGHT_DISTANCE)).

use glam::{Vec3, Vec4};
use umbra_scene::{Camera, Material, Projection};
use umbra_shadow::ShadowsOn;

use crate::lights::{LightList, LightSet, clamp_cos};

/// A point of a surface, in world space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The point's position.
    pub pos_world: Vec3,
    /// N: the unit surface normal, or zero where there is none.
    pub normal_world: Vec3,
}

/// Where the viewer is, for the vector A of docs/MODEL.md §6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Eye {
    /// A viewer at a point (a perspective camera): A = (eye − P) / |eye − P|.
    At(Vec3),
    /// A viewer infinitely far away (an orthographic camera, whose viewing
    /// rays are parallel): the same unit A for every point.
    Infinite(Vec3),
}

impl Eye {
    /// The eye of `camera`: its position for a perspective camera, the
    /// direction opposite to its view for an orthographic one.
    pub fn from_camera(camera: &Camera) -> Self {
        match camera.projection() {
            Projection::Perspective { .. } => Eye::At(camera.eye()),
            Projection::Orthographic { .. } => Eye::Infinite(-camera.forward()),
        }
    }

    /// A: the unit vector from `pos_world` towards the eye (zero at the eye
    /// itself).
    #[inline(always)]
    pub fn direction_from(&self, pos_world: Vec3) -> Vec3 {
        match *self {
            Eye::At(eye) => (eye - pos_world).normalize_or_zero(),
            Eye::Infinite(to_eye) => to_eye,
        }
    }
}

/// A material's factors of docs/MODEL.md §6, multiplied out once per draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialTerms {
    /// k_a · O_d.
    pub ambient: Vec3,
    /// k_d · O_d.
    pub diffuse: Vec3,
    /// k_s · O_s.
    pub specular: Vec3,
    /// O_e.
    pub shininess: f32,
}

impl MaterialTerms {
    /// The terms of `material`.
    pub fn new(material: &Material) -> Self {
        Self {
            ambient: material.ka() * material.diffuse(),
            diffuse: material.kd() * material.diffuse(),
            specular: material.ks() * material.specular(),
            shininess: material.shininess(),
        }
    }
}

impl From<&Material> for MaterialTerms {
    fn from(material: &Material) -> Self {
        Self::new(material)
    }
}

/// C_a = k_a · I_a · O_d (docs/MODEL.md §6).
#[inline(always)]
pub fn ambient_term(material: &MaterialTerms, ambient_intensity: Vec3) -> Vec3 {
    material.ambient * ambient_intensity
}

/// C_d = k_d · I_e · O_d · cos(L, N) (docs/MODEL.md §6), zero when `N · L ≤ 0`.
///
/// `normal` and `to_light` are unit vectors (or a zero normal).
#[inline(always)]
pub fn diffuse_term(
    material: &MaterialTerms,
    intensity: Vec3,
    normal: Vec3,
    to_light: Vec3,
) -> Vec3 {
    let n_dot_l = normal.dot(to_light);
    if n_dot_l > 0.0 {
        material.diffuse * intensity * n_dot_l.min(1.0)
    } else {
        Vec3::ZERO
    }
}

/// C_s = k_s · I_e · O_s · cos(R, A)^O_e with R = 2 (N · L) N − L (docs/MODEL.md §6,
/// classic Phong reflection), zero when `N · L ≤ 0`.
///
/// The cosine is clamped into [0, 1] before the power (negative cosines
/// count as 0; above 1 is rounding), and `0^0 = 1`.
#[inline(always)]
pub fn specular_term(
    material: &MaterialTerms,
    intensity: Vec3,
    normal: Vec3,
    to_light: Vec3,
    to_eye: Vec3,
) -> Vec3 {
    let n_dot_l = normal.dot(to_light);
    if n_dot_l > 0.0 {
        let reflected = 2.0 * n_dot_l * normal - to_light;
        let cos = clamp_cos(reflected.dot(to_eye));
        material.specular * intensity * cos.powf(material.shininess)
    } else {
        Vec3::ZERO
    }
}

/// C = C_a + Σ C_d,i + Σ C_s,i at `point` (docs/MODEL.md §6), in linear RGB, not
/// clamped (docs/MODEL.md §6 clamps only when writing out). Always finite.
#[inline]
pub fn illuminate(
    point: &SurfacePoint,
    eye: &Eye,
    material: &MaterialTerms,
    lights: &LightSet,
) -> Vec3 {
    let normal = point.normal_world;
    let to_eye = eye.direction_from(point.pos_world);
    let mut color = ambient_term(material, lights.ambient());
    lights.for_each_arriving(point.pos_world, |to_light, intensity| {
        color += diffuse_term(material, intensity, normal, to_light)
            + specular_term(material, intensity, normal, to_light, to_eye);
    });
    finite_rgb(color)
}

/// C at `point` (docs/MODEL.md §6, §8) as the frame planner runs it: `ambient` is
/// C_a, computed once per draw; only the lights of `list` are evaluated;
/// and the terms are compile-time choices, so a draw without specular (or
/// diffuse, or shadows) pays nothing for them per point.
///
/// With diffuse and specular on, no shadows, C_a of the whole light set
/// and a list of all lights this is [`illuminate`], bit for bit: the
/// lights are visited and summed in the same order (a test checks it).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the hot path: one flat call, no bundling struct
pub(crate) fn illuminate_planned<const DIFFUSE: bool, const SPECULAR: bool, const SHADOWS: bool>(
    point: &SurfacePoint,
    geometric_normal: Vec3,
    eye: &Eye,
    material: &MaterialTerms,
    ambient: Vec3,
    lights: &LightSet,
    list: LightList<'_>,
    shadows: Option<ShadowsOn<'_>>,
) -> Vec3 {
    let mut color = ambient;
    if DIFFUSE || SPECULAR {
        let normal = point.normal_world;
        let to_eye = if SPECULAR {
            eye.direction_from(point.pos_world)
        } else {
            Vec3::ZERO
        };
        lights.for_each_arriving_in(list, point.pos_world, |to_light, intensity, slot| {
            let added = match (DIFFUSE, SPECULAR) {
                (true, true) => {
                    diffuse_term(material, intensity, normal, to_light)
                        + specular_term(material, intensity, normal, to_light, to_eye)
                }
                (true, false) => diffuse_term(material, intensity, normal, to_light),
                _ => specular_term(material, intensity, normal, to_light, to_eye),
            };
            if SHADOWS {
                if let (Some(slot), Some(shadows)) = (slot, shadows) {
                    if added != Vec3::ZERO {
                        color += added
                            * shadows.visibility(slot as usize, point.pos_world, geometric_normal);
                        return;
                    }
                }
            }
            color += added;
        });
    }
    finite_rgb(color)
}

/// The mean visibility (docs/MODEL.md §8) of the shadowed lights at `point`, in
/// [0, 1]: 1 where every shadowed light reaches it unblocked (or there is
/// none); a light the surface faces away from counts as 0 (the surface's
/// own shadow). `point.normal_world` should be the geometric normal.
#[inline]
pub fn shadow_visibility(point: &SurfacePoint, lights: &LightSet, shadows: ShadowsOn<'_>) -> f32 {
    let count = lights.shadowed();
    if count == 0 {
        return 1.0;
    }
    let sum: f32 = (0..count)
        .map(|slot| shadows.mask_visibility(slot, point.pos_world, point.normal_world))
        .sum();
    (sum / count as f32).clamp(0.0, 1.0)
}

/// How many non-ambient lights add a non-zero diffuse or specular term at
/// `point`.
#[inline]
pub fn count_contributing_lights(
    point: &SurfacePoint,
    eye: &Eye,
    material: &MaterialTerms,
    lights: &LightSet,
) -> u32 {
    let normal = point.normal_world;
    let to_eye = eye.direction_from(point.pos_world);
    let mut count = 0;
    lights.for_each_arriving(point.pos_world, |to_light, intensity| {
        let added = diffuse_term(material, intensity, normal, to_light)
            + specular_term(material, intensity, normal, to_light, to_eye);
        count += u32::from(added.max_element() > 0.0);
    });
    count
}

/// `color` with every channel finite and non-negative: NaN (and anything
/// negative) becomes 0, +∞ becomes `f32::MAX`. The last line of defence
/// that keeps a NaN or an infinity out of every pixel, whatever the inputs
/// (e.g. intensities so large that their sum overflows).
#[inline(always)]
pub fn finite_rgb(color: Vec3) -> Vec3 {
    Vec3::new(
        finite_channel(color.x),
        finite_channel(color.y),
        finite_channel(color.z),
    )
}

/// `color` as an opaque RGBA pixel, made finite like [`finite_rgb`].
#[inline(always)]
pub(crate) fn opaque(color: Vec3) -> Vec4 {
    finite_rgb(color).extend(1.0)
}

#[inline(always)]
fn finite_channel(c: f32) -> f32 {
    if c >= 0.0 { c.min(f32::MAX) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::{
        Attenuation, DirectionalLight, MaterialParams, PointLight, SpotCone, SpotLight,
    };

    fn material(ka: f32, kd: f32, ks: f32, shininess: f32) -> MaterialTerms {
        MaterialTerms::new(
            &Material::new(MaterialParams {
                ka,
                kd,
                ks,
                diffuse: Vec3::new(1.0, 0.5, 0.25),
                specular: Vec3::ONE,
                shininess,
            })
            .unwrap(),
        )
    }

    fn assert_rgb(got: Vec3, expected: Vec3, what: &str) {
        assert!(got.is_finite(), "{what}: {got} is not finite");
        assert!(
            (got - expected).abs().max_element() < 1e-5,
            "{what}: got {got}, expected {expected}"
        );
    }

    fn directional(travel: Vec3, intensity: f32) -> LightSet {
        let mut lights = LightSet::default();
        lights.push_directional(&DirectionalLight::new(travel, Vec3::splat(intensity)).unwrap());
        lights
    }

    const UP: SurfacePoint = SurfacePoint {
        pos_world: Vec3::ZERO,
        normal_world: Vec3::Y,
    };

    /// Each term of docs/MODEL.md §6 on its own, against numbers worked out by hand
    /// (O_d = (1, 0.5, 0.25), O_s = 1, N = +y, point at the origin).
    #[test]
    fn each_term_matches_the_formula_worked_by_hand() {
        let mut ambient = LightSet::default();
        ambient.push_ambient(&umbra_scene::AmbientLight::new(Vec3::splat(0.5)).unwrap());
        let cases: [(&str, MaterialTerms, LightSet, Eye, Vec3); 8] = [
            // C_a = 0.4 · 0.5 · O_d.
            (
                "ambient",
                material(0.4, 0.0, 0.0, 1.0),
                ambient,
                Eye::At(Vec3::Y),
                Vec3::new(0.2, 0.1, 0.05),
            ),
            // Light straight down: cos = 1; C_d = 0.8 · 2 · O_d.
            (
                "diffuse head-on",
                material(0.0, 0.8, 0.0, 1.0),
                directional(Vec3::NEG_Y, 2.0),
                Eye::At(Vec3::Y),
                Vec3::new(1.6, 0.8, 0.4),
            ),
            // Light at 60° from the normal: cos = 0.5; C_d = 0.5 · 1 · 0.5 · O_d.
            (
                "diffuse at 60°",
                material(0.0, 0.5, 0.0, 1.0),
                directional(Vec3::new(-(3f32.sqrt()), -1.0, 0.0), 1.0),
                Eye::At(Vec3::Y),
                Vec3::new(0.25, 0.125, 0.0625),
            ),
            // Light from below the surface: nothing.
            (
                "diffuse from behind",
                material(0.0, 1.0, 0.0, 1.0),
                directional(Vec3::Y, 1.0),
                Eye::At(Vec3::Y),
                Vec3::ZERO,
            ),
            // L = (−s, s, 0) (light travels (s, −s, 0)): R = (s, s, 0). Eye
            // along R: cos = 1; C_s = 0.5 · 1 · 1.
            (
                "specular on the mirror ray",
                material(0.0, 0.0, 0.5, 20.0),
                directional(Vec3::new(1.0, -1.0, 0.0), 1.0),
                Eye::At(Vec3::new(1.0, 1.0, 0.0)),
                Vec3::splat(0.5),
            ),
            // Eye straight above: cos(R, A) = s; C_s = 1 · s^2 = 0.5.
            (
                "specular off the mirror ray",
                material(0.0, 0.0, 1.0, 2.0),
                directional(Vec3::new(1.0, -1.0, 0.0), 1.0),
                Eye::At(Vec3::new(0.0, 3.0, 0.0)),
                Vec3::splat(0.5),
            ),
            // Eye above the surface but past the normal from the mirror ray:
            // R · A = s · (−0.8 + 0.6) < 0 ⇒ 0.
            (
                "specular facing away",
                material(0.0, 0.0, 1.0, 2.0),
                directional(Vec3::new(1.0, -1.0, 0.0), 1.0),
                Eye::Infinite(Vec3::new(-0.8, 0.6, 0.0)),
                Vec3::ZERO,
            ),
            // Orthographic eye along +y, light head-on: R = N, cos = 1;
            // C = C_d + C_s = 0.5 · O_d + 0.5.
            (
                "diffuse + specular",
                material(0.0, 0.5, 0.5, 8.0),
                directional(Vec3::NEG_Y, 1.0),
                Eye::Infinite(Vec3::Y),
                Vec3::new(1.0, 0.75, 0.625),
            ),
        ];
        for (what, m, lights, eye, expected) in cases {
            assert_rgb(illuminate(&UP, &eye, &m, &lights), expected, what);
        }
    }

    /// Point and spot lights with attenuation, computed by hand.
    #[test]
    fn positional_lights_attenuate_and_narrow_as_spec_4_says() {
        // A point light 3 above and 4 to the side: r = 5, L = (0.8, 0.6, 0),
        // I = 10 / (1 + 1.8 · 5) = 1, cos(L, N) = 0.6. C_d = 0.5 · 0.6 · O_d.
        let mut point = LightSet::default();
        point.push_point(
            &PointLight::new(
                Vec3::new(4.0, 3.0, 0.0),
                Vec3::splat(10.0),
                Attenuation::new(1.0, 1.8).unwrap(),
            )
            .unwrap(),
        );
        assert_rgb(
            illuminate(
                &UP,
                &Eye::At(Vec3::Y),
                &material(0.0, 0.5, 0.0, 1.0),
                &point,
            ),
            Vec3::new(0.3, 0.15, 0.075),
            "point light",
        );
        // The same position as a spot aimed at (4, 0, 0), straight down:
        // cos θ = 0.6 (θ ≈ 53.1°), inside a 60° cone, c = 2 ⇒ 0.36.
        // C_d = 0.5 · 1 · 0.36 · 0.6 · O_d = 0.108 · O_d.
        let mut spot = LightSet::default();
        spot.push_spot(
            &SpotLight::new(
                Vec3::new(4.0, 3.0, 0.0),
                Vec3::NEG_Y,
                Vec3::splat(10.0),
                Attenuation::new(1.0, 1.8).unwrap(),
                SpotCone::new(60.0, 2.0).unwrap(),
            )
            .unwrap(),
        );
        let m = material(0.0, 0.5, 0.0, 1.0);
        assert_rgb(
            illuminate(&UP, &Eye::At(Vec3::Y), &m, &spot),
            Vec3::new(0.108, 0.054, 0.027),
            "spot inside its cone",
        );
        // A 50° cone no longer contains the point.
        let mut narrow = LightSet::default();
        narrow.push_spot(
            &SpotLight::new(
                Vec3::new(4.0, 3.0, 0.0),
                Vec3::NEG_Y,
                Vec3::splat(10.0),
                Attenuation::NONE,
                SpotCone::new(50.0, 2.0).unwrap(),
            )
            .unwrap(),
        );
        assert_rgb(
            illuminate(&UP, &Eye::At(Vec3::Y), &m, &narrow),
            Vec3::ZERO,
            "spot outside its cone",
        );
    }

    /// The hard cases of the illumination model: each must stay finite and
    /// give the value the module docs promise.
    #[test]
    fn hard_cases_stay_finite_and_sensible() {
        let at_point = |lights: &mut LightSet| {
            lights.push_point(&PointLight::new(Vec3::ZERO, Vec3::ONE, Attenuation::NONE).unwrap());
            lights.push_spot(
                &SpotLight::new(
                    Vec3::ZERO,
                    Vec3::NEG_Y,
                    Vec3::ONE,
                    Attenuation::NONE,
                    SpotCone::new(90.0, 0.0).unwrap(),
                )
                .unwrap(),
            );
        };
        let mut light_at_point = LightSet::default();
        light_at_point.push_ambient(&umbra_scene::AmbientLight::new(Vec3::ONE).unwrap());
        at_point(&mut light_at_point);

        // Spot with α = 90° and c = 0 just above the surface, pointing down:
        // the point sits on the axis, cos θ = 1, factor 1^0 = 1.
        let mut spot_90 = LightSet::default();
        spot_90.push_spot(
            &SpotLight::new(
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::NEG_Y,
                Vec3::ONE,
                Attenuation::NONE,
                SpotCone::new(90.0, 0.0).unwrap(),
            )
            .unwrap(),
        );
        // The same spot lying in the surface's plane, pointing along it: the
        // point is at θ = 90° = α: inside, 0^0 = 1, but N · L = 0: nothing.
        let mut spot_grazing = LightSet::default();
        spot_grazing.push_spot(
            &SpotLight::new(
                Vec3::new(-1.0, 0.0, 0.0),
                Vec3::Y,
                Vec3::ONE,
                Attenuation::NONE,
                SpotCone::new(90.0, 0.0).unwrap(),
            )
            .unwrap(),
        );
        let zero_normal = SurfacePoint {
            pos_world: Vec3::ZERO,
            normal_world: Vec3::ZERO,
        };
        // A normal a rounding error longer than 1 makes cos(R, A) > 1.
        let long_normal = SurfacePoint {
            pos_world: Vec3::ZERO,
            normal_world: Vec3::new(0.0, 1.000_000_1, 0.0),
        };
        let cases: [(&str, SurfacePoint, MaterialTerms, LightSet, Eye, Vec3); 7] = [
            // Ambient only: 0.5 · 1 · O_d.
            (
                "light at the point",
                UP,
                material(0.5, 0.5, 0.0, 1.0),
                light_at_point,
                Eye::At(Vec3::Y),
                Vec3::new(0.5, 0.25, 0.125),
            ),
            (
                "zero normal",
                zero_normal,
                material(0.0, 0.5, 0.5, 1.0),
                directional(Vec3::NEG_Y, 1.0),
                Eye::At(Vec3::Y),
                Vec3::ZERO,
            ),
            (
                "shininess 10 000, cos above 1",
                long_normal,
                material(0.0, 0.0, 1.0, 10_000.0),
                directional(Vec3::NEG_Y, 1.0),
                Eye::At(Vec3::Y),
                Vec3::ONE,
            ),
            (
                "shininess 10 000, off the mirror ray",
                UP,
                material(0.0, 0.0, 1.0, 10_000.0),
                directional(Vec3::NEG_Y, 1.0),
                Eye::At(Vec3::new(0.1, 1.0, 0.0)),
                Vec3::ZERO,
            ),
            // cos(R, A) = 0 (eye in the plane), 0^0 = 1: C_s = 0.5.
            (
                "shininess 0",
                UP,
                material(0.0, 0.0, 0.5, 0.0),
                directional(Vec3::NEG_Y, 1.0),
                Eye::At(Vec3::X),
                Vec3::splat(0.5),
            ),
            (
                "spot 90°, c = 0, on the axis",
                UP,
                material(0.0, 1.0, 0.0, 1.0),
                spot_90,
                Eye::At(Vec3::Y),
                Vec3::new(1.0, 0.5, 0.25),
            ),
            (
                "spot 90°, c = 0, on the cone's rim",
                UP,
                material(0.0, 1.0, 0.0, 1.0),
                spot_grazing,
                Eye::At(Vec3::Y),
                Vec3::ZERO,
            ),
        ];
        for (what, point, m, lights, eye, expected) in cases {
            assert_rgb(illuminate(&point, &eye, &m, &lights), expected, what);
        }
    }

    #[test]
    fn eye_at_the_point_and_overflowing_sums_stay_finite() {
        let m = material(0.0, 0.5, 0.5, 3.0);
        let mut huge = LightSet::default();
        for _ in 0..4 {
            huge.push_directional(
                &DirectionalLight::new(Vec3::NEG_Y, Vec3::splat(f32::MAX)).unwrap(),
            );
        }
        // The eye at the point: A = 0, no highlight. The diffuse sum of
        // the red channel overflows and is held at f32::MAX.
        let c = illuminate(&UP, &Eye::At(Vec3::ZERO), &m, &huge);
        assert!(c.is_finite(), "{c}");
        assert_eq!(c.x, f32::MAX);
    }

    #[test]
    fn lights_that_add_nothing_are_not_counted() {
        let mut lights = directional(Vec3::NEG_Y, 1.0); // lights the top
        lights.push_directional(&DirectionalLight::new(Vec3::Y, Vec3::ONE).unwrap()); // from below
        lights.push_directional(&DirectionalLight::new(Vec3::NEG_Y, Vec3::ZERO).unwrap()); // dark
        let m = material(0.1, 0.5, 0.4, 8.0);
        assert_eq!(
            count_contributing_lights(&UP, &Eye::At(Vec3::Y), &m, &lights),
            1
        );
    }

    /// The planned path with every term on and a list of all lights is
    /// the reference [`illuminate`], bit for bit, at points and normals of
    /// every kind (lit, grazing, behind, at a light, a zero normal), for
    /// each light kind and a mix of them.
    #[test]
    fn the_planned_path_is_the_reference_bit_for_bit() {
        let lights = crate::lights::mixed_lights();
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let points = [
            (Vec3::ZERO, Vec3::Y),
            (Vec3::new(0.4, 0.0, -0.3), Vec3::new(s, s, 0.0)),
            (Vec3::new(-0.7, 0.1, 0.2), Vec3::new(0.0, 0.0, 1.0)), // grazing
            (Vec3::new(0.1, -0.2, 0.3), Vec3::NEG_Y),              // facing away
            (Vec3::new(1.0, 2.0, -1.0), Vec3::Y),                  // at the point light
            (Vec3::new(0.3, 0.3, 0.3), Vec3::ZERO),                // no normal
        ];
        for (m, eye) in [
            (
                material(0.2, 0.5, 0.3, 12.0),
                Eye::At(Vec3::new(0.5, 4.0, 6.0)),
            ),
            (material(0.0, 0.6, 0.4, 0.0), Eye::Infinite(Vec3::Y)),
        ] {
            let ambient = ambient_term(&m, lights.ambient());
            for (pos_world, normal_world) in points {
                let point = SurfacePoint {
                    pos_world,
                    normal_world,
                };
                let reference = illuminate(&point, &eye, &m, &lights);
                let planned = illuminate_planned::<true, true, false>(
                    &point,
                    normal_world,
                    &eye,
                    &m,
                    ambient,
                    &lights,
                    lights.all(),
                    None,
                );
                assert_eq!(
                    planned.to_array().map(f32::to_bits),
                    reference.to_array().map(f32::to_bits),
                    "at {pos_world} with normal {normal_world}"
                );
            }
        }
    }
}
