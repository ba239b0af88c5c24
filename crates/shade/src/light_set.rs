//! The lights of one frame, gathered from the world into flat arrays, and
//! the light each of them sends to a point (SPEC §4).
//!
//! Gathering happens once per frame; the per-pixel loops only walk these
//! arrays: no ECS query and no allocation per pixel.

use glam::Vec3;
use hecs::{Entity, World};
use umbra_scene::{
    AmbientLight, Attenuation, DirectionalLight, LightShadows, PointLight, SpotCone, SpotLight,
};
use umbra_shadow::{ShadowLight, ShadowLightEntry};

use crate::options::ShadowOverrides;

/// Distance below which a point light or spot counts as sitting exactly at
/// the lit point, in world units.
///
/// There the direction towards the light, L, is undefined. Such a light adds
/// neither diffuse nor specular light: along the surface, the light lies in
/// the tangent plane, where `N · L → 0`, so "no light" is the continuous
/// choice (and it can never produce a NaN).
pub const MIN_LIGHT_DISTANCE: f32 = 1e-12;

/// Every light of a frame, in the form the shaders use.
///
/// Built with [`LightSet::gather`] (from a world) or the `push_*` methods.
/// Light fields are public in `umbra-scene` so systems can animate them;
/// gathering therefore re-checks them: directions are normalized,
/// intensities clamped to finite non-negative values, and a light with a
/// zero or non-finite direction or position is left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LightSet {
    ambient: Vec3,
    directionals: Vec<Directional>,
    points: Vec<Point>,
    spots: Vec<Spot>,
    /// The lights whose shadows are enabled; a light's `shadow` is its
    /// index (slot) here.
    shadow_lights: Vec<ShadowLightEntry>,
    /// Applied to the lights being gathered; the default otherwise (so
    /// `push_*` take a light's settings as they are).
    overrides: ShadowOverrides,
    /// The list of every light ([`Self::all`]): `0..directionals`, then
    /// `0..points`, then `0..spots`, bounded by `all_range`.
    all_indices: Vec<u32>,
    all_range: [[u32; 4]; 1],
}

/// A directional light: L = −L_g everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Directional {
    pub to_light: Vec3,
    pub intensity: Vec3,
    pub shadow: Option<u32>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    pub pos_world: Vec3,
    pub intensity: Vec3,
    pub attenuation: Attenuation,
    pub shadow: Option<u32>,
}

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

/// A subset of a frame's non-ambient lights: for each kind, ascending
/// indices into that kind's lights (directional, point, spot, each in
/// gathering order). The planner builds one per object and per screen
/// tile; [`LightSet::for_each_arriving_in`] walks it.
///
/// Indices out of range are ignored, so a stale list cannot panic.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LightList<'a> {
    /// Indices of directional lights.
    pub directionals: &'a [u32],
    /// Indices of point lights.
    pub points: &'a [u32],
    /// Indices of spot lights.
    pub spots: &'a [u32],
}

impl LightList<'_> {
    /// Number of lights in the list.
    pub fn len(&self) -> usize {
        self.directionals.len() + self.points.len() + self.spots.len()
    }

    /// Whether the list holds no light.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl LightSet {
    /// The lights of `world`: every [`AmbientLight`], [`DirectionalLight`],
    /// [`PointLight`] and [`SpotLight`] component.
    pub fn from_world(world: &World) -> Self {
        let mut lights = Self::default();
        lights.gather(world);
        lights
    }

    /// Replaces the contents with the lights of `world`, keeping the
    /// arrays' memory. Ambient intensities add up.
    pub fn gather(&mut self, world: &World) {
        self.gather_with(world, &ShadowOverrides::default());
    }

    /// [`Self::gather`], each light's shadow settings passed through
    /// `overrides` ([`ShadowOverrides::apply`]): the shadowed lights and
    /// their settings are those the overrides leave.
    pub fn gather_with(&mut self, world: &World, overrides: &ShadowOverrides) {
        self.clear();
        self.overrides = *overrides;
        for light in world.query::<&AmbientLight>().iter() {
            self.push_ambient(light);
        }
        for (entity, light) in world.query::<(Entity, &DirectionalLight)>().iter() {
            self.add_directional(Some(entity), light);
        }
        for (entity, light) in world.query::<(Entity, &PointLight)>().iter() {
            self.add_point(Some(entity), light);
        }
        for (entity, light) in world.query::<(Entity, &SpotLight)>().iter() {
            self.add_spot(Some(entity), light);
        }
        self.overrides = ShadowOverrides::default();
    }

    /// Removes every light.
    pub fn clear(&mut self) {
        self.ambient = Vec3::ZERO;
        self.directionals.clear();
        self.points.clear();
        self.spots.clear();
        self.shadow_lights.clear();
        self.list_all();
    }

    /// Rebuilds the list of every light after a light was added.
    fn list_all(&mut self) {
        self.all_indices.clear();
        let mut bounds = [0; 4];
        for (k, count) in [self.directionals.len(), self.points.len(), self.spots.len()]
            .into_iter()
            .enumerate()
        {
            self.all_indices.extend(0..count as u32);
            bounds[k + 1] = self.all_indices.len() as u32;
        }
        self.all_range = [bounds];
    }

    /// Every non-ambient light, as a list.
    pub fn all(&self) -> LightList<'_> {
        crate::planner::list_of(&self.all_indices, &self.all_range[0])
    }

    /// The list of every light as one tile: `(ranges, indices)`.
    pub(crate) fn all_as_tile(&self) -> (&[[u32; 4]], &[u32]) {
        (&self.all_range, &self.all_indices)
    }

    /// Adds an ambient light (its intensity adds to I_a).
    pub fn push_ambient(&mut self, light: &AmbientLight) {
        self.ambient += intensity(light.intensity);
    }

    /// Adds a directional light; one with a zero direction is left out.
    pub fn push_directional(&mut self, light: &DirectionalLight) {
        self.add_directional(None, light);
    }

    /// Adds a point light; one at a non-finite position is left out.
    pub fn push_point(&mut self, light: &PointLight) {
        self.add_point(None, light);
    }

    /// Adds a spot light; one at a non-finite position or with a zero axis
    /// is left out.
    pub fn push_spot(&mut self, light: &SpotLight) {
        self.add_spot(None, light);
    }

    fn add_directional(&mut self, entity: Option<Entity>, light: &DirectionalLight) {
        if let Some(travel) = light.direction.try_normalize() {
            let shadow = self.shadow_slot(entity, light.shadows, true, || {
                ShadowLight::directional(light)
            });
            self.directionals.push(Directional {
                to_light: -travel,
                intensity: intensity(light.intensity),
                shadow,
            });
            self.list_all();
        }
    }

    fn add_point(&mut self, entity: Option<Entity>, light: &PointLight) {
        if light.position.is_finite() {
            let shadow =
                self.shadow_slot(entity, light.shadows, false, || ShadowLight::point(light));
            self.points.push(Point {
                pos_world: light.position,
                intensity: intensity(light.intensity),
                attenuation: light.attenuation,
                shadow,
            });
            self.list_all();
        }
    }

    fn add_spot(&mut self, entity: Option<Entity>, light: &SpotLight) {
        if let (true, Some(axis)) = (light.position.is_finite(), light.direction.try_normalize()) {
            let shadow =
                self.shadow_slot(entity, light.shadows, false, || ShadowLight::spot(light));
            self.spots.push(Spot {
                pos_world: light.position,
                axis,
                intensity: intensity(light.intensity),
                attenuation: light.attenuation,
                cos_cutoff: light.cone.cos_cutoff(),
                exponent: light.cone.exponent(),
                shadow,
            });
            self.list_all();
        }
    }

    /// Registers a light authored with shadow settings `authored` (as
    /// the overrides leave them) and returns its slot, if its shadows are
    /// enabled.
    fn shadow_slot(
        &mut self,
        entity: Option<Entity>,
        authored: LightShadows,
        directional: bool,
        light: impl FnOnce() -> Option<ShadowLight>,
    ) -> Option<u32> {
        let settings = self.overrides.apply(authored, directional);
        if !settings.enabled {
            return None;
        }
        let light = ShadowLight {
            settings,
            ..light()?
        };
        self.shadow_lights.push(ShadowLightEntry { entity, light });
        Some(self.shadow_lights.len() as u32 - 1)
    }

    /// The shadowed lights; [`Self::for_each_arriving_shadowed`] passes
    /// each light's index here (its shadow slot).
    pub fn shadow_lights(&self) -> &[ShadowLightEntry] {
        &self.shadow_lights
    }

    /// The shadow slot of every non-ambient light, in the order of
    /// [`Self::for_each_arriving`]: `None` for a light without shadows.
    pub fn shadow_slots(&self) -> impl Iterator<Item = Option<u32>> + '_ {
        self.directionals
            .iter()
            .map(|l| l.shadow)
            .chain(self.points.iter().map(|l| l.shadow))
            .chain(self.spots.iter().map(|l| l.shadow))
    }

    /// I_a: the sum of the ambient lights.
    pub fn ambient(&self) -> Vec3 {
        self.ambient
    }

    /// Number of non-ambient lights (directional, point and spot).
    pub fn len(&self) -> usize {
        self.directionals.len() + self.points.len() + self.spots.len()
    }

    /// Whether there is no non-ambient light.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of non-ambient lights whose shadows are enabled.
    pub fn shadowed(&self) -> usize {
        self.shadow_lights.len()
    }

    /// The directional lights (for the planner).
    pub(crate) fn directionals(&self) -> &[Directional] {
        &self.directionals
    }

    /// The point lights (for the planner).
    pub(crate) fn points(&self) -> &[Point] {
        &self.points
    }

    /// The spot lights (for the planner).
    pub(crate) fn spots(&self) -> &[Spot] {
        &self.spots
    }

    /// Calls `f(L_i, I_e,i)` for each non-ambient light, in the order
    /// directional, point, spot: L_i the unit vector from `pos_world`
    /// towards the light, I_e,i the intensity arriving there (SPEC §4).
    ///
    /// Lights that send nothing to the point are skipped: a spot whose cone
    /// does not contain it, and a point or spot light closer than
    /// [`MIN_LIGHT_DISTANCE`] (L undefined).
    #[inline(always)]
    pub fn for_each_arriving(&self, pos_world: Vec3, mut f: impl FnMut(Vec3, Vec3)) {
        self.for_each_arriving_shadowed(pos_world, |to_light, intensity, _| f(to_light, intensity));
    }

    /// Like [`Self::for_each_arriving`], also passing each light's shadow
    /// slot (`None` without shadows): `f(L_i, I_e,i, slot)`.
    #[inline(always)]
    pub fn for_each_arriving_shadowed(
        &self,
        pos_world: Vec3,
        mut f: impl FnMut(Vec3, Vec3, Option<u32>),
    ) {
        for light in &self.directionals {
            directional_arriving(light, &mut f);
        }
        for light in &self.points {
            point_arriving(light, pos_world, &mut f);
        }
        for light in &self.spots {
            spot_arriving(light, pos_world, &mut f);
        }
    }

    /// Like [`Self::for_each_arriving_shadowed`], for the lights of `list`
    /// only, in the same order (so a list of every light gives the very
    /// same sums, bit for bit).
    #[inline(always)]
    pub fn for_each_arriving_in(
        &self,
        list: LightList<'_>,
        pos_world: Vec3,
        mut f: impl FnMut(Vec3, Vec3, Option<u32>),
    ) {
        for &i in list.directionals {
            if let Some(light) = self.directionals.get(i as usize) {
                directional_arriving(light, &mut f);
            }
        }
        for &i in list.points {
            if let Some(light) = self.points.get(i as usize) {
                point_arriving(light, pos_world, &mut f);
            }
        }
        for &i in list.spots {
            if let Some(light) = self.spots.get(i as usize) {
                spot_arriving(light, pos_world, &mut f);
            }
        }
    }
}

#[inline(always)]
fn directional_arriving(light: &Directional, f: &mut impl FnMut(Vec3, Vec3, Option<u32>)) {
    f(light.to_light, light.intensity, light.shadow);
}

#[inline(always)]
fn point_arriving(light: &Point, pos_world: Vec3, f: &mut impl FnMut(Vec3, Vec3, Option<u32>)) {
    if let Some((to_light, r)) = towards(pos_world, light.pos_world) {
        f(
            to_light,
            point_intensity(light.intensity, &light.attenuation, r),
            light.shadow,
        );
    }
}

#[inline(always)]
fn spot_arriving(light: &Spot, pos_world: Vec3, f: &mut impl FnMut(Vec3, Vec3, Option<u32>)) {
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
/// `r` (SPEC §4): `I(r) = I_0 / (C_1 + C_2 · r)`.
#[inline(always)]
pub fn point_intensity(intensity: Vec3, attenuation: &Attenuation, r: f32) -> Vec3 {
    intensity * attenuation.factor(r)
}

/// The cone factor of a spot (SPEC §4): `cos(θ)^c` when `θ ≤ α`, else 0,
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
/// (SPEC §6); values above 1 are rounding errors.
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
fn intensity(value: Vec3) -> Vec3 {
    Vec3::from_array(
        value
            .to_array()
            .map(|c| if c.is_finite() { c.max(0.0) } else { 0.0 }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cone(cutoff_deg: f32, exponent: f32) -> SpotCone {
        SpotCone::new(cutoff_deg, exponent).unwrap()
    }

    #[test]
    fn point_intensity_falls_off_as_spec_4_says() {
        // (I_0, C_1, C_2, r, expected I(r)), expected by hand.
        let cases: [(f32, f32, f32, f32, f32); 5] = [
            (1.0, 1.0, 0.0, 7.0, 1.0),
            (2.0, 1.0, 0.5, 2.0, 1.0),  // 2 / (1 + 1)
            (3.0, 2.0, 1.0, 4.0, 0.5),  // 3 / (2 + 4)
            (1.0, 1.0, 0.25, 0.0, 1.0), // r = 0: I_0 / C_1
            (10.0, 4.0, 3.0, 2.0, 1.0), // 10 / (4 + 6)
        ];
        for (i0, c1, c2, r, expected) in cases {
            let att = Attenuation::new(c1, c2).unwrap();
            let got = point_intensity(Vec3::splat(i0), &att, r);
            assert!(
                (got - Vec3::splat(expected)).abs().max_element() < 1e-6,
                "I_0={i0} C_1={c1} C_2={c2} r={r}: {got}"
            );
        }
    }

    #[test]
    fn spot_cone_factor_cases() {
        // (α, c, cos θ, expected), expected by hand.
        let cases: [(f32, f32, f32, f32); 9] = [
            (30.0, 2.0, 1.0, 1.0),
            (30.0, 2.0, 0.9, 0.81),
            (30.0, 1.0, 0.5, 0.0),              // θ = 60° > α
            (60.0, 3.0, 0.5, 0.125),            // θ = α: inside
            (30.0, 10_000.0, 1.000_000_1, 1.0), // rounding above 1
            (90.0, 0.0, 0.0, 1.0),              // 0^0 = 1 at θ = α = 90°
            (90.0, 2.0, 0.0, 0.0),
            (90.0, 0.0, -0.5, 0.0), // behind the light
            (45.0, 1.0, f32::NAN, 0.0),
        ];
        for (cutoff, exponent, cos_theta, expected) in cases {
            let got = spot_factor(&cone(cutoff, exponent), cos_theta);
            assert!(
                (got - expected).abs() < 1e-6,
                "α={cutoff} c={exponent} cos θ={cos_theta}: {got}"
            );
        }
    }

    #[test]
    fn arriving_light_per_kind() {
        let mut lights = LightSet::default();
        lights.push_directional(&DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap());
        lights.push_point(
            &PointLight::new(
                Vec3::new(0.0, 4.0, 0.0),
                Vec3::splat(3.0),
                Attenuation::new(1.0, 0.5).unwrap(),
            )
            .unwrap(),
        );
        // A spot above (0, 0, 3) pointing straight down, 3 units up: the
        // origin is at θ = 45°, inside a 50° cone: factor cos 45°.
        lights.push_spot(
            &SpotLight::new(
                Vec3::new(0.0, 3.0, 3.0),
                Vec3::NEG_Y,
                Vec3::ONE,
                Attenuation::NONE,
                cone(50.0, 1.0),
            )
            .unwrap(),
        );
        let mut seen = Vec::new();
        lights.for_each_arriving(Vec3::ZERO, |l, i| seen.push((l, i)));
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let expected = [
            (Vec3::Y, Vec3::ONE),
            (Vec3::Y, Vec3::ONE), // 3 / (1 + 0.5 · 4)
            (Vec3::new(0.0, s, s), Vec3::splat(s)),
        ];
        assert_eq!(seen.len(), expected.len());
        for ((l, i), (el, ei)) in seen.iter().zip(expected) {
            assert!(
                (*l - el).length() < 1e-6 && (*i - ei).length() < 1e-6,
                "{l} {i}"
            );
        }
    }

    #[test]
    fn a_light_at_the_point_sends_nothing() {
        let mut lights = LightSet::default();
        let at = Vec3::new(1.0, 2.0, 3.0);
        lights.push_point(&PointLight::new(at, Vec3::ONE, Attenuation::NONE).unwrap());
        lights.push_spot(
            &SpotLight::new(at, Vec3::X, Vec3::ONE, Attenuation::NONE, cone(90.0, 0.0)).unwrap(),
        );
        let mut calls = 0;
        lights.for_each_arriving(at, |_, _| calls += 1);
        assert_eq!(calls, 0);
    }

    #[test]
    fn animated_fields_are_rechecked_when_gathered() {
        let mut world = World::new();
        let mut bad_direction = DirectionalLight::new(Vec3::Y, Vec3::ONE).unwrap();
        bad_direction.direction = Vec3::ZERO;
        let mut scaled = DirectionalLight::new(Vec3::Y, Vec3::ONE).unwrap();
        scaled.direction = Vec3::new(0.0, -5.0, 0.0);
        scaled.intensity = Vec3::new(f32::NAN, -1.0, 2.0);
        let mut far = PointLight::new(Vec3::ZERO, Vec3::ONE, Attenuation::NONE).unwrap();
        far.position = Vec3::INFINITY;
        world.spawn((bad_direction,));
        world.spawn((scaled,));
        world.spawn((far,));
        world.spawn((AmbientLight::new(Vec3::splat(0.25)).unwrap(),));
        world.spawn((AmbientLight::new(Vec3::splat(0.5)).unwrap(),));
        let lights = LightSet::from_world(&world);
        assert_eq!(lights.len(), 1);
        assert_eq!(lights.ambient(), Vec3::splat(0.75));
        let mut seen = Vec::new();
        lights.for_each_arriving(Vec3::ZERO, |l, i| seen.push((l, i)));
        assert_eq!(seen, [(Vec3::Y, Vec3::new(0.0, 0.0, 2.0))]);
    }
}
