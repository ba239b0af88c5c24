//! What `umbra bench` reports: each timed frame's figures, their median,
//! minimum and maximum, and the table or JSON object they are printed as.
//!
//! Only the binary prints benchmarks, so this lives beside `main.rs`
//! rather than in a library crate: nothing here needs a window, a world or
//! the renderer, only the [`FrameStats`] it returns.

use serde_json::{Value, json};
use umbra::shade::{FrameStats, Pass, PassReason, Stage};
use umbra::shadow::PassOutcome;

/// The median, minimum and maximum of a list of figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// The middle figure (the mean of the two middle ones for an even
    /// count): the figure reported, as one slow frame does not move it.
    pub median: f64,
    /// The smallest figure.
    pub min: f64,
    /// The largest figure.
    pub max: f64,
}

impl Spread {
    /// The spread of `figures`, or `None` for an empty list or one with a
    /// NaN (which has no order).
    pub fn of(figures: impl IntoIterator<Item = f64>) -> Option<Self> {
        let mut sorted: Vec<f64> = figures.into_iter().collect();
        if sorted.is_empty() || sorted.iter().any(|f| f.is_nan()) {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        let middle = sorted.len() / 2;
        let median = if sorted.len() % 2 == 0 {
            (sorted[middle - 1] + sorted[middle]) / 2.0
        } else {
            sorted[middle]
        };
        Some(Self {
            median,
            min: sorted[0],
            max: sorted[sorted.len() - 1],
        })
    }

    fn json(self) -> Value {
        json!({ "median": self.median, "min": self.min, "max": self.max })
    }
}

/// The figures of one timed frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    /// Milliseconds of each [`Stage`], in the order of [`Stage::ALL`].
    stage_ms: [f64; Stage::ALL.len()],
    /// Fragments of the main pass shaded.
    fragments_shaded: u64,
    /// Shadow maps rendered (not reused from the frame before).
    shadow_maps_rendered: usize,
}

impl FrameSample {
    /// The figures of a frame the renderer reported as `stats`.
    pub fn new(stats: &FrameStats) -> Self {
        let rendered = PassReason::Map(PassOutcome::Rendered);
        // One record per light, numbered from 0; lights without one end the
        // count only past the last of the frame's passes.
        let shadow_maps_rendered = (0..stats.passes.len())
            .filter_map(|light| stats.pass(Pass::ShadowMap(light)))
            .filter(|pass| pass.reason == rendered)
            .count();
        Self {
            stage_ms: Stage::ALL.map(|stage| stats.timings_ms.ms(stage)),
            fragments_shaded: stats.fragments_shaded(),
            shadow_maps_rendered,
        }
    }

    /// The whole frame: the sum of its stages.
    fn frame_ms(&self) -> f64 {
        self.stage_ms.iter().sum()
    }

    /// Nanoseconds of raster+shade per shaded fragment, if any was shaded.
    fn ns_per_fragment(&self) -> Option<f64> {
        let raster_shade_ms = self.stage_ms[Stage::RasterShade as usize];
        (self.fragments_shaded > 0).then(|| raster_shade_ms * 1e6 / self.fragments_shaded as f64)
    }
}

/// How the frames were rendered, for the report's heading.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchSetup {
    /// The scene's file name, or `"showcase"`.
    pub scene: String,
    /// Width of the image in pixels.
    pub width: u32,
    /// Height of the image in pixels.
    pub height: u32,
    /// Threads the rasterizer ran on.
    pub threads: usize,
    /// Whether every frame rendered its shadow maps (`--cold`).
    pub cold: bool,
    /// Untimed frames rendered before the timed ones.
    pub warm_up: u64,
}

/// The report of a run: its setup and the spread of every figure.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchReport {
    setup: BenchSetup,
    frames: usize,
    /// Per [`Stage`], in the order of [`Stage::ALL`].
    stages_ms: Vec<(Stage, Spread)>,
    frame_ms: Spread,
    fragments_shaded: Spread,
    /// `None` when no frame shaded a fragment.
    ns_per_fragment: Option<Spread>,
    shadow_maps_rendered: Spread,
}

impl BenchReport {
    /// The report of `samples` rendered as `setup` says, or `None` if
    /// there are none.
    pub fn new(setup: BenchSetup, samples: &[FrameSample]) -> Option<Self> {
        let stages_ms = Stage::ALL
            .into_iter()
            .map(|stage| {
                let spread = Spread::of(samples.iter().map(|s| s.stage_ms[stage as usize]))?;
                Some((stage, spread))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            setup,
            frames: samples.len(),
            stages_ms,
            frame_ms: Spread::of(samples.iter().map(FrameSample::frame_ms))?,
            fragments_shaded: Spread::of(samples.iter().map(|s| s.fragments_shaded as f64))?,
            ns_per_fragment: Spread::of(samples.iter().filter_map(FrameSample::ns_per_fragment)),
            shadow_maps_rendered: Spread::of(
                samples.iter().map(|s| s.shadow_maps_rendered as f64),
            )?,
        })
    }

    /// The report as a table: a heading line, a row per stage and one for
    /// the frame (median, min, max in ms), then the per-fragment figures.
    pub fn table(&self) -> String {
        let setup = &self.setup;
        let maps = if setup.cold { "rendered" } else { "cached" };
        let mut out = format!(
            "{}: {} frames at {}x{}, {} threads, shadow maps {maps} (after {} warm-up frames)\n",
            setup.scene, self.frames, setup.width, setup.height, setup.threads, setup.warm_up
        );
        out += &format!("{:<14}{:>10}{:>10}{:>10}\n", "ms", "median", "min", "max");
        let row = |name: &str, s: Spread| {
            format!(
                "{name:<14}{:>10.2}{:>10.2}{:>10.2}\n",
                s.median, s.min, s.max
            )
        };
        for (stage, spread) in &self.stages_ms {
            out += &row(stage.name(), *spread);
        }
        out += &row("frame", self.frame_ms);
        out += &format!(
            "fragments shaded per frame: {:.0} (median)\n",
            self.fragments_shaded.median
        );
        match self.ns_per_fragment {
            Some(ns) => {
                out += &format!("raster+shade: {:.1} ns per fragment (median)\n", ns.median)
            }
            None => out += "raster+shade: no fragments shaded\n",
        }
        out += &format!(
            "shadow maps rendered per frame: {:.0} (median)\n",
            self.shadow_maps_rendered.median
        );
        out
    }

    /// The report as one JSON object (`ns_per_fragment_median` is null
    /// when no fragment was shaded).
    pub fn json(&self) -> Value {
        let setup = &self.setup;
        let stages: serde_json::Map<String, Value> = self
            .stages_ms
            .iter()
            .map(|(stage, spread)| (stage.name().to_owned(), spread.json()))
            .collect();
        json!({
            "scene": setup.scene,
            "frames": self.frames,
            "warm_up_frames": setup.warm_up,
            "cold": setup.cold,
            "width": setup.width,
            "height": setup.height,
            "threads": setup.threads,
            "stages_ms": stages,
            "frame_ms": self.frame_ms.json(),
            "fragments_shaded_median": self.fragments_shaded.median,
            "ns_per_fragment_median": self.ns_per_fragment.map(|ns| ns.median),
            "shadow_maps_rendered_per_frame": self.shadow_maps_rendered.json(),
        })
    }
}

#[cfg(test)]
mod tests {
    use umbra::shade::{PassStats, StageTimings};

    use super::*;

    #[test]
    fn spreads_of_odd_even_and_bad_lists() {
        let spread = |median, min, max| Some(Spread { median, min, max });
        let cases: [(&[f64], Option<Spread>); 5] = [
            (&[3.0, 1.0, 2.0], spread(2.0, 1.0, 3.0)),
            (&[4.0, 1.0, 3.0, 2.0], spread(2.5, 1.0, 4.0)),
            (&[7.0], spread(7.0, 7.0, 7.0)),
            (&[], None),
            (&[1.0, f64::NAN], None),
        ];
        for (figures, expected) in cases {
            assert_eq!(Spread::of(figures.iter().copied()), expected, "{figures:?}");
        }
    }

    fn stats(raster_shade_ms: f64, fragments: u64, rendered_maps: usize) -> FrameStats {
        let mut stats = FrameStats {
            timings_ms: StageTimings::from_fn(|stage| match stage {
                Stage::RasterShade => raster_shade_ms,
                _ => 1.0,
            }),
            passes: vec![PassStats::new(
                Pass::Shadow,
                true,
                PassReason::NoShadowedLights,
            )],
            ..FrameStats::default()
        };
        stats.raster.fragments_shaded = fragments;
        for light in 0..2 {
            let reason = PassReason::Map(if light < rendered_maps {
                PassOutcome::Rendered
            } else {
                PassOutcome::Cached
            });
            stats
                .passes
                .push(PassStats::new(Pass::ShadowMap(light), true, reason));
        }
        stats
    }

    #[test]
    fn the_report_sums_stages_and_divides_by_fragments() {
        let setup = BenchSetup {
            scene: "test".into(),
            width: 4,
            height: 2,
            threads: 1,
            cold: false,
            warm_up: 2,
        };
        let samples = [stats(5.0, 1000, 2), stats(15.0, 1000, 0), stats(10.0, 0, 1)]
            .map(|s| FrameSample::new(&s));
        let json = BenchReport::new(setup.clone(), &samples).unwrap().json();
        // Five other stages of 1 ms each.
        assert_eq!(json["frame_ms"]["median"], 15.0);
        assert_eq!(json["frame_ms"]["min"], 10.0);
        assert_eq!(json["stages_ms"]["raster+shade"]["max"], 15.0);
        // 5 ms and 15 ms over 1000 fragments; the frame with none is left out.
        assert_eq!(json["ns_per_fragment_median"], 10_000.0);
        assert_eq!(json["shadow_maps_rendered_per_frame"]["median"], 1.0);
        assert_eq!(json["shadow_maps_rendered_per_frame"]["max"], 2.0);
        let table = BenchReport::new(setup.clone(), &samples).unwrap().table();
        assert!(table.contains("raster+shade"), "{table}");
        assert!(BenchReport::new(setup, &[]).is_none());
    }
}
