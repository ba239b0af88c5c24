//! The image a frame presents: the last rendered scene image with the
//! overlay text drawn over it, as `0RGB` words.

use std::path::Path;

use crate::error::RuntimeError;
use crate::overlay::{GLYPH, draw_lines};
use crate::overlay_lines::{MARGIN, OverlayLines};

/// Text colour of the statistics.
const STATS_COLOR: u32 = 0x00f0_f0a0;
/// Text colour of the lines that systems write
/// ([`OverlayText`](crate::overlay::OverlayText)).
const HUD_COLOR: u32 = 0x00ff_ffff;

/// The presented image and the text drawn into it.
#[derive(Debug, Default)]
pub(crate) struct PresentedImage {
    /// Row-major `0x00RRGGBB`.
    pixels: Vec<u32>,
    size: (u32, u32),
    /// The text in `pixels`.
    drawn: OverlayLines,
}

impl PresentedImage {
    /// Whether the image shows `lines` over the scene image it was last
    /// composed from.
    pub(crate) fn shows(&self, lines: &OverlayLines) -> bool {
        self.drawn == *lines
    }

    /// Composes the image: `scene` (`width` × `height` words) with `lines`
    /// drawn over it at `ui_scale`.
    pub(crate) fn compose(
        &mut self,
        scene: &[u32],
        (width, height): (u32, u32),
        lines: &OverlayLines,
        ui_scale: u32,
    ) {
        self.pixels.clear();
        self.pixels.extend_from_slice(scene);
        self.size = (width, height);
        let margin = MARGIN * ui_scale;
        let mut y = margin;
        for (text, color) in [(&lines.stats, STATS_COLOR), (&lines.hud, HUD_COLOR)] {
            let text = text.lines();
            if text.is_empty() {
                continue;
            }
            draw_lines(
                &mut self.pixels,
                width,
                height,
                (margin, y),
                ui_scale,
                text,
                color,
            );
            y += (text.len() as u32 * (GLYPH + 2) + 8) * ui_scale;
        }
        self.drawn.copy_from(lines);
    }

    /// The pixels (row-major `0x00RRGGBB`) and their size; empty before
    /// the first frame.
    pub(crate) fn pixels(&self) -> (&[u32], u32, u32) {
        (&self.pixels, self.size.0, self.size.1)
    }

    /// The size of the image, `(0, 0)` before the first frame.
    pub(crate) fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Writes the image to a PNG at `path`.
    pub(crate) fn write_png(&self, path: &Path) -> Result<(), RuntimeError> {
        if self.pixels.is_empty() {
            return Err(RuntimeError::NoFrame(path.to_owned()));
        }
        let rgba: Vec<u8> = self
            .pixels
            .iter()
            .flat_map(|&p| {
                let [_, r, g, b] = p.to_be_bytes();
                [r, g, b, 255]
            })
            .collect();
        umbra_assets::write_png(path, self.size.0, self.size.1, &rgba)?;
        Ok(())
    }
}
