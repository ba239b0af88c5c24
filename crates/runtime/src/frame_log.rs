//! The record of every frame of a run, for `--stats` on a windowed
//! program: each frame's record in the schema of `stats_json`, and how
//! many frames had each outcome.

use serde_json::Value;

use crate::outcome::FrameOutcome;
use crate::stats_json::frame_record;

/// The per-frame records of a run.
#[derive(Debug, Default)]
pub struct FrameLog {
    /// Each frame's record as compact JSON text: a rendered frame's record
    /// is a few kilobytes as text, several times that as a [`Value`] tree,
    /// and a long run keeps up to [`FrameLog::MAX_FRAMES`] of them.
    frames: Vec<String>,
    /// Frames of each outcome among `frames`, in the order of
    /// [`FrameOutcome::ALL`].
    counts: [u64; 3],
}

impl FrameLog {
    /// Most frames kept (a longer run keeps its first frames).
    pub const MAX_FRAMES: usize = 100_000;

    /// Records frame `index`: how it was made and, when it was rendered,
    /// its statistics (`stats` is called for rendered frames only).
    pub fn record(&mut self, index: u64, outcome: FrameOutcome, stats: impl FnOnce() -> Value) {
        if self.frames.len() >= Self::MAX_FRAMES {
            return;
        }
        self.frames
            .push(frame_record(index, outcome, stats).to_string());
        self.counts[outcome as usize] += 1;
    }

    /// Frames recorded with `outcome`.
    pub fn count(&self, outcome: FrameOutcome) -> u64 {
        self.counts[outcome as usize]
    }

    /// The run as JSON text: the count of each outcome under its name
    /// (`"rendered"`, `"overlay_redrawn"`, `"unchanged"`), then
    /// `"frames"`: the records, one a line.
    pub fn to_json(&self) -> String {
        let mut text = String::from("{\n");
        for outcome in FrameOutcome::ALL {
            text += &format!("  \"{}\": {},\n", outcome.name(), self.count(outcome));
        }
        text += "  \"frames\": [";
        for (i, frame) in self.frames.iter().enumerate() {
            text += if i == 0 { "\n    " } else { ",\n    " };
            text += frame;
        }
        text += if self.frames.is_empty() {
            "]\n}\n"
        } else {
            "\n  ]\n}\n"
        };
        text
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    #[test]
    fn the_log_counts_outcomes_and_keeps_stats_of_rendered_frames() {
        let mut log = FrameLog::default();
        assert_eq!(
            serde_json::from_str::<Value>(&log.to_json()).unwrap(),
            json!({ "rendered": 0, "overlay_redrawn": 0, "unchanged": 0, "frames": [] })
        );
        log.record(0, FrameOutcome::Rendered, || json!({ "width": 4 }));
        log.record(1, FrameOutcome::Unchanged, || unreachable!());
        log.record(2, FrameOutcome::OverlayRedrawn, || unreachable!());
        log.record(3, FrameOutcome::Unchanged, || unreachable!());
        let json: Value = serde_json::from_str(&log.to_json()).unwrap();
        assert_eq!(json["rendered"], 1);
        assert_eq!(json["overlay_redrawn"], 1);
        assert_eq!(json["unchanged"], 2);
        assert_eq!(json["frames"][0]["width"], 4);
        assert!(json["frames"][1].get("stats").is_none());
        assert_eq!(json["frames"][3]["frame"], 3);
        assert_eq!(json["frames"][3]["outcome"], "unchanged");
    }
}
