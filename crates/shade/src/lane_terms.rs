//! The illumination of docs/MODEL.md §6 (the SIMD kernel of §6.4) for
//! [`LANES`] surface points at once:
//! [`illuminate_planned`](crate::terms::illuminate_planned) with every
//! operation on lanes.
//!
//! Each light is visited once per batch, in the order the scalar code
//! visits it, and its terms are summed in the same order, with the same
//! operations: a lane's colour differs from the scalar colour only by the
//! polynomial [`pow`] (a few ulp; docs/MODEL.md §6 notes it). Shadow
//! lookups stay scalar, one call per lane that the light reaches.

use glam::Vec3;
use umbra_scene::Attenuation;
use umbra_shadow::ShadowsOn;

use crate::lights::{LightList, LightSet, MIN_LIGHT_DISTANCE};
use crate::terms::{Eye, MaterialTerms};
use umbra_raster::lanes::{
    Lanes, Mask, Select, Simd, SimdBase, SimdFloat, Vec3Lanes, clamp_cos, finite_channel, flags,
    is_finite, pow, splat,
};

/// A light as it arrives at each lane: the unit vector towards it, the
/// intensity, and whether it arrives at all (a spot outside its cone, a
/// light at the point itself: not).
struct Arriving<S: Simd> {
    to_light: Vec3Lanes<S>,
    intensity: Vec3Lanes<S>,
    arrives: Mask<S>,
}

/// The surface points of a batch and what lights them.
pub(crate) struct SurfaceLanes<S: Simd> {
    /// P, per lane.
    pub pos_world: Vec3Lanes<S>,
    /// N: unit normals (or zero), per lane.
    pub normal_world: Vec3Lanes<S>,
    /// The normal the shadow lookups offset along (the face normal).
    pub geometric_normal: Vec3Lanes<S>,
}

/// C per lane (docs/MODEL.md §6, §8) for the lights of `list`, like
/// [`illuminate_planned`](crate::terms::illuminate_planned); only the
/// lanes `active` marks look shadows up. Always finite.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the hot path: one flat call, no bundling struct
pub(crate) fn illuminate_lanes<S: Simd>(
    simd: S,
    surface: &SurfaceLanes<S>,
    eye: &Eye,
    material: &MaterialTerms,
    ambient: Vec3,
    lights: &LightSet,
    list: LightList<'_>,
    shadows: Option<ShadowsOn<'_>>,
    terms: LaneTerms,
    active: Mask<S>,
) -> Vec3Lanes<S> {
    let mut color = Vec3Lanes::splat(simd, ambient);
    if terms.diffuse || terms.specular {
        let to_eye = if terms.specular {
            eye_directions(simd, eye, &surface.pos_world)
        } else {
            Vec3Lanes::splat(simd, Vec3::ZERO)
        };
        let context = LightContext {
            simd,
            terms,
            material,
            surface,
            to_eye: &to_eye,
            shadows,
            active,
        };
        let all = simd.splat_mask32x8(true);
        for &i in list.directionals {
            if let Some(light) = lights.directionals().get(i as usize) {
                let arriving = Arriving {
                    to_light: Vec3Lanes::splat(simd, light.to_light),
                    intensity: Vec3Lanes::splat(simd, light.intensity),
                    arrives: all,
                };
                add_light(&mut color, &context, &arriving, light.shadow);
            }
        }
        for &i in list.points {
            if let Some(light) = lights.points().get(i as usize) {
                let (to_light, r, arrives) = towards(simd, &surface.pos_world, light.pos_world);
                let factor = attenuation(simd, r, &light.attenuation);
                let arriving = Arriving {
                    to_light,
                    intensity: Vec3Lanes::splat(simd, light.intensity).scale(factor),
                    arrives,
                };
                add_light(&mut color, &context, &arriving, light.shadow);
            }
        }
        for &i in list.spots {
            if let Some(light) = lights.spots().get(i as usize) {
                let (to_light, r, reached) = towards(simd, &surface.pos_world, light.pos_world);
                // θ between the axis and the ray from the light, −L.
                let cos_theta = -to_light.dot_splat(light.axis);
                let inside = cos_theta.simd_ge(light.cos_cutoff);
                let powered = pow(clamp_cos(cos_theta), light.exponent);
                let cone = inside.select(powered, splat(simd, 0.0));
                let factor = attenuation(simd, r, &light.attenuation);
                let intensity = Vec3Lanes::splat(simd, light.intensity)
                    .scale(factor)
                    .scale(cone);
                let arriving = Arriving {
                    to_light,
                    intensity,
                    arrives: reached & cone.simd_gt(0.0),
                };
                add_light(&mut color, &context, &arriving, light.shadow);
            }
        }
    }
    Vec3Lanes {
        x: finite_channel(color.x),
        y: finite_channel(color.y),
        z: finite_channel(color.z),
    }
}

/// Which terms of docs/MODEL.md §6 a batch evaluates (the planner's
/// [`DrawTerms`](crate::DrawTerms) for diffuse and specular): flags read
/// once per light and batch, not compile-time choices, so that the SIMD
/// kernel is compiled once per SIMD level rather than once per
/// combination.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct LaneTerms {
    pub diffuse: bool,
    pub specular: bool,
}

/// What every light of a batch is added with.
struct LightContext<'a, S: Simd> {
    simd: S,
    terms: LaneTerms,
    material: &'a MaterialTerms,
    surface: &'a SurfaceLanes<S>,
    to_eye: &'a Vec3Lanes<S>,
    shadows: Option<ShadowsOn<'a>>,
    active: Mask<S>,
}

/// Adds one light's terms (times its visibility, where it is shadowed)
/// to `color` in the lanes it arrives at.
#[inline(always)]
fn add_light<S: Simd>(
    color: &mut Vec3Lanes<S>,
    context: &LightContext<'_, S>,
    arriving: &Arriving<S>,
    slot: Option<u32>,
) {
    let simd = context.simd;
    let mut added = light_terms(
        simd,
        context.terms,
        context.material,
        context.surface,
        context.to_eye,
        arriving,
    );
    if let (Some(slot), Some(shadows)) = (slot, context.shadows) {
        let visibility = shadow_lanes(simd, shadows, slot, context, &added, arriving);
        added = added.scale(visibility);
    }
    let nothing = Vec3Lanes::splat(simd, Vec3::ZERO);
    *color = color.add(&Vec3Lanes::select(arriving.arrives, &added, &nothing));
}

/// `I(r) / I_0 = w(r) / (C_1 + C_2 · r)` per lane (docs/MODEL.md §4.2).
#[inline(always)]
fn attenuation<S: Simd>(simd: S, r: Lanes<S>, attenuation: &Attenuation) -> Lanes<S> {
    let fall_off = r * attenuation.c2() + attenuation.c1();
    // Without a range (every light but a glTF file's) the window is 1:
    // not computed, per light rather than per lane.
    if attenuation.inverse_range() == 0.0 {
        return splat(simd, 1.0) / fall_off;
    }
    // The window as `Attenuation::window` computes it, with f32::min's and
    // f32::max's NaN rule.
    let t = r * attenuation.inverse_range();
    let t2 = t * t;
    let w =
        (splat(simd, 1.0) - (t2 * t2).min_precise(splat(simd, 1.0))).max_precise(splat(simd, 0.0));
    (w * w) / fall_off
}

/// C_d + C_s of one light per lane (docs/MODEL.md §6), zero where
/// `N · L ≤ 0`.
#[inline(always)]
fn light_terms<S: Simd>(
    simd: S,
    terms: LaneTerms,
    material: &MaterialTerms,
    surface: &SurfaceLanes<S>,
    to_eye: &Vec3Lanes<S>,
    arriving: &Arriving<S>,
) -> Vec3Lanes<S> {
    let normal = &surface.normal_world;
    let n_dot_l = normal.dot(&arriving.to_light);
    let lit = n_dot_l.simd_gt(0.0);
    let zero = Vec3Lanes::splat(simd, Vec3::ZERO);
    let intensity = &arriving.intensity;
    let diffuse = if terms.diffuse {
        intensity.times(material.diffuse).scale(n_dot_l.min(1.0))
    } else {
        zero
    };
    let specular = if terms.specular {
        // R = 2 (N · L) N − L.
        let twice = n_dot_l * 2.0;
        let l = &arriving.to_light;
        let reflected = Vec3Lanes {
            x: twice * normal.x - l.x,
            y: twice * normal.y - l.y,
            z: twice * normal.z - l.z,
        };
        let highlight = pow(clamp_cos(reflected.dot(to_eye)), material.shininess);
        intensity.times(material.specular).scale(highlight)
    } else {
        zero
    };
    let sum = match (terms.diffuse, terms.specular) {
        (true, true) => diffuse.add(&specular),
        (true, false) => diffuse,
        _ => specular,
    };
    Vec3Lanes::select(lit, &sum, &zero)
}

/// The visibility of the light of `slot` per lane (docs/MODEL.md §8):
/// looked up only where the light adds something to an active lane; 1
/// elsewhere (the scalar code looks up nothing there either).
#[inline(always)]
fn shadow_lanes<S: Simd>(
    simd: S,
    shadows: ShadowsOn<'_>,
    slot: u32,
    context: &LightContext<'_, S>,
    added: &Vec3Lanes<S>,
    arriving: &Arriving<S>,
) -> Lanes<S> {
    let something = added.x.simd_ne(0.0) | added.y.simd_ne(0.0) | added.z.simd_ne(0.0);
    let wanted = flags(simd, context.active & arriving.arrives & something);
    let visibility = shadows.visibility_lanes(
        slot as usize,
        &context.surface.pos_world.to_batch(),
        &context.surface.geometric_normal.to_batch(),
        wanted,
    );
    umbra_raster::lanes::load(simd, visibility)
}

/// A per lane (docs/MODEL.md §6): the unit vector towards the eye, zero at
/// the eye itself — `normalize_or_zero` lane by lane.
#[inline(always)]
fn eye_directions<S: Simd>(simd: S, eye: &Eye, pos_world: &Vec3Lanes<S>) -> Vec3Lanes<S> {
    match *eye {
        Eye::At(at) => {
            let offset = pos_world.towards_point(at);
            let rcp = splat(simd, 1.0) / offset.dot(&offset).sqrt();
            let usable = is_finite(rcp) & rcp.simd_gt(0.0);
            Vec3Lanes::select(
                usable,
                &offset.scale(rcp),
                &Vec3Lanes::splat(simd, Vec3::ZERO),
            )
        }
        Eye::Infinite(to_eye) => Vec3Lanes::splat(simd, to_eye),
    }
}

/// L and the distance per lane towards a light at `light_pos`, and
/// whether the light is far enough for L to be defined (docs/MODEL.md §4,
/// [`MIN_LIGHT_DISTANCE`]).
#[inline(always)]
fn towards<S: Simd>(
    simd: S,
    pos_world: &Vec3Lanes<S>,
    light_pos: Vec3,
) -> (Vec3Lanes<S>, Lanes<S>, Mask<S>) {
    let offset = pos_world.towards_point(light_pos);
    let r = offset.dot(&offset).sqrt();
    let defined = r.simd_ge(MIN_LIGHT_DISTANCE) & is_finite(r);
    // Undefined lanes divide by 1 so nothing non-finite is computed.
    let divisor = defined.select(r, splat(simd, 1.0));
    (offset.divide(divisor), r, defined)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::{SurfacePoint, ambient_term, illuminate_planned};
    use umbra_raster::dispatch_lanes;
    use umbra_raster::lanes::{LANES, load};
    use umbra_scene::{Material, MaterialParams};

    /// Lit, grazing, facing away, at a light, a zero normal, inside and
    /// outside the spot's cone.
    fn points() -> [(Vec3, Vec3); LANES] {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        [
            (Vec3::ZERO, Vec3::Y),
            (Vec3::new(0.4, 0.0, -0.3), Vec3::new(s, s, 0.0)),
            (Vec3::new(-0.7, 0.1, 0.2), Vec3::Z),
            (Vec3::new(0.1, -0.2, 0.3), Vec3::NEG_Y),
            (Vec3::new(1.0, 2.0, -1.0), Vec3::Y),
            (Vec3::new(0.3, 0.3, 0.3), Vec3::ZERO),
            (Vec3::new(-0.5, 0.0, 0.5), Vec3::Y),
            (Vec3::new(4.0, 0.0, 4.0), Vec3::Y),
        ]
    }

    fn surface<S: Simd>(simd: S) -> SurfaceLanes<S> {
        let points = points();
        let lanes = |f: fn(&(Vec3, Vec3)) -> f32| load(simd, points.each_ref().map(f));
        SurfaceLanes {
            pos_world: Vec3Lanes {
                x: lanes(|p| p.0.x),
                y: lanes(|p| p.0.y),
                z: lanes(|p| p.0.z),
            },
            normal_world: Vec3Lanes {
                x: lanes(|p| p.1.x),
                y: lanes(|p| p.1.y),
                z: lanes(|p| p.1.z),
            },
            geometric_normal: Vec3Lanes::splat(simd, Vec3::Y),
        }
    }

    /// [`illuminate_lanes`] at [`surface`] with every light, per lane.
    #[inline(always)]
    fn run<S: Simd>(
        simd: S,
        terms: LaneTerms,
        eye: &Eye,
        material: &MaterialTerms,
        ambient: Vec3,
        lights: &LightSet,
    ) -> [Vec3; LANES] {
        let color = illuminate_lanes(
            simd,
            &surface(simd),
            eye,
            material,
            ambient,
            lights,
            lights.all(),
            None,
            terms,
            simd.splat_mask32x8(true),
        );
        std::array::from_fn(|i| color.lane(i))
    }

    /// Every lane equals the scalar planned illumination up to the
    /// polynomial power, at the points of [`points`], for each
    /// combination of terms and eyes (at a point, at infinity), for
    /// shininess 0, 12 and 300, on this CPU's best SIMD level.
    #[test]
    fn lanes_match_the_scalar_illumination() {
        let lights = crate::lights::mixed_lights();
        let list = lights.all();
        for (shininess, eye) in [
            (12.0, Eye::At(Vec3::new(0.5, 4.0, 6.0))),
            (0.0, Eye::Infinite(Vec3::Y)),
            (300.0, Eye::At(Vec3::new(-2.0, 1.0, 1.0))),
        ] {
            let material = MaterialTerms::new(
                &Material::new(MaterialParams {
                    ka: 0.2,
                    kd: 0.5,
                    ks: 0.3,
                    diffuse: Vec3::new(1.0, 0.5, 0.25),
                    specular: Vec3::ONE,
                    shininess,
                })
                .unwrap(),
            );
            let ambient = ambient_term(&material, lights.ambient());
            macro_rules! compare {
                ($d:literal, $s:literal, $what:literal) => {{
                    let terms = LaneTerms { diffuse: $d, specular: $s };
                    let best = dispatch_lanes!(
                        simd => run(simd, terms, &eye, &material, ambient, &lights),
                        else => panic!("no SIMD level on this machine")
                    );
                    for (i, &(pos_world, normal_world)) in points().iter().enumerate() {
                        let point = SurfacePoint { pos_world, normal_world };
                        let want = illuminate_planned::<$d, $s, false>(
                            &point, normal_world, &eye, &material, ambient, &lights, list, None,
                        );
                        let got = best[i];
                        let error = (got - want).abs().max_element();
                        assert!(
                            error <= 1e-6 * (1.0 + want.max_element()),
                            "{}, shininess {shininess}, lane {i}: {got} against {want}",
                            $what
                        );
                    }
                }};
            }
            compare!(true, true, "diffuse + specular");
            compare!(true, false, "diffuse");
            compare!(false, true, "specular");
        }
    }
}
