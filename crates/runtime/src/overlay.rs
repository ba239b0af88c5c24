//! Text drawn over the presented image with an 8×8 bitmap font: the frame
//! statistics and whatever systems put in [`OverlayText`] components.

use font8x8::UnicodeFonts;

/// A line of text that systems show on screen (a score, a hint), drawn
/// under the statistics whether or not the statistics overlay is on.
/// Lines are drawn in the order of their `order` key, then their text.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct OverlayText {
    /// Sort key among the lines (smaller first).
    pub order: i32,
    /// The text; characters the font lacks are drawn as `?`.
    pub text: String,
}

impl OverlayText {
    /// A line with sort key `order`.
    pub fn new(order: i32, text: impl Into<String>) -> Self {
        Self {
            order,
            text: text.into(),
        }
    }
}

/// Pixels per glyph side at scale 1.
pub const GLYPH: u32 = 8;

/// Draws `lines` into a row-major `0RGB` image of `width` × `height` at
/// `(x, y)`, each glyph `scale` × 8 pixels, on a darkened band so that it
/// reads on any background. Text that runs off the image is clipped.
pub fn draw_lines(
    pixels: &mut [u32],
    width: u32,
    height: u32,
    (x, y): (u32, u32),
    scale: u32,
    lines: &[impl AsRef<str>],
    color: u32,
) {
    let scale = scale.max(1);
    let line_height = (GLYPH + 2) * scale;
    let pad = 2 * scale;
    darken(pixels, width, height, (x, y), lines_extent(lines, scale));
    for (i, line) in lines.iter().enumerate() {
        let y0 = y + pad + i as u32 * line_height;
        for (j, c) in line.as_ref().chars().enumerate() {
            let x0 = x + pad + j as u32 * GLYPH * scale;
            draw_glyph(pixels, width, height, (x0, y0), scale, c, color);
        }
    }
}

/// The width and height in pixels of the band [`draw_lines`] draws
/// `lines` on at `scale`: every pixel it changes lies inside.
pub(crate) fn lines_extent(lines: &[impl AsRef<str>], scale: u32) -> (u32, u32) {
    let scale = scale.max(1);
    let widest = (lines.iter())
        .map(|l| l.as_ref().chars().count())
        .max()
        .unwrap_or(0) as u32;
    let pad = 2 * scale;
    (
        widest.saturating_mul(GLYPH * scale).saturating_add(2 * pad),
        (lines.len() as u32)
            .saturating_mul((GLYPH + 2) * scale)
            .saturating_add(2 * pad),
    )
}

/// Joins `items` with two spaces into lines of at most `max_chars`
/// characters, breaking only between items (an item longer than a line
/// gets a line of its own).
pub fn wrap_items<S: AsRef<str>>(items: &[S], max_chars: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for item in items {
        let item = item.as_ref();
        let needed = line.chars().count() + 2 + item.chars().count();
        if !line.is_empty() && needed > max_chars {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push_str("  ");
        }
        line.push_str(item);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Bytes reserved for a line at most (a line of a very wide image may
/// still grow past it).
const LINE_RESERVE: usize = 256;

/// Lines of text built in place, item by item, as [`wrap_items`] builds
/// them: the lines and the item being written keep their memory from one
/// build to the next, so the overlay's text of a frame allocates nothing
/// once its lines have been as long before.
#[derive(Debug, Clone, Default)]
pub(crate) struct WrappedLines {
    /// The lines; those past `len` are left over from a longer build.
    lines: Vec<String>,
    len: usize,
    /// Whether the last line takes more items (false at the start of a
    /// group).
    open: bool,
    /// The item being written.
    item: String,
    max_chars: usize,
}

impl WrappedLines {
    /// Starts again with no lines, wrapping at `max_chars` characters.
    pub fn clear(&mut self, max_chars: usize) {
        self.len = 0;
        self.open = false;
        self.max_chars = max_chars;
    }

    /// Starts a group: the next item begins a new line, as the first item
    /// of a [`wrap_items`] call does.
    pub fn group(&mut self) {
        self.open = false;
    }

    /// Appends one item: to the last line, two spaces after what it
    /// holds, if it fits there; else on a line of its own.
    pub fn item(&mut self, text: std::fmt::Arguments<'_>) {
        use std::fmt::Write;
        self.item.clear();
        self.item.reserve(self.max_chars.min(LINE_RESERVE));
        // Writing into a `String` cannot fail.
        let _ = self.item.write_fmt(text);
        if self.item.is_empty() {
            return;
        }
        if self.open {
            let line = &mut self.lines[self.len - 1];
            if line.chars().count() + 2 + self.item.chars().count() <= self.max_chars {
                line.push_str("  ");
                line.push_str(&self.item);
                return;
            }
        }
        if self.len == self.lines.len() {
            self.lines.push(String::new());
        }
        let line = &mut self.lines[self.len];
        line.clear();
        // A whole line's worth at once, so that a line whose figures grow
        // by a digit does not grow its memory.
        line.reserve(self.max_chars.min(LINE_RESERVE).max(self.item.len()));
        line.push_str(&self.item);
        self.len += 1;
        self.open = true;
    }

    /// Appends lines as they are (no wrapping), each on its own.
    pub fn push_lines<'a>(&mut self, lines: impl Iterator<Item = &'a str>) {
        for text in lines {
            if self.len == self.lines.len() {
                self.lines.push(String::new());
            }
            let line = &mut self.lines[self.len];
            line.clear();
            line.push_str(text);
            self.len += 1;
        }
        self.open = false;
    }

    /// The lines built.
    pub fn lines(&self) -> &[String] {
        &self.lines[..self.len]
    }

    /// Makes these lines a copy of `other`'s, reusing their memory.
    pub fn copy_from(&mut self, other: &WrappedLines) {
        if self.lines.len() < other.len {
            self.lines.resize_with(other.len, String::new);
        }
        for (line, text) in self.lines.iter_mut().zip(other.lines()) {
            line.clear();
            line.reserve(other.max_chars.min(LINE_RESERVE).max(text.len()));
            line.push_str(text);
        }
        self.len = other.len;
        self.max_chars = other.max_chars;
        self.open = false;
    }
}

impl PartialEq for WrappedLines {
    /// Equal when the lines built are (whatever memory is left over).
    fn eq(&self, other: &Self) -> bool {
        self.lines() == other.lines()
    }
}

impl Eq for WrappedLines {}

/// Halves the brightness of a rectangle (clipped to the image).
fn darken(pixels: &mut [u32], width: u32, height: u32, (x, y): (u32, u32), (w, h): (u32, u32)) {
    let x_end = x.saturating_add(w).min(width);
    for row in y..y.saturating_add(h).min(height) {
        let start = (row * width) as usize;
        for p in &mut pixels[start + x.min(x_end) as usize..start + x_end as usize] {
            *p = (*p >> 1) & 0x007f_7f7f;
        }
    }
}

fn draw_glyph(
    pixels: &mut [u32],
    width: u32,
    height: u32,
    (x, y): (u32, u32),
    scale: u32,
    c: char,
    color: u32,
) {
    let Some(glyph) = font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::BASIC_FONTS.get('?'))
    else {
        return;
    };
    // Each byte is a row, top first; bit 0 is the leftmost pixel.
    for (gy, bits) in glyph.iter().enumerate() {
        for gx in 0..GLYPH {
            if bits & (1 << gx) == 0 {
                continue;
            }
            for sy in 0..scale {
                let py = y + gy as u32 * scale + sy;
                if py >= height {
                    break;
                }
                for sx in 0..scale {
                    let px = x + gx * scale + sx;
                    if px < width {
                        pixels[(py * width + px) as usize] = color;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_glyph_lands_where_the_font_says() {
        let (w, h) = (20u32, 14u32);
        let mut pixels = vec![0x00ff_ffffu32; (w * h) as usize];
        draw_lines(&mut pixels, w, h, (0, 0), 1, &["A"], 0x00ff_0000);
        let glyph = font8x8::BASIC_FONTS.get('A').unwrap();
        let pad = 2;
        for gy in 0..8u32 {
            for gx in 0..8u32 {
                let p = pixels[((pad + gy) * w + pad + gx) as usize];
                let on = glyph[gy as usize] & (1 << gx) != 0;
                assert_eq!(
                    p,
                    if on { 0x00ff_0000 } else { 0x007f_7f7f },
                    "({gx}, {gy})"
                );
            }
        }
        // Outside the band the image is untouched.
        assert_eq!(pixels[(13 * w + 19) as usize], 0x00ff_ffff);
    }

    #[test]
    fn items_wrap_between_items_only() {
        let items = [
            "shadow 1.0",
            "vertex 2.0",
            "raster+shade 30.1",
            "a-very-long-item-indeed",
        ];
        assert_eq!(
            wrap_items(&items, 24),
            [
                "shadow 1.0  vertex 2.0",
                "raster+shade 30.1",
                "a-very-long-item-indeed"
            ]
        );
        assert_eq!(wrap_items(&items, 200).len(), 1);
        assert!(wrap_items::<&str>(&[], 10).is_empty());
    }

    /// Lines built in place are those of `wrap_items`, group by group,
    /// whatever was built before.
    #[test]
    fn lines_built_in_place_wrap_as_wrap_items_does() {
        let groups: [&[&str]; 3] = [
            &["shadow 1.0", "vertex 2.0", "raster+shade 30.1"],
            &["a-very-long-item-indeed", "x"],
            &["F2 shading scene", "F3 perspective", "F4 shadows hard"],
        ];
        let mut built = WrappedLines::default();
        for max_chars in [1, 12, 24, 40, 200] {
            let mut expected: Vec<String> = Vec::new();
            built.clear(max_chars);
            for group in groups {
                expected.extend(wrap_items(group, max_chars));
                built.group();
                for item in group {
                    built.item(format_args!("{item}"));
                }
            }
            assert_eq!(built.lines(), expected, "{max_chars}");
            let mut copy = WrappedLines::default();
            copy.copy_from(&built);
            assert_eq!(copy, built);
        }
    }

    #[test]
    fn text_off_the_image_is_clipped_not_a_panic() {
        let (w, h) = (10u32, 5u32);
        let mut pixels = vec![0u32; (w * h) as usize];
        draw_lines(
            &mut pixels,
            w,
            h,
            (0, 0),
            1,
            &["long line", "ö€"],
            0x00ff_ffff,
        );
        draw_lines(&mut pixels, w, h, (6, 3), 3, &["long line"], 0x00ff_ffff);
        draw_lines(&mut pixels, w, h, (100, 100), 1, &["x"], 0x00ff_ffff);
        draw_lines(&mut pixels, w, h, (0, 0), 0, &[] as &[&str], 0x00ff_ffff);
        assert!(pixels.contains(&0x00ff_ffff));
    }
}
