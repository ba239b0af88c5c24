//! The sRGB encode of docs/MODEL.md §6 for [`LANES`] pixels at once: the
//! window's `0RGB` words on SIMD lanes.
//!
//! It is the scalar table lookup of `encode.rs` (one packed word per
//! bucket of the value's top 16 bits, then one comparison) with every
//! step but the table reads on lanes: the range test, the bucket, the
//! comparison with the bucket's threshold, the packing of the word. So its
//! words are the scalar encode's, bit for bit (a test compares them).

use glam::Vec4;
use umbra_raster::dispatch_lanes;
use umbra_raster::lanes::{Bytes, LANES, Lanes, Select, Simd, SimdBase, SimdFrom, f32x8, u32x8};

/// The packed sRGB table: per bucket of a value's top 16 bits, the byte of
/// its smallest value in the top 8 bits and the low 16 bits of the next
/// byte's threshold in the low 17 (2^16 when it lies beyond the bucket).
pub(crate) type PackedTable = [u32; TABLE_SIZE];

/// Entries of a [`PackedTable`]: a power of two, so that a masked index
/// needs no bounds check.
pub(crate) const TABLE_SIZE: usize = 1 << 14;

/// Shift from a value's bits to its bucket.
pub(crate) const BUCKET_SHIFT: u32 = 16;

/// Mask of a table word's threshold part.
pub(crate) const THRESHOLD_BITS: u32 = (1 << 17) - 1;

/// The sRGB byte of `c` from `table` (0 for zero, negatives and NaN, 255
/// from 1 up), without a branch.
#[inline(always)]
pub(crate) fn table_byte(table: &PackedTable, c: f32) -> u8 {
    let bits = c.to_bits();
    // (0, 1): the bit patterns 1 ..= 0x3f7f_ffff (negatives, NaN and
    // values from 1 up lie above, zero at 0).
    let inside = bits.wrapping_sub(1) < 0x3f7f_ffff;
    let word = table[(bits >> BUCKET_SHIFT) as usize & (TABLE_SIZE - 1)];
    let step = u32::from((bits & 0xffff) >= (word & THRESHOLD_BITS));
    let looked_up = (word >> 24) + step;
    let outside = if c >= 1.0 { 255 } else { 0 };
    (if inside { looked_up } else { outside }) as u8
}

/// The `0x00RRGGBB` word of every colour of `colors` into `words`
/// (pairwise, as far as both reach), sRGB by `table`: on SIMD lanes
/// where this CPU has them, else pixel by pixel with [`table_byte`].
pub(crate) fn srgb_words(table: &PackedTable, colors: &[Vec4], words: &mut [u32]) {
    dispatch_lanes!(
        simd => srgb_words_in(simd, table, colors, words),
        else => {
            for (word, &color) in words.iter_mut().zip(colors) {
                *word = word_of(table, color);
            }
        }
    )
}

/// The `0x00RRGGBB` word of `color`, each channel's byte by `byte`.
#[inline(always)]
pub(crate) fn xrgb_word(color: Vec4, byte: impl Fn(f32) -> u8) -> u32 {
    let (r, g, b) = (byte(color.x), byte(color.y), byte(color.z));
    (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b)
}

/// One pixel's word with [`table_byte`].
#[inline(always)]
fn word_of(table: &PackedTable, color: Vec4) -> u32 {
    xrgb_word(color, |c| table_byte(table, c))
}

/// [`srgb_words`] at the SIMD level `S`; a remainder of fewer than
/// [`LANES`] pixels goes pixel by pixel.
#[inline(always)]
fn srgb_words_in<S: Simd>(simd: S, table: &PackedTable, colors: &[Vec4], words: &mut [u32]) {
    let len = colors.len().min(words.len());
    let (colors, words) = (&colors[..len], &mut words[..len]);
    let mut color_groups = colors.chunks_exact(LANES);
    let mut word_groups = words.chunks_exact_mut(LANES);
    for (group, out) in (&mut color_groups).zip(&mut word_groups) {
        let mut channels = [[0.0f32; LANES]; 3];
        for (i, color) in group.iter().enumerate() {
            channels[0][i] = color.x;
            channels[1][i] = color.y;
            channels[2][i] = color.z;
        }
        let r = bytes_lanes(simd, table, channels[0]);
        let g = bytes_lanes(simd, table, channels[1]);
        let b = bytes_lanes(simd, table, channels[2]);
        let packed: [u32; LANES] = ((r << 16) | (g << 8) | b).into();
        out.copy_from_slice(&packed);
    }
    for (word, &color) in word_groups
        .into_remainder()
        .iter_mut()
        .zip(color_groups.remainder())
    {
        *word = word_of(table, color);
    }
}

/// [`table_byte`] of each lane, as `u32` lanes.
#[inline(always)]
fn bytes_lanes<S: Simd>(simd: S, table: &PackedTable, c: [f32; LANES]) -> u32x8<S> {
    let values: Lanes<S> = f32x8::simd_from(simd, c);
    let bits: u32x8<S> = values.bitcast();
    let inside = (bits - 1).simd_lt(0x3f7f_ffff);
    let buckets: [u32; LANES] = ((bits >> BUCKET_SHIFT) & (TABLE_SIZE as u32 - 1)).into();
    // The one step off lanes: there is no gather in the SIMD vocabulary.
    let mut looked_up = [0u32; LANES];
    for (word, bucket) in looked_up.iter_mut().zip(buckets) {
        *word = table[bucket as usize & (TABLE_SIZE - 1)];
    }
    let word = u32x8::simd_from(simd, looked_up);
    let step = (bits & 0xffff)
        .simd_ge(word & THRESHOLD_BITS)
        .select(u32x8::splat(simd, 1), u32x8::splat(simd, 0));
    let outside = values
        .simd_ge(1.0)
        .select(u32x8::splat(simd, 255), u32x8::splat(simd, 0));
    inside.select((word >> 24) + step, outside)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table whose every bucket steps from its own index's low byte at
    /// the middle of the bucket (not the sRGB table: any table must be
    /// read the same way on lanes and pixel by pixel).
    fn test_table() -> Box<PackedTable> {
        let mut table = Box::new([0u32; TABLE_SIZE]);
        for (i, word) in table.iter_mut().enumerate() {
            let threshold = if i % 3 == 0 { 1 << 16 } else { 0x8000 };
            *word = ((i as u32 % 250) << 24) | threshold;
        }
        table
    }

    /// Lanes and pixel-by-pixel lookups give the same words for values of
    /// every kind (around bucket thresholds, 0, ±0, 1, beyond 1, ±∞,
    /// NaN, negatives), with a remainder.
    #[test]
    fn lanes_read_the_table_as_the_scalar_lookup_does() {
        let table = test_table();
        let mut values: Vec<f32> = vec![
            0.0,
            -0.0,
            1.0,
            1.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -0.25,
            f32::MIN_POSITIVE,
            f32::from_bits(1),
            f32::from_bits(0x3f7f_ffff),
        ];
        for bucket in (0..0x3f80u32).step_by(7) {
            for low in [0, 0x7fff, 0x8000, 0xffff] {
                values.push(f32::from_bits((bucket << 16) | low));
            }
        }
        let colors: Vec<Vec4> = (0..values.len())
            .map(|i| {
                let v = |k: usize| values[(i * 5 + k * 3) % values.len()];
                Vec4::new(v(0), v(1), v(2), 1.0)
            })
            .collect();
        assert_ne!(colors.len() % LANES, 0, "the test wants a remainder");
        let mut words = vec![0u32; colors.len()];
        srgb_words(&table, &colors, &mut words);
        for (word, &color) in words.iter().zip(&colors) {
            assert_eq!(*word, word_of(&table, color), "{color}");
        }
    }
}
