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
    /// shading), `"vertex"` (world and clip transforms, vertex lighting)
    /// and `"raster+shade"`. For display only: timings are never compared.
    pub timings_ms: Vec<(&'static str, f64)>,
    /// The passes of the frame, in the order they are considered.
    pub passes: Vec<PassStats>,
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
