//! The lights of one frame, gathered from the world into flat arrays, and
//! the light each of them sends to a point (docs/MODEL.md §4).
//!
//! Gathering happens once per frame; the per-pixel loops only walk these
//! arrays: no ECS query and no allocation per pixel.
//!
//! - [`kinds`]: the light kinds as the shaders hold them, attenuation and
//!   the spot cone;
//! - [`list`]: subsets of the lights (per object, per screen tile).

mod kinds;
mod list;

pub(crate) use kinds::{Directional, Point, Spot, clamp_cos};
pub use kinds::{MIN_LIGHT_DISTANCE, point_intensity, spot_factor};
pub use list::{LIGHT_TILE_SHIFT, LIGHT_TILE_SIZE, LightList, TileLights};
pub(crate) use list::{ListRange, TileRect};

use glam::Vec3;
use hecs::{Entity, World};
use umbra_scene::{AmbientLight, DirectionalLight, LightShadows, PointLight, SpotLight};
use umbra_shadow::{ShadowLight, ShadowLightEntry};

use crate::options::ShadowOverrides;
use crate::reads::{LightSink, read_lights};
use kinds::{directional_arriving, intensity, point_arriving, spot_arriving};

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
    /// `0, 1, 2, …` as long as the largest kind: the list of every light
    /// ([`Self::all`]) is its first `directionals`, `points` and `spots`
    /// entries, so adding a light extends it by one at most.
    counting: Vec<u32>,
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
        read_lights(world, &mut Gathering(self));
        self.overrides = ShadowOverrides::default();
    }

    /// Removes every light.
    pub fn clear(&mut self) {
        self.ambient = Vec3::ZERO;
        self.directionals.clear();
        self.points.clear();
        self.spots.clear();
        self.shadow_lights.clear();
    }

    /// Extends [`Self::counting`] to the largest kind's count.
    fn count_lights(&mut self) {
        let largest = self
            .directionals
            .len()
            .max(self.points.len())
            .max(self.spots.len());
        while self.counting.len() < largest {
            self.counting.push(self.counting.len() as u32);
        }
    }

    /// Every non-ambient light, as a list.
    pub fn all(&self) -> LightList<'_> {
        LightList {
            directionals: &self.counting[..self.directionals.len()],
            points: &self.counting[..self.points.len()],
            spots: &self.counting[..self.spots.len()],
        }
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
            self.count_lights();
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
            self.count_lights();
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
            self.count_lights();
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
    /// towards the light, I_e,i the intensity arriving there (docs/MODEL.md §4).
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

/// A light set of every kind for the tests of the illumination: a dim
/// ambient, a directional, an attenuated point and an attenuated spot.
#[cfg(test)]
pub(crate) fn mixed_lights() -> LightSet {
    use umbra_scene::{Attenuation, SpotCone};
    let mut lights = LightSet::default();
    lights.push_ambient(&AmbientLight::new(Vec3::splat(0.2)).unwrap());
    lights.push_directional(
        &DirectionalLight::new(Vec3::new(0.3, -1.0, 0.2), Vec3::new(1.0, 0.9, 0.8)).unwrap(),
    );
    lights.push_point(
        &PointLight::new(
            Vec3::new(1.0, 2.0, -1.0),
            Vec3::splat(3.0),
            Attenuation::new(1.0, 0.7).unwrap(),
        )
        .unwrap(),
    );
    lights.push_spot(
        &SpotLight::new(
            Vec3::new(-1.0, 3.0, 0.5),
            Vec3::new(0.2, -1.0, 0.0),
            Vec3::new(2.0, 1.0, 0.5),
            Attenuation::new(1.5, 0.25).unwrap(),
            SpotCone::new(40.0, 6.0).unwrap(),
        )
        .unwrap(),
    );
    lights
}

/// [`LightSet::gather_with`]'s receiver of the world's lights.
struct Gathering<'a>(&'a mut LightSet);

impl LightSink for Gathering<'_> {
    fn ambient(&mut self, _: Entity, light: &AmbientLight) {
        self.0.push_ambient(light);
    }

    fn directional(&mut self, entity: Entity, light: &DirectionalLight) {
        self.0.add_directional(Some(entity), light);
    }

    fn point(&mut self, entity: Entity, light: &PointLight) {
        self.0.add_point(Some(entity), light);
    }

    fn spot(&mut self, entity: Entity, light: &SpotLight) {
        self.0.add_spot(Some(entity), light);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::{Attenuation, SpotCone};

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

    /// The list of every light holds each kind's lights in gathering
    /// order, however the kinds were interleaved when they were added.
    #[test]
    fn the_list_of_every_light_counts_each_kind() {
        let mut lights = LightSet::default();
        let sun = DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap();
        let lamp = PointLight::new(Vec3::Y, Vec3::ONE, Attenuation::NONE).unwrap();
        let torch = SpotLight::new(
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::ONE,
            Attenuation::NONE,
            cone(30.0, 1.0),
        )
        .unwrap();
        for i in 0..7 {
            lights.push_point(&lamp);
            if i % 3 == 0 {
                lights.push_directional(&sun);
            }
            if i % 2 == 0 {
                lights.push_spot(&torch);
            }
        }
        let all = lights.all();
        assert_eq!(all.directionals, [0, 1, 2]);
        assert_eq!(all.points, [0, 1, 2, 3, 4, 5, 6]);
        assert_eq!(all.spots, [0, 1, 2, 3]);
        lights.clear();
        assert!(lights.all().is_empty());
    }
}
