//! Writing out: the linear `f32` framebuffer as 8-bit pixels.
//!
//! docs/MODEL.md §6 clamps the colour to [0, 1] per channel only here. Overbright
//! values clamp to 255 (never wrap) and NaN becomes 0 (though the shaders
//! never produce one). Alpha is always written linearly; RGB follows the
//! [`Encoding`]:
//! - [`Encoding::Srgb`]: the IEC 61966-2-1 transfer curve,
//!   `12.92 · C` for `C ≤ 0.003 130 8`, else `1.055 · C^(1/2.4) − 0.055`,
//!   then `round(· 255)` to nearest. The result is exactly that formula
//!   evaluated in `f64`, found by one lookup on the value's top 16 bits and
//!   one comparison with the `f32` threshold where the byte changes (no
//!   `powf` and no search per pixel).
//! - [`Encoding::Linear`]: `round(clamp(C, 0, 1) · 255)`.

use std::sync::OnceLock;

use glam::Vec4;
use umbra_raster::Framebuffer;
use umbra_scene::Encoding;

use crate::encode_lanes::{
    BUCKET_SHIFT, PackedTable, TABLE_SIZE, srgb_words, table_byte, xrgb_word,
};

/// The framebuffer's colours as 8-bit RGBA, row-major, top row first.
pub fn encode_rgba8(framebuffer: &Framebuffer, encoding: Encoding) -> Vec<u8> {
    let mut out = Vec::new();
    encode_rgba8_into(framebuffer, encoding, &mut out);
    out
}

/// The framebuffer's colours as 8-bit RGB, row-major, top row first.
pub fn encode_rgb8(framebuffer: &Framebuffer, encoding: Encoding) -> Vec<u8> {
    let mut out = Vec::new();
    encode_rgb8_into(framebuffer, encoding, &mut out);
    out
}

/// [`encode_rgba8`] into `out` (replacing its contents, keeping its memory).
pub fn encode_rgba8_into(framebuffer: &Framebuffer, encoding: Encoding, out: &mut Vec<u8>) {
    encode_bytes::<4>(framebuffer, encoding, out);
}

/// [`encode_rgb8`] into `out` (replacing its contents, keeping its memory).
pub fn encode_rgb8_into(framebuffer: &Framebuffer, encoding: Encoding, out: &mut Vec<u8>) {
    encode_bytes::<3>(framebuffer, encoding, out);
}

/// The framebuffer's colours as `0x00RRGGBB` words (the "0RGB" format of
/// window surfaces such as softbuffer's), row-major, top row first, RGB in
/// `encoding`; alpha is dropped. Replaces the contents of `out` (keeping
/// its memory), so it always holds exactly `width · height` words.
///
/// Bands of rows are encoded in parallel (the window encodes every frame).
pub fn encode_xrgb8888_into(framebuffer: &Framebuffer, encoding: Encoding, out: &mut Vec<u32>) {
    // Every word is written below; the old contents (or zeros) are kept
    // only until then, and the memory is kept from frame to frame.
    out.resize(
        framebuffer.width() as usize * framebuffer.height() as usize,
        0,
    );
    match encoding {
        Encoding::Srgb => {
            // On SIMD lanes, reading the same table (`encode_lanes.rs`).
            let table = &srgb_table().words;
            framebuffer.convert_colors_into(out, |colors, words| {
                srgb_words(table, colors, words);
            });
        }
        Encoding::Linear => {
            framebuffer.convert_colors_into(out, |colors, words| {
                for (word, &color) in words.iter_mut().zip(colors) {
                    *word = xrgb_word(color, linear_byte);
                }
            });
        }
    }
}

/// One linear colour channel as an 8-bit value in `encoding`.
#[inline]
pub fn encode_channel(linear: f32, encoding: Encoding) -> u8 {
    match encoding {
        Encoding::Srgb => srgb_byte(linear),
        Encoding::Linear => linear_byte(linear),
    }
}

/// Calls `f(row)` with every row of colours, top first.
fn for_each_row(framebuffer: &Framebuffer, mut f: impl FnMut(&[Vec4])) {
    let mut row = vec![Vec4::ZERO; framebuffer.width() as usize];
    for y in 0..framebuffer.height() {
        // The row has the framebuffer's width and y is inside: always read.
        framebuffer.read_color_row(y, &mut row);
        f(&row);
    }
}

/// RGB (in `encoding`) then, for 4 channels, linear alpha, as bytes.
fn encode_bytes<const CHANNELS: usize>(
    framebuffer: &Framebuffer,
    encoding: Encoding,
    out: &mut Vec<u8>,
) {
    fn bytes<const CHANNELS: usize>(
        framebuffer: &Framebuffer,
        out: &mut Vec<u8>,
        byte: impl Fn(f32) -> u8,
    ) {
        for_each_row(framebuffer, |row| {
            out.extend(row.iter().flat_map(|color| {
                let channels = color.to_array();
                std::array::from_fn::<u8, CHANNELS, _>(|c| {
                    if c < 3 {
                        byte(channels[c])
                    } else {
                        linear_byte(channels[c])
                    }
                })
            }));
        });
    }
    let pixels = framebuffer.width() as usize * framebuffer.height() as usize;
    out.clear();
    out.reserve(pixels * CHANNELS);
    match encoding {
        Encoding::Srgb => {
            let table = srgb_table();
            bytes::<CHANNELS>(framebuffer, out, |c| table.byte(c));
        }
        Encoding::Linear => bytes::<CHANNELS>(framebuffer, out, linear_byte),
    }
}

/// `round(clamp(C, 0, 1) · 255)`, NaN → 0.
#[inline]
fn linear_byte(c: f32) -> u8 {
    if c > 0.0 {
        // `f32::round` is a library call on baseline x86-64; for y ≥ 0,
        // y + 0.5 is exact in f64 and truncation is the floor, so this is
        // the same rounding (half away from zero) without the call.
        (f64::from(c.min(1.0) * 255.0) + 0.5) as u8
    } else {
        0
    }
}

/// The sRGB byte of a linear value, exactly as [`srgb_byte_f64`] computes
/// it: a table lookup on the top 16 bits of `c`, and one comparison with
/// the next threshold (see [`SrgbTable`]).
#[inline]
fn srgb_byte(c: f32) -> u8 {
    srgb_table().byte(c)
}

/// The sRGB byte by binary search of the thresholds (8 comparisons); what
/// [`SrgbTable`] is built from.
fn srgb_byte_searched(c: f32) -> u8 {
    if c >= 1.0 {
        255
    } else if c > 0.0 {
        srgb_thresholds().partition_point(|&t| t <= c) as u8
    } else {
        0
    }
}

/// The sRGB bytes of all `f32` in (0, 1), bucketed by their top 16 bits
/// (sign, exponent and 7 mantissa bits). A bucket spans at most 1/128 of
/// its value, over which the transfer curve rises by less than one byte
/// (at most 0.9 near 1, where its slope in bytes is smallest relative to
/// its value), so each bucket holds at most one threshold and one
/// comparison finishes the lookup; a test checks this for every bucket.
///
/// One word per bucket ([`PackedTable`]), so that a channel costs one
/// load: the byte of the bucket's smallest value in the top 8 bits, and
/// in the low 17 the low 16 bits of the threshold where the byte after it
/// starts, or 2^16 when that threshold lies beyond the bucket (a value's
/// low 16 bits never reach it).
struct SrgbTable {
    words: Box<PackedTable>,
}

impl SrgbTable {
    const SHIFT: u32 = BUCKET_SHIFT;
    /// Buckets below 1.0.
    const LEN: usize = (0x3f80_0000 >> Self::SHIFT) as usize;

    /// The sRGB byte of `c`, without a branch.
    #[inline(always)]
    fn byte(&self, c: f32) -> u8 {
        table_byte(&self.words, c)
    }

    /// The byte of bucket `bucket`'s smallest value.
    #[cfg(test)]
    fn base(&self, bucket: usize) -> u8 {
        (self.words[bucket] >> 24) as u8
    }
}

fn srgb_table() -> &'static SrgbTable {
    static TABLE: OnceLock<SrgbTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let thresholds = srgb_thresholds();
        let mut words = Box::new([0u32; TABLE_SIZE]);
        for (bucket, word) in words.iter_mut().enumerate().take(SrgbTable::LEN) {
            let start = f32::from_bits((bucket as u32) << SrgbTable::SHIFT);
            let byte = srgb_byte_searched(start);
            let low = match thresholds.get(usize::from(byte)) {
                Some(next) if next.to_bits() >> SrgbTable::SHIFT == bucket as u32 => {
                    next.to_bits() & 0xffff
                }
                // Beyond the bucket (or no byte after 255).
                _ => 1 << 16,
            };
            *word = (u32::from(byte) << 24) | low;
        }
        SrgbTable { words }
    })
}

/// `thresholds[k]` is the smallest `f32` whose sRGB byte is at least
/// `k + 1`.
fn srgb_thresholds() -> &'static [f32; 255] {
    static THRESHOLDS: OnceLock<[f32; 255]> = OnceLock::new();
    THRESHOLDS.get_or_init(|| {
        std::array::from_fn(|k| {
            let byte = k as u32 + 1;
            // Non-negative f32 values are ordered like their bit patterns:
            // search the bits of [0, 1] for the first value that reaches
            // `byte` (the formula is monotonic).
            let (mut lo, mut hi) = (0u32, 1f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if u32::from(srgb_byte_f64(f32::from_bits(mid))) >= byte {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            f32::from_bits(lo)
        })
    })
}

/// The IEC 61966-2-1 transfer curve and rounding to nearest, in `f64`,
/// for `c` in [0, 1].
fn srgb_byte_f64(c: f32) -> u8 {
    let c = f64::from(c).clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_encode_to_hand_computed_bytes() {
        // (linear, sRGB byte, linear byte). sRGB by hand:
        // 0.5 → 1.055 · 0.5^(1/2.4) − 0.055 = 0.73536 → 187.5 → 188;
        // 0.18 → 0.46135 → 117.6 → 118; 0.0031308 → 0.040450 → 10.3 → 10;
        // 0.001 → 0.01292 → 3.29 → 3; 0.8 → 0.90633 → 231.1 → 231.
        let cases: [(f32, u8, u8); 12] = [
            (0.0, 0, 0),
            (0.001, 3, 0),
            (0.003_130_8, 10, 1),
            (0.18, 118, 46),
            (0.5, 188, 128),
            (0.8, 231, 204),
            (1.0, 255, 255),
            (1.5, 255, 255),
            (f32::INFINITY, 255, 255),
            (-0.5, 0, 0),
            (f32::NEG_INFINITY, 0, 0),
            (f32::NAN, 0, 0),
        ];
        for (linear, srgb, lin) in cases {
            assert_eq!(
                encode_channel(linear, Encoding::Srgb),
                srgb,
                "sRGB of {linear}"
            );
            assert_eq!(
                encode_channel(linear, Encoding::Linear),
                lin,
                "linear of {linear}"
            );
        }
    }

    #[test]
    fn no_bucket_of_the_table_holds_two_thresholds() {
        let table = srgb_table();
        for bucket in 0..SrgbTable::LEN {
            let last = f32::from_bits(((bucket as u32 + 1) << SrgbTable::SHIFT) - 1);
            let byte = usize::from(table.base(bucket));
            // The threshold after `next` lies beyond the bucket's last value.
            if let Some(&after) = srgb_thresholds().get(byte + 1) {
                assert!(after > last, "bucket {bucket} spans two thresholds");
            }
            let first = f32::from_bits((bucket as u32) << SrgbTable::SHIFT);
            for c in [first, last] {
                assert_eq!(
                    srgb_byte(c),
                    srgb_byte_searched(c),
                    "bucket {bucket}: {c:e}"
                );
            }
        }
    }

    #[test]
    fn the_threshold_table_agrees_with_the_formula_everywhere() {
        // Both sides of every threshold, and a dense sweep of [0, 1].
        for &t in srgb_thresholds() {
            for bits in [t.to_bits() - 1, t.to_bits(), t.to_bits() + 1] {
                let c = f32::from_bits(bits);
                assert_eq!(srgb_byte(c), srgb_byte_f64(c), "at {c:e}");
            }
        }
        for i in 0..=200_000u32 {
            let c = i as f32 / 200_000.0;
            assert_eq!(srgb_byte(c), srgb_byte_f64(c), "at {c:e}");
        }
    }

    #[test]
    fn framebuffers_encode_row_major_top_row_first() {
        let mut framebuffer = Framebuffer::new(70, 2).unwrap();
        framebuffer.clear_color(Vec4::new(0.5, 2.0, f32::NAN, 0.25));
        let rgba = encode_rgba8(&framebuffer, Encoding::Srgb);
        assert_eq!(rgba.len(), 70 * 2 * 4);
        assert!(rgba.chunks_exact(4).all(|p| p == [188, 255, 0, 64]));
        let rgb = encode_rgb8(&framebuffer, Encoding::Linear);
        assert_eq!(rgb.len(), 70 * 2 * 3);
        assert!(rgb.chunks_exact(3).all(|p| p == [128, 255, 0]));
    }

    #[test]
    fn xrgb_words_match_the_rgba_bytes() {
        let mut framebuffer = Framebuffer::new(70, 3).unwrap();
        framebuffer.clear_color(Vec4::new(0.5, 2.0, 0.001, 0.25));
        // Too short and too long both come out at the framebuffer's size.
        for start in [70 * 3 - 1, 70 * 3 + 5] {
            let mut words = vec![7u32; start];
            encode_xrgb8888_into(&framebuffer, Encoding::Srgb, &mut words);
            assert_eq!(words.len(), 70 * 3);
            assert!(words.iter().all(|&w| w == (188 << 16) | (255 << 8) | 3));
        }
    }
}
