//! What a frame cost and did: triangle and fragment counts, stage timings
//! and the passes that ran.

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
    /// Wall-clock milliseconds per stage, in order: `"gather"` (lights),
    /// `"clear"`, `"shadow"` (phase 1 of SPEC §8: fitting, rendering or
    /// reusing the shadow maps; the lookups of phase 2 are part of
    /// shading), `"plan"` (the frame planner: culling, light lists, tile
    /// lists), `"vertex"` (world and clip transforms, vertex lighting)
    /// and `"raster+shade"`. For display only: timings are never compared.
    pub timings_ms: Vec<(&'static str, f64)>,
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
    /// skipped: the light cannot change the object's pixels (below its
    /// budget at the bounding sphere, or a cone that misses it).
    pub light_object_pairs_skipped: u64,
    /// Over the tiles of the tiled (Phong) draws, the (light, tile) pairs
    /// evaluated: lights of the object's list whose reach covers the tile.
    pub light_tile_pairs_evaluated: u64,
    /// Over the tiles of the tiled draws, the (light, tile) pairs of the
    /// object's list skipped for the tile.
    pub light_tile_pairs_skipped: u64,
    /// How many draws evaluated each term of SPEC §6.
    pub terms: TermCounts,
    /// The largest contribution (linear light, per channel) a skipped
    /// light may have at a pixel: `SKIP_BUDGET / lights`.
    pub light_budget: f32,
}

/// Numbers of draws that evaluated each term of SPEC §6 (debug views
/// evaluate none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct TermCounts {
    /// Draws with an ambient term C_a.
    pub ambient: u32,
    /// Draws with diffuse terms C_d,i.
    pub diffuse: u32,
    /// Draws with specular terms C_s,i.
    pub specular: u32,
    /// Draws that look shadows up (SPEC §8).
    pub shadows: u32,
}

impl FrameStats {
    /// Fragments of the main pass that passed the depth test and were shaded.
    pub fn fragments_shaded(&self) -> u64 {
        self.raster.fragments_shaded
    }
}

/// Whether one pass of the frame ran, and why (not).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PassStats {
    /// The pass: `"shadow"` (a summary of phase 1), `"shadow:light[i]"`
    /// (light i's phase-1 pass, i in the order of
    /// [`LightSet::for_each_arriving`](crate::LightSet::for_each_arriving))
    /// or `"main"`.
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
    /// A pass record.
    pub fn new(name: impl Into<String>, ran: bool, reason: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ran,
            reason: reason.into(),
        }
    }
}
