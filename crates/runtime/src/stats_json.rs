//! The JSON schema of frame statistics. `umbra render --stats` writes one
//! frame record; `--stats` on a windowed program writes the record of every
//! frame of the run (the frame log); both build them here, so the same
//! figure has the same field in both.
//!
//! A frame record is `{ "frame": index, "outcome": name, … }`, `outcome`
//! one of the [`FrameOutcome`] names, and the statistics' fields
//! ([`frame_stats_json`]: `width`, `timings_ms`, `passes`, `plan`, …) beside
//! them for rendered frames only (an unchanged frame has no statistics of
//! its own). The fields stay at the top level of the record, where scripts
//! read `umbra render --stats` output (`timings_ms` above all).

use hecs::World;
use serde_json::{Value, json};
use umbra_scene::Name;
use umbra_shade::{FramePlan, FrameStats};

use crate::outcome::FrameOutcome;

/// The record of displayed frame `index`; `stats` is called for a
/// [`FrameOutcome::Rendered`] frame only, to give its statistics
/// ([`frame_stats_json`]).
pub fn frame_record(index: u64, outcome: FrameOutcome, stats: impl FnOnce() -> Value) -> Value {
    let mut record = json!({ "frame": index, "outcome": outcome.name() });
    if outcome == FrameOutcome::Rendered
        && let (Value::Object(fields), Value::Object(stats)) = (&mut record, stats())
    {
        fields.extend(stats);
    }
    record
}

/// One rendered frame's statistics: size, threads, triangle and fragment
/// counts, stage timings (milliseconds), the passes with whether and why
/// each ran, and the plan: its counters and, per object of `world` in
/// `plan` (the plan the frame was rendered with), whether it was drawn and
/// which terms and how many lights its draw evaluated.
pub fn frame_stats_json(stats: &FrameStats, plan: &FramePlan, world: &World) -> Value {
    let timings: serde_json::Map<String, Value> = stats
        .timings_ms
        .iter()
        .map(|(stage, ms)| (stage.name().to_owned(), json!(ms)))
        .collect();
    let passes: Vec<Value> = stats
        .passes
        .iter()
        .map(
            |p| json!({ "name": p.pass.to_string(), "ran": p.ran, "reason": p.reason.to_string() }),
        )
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
            "draws": draws_json(plan, world),
        },
    })
}

/// Per object of the plan, by its [`Name`] (else its entity id): whether
/// it was drawn, its shading, and the lights and terms its draw evaluated.
fn draws_json(plan: &FramePlan, world: &World) -> Vec<Value> {
    plan.draws()
        .iter()
        .map(|draw| {
            let name = world
                .get::<&Name>(draw.entity)
                .map(|n| n.to_string())
                .unwrap_or_else(|_| format!("entity {}", draw.entity.id()));
            let terms = draw.terms;
            json!({
                "object": name,
                "drawn": draw.visible,
                "shading": draw.shading.name(),
                "lights": plan.lights_of(draw).len(),
                "terms": {
                    "ambient": terms.ambient,
                    "diffuse": terms.diffuse,
                    "specular": terms.specular,
                    "shadows": terms.shadows,
                },
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_rendered_frames_carry_statistics() {
        let stats = FrameStats {
            width: 4,
            height: 3,
            ..FrameStats::default()
        };
        let (plan, world) = (FramePlan::default(), World::new());
        let rendered = frame_record(7, FrameOutcome::Rendered, || {
            frame_stats_json(&stats, &plan, &world)
        });
        assert_eq!(rendered["frame"], 7);
        assert_eq!(rendered["outcome"], "rendered");
        assert_eq!(rendered["width"], 4);
        assert_eq!(rendered["plan"]["draws"], json!([]));
        let names: Vec<&String> = rendered["timings_ms"].as_object().unwrap().keys().collect();
        assert_eq!(names.len(), umbra_shade::Stage::ALL.len());
        for outcome in [FrameOutcome::OverlayRedrawn, FrameOutcome::Unchanged] {
            let record = frame_record(8, outcome, || unreachable!("no stats for {outcome:?}"));
            assert_eq!(record["outcome"], outcome.name());
            assert!(record.get("timings_ms").is_none());
        }
    }
}
