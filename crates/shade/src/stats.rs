//! What a frame cost and did: triangle and fragment counts, the time of
//! each [`Stage`] and the [`Pass`]es that ran.

use umbra_raster::DrawStats;
use umbra_shadow::PassOutcome;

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
    /// The raster core's counts for the depth pre-pass, when the frame
    /// drew one ([`DepthPrepass`](crate::DepthPrepass)): its
    /// `fragments_shaded` are the fragments the main pass would have
    /// shaded without it.
    pub prepass: Option<DrawStats>,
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
    /// Shadow maps that could not get their memory this frame: their
    /// lights are drawn unshadowed.
    pub fn shadow_maps_out_of_memory(&self) -> usize {
        self.passes
            .iter()
            .filter(|p| p.reason == PassReason::Map(PassOutcome::OutOfMemory))
            .count()
    }

    /// Fragments of the main pass that passed the depth test and were shaded.
    pub fn fragments_shaded(&self) -> u64 {
        self.raster.fragments_shaded
    }

    /// The record of `pass`, if the frame considered it.
    pub fn pass(&self, pass: Pass) -> Option<&PassStats> {
        self.passes.iter().find(|p| p.pass == pass)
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

/// A pass of a frame. Its text (`Display`) is what the overlay, logs and
/// JSON statistics call it: `"shadow"`, `"shadow:light[i]"` or `"main"`;
/// code finds a pass by this value, never by spelling its name.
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

impl std::fmt::Display for Pass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Pass::Shadow => f.write_str("shadow"),
            Pass::ShadowMap(light) => write!(f, "shadow:light[{light}]"),
            Pass::Main => f.write_str("main"),
        }
    }
}

/// Why a pass ran or did not. A value, not text, so that a frame's
/// statistics allocate nothing; its text (`Display`) is what the overlay,
/// logs and JSON statistics show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassReason {
    /// Shadows are off by the quality override: "shadows off (quality
    /// override)".
    ShadowsOverriddenOff,
    /// No light casts shadows: "no shadowed lights".
    NoShadowedLights,
    /// The view needs no shadows: "N shadowed light(s), not needed for
    /// the V view".
    NotNeededForView {
        /// Lights that cast shadows.
        shadowed: usize,
        /// The view's name ([`View::name`](crate::View::name)).
        view: &'static str,
    },
    /// The summary of the lights' passes: "N shadowed light(s): R
    /// rendered, C cached, E without casters in reach".
    ShadowLights {
        /// Lights that cast shadows.
        shadowed: usize,
        /// Maps rendered this frame.
        rendered: usize,
        /// Maps kept from an earlier frame.
        cached: usize,
        /// Lights with no caster in reach.
        no_casters: usize,
    },
    /// What one light's pass did: "rendered", "cached", "no casters in
    /// reach" or "out of memory".
    Map(PassOutcome),
    /// One light's map is not needed for the view: "not needed for this
    /// view".
    MapNotNeeded,
    /// The light casts no shadow: "shadows off".
    MapShadowsOff,
    /// The main pass renders the view of this name
    /// ([`View::name`](crate::View::name)): "V view".
    View(&'static str),
}

impl std::fmt::Display for PassReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            PassReason::ShadowsOverriddenOff => f.write_str("shadows off (quality override)"),
            PassReason::NoShadowedLights => f.write_str("no shadowed lights"),
            PassReason::NotNeededForView { shadowed, view } => write!(
                f,
                "{shadowed} shadowed light(s), not needed for the {view} view"
            ),
            PassReason::ShadowLights {
                shadowed,
                rendered,
                cached,
                no_casters,
            } => write!(
                f,
                "{shadowed} shadowed light(s): {rendered} rendered, {cached} cached, \
                 {no_casters} without casters in reach"
            ),
            PassReason::Map(outcome) => f.write_str(outcome.reason()),
            PassReason::MapNotNeeded => f.write_str("not needed for this view"),
            PassReason::MapShadowsOff => f.write_str("shadows off"),
            PassReason::View(view) => write!(f, "{view} view"),
        }
    }
}

/// Whether one pass of the frame ran, and why (not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PassStats {
    /// The pass.
    pub pass: Pass,
    /// Whether it ran.
    pub ran: bool,
    /// Why it ran or did not.
    pub reason: PassReason,
}

impl PassStats {
    /// The record of `pass`.
    pub fn new(pass: Pass, ran: bool, reason: PassReason) -> Self {
        Self { pass, ran, reason }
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
                PassStats::new(Pass::Shadow, false, PassReason::NoShadowedLights),
                PassStats::new(
                    Pass::ShadowMap(2),
                    true,
                    PassReason::Map(PassOutcome::Rendered),
                ),
                PassStats::new(Pass::Main, true, PassReason::View("color")),
            ],
            ..FrameStats::default()
        };
        assert_eq!(stats.passes[1].pass.to_string(), "shadow:light[2]");
        assert_eq!(
            stats.pass(Pass::Shadow).map(|p| p.reason),
            Some(PassReason::NoShadowedLights)
        );
        assert!(stats.pass(Pass::ShadowMap(2)).is_some_and(|p| p.ran));
        assert!(stats.pass(Pass::ShadowMap(1)).is_none());
    }

    #[test]
    fn reasons_read_as_the_documented_text() {
        let cases = [
            (
                PassReason::ShadowsOverriddenOff,
                "shadows off (quality override)",
            ),
            (PassReason::NoShadowedLights, "no shadowed lights"),
            (
                PassReason::NotNeededForView {
                    shadowed: 2,
                    view: "depth",
                },
                "2 shadowed light(s), not needed for the depth view",
            ),
            (
                PassReason::ShadowLights {
                    shadowed: 3,
                    rendered: 1,
                    cached: 1,
                    no_casters: 1,
                },
                "3 shadowed light(s): 1 rendered, 1 cached, 1 without casters in reach",
            ),
            (PassReason::Map(PassOutcome::Cached), "cached"),
            (PassReason::MapNotNeeded, "not needed for this view"),
            (PassReason::MapShadowsOff, "shadows off"),
            (PassReason::View("color"), "color view"),
        ];
        for (reason, text) in cases {
            assert_eq!(reason.to_string(), text);
        }
        assert_eq!(Pass::Main.to_string(), "main");
        assert_eq!(Pass::Shadow.to_string(), "shadow");
    }
}
