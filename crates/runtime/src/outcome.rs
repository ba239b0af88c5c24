//! How a displayed frame's image was made: the one name each outcome has
//! in code, in the `--stats` JSON and in the docs.

/// How a frame's image was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameOutcome {
    /// Rendered: something the image depends on changed.
    Rendered,
    /// The last rendered image kept, with new overlay text drawn over it.
    OverlayRedrawn,
    /// Nothing changed: the image on screen stands as it was.
    Unchanged,
}

impl FrameOutcome {
    /// Every outcome.
    pub const ALL: [FrameOutcome; 3] = [
        FrameOutcome::Rendered,
        FrameOutcome::OverlayRedrawn,
        FrameOutcome::Unchanged,
    ];

    /// `"rendered"`, `"overlay_redrawn"` or `"unchanged"`: the outcome of a
    /// frame record in the statistics, and the key that counts them.
    pub fn name(self) -> &'static str {
        match self {
            FrameOutcome::Rendered => "rendered",
            FrameOutcome::OverlayRedrawn => "overlay_redrawn",
            FrameOutcome::Unchanged => "unchanged",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_outcome_has_its_place_and_its_own_name() {
        // Counters are indexed by `outcome as usize`.
        for (place, outcome) in FrameOutcome::ALL.into_iter().enumerate() {
            assert_eq!(outcome as usize, place, "{outcome:?}");
        }
        let names = FrameOutcome::ALL.map(FrameOutcome::name);
        assert_eq!(names, ["rendered", "overlay_redrawn", "unchanged"]);
    }
}
