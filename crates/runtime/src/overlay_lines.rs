//! What text goes over a frame: the statistics (when the overlay is on)
//! and the lines systems put in [`OverlayText`] components. The text is
//! compared frame to frame, so an unchanged image gets its overlay redrawn
//! only when the text changed.

use hecs::World;
use umbra_shade::{FrameStats, Pass};

use crate::overlay::{GLYPH, OverlayText, wrap_items};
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
}

/// The text drawn over a frame.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub(crate) struct OverlayLines {
    /// The statistics lines (empty with the overlay off).
    pub stats: Vec<String>,
    /// The systems' lines, in their order.
    pub hud: Vec<String>,
}

impl OverlayLines {
    /// The text for a frame of `world` with `figures`, wrapped to the
    /// image's width.
    pub(crate) fn new(figures: &OverlayFigures<'_>, world: &World) -> Self {
        let stats = if figures.quality.overlay {
            stats_lines(figures)
        } else {
            Vec::new()
        };
        let mut hud: Vec<&OverlayText> = Vec::new();
        let mut query = world.query::<&OverlayText>();
        hud.extend(query.iter());
        hud.sort_by(|a, b| a.order.cmp(&b.order).then_with(|| a.text.cmp(&b.text)));
        let hud = hud.iter().map(|t| t.text.clone()).collect();
        Self { stats, hud }
    }
}

/// The statistics lines: title, rate and size; the time of each stage;
/// triangles and fragments; the shadow summary; the quality keys.
fn stats_lines(figures: &OverlayFigures<'_>) -> Vec<String> {
    let OverlayFigures {
        title,
        frame_rate: (fps, ms),
        size: (width, height),
        ui_scale,
        stats,
        encode_ms,
        present_ms,
        quality,
    } = *figures;
    let margin = MARGIN * ui_scale;
    let max_chars = (width.saturating_sub(2 * margin) / (GLYPH * ui_scale)) as usize;
    let max_chars = max_chars.saturating_sub(1).max(1);
    let mut lines = wrap_items(
        &[
            title.to_owned(),
            format!("{fps:.1} fps"),
            format!("{ms:.1} ms/frame"),
            format!("{width}x{height}"),
            format!("{} threads", stats.threads),
        ],
        max_chars,
    );
    let stages: Vec<String> = std::iter::once("ms:".to_owned())
        .chain(
            stats
                .timings_ms
                .iter()
                .map(|(stage, ms)| format!("{} {ms:.1}", stage.name())),
        )
        .chain([
            format!("encode {encode_ms:.1}"),
            format!("present {present_ms:.1}"),
        ])
        .collect();
    lines.extend(wrap_items(&stages, max_chars));
    lines.extend(wrap_items(
        &[
            format!(
                "{} of {} triangles drawn,",
                stats.raster.visible, stats.raster.submitted
            ),
            format!("{} fragments shaded", stats.fragments_shaded()),
        ],
        max_chars,
    ));
    if let Some(shadow) = stats.pass(Pass::Shadow) {
        lines.extend(wrap_items(
            &[format!("shadows: {}", shadow.reason)],
            max_chars,
        ));
    }
    lines.extend(wrap_items(&quality.describe(), max_chars));
    lines
}
