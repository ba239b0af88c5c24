//! Writing out: the linear `f32` framebuffer as 8-bit pixels.
//!
//! SPEC §6 clamps the colour to [0, 1] per channel only here. Overbright
//! values clamp to 255 (never wrap) and NaN becomes 0 (though the shaders
//! never produce one). Alpha is always written linearly; RGB follows the
//! [`Encoding`]:
//! - [`Encoding::Srgb`]: the IEC 61966-2-1 transfer curve,
//!   `12.92 · C` for `C ≤ 0.003 130 8`, else `1.055 · C^(1/2.4) − 0.055`,
//!   then `round(· 255)` to nearest. The result is exactly that formula
//!   evaluated in `f64`, found by binary search in a table of the 255 `f32`
//!   values where the byte changes (8 comparisons, no `powf` per pixel).
//! - [`Encoding::Linear`]: `round(clamp(C, 0, 1) · 255)`.

use std::sync::OnceLock;

use glam::Vec4;
use umbra_raster::Framebuffer;
use umbra_scene::Encoding;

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
    encode_into::<4>(framebuffer, encoding, out);
}

/// [`encode_rgb8`] into `out` (replacing its contents, keeping its memory).
pub fn encode_rgb8_into(framebuffer: &Framebuffer, encoding: Encoding, out: &mut Vec<u8>) {
    encode_into::<3>(framebuffer, encoding, out);
}

/// One linear colour channel as an 8-bit value in `encoding`.
#[inline]
pub fn encode_channel(linear: f32, encoding: Encoding) -> u8 {
    match encoding {
        Encoding::Srgb => srgb_byte(linear),
        Encoding::Linear => linear_byte(linear),
    }
}

/// One pixel as `CHANNELS` bytes: RGB in `encoding`, then alpha (linear)
/// if `CHANNELS` is 4.
#[inline]
fn encode_pixel<const CHANNELS: usize>(color: Vec4, encoding: Encoding) -> [u8; CHANNELS] {
    let channels = color.to_array();
    std::array::from_fn(|c| {
        if c < 3 {
            encode_channel(channels[c], encoding)
        } else {
            linear_byte(channels[c])
        }
    })
}

fn encode_into<const CHANNELS: usize>(
    framebuffer: &Framebuffer,
    encoding: Encoding,
    out: &mut Vec<u8>,
) {
    let (width, height) = (framebuffer.width() as usize, framebuffer.height() as usize);
    out.clear();
    out.reserve(width * height * CHANNELS);
    let mut row = vec![Vec4::ZERO; width];
    for y in 0..framebuffer.height() {
        // The row has the framebuffer's width and y is inside: always read.
        framebuffer.read_color_row(y, &mut row);
        out.extend(
            row.iter()
                .flat_map(|&c| encode_pixel::<CHANNELS>(c, encoding)),
        );
    }
}

/// `round(clamp(C, 0, 1) · 255)`, NaN → 0.
#[inline]
fn linear_byte(c: f32) -> u8 {
    if c > 0.0 {
        (c.min(1.0) * 255.0).round() as u8
    } else {
        0
    }
}

/// The sRGB byte of a linear value, exactly as [`srgb_byte_f64`] computes
/// it, by counting the thresholds at or below `c`.
#[inline]
fn srgb_byte(c: f32) -> u8 {
    if c >= 1.0 {
        255
    } else if c > 0.0 {
        srgb_thresholds().partition_point(|&t| t <= c) as u8
    } else {
        // Zero, negative or NaN.
        0
    }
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
}
