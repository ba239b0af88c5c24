//! Depth comparisons, as types, so that each draw's inner loop is compiled
//! for its own comparison with no per-pixel branch on the mode.

/// A depth comparison between an incoming and a stored depth.
pub(crate) trait DepthCompare: Send + Sync {
    /// Whether a fragment at depth `incoming` passes against `stored`.
    fn passes(incoming: f32, stored: f32) -> bool;
}

/// Every fragment passes.
pub(crate) struct Always;
/// `incoming < stored`.
pub(crate) struct Less;
/// `incoming <= stored`.
pub(crate) struct LessEqual;
/// `incoming > stored`.
pub(crate) struct Greater;
/// `incoming >= stored`.
pub(crate) struct GreaterEqual;

impl DepthCompare for Always {
    #[inline(always)]
    fn passes(_: f32, _: f32) -> bool {
        true
    }
}

impl DepthCompare for Less {
    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming < stored
    }
}

impl DepthCompare for LessEqual {
    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming <= stored
    }
}

impl DepthCompare for Greater {
    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming > stored
    }
}

impl DepthCompare for GreaterEqual {
    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming >= stored
    }
}
