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
    /// Triangle counts of the main pass, summed over its draws.
    pub triangles: TriangleStats,
    /// Fragments that passed the depth test and were shaded.
    pub fragments_shaded: u64,
    /// Wall-clock milliseconds per stage, in order: `"gather"` (lights),
    /// `"clear"`, `"vertex"` (world and clip transforms, vertex lighting)
    /// and `"raster+shade"`. For display only: timings are never compared.
    pub timings_ms: Vec<(&'static str, f64)>,
    /// The passes of the frame, in the order they are considered.
    pub passes: Vec<PassStats>,
}

/// What happened to the submitted triangles. Every submitted triangle is
/// counted in exactly one of `rejected`, `outside`, `culled`, `empty` or
/// `visible`; `clipped` counts those that went through the clipper, and
/// `rasterized` the pieces that reached traversal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TriangleStats {
    /// Triangles handed to the rasterizer.
    pub submitted: u64,
    /// Dropped for a NaN or infinite clip-space coordinate.
    pub rejected: u64,
    /// Entirely outside the view volume.
    pub outside: u64,
    /// Crossed a clip plane and were clipped.
    pub clipped: u64,
    /// Removed by back-face culling.
    pub culled: u64,
    /// Zero area after snapping, or covering no pixel centre.
    pub empty: u64,
    /// Reached traversal with at least one piece.
    pub visible: u64,
    /// Pieces set up and traversed (a clipped triangle may make several).
    pub rasterized: u64,
}

impl TriangleStats {
    /// Adds the triangle counts of one draw.
    pub fn add(&mut self, draw: &DrawStats) {
        self.submitted += draw.submitted;
        self.rejected += draw.rejected;
        self.outside += draw.outside;
        self.clipped += draw.clipped;
        self.culled += draw.culled;
        self.empty += draw.empty;
        self.visible += draw.visible;
        self.rasterized += draw.rasterized;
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
