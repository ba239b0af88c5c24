//! Depth comparisons, as types, so that each draw's inner loop is compiled
//! for its own comparison with no per-pixel branch on the mode.

/// A depth comparison between an incoming and a stored depth.
pub(crate) trait DepthCompare: Send + Sync {
    /// The comparison, as a value: code on SIMD lanes matches on it (a
    /// constant per type, so the match compiles away).
    const OP: DepthOp;

    /// Whether a fragment at depth `incoming` passes against `stored`.
    fn passes(incoming: f32, stored: f32) -> bool;
}

/// The comparisons of [`DepthCompare`], one per type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DepthOp {
    Always,
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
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
    const OP: DepthOp = DepthOp::Always;

    #[inline(always)]
    fn passes(_: f32, _: f32) -> bool {
        true
    }
}

impl DepthCompare for Less {
    const OP: DepthOp = DepthOp::Less;

    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming < stored
    }
}

impl DepthCompare for LessEqual {
    const OP: DepthOp = DepthOp::LessEqual;

    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming <= stored
    }
}

impl DepthCompare for Greater {
    const OP: DepthOp = DepthOp::Greater;

    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming > stored
    }
}

impl DepthCompare for GreaterEqual {
    const OP: DepthOp = DepthOp::GreaterEqual;

    #[inline(always)]
    fn passes(incoming: f32, stored: f32) -> bool {
        incoming >= stored
    }
}
