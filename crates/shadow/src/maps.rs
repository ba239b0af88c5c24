//! The shadow maps of a frame: which lights need a phase-1 pass, which
//! maps can be reused, and the lookups the shaders call.

use glam::Vec3;
use hecs::{Entity, World};
use umbra_raster::lanes::{LANES, Vec3Batch};
use umbra_raster::{FramebufferError, Rasterizer};
use umbra_scene::Camera;

use crate::bias::ShadowBias;
use crate::cache::MapKey;
use crate::filter::ShadowFilter;
use crate::fitting::{FitScratch, MapProjection, ShadowScene};
use crate::light::{LightShape, ShadowLight};
use crate::map::{ConvexReceiver, ShadowMap};
use crate::pyramid::{DepthPyramid, OwnerGrid};
use crate::render::DepthPass;
use crate::texels::FaceTexels;

/// One shadowed light of a frame, in the order the shaders number them
/// (its slot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowLightEntry {
    /// The light's entity, which identifies its map from frame to frame;
    /// `None` for a light not from a world (its map is matched by slot).
    pub entity: Option<Entity>,
    /// The light.
    pub light: ShadowLight,
}

/// What became of one light's phase-1 pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassOutcome {
    /// The map was rendered this frame.
    Rendered,
    /// The map of an earlier frame was reused: neither the light, its
    /// fitted projection nor any caster in its reach changed.
    Cached,
    /// No caster lies in the light's reach of a visible receiver: no map,
    /// everything is lit.
    NoCastersInReach,
    /// The map could not be allocated: no map, everything is lit.
    OutOfMemory,
}

impl PassOutcome {
    /// The reason shown in frame statistics.
    pub fn reason(self) -> &'static str {
        match self {
            PassOutcome::Rendered => "rendered",
            PassOutcome::Cached => "cached",
            PassOutcome::NoCastersInReach => "no casters in reach",
            PassOutcome::OutOfMemory => "out of memory",
        }
    }
}

/// The outcome of one light's pass and how many casters it drew.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadowPassReport {
    /// What happened.
    pub outcome: PassOutcome,
    /// Casters in the light's reach.
    pub casters: usize,
}

/// A map and whose it is.
#[derive(Debug)]
struct OwnedMap {
    entity: Option<Entity>,
    slot: usize,
    map: ShadowMap,
}

/// The shadow maps of the shadowed lights, kept from frame to frame.
///
/// [`ShadowMaps::update`] runs phase 1 for the lights that need it;
/// [`ShadowMaps::visibility`] is phase 2's lookup. A map is re-rendered
/// only when its light, its fitted projection (for a directional light
/// this follows the camera) or a caster in its reach changed.
#[derive(Debug, Default)]
pub struct ShadowMaps {
    scene: ShadowScene,
    maps: Vec<Option<OwnedMap>>,
    spare: Vec<OwnedMap>,
    pass: DepthPass,
    casters: Vec<usize>,
    /// The working lists of fitting, kept from frame to frame.
    fitting: FitScratch,
    /// The key of the map being updated: compared with the map's own,
    /// and traded with it when the map is rendered again, so that keys
    /// keep their memory.
    key: MapKey,
    /// One report per light of the last update.
    reports: Vec<ShadowPassReport>,
    bias: ShadowBias,
    /// The shape of each slot's light, this frame.
    shapes: Vec<LightShape>,
    /// Who can have drawn where in the map being rendered.
    owners: OwnerGrid,
}

impl ShadowMaps {
    /// The bias lookups use.
    pub fn bias(&self) -> ShadowBias {
        self.bias
    }

    /// Sets the bias (takes effect on the next lookup; no map is redrawn).
    pub fn set_bias(&mut self, bias: ShadowBias) {
        self.bias = bias;
        for owned in self.maps.iter_mut().flatten() {
            owned.map.bias = bias;
        }
    }

    /// The scene of the last update.
    pub fn scene(&self) -> &ShadowScene {
        &self.scene
    }

    /// The map of `slot`, if the last update made or kept one.
    pub fn map(&self, slot: usize) -> Option<&ShadowMap> {
        self.maps.get(slot)?.as_ref().map(|owned| &owned.map)
    }

    /// Drops this frame's maps (kept for reuse by the next update).
    pub fn clear(&mut self) {
        self.shapes.clear();
        self.reports.clear();
        self.spare.extend(self.maps.drain(..).flatten());
    }

    /// Makes the next [`ShadowMaps::update`] render every map again, as a
    /// renderer without a cache does each frame, while keeping the maps'
    /// memory for reuse (so a cold frame costs the passes, not allocation).
    pub fn forget(&mut self) {
        for owned in self.maps.iter_mut().flatten().chain(&mut self.spare) {
            // A key with no light is never equal to a fitted map's key.
            owned.map.key.shape = None;
        }
    }

    /// Phase 1 for a frame of `world` seen by `camera` on an image of
    /// `aspect` (width / height): one map per entry of `lights` (slot =
    /// index), rendered, reused or skipped. Returns one report per light.
    pub fn update(
        &mut self,
        world: &World,
        camera: &Camera,
        aspect: f32,
        lights: &[ShadowLightEntry],
        rasterizer: &mut Rasterizer,
    ) -> &[ShadowPassReport] {
        self.scene.gather(world, camera, aspect);
        self.clear();
        self.shapes.clear();
        self.shapes
            .extend(lights.iter().map(|entry| entry.light.shape));
        for (slot, entry) in lights.iter().enumerate() {
            let (map, report) = self.update_one(slot, entry, rasterizer);
            self.maps.push(map);
            self.reports.push(report);
        }
        // Maps of lights that are gone are dropped.
        self.spare.clear();
        &self.reports
    }

    /// One report per light of the last [`ShadowMaps::update`] (none
    /// after [`ShadowMaps::clear`]).
    pub fn reports(&self) -> &[ShadowPassReport] {
        &self.reports
    }

    fn update_one(
        &mut self,
        slot: usize,
        entry: &ShadowLightEntry,
        rasterizer: &mut Rasterizer,
    ) -> (Option<OwnedMap>, ShadowPassReport) {
        let size = entry.light.settings.map_size.clamp(
            umbra_scene::LightShadows::MIN_MAP_SIZE,
            umbra_scene::LightShadows::MAX_MAP_SIZE,
        );
        let report = |outcome| ShadowPassReport {
            outcome,
            casters: 0,
        };
        let Some(projection) =
            self.scene
                .fit(&entry.light, size, &mut self.casters, &mut self.fitting)
        else {
            return (None, report(PassOutcome::NoCastersInReach));
        };
        let casters = self.casters.len();
        let previous = self
            .spare
            .iter()
            .position(|m| m.entity == entry.entity && (m.entity.is_some() || m.slot == slot))
            .map(|i| self.spare.swap_remove(i));
        let filter = ShadowFilter::from_settings(&entry.light.settings);
        // The one hard tap reads neither the pyramid nor the claims
        // (`ShadowMap::occlusion` on its exact path): a hard map goes
        // without them, and with them once a filter wants them.
        let summaries = filter != ShadowFilter::Hard;
        self.key.set(
            entry.light.shape,
            size,
            projection,
            (&self.scene.objects, &self.casters),
            summaries,
        );
        if let Some(mut owned) = previous {
            owned.slot = slot;
            owned.map.filter = filter;
            owned.map.bias = self.bias;
            if owned.map.key.serves(&self.key) {
                return (
                    Some(owned),
                    ShadowPassReport {
                        outcome: PassOutcome::Cached,
                        casters,
                    },
                );
            }
            std::mem::swap(&mut owned.map.key, &mut self.key);
            return match self.render(&mut owned.map, projection, size, rasterizer) {
                Ok(()) => (
                    Some(owned),
                    ShadowPassReport {
                        outcome: PassOutcome::Rendered,
                        casters,
                    },
                ),
                Err(_) => (None, report(PassOutcome::OutOfMemory)),
            };
        }
        let mut map = ShadowMap {
            projection,
            size,
            texels: FaceTexels::default(),
            nearest: f32::INFINITY,
            pyramid: DepthPyramid::default(),
            filter,
            bias: self.bias,
            key: std::mem::take(&mut self.key),
        };
        match self.render(&mut map, projection, size, rasterizer) {
            Ok(()) => (
                Some(OwnedMap {
                    entity: entry.entity,
                    slot,
                    map,
                }),
                ShadowPassReport {
                    outcome: PassOutcome::Rendered,
                    casters,
                },
            ),
            Err(_) => (None, report(PassOutcome::OutOfMemory)),
        }
    }

    fn render(
        &mut self,
        map: &mut ShadowMap,
        projection: MapProjection,
        size: u32,
        rasterizer: &mut Rasterizer,
    ) -> Result<(), FramebufferError> {
        map.projection = projection;
        map.size = size;
        map.texels.reset(size);
        let summaries = map.key.summaries;
        let owners = &mut self.owners;
        if summaries {
            rasterizer.install(|| owners.reset(size, projection.faces()));
        } else {
            owners.disable();
        }
        self.pass.render(
            rasterizer,
            size,
            projection.face_views(),
            projection.measure(),
            projection.near(),
            &self.scene.objects,
            &self.casters,
            &mut map.texels,
            &mut self.owners,
        )?;
        if !summaries {
            // No early-outs: every lookup takes its tap, and none is
            // "beyond every caster".
            map.pyramid.clear();
            map.nearest = f32::NEG_INFINITY;
            return Ok(());
        }
        let ShadowMap {
            texels, pyramid, ..
        } = map;
        let owners = &self.owners;
        rasterizer.install(|| pyramid.build(texels, owners));
        map.nearest = map.pyramid.nearest().unwrap_or_else(|| {
            map.texels
                .stored()
                .iter()
                .copied()
                .filter(|d| d.is_finite())
                .fold(f32::INFINITY, f32::min)
        });
        Ok(())
    }

    /// The maps as the lookups on `entity` see them ([`ShadowsOn`]); on
    /// no object for `None` (every texel counts).
    pub fn on(&self, entity: Option<Entity>, double_sided: bool) -> ShadowsOn<'_> {
        ShadowsOn {
            maps: self,
            receiver: entity.and_then(|e| self.convex_receiver(e, double_sided)),
        }
    }

    /// What the lookups on `entity` may pass over (docs/MODEL.md §8.8):
    /// `Some` where it is convex (or flat) in the last update's scene.
    /// A draw that lights back faces (`double_sided`) passes its normals
    /// turned, so only a flat object keeps the exemption there.
    pub fn convex_receiver(&self, entity: Entity, double_sided: bool) -> Option<ConvexReceiver> {
        let object = self.scene.objects.iter().find(|o| o.entity == entity)?;
        let id = object.receiver_id()?;
        (object.flat || !double_sided).then_some(ConvexReceiver {
            id,
            two_sided: object.flat,
        })
    }

    /// What the shadow-mask view shows for the light of `slot`: 0 where the
    /// surface faces away from the light (its own, attached shadow), else
    /// [`Self::visibility_on`].
    pub fn mask_visibility(
        &self,
        slot: usize,
        pos_world: Vec3,
        normal_world: Vec3,
        receiver: Option<ConvexReceiver>,
    ) -> f32 {
        let to_light = match self.shapes.get(slot) {
            Some(LightShape::Directional { direction }) => -*direction,
            Some(LightShape::Spot { position, .. } | LightShape::Point { position }) => {
                *position - pos_world
            }
            None => return 1.0,
        };
        if normal_world.dot(to_light) > 0.0 {
            self.visibility_on(slot, pos_world, normal_world, receiver)
        } else {
            0.0
        }
    }

    /// [`Self::visibility_on`] of the light of `slot` for each lane of a
    /// batch where `wanted`, 1 elsewhere (bit for bit the scalar lookups).
    #[inline]
    pub fn visibility_lanes(
        &self,
        slot: usize,
        pos_world: &Vec3Batch,
        normal_world: &Vec3Batch,
        wanted: [bool; LANES],
        receiver: Option<ConvexReceiver>,
    ) -> [f32; LANES] {
        match self.maps.get(slot) {
            Some(Some(owned)) => {
                owned
                    .map
                    .visibility_lanes(pos_world, normal_world, wanted, receiver)
            }
            _ => [1.0; LANES],
        }
    }

    /// [`Self::visibility`] of a point on `receiver`
    /// ([`ShadowMap::visibility_on`]).
    #[inline]
    pub fn visibility_on(
        &self,
        slot: usize,
        pos_world: Vec3,
        normal_world: Vec3,
        receiver: Option<ConvexReceiver>,
    ) -> f32 {
        match self.maps.get(slot) {
            Some(Some(owned)) => owned.map.visibility_on(pos_world, normal_world, receiver),
            _ => 1.0,
        }
    }

    /// Phase 2: how much of the light of `slot` reaches `pos_world` on a
    /// surface with normal `normal_world`, in [0, 1] (1 = lit). A slot
    /// without a map is lit everywhere.
    #[inline]
    pub fn visibility(&self, slot: usize, pos_world: Vec3, normal_world: Vec3) -> f32 {
        match self.maps.get(slot) {
            Some(Some(owned)) => owned.map.visibility(pos_world, normal_world),
            _ => 1.0,
        }
    }
}

/// The shadow maps as the lookups on one object see them: a convex
/// object's own texels do not shadow it (docs/MODEL.md §8.8).
#[derive(Debug, Clone, Copy)]
pub struct ShadowsOn<'a> {
    maps: &'a ShadowMaps,
    receiver: Option<ConvexReceiver>,
}

impl<'a> ShadowsOn<'a> {
    /// The maps.
    pub fn maps(&self) -> &'a ShadowMaps {
        self.maps
    }

    /// [`ShadowMaps::visibility_on`] on this object.
    #[inline(always)]
    pub fn visibility(&self, slot: usize, pos_world: Vec3, normal_world: Vec3) -> f32 {
        self.maps
            .visibility_on(slot, pos_world, normal_world, self.receiver)
    }

    /// [`ShadowMaps::visibility_lanes`] on this object.
    #[inline]
    pub fn visibility_lanes(
        &self,
        slot: usize,
        pos_world: &Vec3Batch,
        normal_world: &Vec3Batch,
        wanted: [bool; LANES],
    ) -> [f32; LANES] {
        self.maps
            .visibility_lanes(slot, pos_world, normal_world, wanted, self.receiver)
    }

    /// [`ShadowMaps::mask_visibility`] on this object.
    #[inline]
    pub fn mask_visibility(&self, slot: usize, pos_world: Vec3, normal_world: Vec3) -> f32 {
        self.maps
            .mask_visibility(slot, pos_world, normal_world, self.receiver)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::map::{Step, TapPath};
    use umbra_raster::lanes::{LANES, Vec3Batch};
    use umbra_scene::{
        Attenuation, DirectionalLight, LightShadows, Material, Mesh, PointLight, SpotCone,
        SpotLight, Transform, shapes,
    };

    /// Storing each face as the window of tiles its casters reached, and
    /// drawing only the front faces of solid casters, all casters of a
    /// face in one draw, give the very map of storing every face whole
    /// with every triangle drawn, caster by caster: every texel
    /// and the pyramid's bounds bit for bit, for every light kind; a cube
    /// map stores under half its texels (a face that sees no caster,
    /// nothing), and the solids' back faces are left out.
    #[test]
    fn windows_store_the_whole_map_in_a_fraction_of_its_texels() {
        let (world, _, _) = every_kind_of_caster(4);
        let camera =
            Camera::perspective(Vec3::new(0.0, 3.0, 5.0), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
        let pcf = LightShadows::default().with_map_size(256).unwrap();
        let hard = pcf.with_filter(false, 1).unwrap();
        let pcss = LightShadows::new(true, 0.3)
            .unwrap()
            .with_filter(true, 1)
            .unwrap()
            .with_map_size(256)
            .unwrap();
        for settings in [hard, pcf, pcss] {
            compare_windowed_with_whole(&world, &camera, settings);
        }
    }

    /// A floor point under the middle of a wide box, lit by a small
    /// soft spot and point light, is umbra by the pyramid alone: the
    /// search proves every tap occluded and the filter within it, so no
    /// tap is taken — and taking every tap of the search and the filter
    /// (the reference) gives 0 too. Under the edge of the box's top (whose
    /// shadow's edge lies at x = 1.5) the search must take its taps.
    #[test]
    fn pcss_in_umbra_takes_no_taps() {
        let mut world = World::new();
        world.spawn((
            Transform::from_translation(Vec3::ZERO),
            Mesh::new(shapes::plane(8.0, 4).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
            Mesh::new(shapes::cube(2.0).unwrap()),
            Material::default(),
        ));
        let camera =
            Camera::perspective(Vec3::new(0.0, 3.0, 5.0), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
        let settings = LightShadows::new(true, 0.05)
            .unwrap()
            .with_filter(true, 9)
            .unwrap()
            .with_map_size(512)
            .unwrap();
        let lights = [
            ShadowLight::spot(
                &SpotLight::new(
                    Vec3::new(0.0, 6.0, 0.0),
                    Vec3::NEG_Y,
                    Vec3::ONE,
                    Attenuation::NONE,
                    SpotCone::new(45.0, 2.0).unwrap(),
                )
                .unwrap(),
            ),
            ShadowLight::point(
                &PointLight::new(Vec3::new(0.0, 6.0, 0.0), Vec3::ONE, Attenuation::NONE).unwrap(),
            ),
        ];
        for light in lights.map(|light| light.expect("a shadowable light")) {
            let entries = [ShadowLightEntry {
                entity: None,
                light: ShadowLight { settings, ..light },
            }];
            let mut maps = ShadowMaps::default();
            maps.update(&world, &camera, 1.5, &entries, &mut Rasterizer::default());
            let map = maps.map(0).expect("the box is in reach");
            let ShadowFilter::Pcss { radius, taps } = map.filter() else {
                panic!("a soft light's map filters with PCSS");
            };
            let step = |pos: Vec3| {
                let r = map
                    .receiver(pos, Vec3::Y, None)
                    .expect("the floor faces the light");
                let path = TapPath::Plane(map.texel_plane(&r));
                map.pcss_search(&r, &path, radius, taps)
            };
            let middle = Vec3::new(0.1, 0.0, -0.1);
            assert_eq!(step(middle), Step::Done(0.0), "{light:?}");
            assert_eq!(map.visibility_reference(middle, Vec3::Y), 0.0);
            assert!(
                matches!(step(Vec3::new(1.5, 0.0, 0.2)), Step::Taps { .. }),
                "{light:?}: under the slab's edge"
            );
        }
    }

    /// A floor of `floor_subdivisions` (8 × 8 world units) with a sphere
    /// (convex), a cube, a torus (solid but not convex, so it shadows
    /// itself) and, under the floor, a box that keeps the floor a caster
    /// too; and the floor's and the sphere's entities.
    pub(crate) fn every_kind_of_caster(floor_subdivisions: u32) -> (World, Entity, Entity) {
        let mut world = World::new();
        let floor = world.spawn((
            Transform::from_translation(Vec3::ZERO),
            Mesh::new(shapes::plane(8.0, floor_subdivisions).unwrap()),
            Material::default(),
        ));
        let sphere = world.spawn((
            Transform::from_translation(Vec3::new(-0.8, 0.6, 0.3)),
            Mesh::new(shapes::sphere(0.6, 24).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(0.9, 0.5, -0.4)),
            Mesh::new(shapes::cube(0.5).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(0.4, 0.35, 1.2)),
            Mesh::new(shapes::torus(0.5, 0.18, 32, 12).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(0.2, -0.5, 0.1)),
            Mesh::new(shapes::cube(0.3).unwrap()),
            Material::default(),
        ));
        (world, floor, sphere)
    }

    /// A map for the one hard tap keeps neither the pyramid nor the
    /// claims (they cost a pass over its texels), and its lookups are the
    /// tap-by-tap reference's; a filter that reads them renders the map
    /// again with them, and a map with them serves the hard tap as it is.
    #[test]
    fn a_hard_map_goes_without_summaries_until_a_filter_wants_them() {
        let mut world = World::new();
        world.spawn((
            Transform::from_translation(Vec3::ZERO),
            Mesh::new(shapes::plane(8.0, 4).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(-0.8, 0.6, 0.3)),
            Mesh::new(shapes::sphere(0.6, 24).unwrap()),
            Material::default(),
        ));
        let camera =
            Camera::perspective(Vec3::new(0.0, 3.0, 5.0), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
        let light = ShadowLight::point(
            &PointLight::new(Vec3::new(0.1, 2.4, 0.2), Vec3::ONE, Attenuation::NONE).unwrap(),
        )
        .expect("a shadowable light");
        let pcf = LightShadows::default().with_map_size(256).unwrap();
        let hard = pcf.with_filter(false, 1).unwrap();
        assert_eq!(ShadowFilter::from_settings(&hard), ShadowFilter::Hard);
        assert_ne!(ShadowFilter::from_settings(&pcf), ShadowFilter::Hard);
        let entry = |settings| {
            [ShadowLightEntry {
                entity: None,
                light: ShadowLight { settings, ..light },
            }]
        };
        let mut maps = ShadowMaps::default();
        let mut rasterizer = Rasterizer::default();
        let mut update = |maps: &mut ShadowMaps, settings| {
            maps.update(&world, &camera, 1.5, &entry(settings), &mut rasterizer);
            let map = maps.map(0).expect("the sphere is in reach");
            (maps.reports()[0].outcome, map.pyramid.nearest().is_some())
        };
        assert_eq!(update(&mut maps, hard), (PassOutcome::Rendered, false));
        // The hard tap on SIMD lanes (the scalar one is the reference's
        // exact path) on a map without summaries.
        let map = maps.map(0).unwrap();
        let mut shadowed = 0;
        for row in 0..24 {
            let points: [Vec3; LANES] = std::array::from_fn(|l| {
                let (x, z) = ((row * LANES + l) % 16, (row * LANES + l) / 16);
                Vec3::new(-3.0 + 0.4 * x as f32, 0.0, -3.0 + 0.5 * z as f32)
            });
            let lanes = map.visibility_lanes(
                &Vec3Batch::from_vectors(points),
                &Vec3Batch::from_vectors([Vec3::Y; LANES]),
                [true; LANES],
                None,
            );
            for (pos, lane) in points.into_iter().zip(lanes) {
                assert_eq!(lane, map.visibility_reference(pos, Vec3::Y), "{pos}");
                shadowed += usize::from(lane == 0.0);
            }
        }
        assert!(shadowed > 3, "the sphere's shadow is among the points");
        assert_eq!(update(&mut maps, hard), (PassOutcome::Cached, false));
        assert_eq!(update(&mut maps, pcf), (PassOutcome::Rendered, true));
        assert_eq!(update(&mut maps, pcf), (PassOutcome::Cached, true));
        assert_eq!(update(&mut maps, hard), (PassOutcome::Cached, true));
    }

    fn compare_windowed_with_whole(world: &World, camera: &Camera, settings: LightShadows) {
        // The lights, and (`moved`) the lights somewhere else, whose maps
        // the windowed maps are first rendered for: so they are rendered
        // again over an earlier render's texels, as a moving light's are
        // every frame, and must come out as if fresh.
        let lights = |moved: bool| {
            let shift = if moved {
                Vec3::new(1.3, -0.6, -0.9)
            } else {
                Vec3::ZERO
            };
            [
                ShadowLight::directional(
                    &DirectionalLight::new(Vec3::new(-0.9, -1.0, 0.1) + shift, Vec3::ONE).unwrap(),
                ),
                ShadowLight::spot(
                    &SpotLight::new(
                        Vec3::new(3.0, 5.0, 1.6) + shift,
                        Vec3::new(-3.3, -5.0, -0.8),
                        Vec3::ONE,
                        Attenuation::NONE,
                        SpotCone::new(40.0, 2.0).unwrap(),
                    )
                    .unwrap(),
                ),
                ShadowLight::point(
                    &PointLight::new(
                        Vec3::new(0.1, 2.4, 0.2) + shift,
                        Vec3::ONE,
                        Attenuation::NONE,
                    )
                    .unwrap(),
                ),
            ]
        };
        let entries_of = |moved: bool| -> Vec<ShadowLightEntry> {
            lights(moved)
                .into_iter()
                .map(|light| ShadowLightEntry {
                    entity: None,
                    light: ShadowLight {
                        settings,
                        ..light.unwrap()
                    },
                })
                .collect()
        };
        let entries = entries_of(false);
        let render = |reference: bool| {
            let mut maps = ShadowMaps::default();
            maps.pass.whole_faces = reference;
            maps.pass.reference_draws = reference;
            let mut rasterizer = Rasterizer::default();
            if !reference {
                maps.update(world, camera, 1.5, &entries_of(true), &mut rasterizer);
            }
            let reports = maps.update(world, camera, 1.5, &entries, &mut rasterizer);
            assert!(
                reports.iter().all(|r| r.outcome == PassOutcome::Rendered),
                "{reports:?}"
            );
            maps
        };
        let (windowed, whole) = (render(false), render(true));
        // The last map's solid casters (the sphere's 528 triangles, the
        // torus's 768, two cubes' 12 each) were drawn by their front faces
        // only: about half of them.
        let facing = windowed.pass.facing_triangles();
        assert!((500..800).contains(&facing), "{facing} front faces");
        assert_eq!(whole.pass.facing_triangles(), 0);
        for slot in 0..entries.len() {
            let (a, b) = (windowed.map(slot).unwrap(), whole.map(slot).unwrap());
            let size = a.size();
            let dense = a.faces() * (size * size) as usize;
            assert_eq!(b.texels.stored().len(), dense);
            let stored = a.texels.stored().len();
            // A map fitted to its casters (directional, spot) may have
            // casters in every tile; a cube map's faces mostly do not
            // (here the floor fills the lower face and the lower half of
            // each side: a third of the texels).
            assert!(
                stored <= dense && (slot < 2 || 2 * stored < dense),
                "slot {slot}: {stored} of {dense} stored"
            );
            let mut drawn = 0;
            for face in 0..a.faces() {
                for y in 0..size {
                    for x in 0..size {
                        let (got, want) = (a.texel(face, x, y), b.texel(face, x, y));
                        assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits));
                        drawn += usize::from(want.is_some_and(f32::is_finite));
                    }
                }
                for (x0, y0) in [(0, 0), (40, 17), (100, 130), (250, 3)] {
                    for extent in [0, 5, 31, 255] {
                        let (x1, y1) = ((x0 + extent).min(255), (y0 + extent).min(255));
                        assert_eq!(
                            a.pyramid.bounds(face, x0, y0, x1, y1),
                            b.pyramid.bounds(face, x0, y0, x1, y1)
                        );
                    }
                }
            }
            assert!(drawn > 0 && stored >= drawn);
            assert_eq!(a.nearest.to_bits(), b.nearest.to_bits());
            // And so every lookup: on the floor and on the sphere.
            let mut receivers: Vec<(Vec3, Vec3)> = (0..40 * 40)
                .map(|i| {
                    let (x, z) = ((i % 40) as f32 / 39.0, (i / 40) as f32 / 39.0);
                    (Vec3::new(-3.0 + 6.0 * x, 0.0, -3.0 + 6.0 * z), Vec3::Y)
                })
                .collect();
            receivers.extend((0..600).map(|i| {
                let t = i as f32 * 2.399_963;
                let y = 1.0 - 2.0 * (i as f32 + 0.5) / 600.0;
                let r = (1.0 - y * y).sqrt();
                let normal = Vec3::new(r * t.cos(), y, r * t.sin());
                (Vec3::new(-0.8, 0.6, 0.3) + 0.6 * normal, normal)
            }));
            let (mut shadowed, mut partly) = (0, 0);
            for (pos, normal) in receivers {
                let (got, want) = (
                    windowed.visibility(slot, pos, normal),
                    whole.visibility(slot, pos, normal),
                );
                assert_eq!(got.to_bits(), want.to_bits(), "slot {slot} at {pos}");
                shadowed += usize::from(want < 1.0);
                partly += usize::from(want > 0.0 && want < 1.0);
            }
            assert!(shadowed > 50, "slot {slot}: {shadowed} receivers in shadow");
            if settings.soft || settings.pcf_kernel > 1 {
                assert!(partly > 10, "slot {slot}: {partly} in a penumbra");
            }
        }
        // The point light above the objects sees them on its lower face
        // and the sides; its upper face stores nothing.
        let point = windowed.map(2).unwrap();
        assert_eq!(
            point.texels.window(2).width * point.texels.window(2).height,
            0
        );
    }
}
