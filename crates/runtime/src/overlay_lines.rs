//! What text goes over a frame: the statistics (when the overlay is on)
//! and the lines systems put in [`OverlayText`] components. The text is
//! compared frame to frame, so an unchanged image gets its overlay redrawn
//! only when the text changed.

use hecs::World;
use umbra_reference::ImageError;
use umbra_shade::{FrameStats, Pass};

use crate::accuracy::ReferenceProgress;
use crate::budget::Budget;
use crate::overlay::{GLYPH, OverlayText, WrappedLines};
use crate::quality::Quality;

/// Pixels between the image's edge and the overlay, at scale 1.
pub(crate) const MARGIN: u32 = 6;

/// The figures the statistics lines show.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OverlayFigures<'a> {
    /// The program's title.
    pub title: &'a str,
    /// Frames per second and milliseconds per frame, recently.
    pub frame_rate: (f64, f64),
    /// The image size in pixels.
    pub size: (u32, u32),
    /// Text scale (pixels per font pixel).
    pub ui_scale: u32,
    /// The last rendered frame's statistics.
    pub stats: &'a FrameStats,
    /// Milliseconds the last rendered frame took to encode.
    pub encode_ms: f64,
    /// Milliseconds the last presented frame took to present.
    pub present_ms: f64,
    /// The live settings, listed with their keys.
    pub quality: &'a Quality,
    /// The accuracy panel's figures, when it is open.
    pub accuracy: Option<AccuracyFigures>,
    /// The frame budget, once one is asked for.
    pub budget: Option<&'a Budget>,
}

/// What the accuracy panel (F10) shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AccuracyFigures {
    /// The last lit frame's error over the reference's rows done.
    pub error: Option<ImageError>,
    /// Where the reference stands.
    pub progress: ReferenceProgress,
    /// Whether the frame shown is lit (a debug view has no error).
    pub lit: bool,
    /// Milliseconds the last rendered frame took, encoding included.
    pub frame_ms: f64,
    /// Threads the reference is traced on.
    pub threads: usize,
}

/// The text drawn over a frame, built in place from frame to frame (no
/// allocation once its lines have been as long before).
#[derive(Debug, Clone, Default)]
pub(crate) struct OverlayLines {
    /// The statistics lines (none with the overlay off).
    pub stats: WrappedLines,
    /// The systems' lines, in their order.
    pub hud: WrappedLines,
    /// The systems' lines with their sort keys, before sorting.
    hud_items: Vec<(i32, String)>,
    hud_len: usize,
}

impl OverlayLines {
    /// Rebuilds the text for a frame of `world` with `figures`, wrapped to
    /// the image's width.
    pub(crate) fn fill(&mut self, figures: &OverlayFigures<'_>, world: &World) {
        let max_chars = max_chars(figures);
        self.stats.clear(max_chars);
        if figures.quality.overlay {
            stats_lines(figures, &mut self.stats);
        }
        if let Some(accuracy) = &figures.accuracy {
            accuracy_lines(accuracy, &mut self.stats);
        }
        if let Some(budget) = figures.budget {
            self.stats.group();
            budget.describe_with(|item| self.stats.item(item));
        }
        self.hud_len = 0;
        let mut query = world.query::<&OverlayText>();
        for text in query.iter() {
            if self.hud_len == self.hud_items.len() {
                self.hud_items.push((0, String::new()));
            }
            let item = &mut self.hud_items[self.hud_len];
            item.0 = text.order;
            item.1.clone_from(&text.text);
            self.hud_len += 1;
        }
        let items = &mut self.hud_items[..self.hud_len];
        // Equal keys are equal items, so an unstable sort (which needs no
        // buffer) orders them as a stable one would.
        items.sort_unstable_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        self.hud.clear(usize::MAX);
        self.hud
            .push_lines(items.iter().map(|(_, text)| text.as_str()));
    }

    /// Makes this text a copy of `other`, reusing its memory.
    pub(crate) fn copy_from(&mut self, other: &OverlayLines) {
        self.stats.copy_from(&other.stats);
        self.hud.copy_from(&other.hud);
    }
}

impl PartialEq for OverlayLines {
    /// Equal when the text drawn is.
    fn eq(&self, other: &Self) -> bool {
        self.stats == other.stats && self.hud == other.hud
    }
}

impl Eq for OverlayLines {}

/// The characters that fit on a statistics line of the image.
fn max_chars(figures: &OverlayFigures<'_>) -> usize {
    let margin = MARGIN * figures.ui_scale;
    let max_chars =
        (figures.size.0.saturating_sub(2 * margin) / (GLYPH * figures.ui_scale)) as usize;
    max_chars.saturating_sub(1).max(1)
}

/// The accuracy panel's lines: the frame's error against the reference
/// (over the rows traced so far), the reference's progress and the frame
/// time.
fn accuracy_lines(figures: &AccuracyFigures, lines: &mut WrappedLines) {
    lines.group();
    lines.item(format_args!("accuracy (F10):"));
    match (figures.lit, figures.error) {
        (false, _) => lines.item(format_args!("error of the lit view only (F9)")),
        (true, None) => lines.item(format_args!("error: no reference yet")),
        (true, Some(e)) => {
            lines.item(format_args!(
                "error mean {:.3} p99 {} max {} levels,",
                e.mean, e.p99, e.max
            ));
            lines.item(format_args!(
                "{:.2} % of pixels > 1 level",
                e.over_one_percent
            ));
        }
    }
    match figures.progress {
        ReferenceProgress::Waiting => lines.item(format_args!(
            "reference: waiting for the scene to hold still"
        )),
        ReferenceProgress::Tracing { done, seconds } => lines.item(format_args!(
            "reference {:.0} % ({seconds:.0} s, {} threads)",
            100.0 * done,
            figures.threads
        )),
        ReferenceProgress::Complete => lines.item(format_args!("reference complete")),
        ReferenceProgress::Failed => lines.item(format_args!("reference failed")),
    }
    lines.item(format_args!("frame {:.1} ms", figures.frame_ms));
}

/// The statistics lines: title, rate and size; the time of each stage;
/// triangles and fragments; the shadow summary; the quality keys.
fn stats_lines(figures: &OverlayFigures<'_>, lines: &mut WrappedLines) {
    let OverlayFigures {
        title,
        frame_rate: (fps, ms),
        size: (width, height),
        stats,
        encode_ms,
        present_ms,
        quality,
        ..
    } = *figures;
    lines.group();
    lines.item(format_args!("{title}"));
    lines.item(format_args!("{fps:.1} fps"));
    lines.item(format_args!("{ms:.1} ms/frame"));
    lines.item(format_args!("{width}x{height}"));
    lines.item(format_args!("{} threads", stats.threads));
    lines.group();
    lines.item(format_args!("ms:"));
    for (stage, ms) in stats.timings_ms.iter() {
        lines.item(format_args!("{} {ms:.1}", stage.name()));
    }
    lines.item(format_args!("encode {encode_ms:.1}"));
    lines.item(format_args!("present {present_ms:.1}"));
    lines.group();
    lines.item(format_args!(
        "{} of {} triangles drawn,",
        stats.raster.visible, stats.raster.submitted
    ));
    lines.item(format_args!(
        "{} fragments shaded",
        stats.fragments_shaded()
    ));
    if let Some(shadow) = stats.pass(Pass::Shadow) {
        lines.group();
        lines.item(format_args!("shadows: {}", shadow.reason));
    }
    lines.group();
    quality.describe_with(|item| lines.item(item));
}
