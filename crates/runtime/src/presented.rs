//! The image a frame presents: the last rendered scene image with the
//! overlay text drawn over it, as `0RGB` words.

use std::path::Path;

use umbra_assets::Outputs;

use crate::error::RuntimeError;
use crate::overlay::{GLYPH, draw_lines, lines_extent};
use crate::overlay_lines::{MARGIN, OverlayLines};

/// How far down the next block of text starts after one of `lines`
/// lines: its band (as [`lines_extent`] has it, with the band's padding)
/// and a gap.
fn block_step(lines: usize, ui_scale: u32) -> u32 {
    ((lines as u32).saturating_mul(GLYPH + 2) + 8).saturating_mul(ui_scale)
}

/// Text colour of the statistics.
const STATS_COLOR: u32 = 0x00f0_f0a0;
/// Text colour of the lines that systems write
/// ([`OverlayText`](crate::overlay::OverlayText)).
const HUD_COLOR: u32 = 0x00ff_ffff;

/// The presented image and the text drawn into it.
///
/// A newly rendered scene image is taken over whole (its buffer swapped
/// in, not copied), and the scene's pixels under the text are kept, so
/// that new text over the same image only puts those back first.
#[derive(Debug, Default)]
pub(crate) struct PresentedImage {
    /// Row-major `0x00RRGGBB`.
    pixels: Vec<u32>,
    size: (u32, u32),
    /// The text in `pixels`.
    drawn: OverlayLines,
    /// The scene's pixels of rows `under_rows` and columns
    /// `0..under_width` before the text was drawn over them, row by row.
    under: Vec<u32>,
    under_rows: (u32, u32),
    under_width: u32,
}

impl PresentedImage {
    /// Whether the image shows `lines` over the scene image it was last
    /// composed from.
    pub(crate) fn shows(&self, lines: &OverlayLines) -> bool {
        self.drawn == *lines
    }

    /// Presents a newly rendered scene image, `scene` (`width` × `height`
    /// words), with `lines` drawn over it at `ui_scale`: `scene`'s buffer
    /// becomes the image, and `scene` gets the previous image's buffer
    /// back (to be written over by the next encode).
    pub(crate) fn compose(
        &mut self,
        scene: &mut Vec<u32>,
        (width, height): (u32, u32),
        lines: &OverlayLines,
        ui_scale: u32,
    ) {
        std::mem::swap(&mut self.pixels, scene);
        self.size = (width, height);
        self.draw(lines, ui_scale);
    }

    /// Draws `lines` over the same scene image instead of the text it
    /// shows.
    pub(crate) fn redraw(&mut self, lines: &OverlayLines, ui_scale: u32) {
        let width = self.size.0 as usize;
        let (y0, y1) = self.under_rows;
        let columns = self.under_width as usize;
        for (row, saved) in (y0 as usize..y1 as usize).zip(self.under.chunks_exact(columns.max(1)))
        {
            if let Some(pixels) = self.pixels.get_mut(row * width..row * width + columns) {
                pixels.copy_from_slice(saved);
            }
        }
        self.draw(lines, ui_scale);
    }

    /// Keeps the pixels the text of `lines` will cover, then draws it.
    fn draw(&mut self, lines: &OverlayLines, ui_scale: u32) {
        let (width, height) = self.size;
        let margin = MARGIN * ui_scale;
        let blocks = [(&lines.stats, STATS_COLOR), (&lines.hud, HUD_COLOR)];
        // The rectangle every block's band lies in.
        let (mut y, mut right) = (margin, 0u32);
        for (text, _) in blocks {
            let text = text.lines();
            if text.is_empty() {
                continue;
            }
            right = right.max(margin.saturating_add(lines_extent(text, ui_scale).0));
            y = y.saturating_add(block_step(text.len(), ui_scale));
        }
        let (rows, columns) = (margin.min(height)..y.min(height), right.min(width));
        self.under.clear();
        self.under_rows = (0, 0);
        if !rows.is_empty() && columns > 0 {
            for row in rows.clone() {
                let start = (row * width) as usize;
                if let Some(pixels) = self.pixels.get(start..start + columns as usize) {
                    self.under.extend_from_slice(pixels);
                }
            }
            if self.under.len() == rows.len() * columns as usize {
                self.under_rows = (rows.start, rows.end);
                self.under_width = columns;
            }
        }
        let mut y = margin;
        for (text, color) in blocks {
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
            y = y.saturating_add(block_step(text.len(), ui_scale));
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
        let mut outputs = Outputs::default();
        self.stage_png(&mut outputs, path)?;
        Ok(outputs.commit()?)
    }

    /// Writes the image as a PNG to appear at `path` with `outputs`.
    pub(crate) fn stage_png(&self, outputs: &mut Outputs, path: &Path) -> Result<(), RuntimeError> {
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
        outputs.png(path, self.size.0, self.size.1, &rgba)?;
        Ok(())
    }
}
