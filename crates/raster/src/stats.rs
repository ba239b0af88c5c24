//! Counters of what a draw call did.

/// What one draw call did, triangle by triangle and fragment by fragment.
///
/// Every submitted triangle is counted in exactly one of `rejected`,
/// `outside`, `culled`, `empty` or `visible`; `clipped` counts those that
/// went through the clipper (whatever became of them), and `rasterized`
/// the pieces that reached traversal (a clipped triangle may become several).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Triangles in the draw call.
    pub submitted: u64,
    /// Triangles with a NaN or infinite clip-space coordinate: dropped.
    pub rejected: u64,
    /// Triangles entirely outside the clip volume.
    pub outside: u64,
    /// Triangles that crossed a clip plane and were clipped.
    pub clipped: u64,
    /// Triangles removed by back-face culling.
    pub culled: u64,
    /// Triangles with zero area after snapping, or covering no pixel centre.
    pub empty: u64,
    /// Triangles that reached traversal with at least one piece.
    pub visible: u64,
    /// Triangle pieces set up and traversed.
    pub rasterized: u64,
    /// Pixel centres covered, before the depth test.
    pub fragments_covered: u64,
    /// Fragments that passed the depth test and were shaded.
    pub fragments_shaded: u64,
}

impl std::ops::AddAssign for DrawStats {
    fn add_assign(&mut self, o: Self) {
        self.submitted += o.submitted;
        self.rejected += o.rejected;
        self.outside += o.outside;
        self.clipped += o.clipped;
        self.culled += o.culled;
        self.empty += o.empty;
        self.visible += o.visible;
        self.rasterized += o.rasterized;
        self.fragments_covered += o.fragments_covered;
        self.fragments_shaded += o.fragments_shaded;
    }
}
