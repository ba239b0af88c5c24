//! The shadow maps of a frame: which lights need a phase-1 pass, which
//! maps can be reused, and the lookups the shaders call.

use glam::Vec3;
use hecs::{Entity, World};
use umbra_raster::lanes::{LANES, Simd, Vec3Lanes};
use umbra_raster::{FramebufferError, Rasterizer};
use umbra_scene::Camera;

use crate::bias::ShadowBias;
use crate::cache::MapKey;
use crate::filter::ShadowFilter;
use crate::fitting::{MapProjection, ShadowScene};
use crate::light::{LightShape, ShadowLight};
use crate::map::ShadowMap;
use crate::pyramid::DepthPyramid;
use crate::render::DepthPass;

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
    bias: ShadowBias,
    /// The shape of each slot's light, this frame.
    shapes: Vec<LightShape>,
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
    ) -> Vec<ShadowPassReport> {
        self.scene.gather(world, camera, aspect);
        self.clear();
        self.shapes.clear();
        self.shapes
            .extend(lights.iter().map(|entry| entry.light.shape));
        let mut reports = Vec::with_capacity(lights.len());
        for (slot, entry) in lights.iter().enumerate() {
            let (map, report) = self.update_one(slot, entry, rasterizer);
            self.maps.push(map);
            reports.push(report);
        }
        // Maps of lights that are gone are dropped.
        self.spare.clear();
        reports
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
        let Some(projection) = self.scene.fit(&entry.light, size, &mut self.casters) else {
            return (None, report(PassOutcome::NoCastersInReach));
        };
        let casters = self.casters.len();
        let previous = self
            .spare
            .iter()
            .position(|m| m.entity == entry.entity && (m.entity.is_some() || m.slot == slot))
            .map(|i| self.spare.swap_remove(i));
        let mut key = MapKey::default();
        key.set(
            entry.light.shape,
            size,
            projection,
            &self.scene.objects,
            &self.casters,
        );
        let filter = ShadowFilter::from_settings(&entry.light.settings);
        if let Some(mut owned) = previous {
            owned.slot = slot;
            owned.map.filter = filter;
            owned.map.bias = self.bias;
            if owned.map.key == key {
                return (
                    Some(owned),
                    ShadowPassReport {
                        outcome: PassOutcome::Cached,
                        casters,
                    },
                );
            }
            owned.map.key = key;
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
            texels: Vec::new(),
            nearest: f32::INFINITY,
            pyramid: DepthPyramid::default(),
            filter,
            bias: self.bias,
            key,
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
        let face_len = size as usize * size as usize;
        let len = projection.faces() * face_len;
        if map.texels.len() != len {
            map.texels.clear();
            map.texels
                .try_reserve_exact(len)
                .map_err(|_| FramebufferError::OutOfMemory { bytes: len * 4 })?;
            // Every texel is written by the pass below; the fill only
            // sizes the vector (and is the one first touch of its pages).
            map.texels.resize(len, 0.0);
        }
        self.pass.render(
            rasterizer,
            size,
            projection.face_views(),
            &self.scene.objects,
            &self.casters,
            &mut map.texels,
        )?;
        let ShadowMap {
            texels, pyramid, ..
        } = map;
        rasterizer.install(|| pyramid.build(texels, size as usize, projection.faces()));
        map.nearest = map.pyramid.nearest().unwrap_or_else(|| {
            map.texels
                .iter()
                .copied()
                .filter(|d| d.is_finite())
                .fold(f32::INFINITY, f32::min)
        });
        Ok(())
    }

    /// What the shadow-mask view shows for the light of `slot`: 0 where the
    /// surface faces away from the light (its own, attached shadow), else
    /// [`Self::visibility`].
    pub fn mask_visibility(&self, slot: usize, pos_world: Vec3, normal_world: Vec3) -> f32 {
        let to_light = match self.shapes.get(slot) {
            Some(LightShape::Directional { direction }) => -*direction,
            Some(LightShape::Spot { position, .. } | LightShape::Point { position }) => {
                *position - pos_world
            }
            None => return 1.0,
        };
        if normal_world.dot(to_light) > 0.0 {
            self.visibility(slot, pos_world, normal_world)
        } else {
            0.0
        }
    }

    /// [`Self::visibility`] of the light of `slot` for each lane of a batch
    /// where `wanted`, 1 elsewhere (bit for bit the scalar lookups).
    #[inline(always)]
    pub fn visibility_lanes<S: Simd>(
        &self,
        slot: usize,
        pos_world: &Vec3Lanes<S>,
        normal_world: &Vec3Lanes<S>,
        wanted: [bool; LANES],
    ) -> [f32; LANES] {
        match self.maps.get(slot) {
            Some(Some(owned)) => owned.map.visibility_lanes(pos_world, normal_world, wanted),
            _ => [1.0; LANES],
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
