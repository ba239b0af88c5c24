//! What a frame cost and did: triangle and fragment counts, the time of
//! each [`Stage`] and the [`Pass`]es that ran.

use umbra_raster::DrawStats;

/// What one rendered frame did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameStats {
    /// Framebuffer width in pixels.
    pub width: u32,
    /// Framebuffer height in pixels.
    pub height: u32,
    /// Threads the rasterizer ran on.
    pub threads: usize,
    /// Entities drawn (those with a transform, a mesh and a material).
    pub draws: u32,
    /// The raster core's counts for the main pass, summed over its draws:
    /// every submitted triangle in exactly one of `rejected`, `outside`,
    /// `culled`, `empty` or `visible`, and the fragments covered and shaded.
    pub raster: DrawStats,
    /// Wall-clock milliseconds of each [`Stage`]. For display only:
    /// timings are never compared.
    pub timings_ms: StageTimings,
    /// The passes of the frame, in the order they are considered.
    pub passes: Vec<PassStats>,
    /// What the frame planner drew and skipped.
    pub plan: PlanStats,
}

/// What the frame planner decided for one frame: the work done and the
/// work skipped. "Objects" are the entities with a transform, a mesh and a
/// material; light counts are of non-ambient lights.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanStats {
    /// Whether the frame was rendered with
    /// [`RenderOptions::exhaustive`](crate::RenderOptions::exhaustive)
    /// (nothing skipped).
    pub exhaustive: bool,
    /// Objects drawn (a draw call each).
    pub objects_drawn: u32,
    /// Objects not drawn because their world box lies outside the view
    /// volume.
    pub objects_culled: u32,
    /// Over the drawn objects in the lit view, the (light, object) pairs
    /// whose light is evaluated for the object.
    pub light_object_pairs_evaluated: u64,
    /// Over the drawn objects in the lit view, the (light, object) pairs
    /// skipped: the lights with the smallest bounds at the bounding sphere
    /// whose sum fits the draw's budget (a cone that misses the sphere
    /// bounds its light by 0).
    pub light_object_pairs_skipped: u64,
    /// Over the tiles of the tiled (Phong) draws, the (light, tile) pairs
    /// evaluated: lights of the object's list whose reach covers the tile.
    pub light_tile_pairs_evaluated: u64,
    /// Over the tiles of the tiled draws, the (light, tile) pairs of the
    /// object's list skipped for the tile.
    pub light_tile_pairs_skipped: u64,
    /// How many draws evaluated each term of docs/MODEL.md §6.
    pub terms: TermCounts,
    /// The largest total of skipped light (linear, per channel) any pixel
    /// may miss: the largest draw budget, [`skip_budget`](crate::skip_budget)
    /// of its ambient floor (0 when exhaustive).
    pub light_budget: f32,
}

/// Numbers of draws that evaluated each term of docs/MODEL.md §6 (debug views
/// evaluate none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct TermCounts {
    /// Draws with an ambient term C_a.
    pub ambient: u32,
    /// Draws with diffuse terms C_d,i.
    pub diffuse: u32,
    /// Draws with specular terms C_s,i.
    pub specular: u32,
    /// Draws that look shadows up (docs/MODEL.md §8).
    pub shadows: u32,
}

impl FrameStats {
    /// Fragments of the main pass that passed the depth test and were shaded.
    pub fn fragments_shaded(&self) -> u64 {
        self.raster.fragments_shaded
    }

    /// The record of `pass`, if the frame considered it.
    pub fn pass(&self, pass: Pass) -> Option<&PassStats> {
        self.passes.iter().find(|p| p.is(pass))
    }
}

/// A stage of a frame, in the order the renderer runs them. Its
/// [`Stage::name`] is what the overlay shows and the JSON statistics write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Gathering the lights into the frame's
    /// [`LightSet`](crate::LightSet).
    Gather,
    /// Clearing the framebuffer.
    Clear,
    /// Phase 1 of docs/MODEL.md §8: fitting, rendering or reusing the shadow maps
    /// (the lookups of phase 2 are part of shading).
    Shadow,
    /// The frame planner: culling, light lists, tile lists.
    Plan,
    /// World and clip transforms, vertex lighting.
    Vertex,
    /// Rasterization and fragment shading.
    RasterShade,
}

impl Stage {
    /// Every stage, in the order the renderer runs them.
    pub const ALL: [Stage; 6] = [
        Stage::Gather,
        Stage::Clear,
        Stage::Shadow,
        Stage::Plan,
        Stage::Vertex,
        Stage::RasterShade,
    ];

    /// `"gather"`, `"clear"`, `"shadow"`, `"plan"`, `"vertex"` or
    /// `"raster+shade"`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Gather => "gather",
            Stage::Clear => "clear",
            Stage::Shadow => "shadow",
            Stage::Plan => "plan",
            Stage::Vertex => "vertex",
            Stage::RasterShade => "raster+shade",
        }
    }
}

/// Wall-clock milliseconds spent in each [`Stage`] of one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StageTimings {
    /// Indexed by the stage's place in [`Stage::ALL`].
    ms: [f64; Stage::ALL.len()],
}

impl StageTimings {
    /// Timings with `ms(stage)` milliseconds for each stage: a `match` in
    /// `ms` makes sure no stage is left out.
    pub fn from_fn(mut ms: impl FnMut(Stage) -> f64) -> Self {
        Self {
            ms: Stage::ALL.map(&mut ms),
        }
    }

    /// Milliseconds spent in `stage`.
    pub fn ms(&self, stage: Stage) -> f64 {
        // The discriminants are the places in `Stage::ALL` (a test checks).
        self.ms[stage as usize]
    }

    /// Every stage with its milliseconds, in the order the renderer runs
    /// them.
    pub fn iter(&self) -> impl Iterator<Item = (Stage, f64)> + '_ {
        Stage::ALL.into_iter().zip(self.ms)
    }
}

/// A pass of a frame: what [`PassStats::name`] calls it is
/// [`Pass::name`], so code finds a pass by this value, never by spelling
/// its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pass {
    /// The summary of phase 1 of docs/MODEL.md §8 (every light's shadow map).
    Shadow,
    /// Phase 1 for the light of this index, in the order of
    /// [`LightSet::for_each_arriving`](crate::LightSet::for_each_arriving).
    ShadowMap(usize),
    /// The main pass.
    Main,
}

impl Pass {
    /// `"shadow"`, `"shadow:light[i]"` or `"main"`.
    pub fn name(self) -> String {
        match self {
            Pass::Shadow => "shadow".to_owned(),
            Pass::ShadowMap(light) => format!("shadow:light[{light}]"),
            Pass::Main => "main".to_owned(),
        }
    }
}

/// Whether one pass of the frame ran, and why (not).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PassStats {
    /// The pass's [`Pass::name`], for the overlay and logs.
    pub name: String,
    /// Whether it ran.
    pub ran: bool,
    /// Why it ran or did not, for the overlay and logs; for a light's
    /// shadow pass one of `"rendered"`, `"cached"`, `"no casters in
    /// reach"`, `"shadows off"`, `"not needed for this view"`, `"out of
    /// memory"`.
    pub reason: String,
}

impl PassStats {
    /// The record of `pass`.
    pub fn new(pass: Pass, ran: bool, reason: impl Into<String>) -> Self {
        Self {
            name: pass.name(),
            ran,
            reason: reason.into(),
        }
    }

    /// Whether this is the record of `pass`.
    pub fn is(&self, pass: Pass) -> bool {
        self.name == pass.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_are_timed_in_order_each_in_its_own_place() {
        for (place, stage) in Stage::ALL.into_iter().enumerate() {
            assert_eq!(stage as usize, place, "{stage:?}");
        }
        let timings = StageTimings::from_fn(|stage| stage as usize as f64);
        assert_eq!(timings.ms(Stage::Plan), 3.0);
        let names: Vec<&str> = timings.iter().map(|(stage, _)| stage.name()).collect();
        assert_eq!(
            names,
            [
                "gather",
                "clear",
                "shadow",
                "plan",
                "vertex",
                "raster+shade"
            ]
        );
    }

    #[test]
    fn passes_are_found_by_value() {
        let stats = FrameStats {
            passes: vec![
                PassStats::new(Pass::Shadow, false, "no shadowed lights"),
                PassStats::new(Pass::ShadowMap(2), true, "rendered"),
                PassStats::new(Pass::Main, true, "color view"),
            ],
            ..FrameStats::default()
        };
        assert_eq!(stats.passes[1].name, "shadow:light[2]");
        assert_eq!(
            stats.pass(Pass::Shadow).map(|p| p.reason.as_str()),
            Some("no shadowed lights")
        );
        assert!(stats.pass(Pass::ShadowMap(2)).is_some_and(|p| p.ran));
        assert!(stats.pass(Pass::ShadowMap(1)).is_none());
    }
}
