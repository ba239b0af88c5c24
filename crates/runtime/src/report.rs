//! Frame statistics as JSON: one frame for `umbra render --stats`, every
//! frame of a run for `--stats` on a windowed program.

use serde_json::{Value, json};
use umbra_shade::FrameStats;

use crate::session::FrameOutcome;

/// One rendered frame's statistics: size, threads, triangle and fragment
/// counts, stage timings (milliseconds) and the passes with whether and
/// why each ran.
pub fn frame_stats_json(stats: &FrameStats) -> Value {
    let timings: serde_json::Map<String, Value> = stats
        .timings_ms
        .iter()
        .map(|(stage, ms)| (stage.to_string(), json!(ms)))
        .collect();
    let passes: Vec<Value> = stats
        .passes
        .iter()
        .map(|p| json!({ "name": p.name, "ran": p.ran, "reason": p.reason }))
        .collect();
    json!({
        "width": stats.width,
        "height": stats.height,
        "threads": stats.threads,
        "draws": stats.draws,
        "triangles": {
            "submitted": stats.raster.submitted,
            "culled": stats.raster.culled,
            "clipped": stats.raster.clipped,
            "rasterized": stats.raster.rasterized,
        },
        "fragments": { "shaded": stats.fragments_shaded() },
        "timings_ms": timings,
        "passes": passes,
        "plan": {
            "exhaustive": stats.plan.exhaustive,
            "objects": {
                "drawn": stats.plan.objects_drawn,
                "culled": stats.plan.objects_culled,
            },
            "light_object_pairs": {
                "evaluated": stats.plan.light_object_pairs_evaluated,
                "skipped": stats.plan.light_object_pairs_skipped,
            },
            "light_tile_pairs": {
                "evaluated": stats.plan.light_tile_pairs_evaluated,
                "skipped": stats.plan.light_tile_pairs_skipped,
            },
            "draws_with_term": {
                "ambient": stats.plan.terms.ambient,
                "diffuse": stats.plan.terms.diffuse,
                "specular": stats.plan.terms.specular,
                "shadows": stats.plan.terms.shadows,
            },
            "skipped_light_budget": stats.plan.light_budget,
        },
    })
}

/// The per-frame records of a run, for `--stats`.
#[derive(Debug, Default)]
pub struct FrameLog {
    frames: Vec<Value>,
}

impl FrameLog {
    /// Most frames kept (a longer run keeps its first frames).
    pub const MAX_FRAMES: usize = 100_000;

    /// Records frame `index`: how it was made and, when it was rendered,
    /// its statistics.
    pub fn record(&mut self, index: u64, outcome: FrameOutcome, stats: &FrameStats) {
        if self.frames.len() >= Self::MAX_FRAMES {
            return;
        }
        let mut record = json!({ "frame": index, "outcome": outcome.name() });
        if outcome == FrameOutcome::Rendered {
            record["stats"] = frame_stats_json(stats);
        }
        self.frames.push(record);
    }

    /// The run as JSON text: `{ "frames": [...], "rendered": n,
    /// "re_presented": m }`.
    pub fn to_json(&self) -> String {
        let count = |name: &str| self.frames.iter().filter(|f| f["outcome"] == name).count();
        let value = json!({
            "rendered": count(FrameOutcome::Rendered.name()),
            "overlay_only": count(FrameOutcome::OverlayRedrawn.name()),
            "re_presented": count(FrameOutcome::Unchanged.name()),
            "frames": self.frames,
        });
        serde_json::to_string_pretty(&value).expect("JSON values always serialize") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_counts_outcomes_and_keeps_stats_of_rendered_frames() {
        let mut log = FrameLog::default();
        let stats = FrameStats {
            width: 4,
            height: 3,
            ..FrameStats::default()
        };
        log.record(0, FrameOutcome::Rendered, &stats);
        log.record(1, FrameOutcome::Unchanged, &stats);
        log.record(2, FrameOutcome::Unchanged, &stats);
        let json: Value = serde_json::from_str(&log.to_json()).unwrap();
        assert_eq!(json["rendered"], 1);
        assert_eq!(json["re_presented"], 2);
        assert_eq!(json["frames"][0]["stats"]["width"], 4);
        assert!(json["frames"][1].get("stats").is_none());
        assert_eq!(json["frames"][2]["outcome"], "re-presented");
    }
}
