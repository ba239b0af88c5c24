//! `KHR_lights_punctual` lights and glTF cameras mapped onto Umbra's.
//!
//! # Lights
//!
//! glTF gives photometric units: lux (lm/m²) for directional lights,
//! candela (lm/sr) for point and spot lights, with inverse-square fall-off.
//! Umbra's intensities are unitless (docs/MODEL.md §4; 1 is "full white" on a
//! surface facing the light) and fall off as `1 / (C_1 + C_2 · r)`. The
//! mapping, with `color` the light's colour and `E`/`I_v` its intensity:
//!
//! - **Directional**: `I_g = color · E / E_ref` with `E_ref = 1 lux` (the
//!   convention of three.js and Babylon.js); direction: the node's −Z axis.
//! - **Point and spot**: the inverse square cannot be expressed in docs/MODEL.md §4's
//!   linear model, so it is matched at a reference distance `d_ref`: the
//!   distance from the light to the centre of the model's bounds, at most
//!   `range / 2` when the light has a `range`, and the bounds' radius (or 1)
//!   if the light sits at the centre. With `C_1 = 1`, `C_2 = 4 / d_ref` and
//!   `I_0 = color · I_v · 5 / d_ref²`, the light delivers exactly
//!   `color · I_v / d_ref²` at `d_ref` (like glTF), falls off like `1/r`
//!   beyond it and saturates at `I_0` close to the light. `range` is
//!   A `range` windows the fall-off to zero there (docs/MODEL.md §4.2,
//!   the window glTF suggests).
//! - **Exposure**: photometric intensities span orders of magnitude (a
//!   15 cd desk lamp, a 1000 cd Blender export, a 100 000 lux sun), and
//!   Umbra's image is linear up to white, with no tone mapping. So the
//!   file's lights are exposed together, as a camera meters a scene: each
//!   light's illuminance at the centre of the model's bounds is taken
//!   (directional: `E`; point and spot: `I_v / d_ref²`, the brightest
//!   channel of its colour), and every intensity is multiplied by
//!   `1 / Σ` of them, so that a surface there facing all the lights at once
//!   would receive full white. Their ratios, and so their colours, are
//!   kept (an unexposed 180 cd lamp at 1 m is 180 times white, and every
//!   colour clips to white).
//! - **Spot cone**: the cut-off α is the outer cone angle. glTF fades from
//!   full intensity at the inner angle to none at the outer one, as the
//!   square of a linear ramp in cos θ; docs/MODEL.md §4 uses `cos(θ)^c`. The exponent
//!   `c = ln(1/4) / ln(cos_m)`, `cos_m = (cos θ_inner + cos θ_outer) / 2`,
//!   makes both equal (1/4) halfway through the fade, clamped to `[0, 10⁴]`.
//!   (Inner 0°, outer 45° gives c ≈ 8.8.)
//! - Shadows are off, as for every light that does not ask for them.
//!
//! # Cameras
//!
//! The eye is the node's origin, the view direction its −Z axis and up its
//! +Y axis; the target is the point on the view ray nearest to the model's
//! centre (a sensible orbit pivot). `yfov` becomes `fov_y_deg`, `ymag`
//! half the orthographic `height`; `zfar` omitted means an infinite far
//! plane. `aspectRatio` is ignored: the render settings decide the image.

use glam::{Mat4, Vec3};
use gltf::khr_lights_punctual::Kind;
use umbra_scene::{
    Attenuation, Camera, DirectionalLight, FieldError, PointLight, Projection, SpotCone, SpotLight,
};

use crate::model::LightComponent;

/// The reference distance for a point or spot light at `position` (see the
/// module docs).
pub(crate) fn reference_distance(
    position: Vec3,
    centre: Vec3,
    radius: f32,
    range: Option<f32>,
) -> f32 {
    let mut d = position.distance(centre);
    if !(d.is_finite() && d > 1e-6) {
        d = if radius.is_finite() && radius > 1e-6 {
            radius
        } else {
            1.0
        };
    }
    match range {
        Some(range) if range.is_finite() && range > 0.0 => d.min(0.5 * range),
        _ => d,
    }
}

/// The spot exponent for glTF's inner and outer cone angles (radians).
pub(crate) fn spot_exponent(inner_rad: f32, outer_rad: f32) -> f32 {
    let cos_m = 0.5 * (inner_rad.cos() + outer_rad.cos());
    let c = 0.25f32.ln() / cos_m.ln();
    if c.is_finite() {
        c.clamp(0.0, 1e4)
    } else {
        1e4
    }
}

/// A light of the file before its exposure: the light, and its
/// illuminance at the model's centre (the brightest channel; see the
/// module docs).
pub(crate) struct MappedLight {
    pub light: LightComponent,
    pub illuminance: f32,
}

/// Maps a `KHR_lights_punctual` light placed by the world matrix `world`,
/// before exposure ([`exposure`]).
pub(crate) fn map_light(
    light: &gltf::khr_lights_punctual::Light<'_>,
    world: Mat4,
    centre: Vec3,
    radius: f32,
) -> Result<MappedLight, FieldError> {
    let colour = Vec3::from(light.color()) * light.intensity();
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z);
    let d = reference_distance(position, centre, radius, light.range());
    let punctual = || {
        let attenuation = Attenuation::new(1.0, 4.0 / d)?;
        let attenuation = match light.range() {
            Some(range) => attenuation.with_range(range)?,
            None => attenuation,
        };
        Ok::<_, FieldError>((colour * 5.0 / (d * d), attenuation))
    };
    let illuminance = match light.kind() {
        Kind::Directional => colour.max_element(),
        Kind::Point | Kind::Spot { .. } => colour.max_element() / (d * d),
    };
    let light = match light.kind() {
        Kind::Directional => LightComponent::Directional(DirectionalLight::new(direction, colour)?),
        Kind::Point => {
            let (intensity, attenuation) = punctual()?;
            LightComponent::Point(PointLight::new(position, intensity, attenuation)?)
        }
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            let (intensity, attenuation) = punctual()?;
            let cutoff_deg = outer_cone_angle.to_degrees().clamp(1e-3, 90.0);
            let cone = SpotCone::new(
                cutoff_deg,
                spot_exponent(inner_cone_angle, outer_cone_angle),
            )?;
            LightComponent::Spot(SpotLight::new(
                position,
                direction,
                intensity,
                attenuation,
                cone,
            )?)
        }
    };
    Ok(MappedLight { light, illuminance })
}

/// What the file's lights are exposed by, together (module docs): every
/// intensity times `1 / Σ illuminance`; 1 when that sum is zero or not a
/// number (no light, or only black ones).
pub(crate) fn exposure(illuminances: impl Iterator<Item = f32>) -> f32 {
    let total: f32 = illuminances.sum();
    if total.is_finite() && total > 0.0 {
        1.0 / total
    } else {
        1.0
    }
}

/// Maps a glTF camera placed by the world matrix `world`.
pub(crate) fn map_camera(
    camera: &gltf::Camera<'_>,
    world: Mat4,
    centre: Vec3,
) -> Result<Camera, FieldError> {
    let eye = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
    let up = world.transform_vector3(Vec3::Y);
    let along = (centre - eye).dot(forward);
    let target = eye
        + forward
            * if along.is_finite() && along > 1e-3 {
                along
            } else {
                1.0
            };
    match camera.projection() {
        gltf::camera::Projection::Perspective(p) => Camera::new(
            eye,
            target,
            up,
            Projection::Perspective {
                fov_y_deg: p.yfov().to_degrees(),
            },
            p.znear(),
            p.zfar().unwrap_or(f32::INFINITY),
        ),
        gltf::camera::Projection::Orthographic(o) => Camera::new(
            eye,
            target,
            up,
            Projection::Orthographic {
                height: 2.0 * o.ymag(),
            },
            // glTF allows an orthographic near plane at 0; ours must be positive.
            if o.znear() > 0.0 {
                o.znear()
            } else {
                1e-4 * o.zfar().max(1e-3)
            },
            o.zfar(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spot_exponent_matches_gltf_halfway_through_the_fade() {
        let cases = [(0.0f32, 45f32), (10.0, 30.0), (29.0, 30.0), (0.0, 90.0)];
        for (inner, outer) in cases {
            let (inner, outer) = (inner.to_radians(), outer.to_radians());
            let c = spot_exponent(inner, outer);
            let cos_m = 0.5 * (inner.cos() + outer.cos());
            // glTF's reference falloff, squared linear ramp in cos θ.
            let ramp = ((cos_m - outer.cos()) / (inner.cos() - outer.cos())).clamp(0.0, 1.0);
            assert!((cos_m.powf(c) - ramp * ramp).abs() < 1e-4, "{c}");
        }
        assert!((spot_exponent(0.0, 45f32.to_radians()) - 8.76).abs() < 0.01);
        assert_eq!(spot_exponent(0.0, 0.0), 1e4);
    }

    #[test]
    fn point_lights_deliver_the_inverse_square_value_at_the_reference_distance() {
        let d = reference_distance(Vec3::new(0.0, 4.0, 0.0), Vec3::ZERO, 1.0, None);
        assert_eq!(d, 4.0);
        assert_eq!(reference_distance(Vec3::ZERO, Vec3::ZERO, 2.0, None), 2.0);
        assert_eq!(
            reference_distance(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, 1.0, Some(6.0)),
            3.0
        );
        let (candela, i0) = (100.0f32, 100.0 * 5.0 / 16.0);
        let attenuation = Attenuation::new(1.0, 4.0 / d).unwrap();
        assert!((i0 * attenuation.factor(d) - candela / (d * d)).abs() < 1e-4);
    }
}
