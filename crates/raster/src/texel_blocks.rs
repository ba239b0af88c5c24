//! The blocked texel order a [`DepthTarget`](crate::DepthTarget) can
//! resolve into: an image stored as 4 × 4 blocks of texels, each block's
//! 16 `f32` contiguous (64 bytes, one cache line) and the blocks
//! row-major. Lookups of neighbouring points — the pixels of a screen
//! row and of the rows above and below it — land on neighbouring texels
//! in any direction across the image, and in this order they share cache
//! lines whichever way they run; in row-major order a step down the image
//! is a new line every time.
//!
//! An image `width` texels wide stores whole blocks: its rows and columns
//! are padded up to multiples of [`BLOCK_SIDE`], and the padding is never
//! addressed.

/// Texels per side of a block.
pub const BLOCK_SIDE: u32 = 4;

/// Texels per block.
pub const BLOCK_TEXELS: usize = (BLOCK_SIDE * BLOCK_SIDE) as usize;

/// The values a `width × height` blocked image stores, padding included.
pub fn blocked_len(width: u32, height: u32) -> usize {
    width.div_ceil(BLOCK_SIDE) as usize * height.div_ceil(BLOCK_SIDE) as usize * BLOCK_TEXELS
}

/// The values one row of blocks stores: [`BLOCK_SIDE`] image rows.
#[inline(always)]
pub fn block_row_len(width: u32) -> usize {
    width.div_ceil(BLOCK_SIDE) as usize * BLOCK_TEXELS
}

/// Where texel (`x`, `y`) of a blocked image `width` texels wide is
/// stored (`x < width`; the caller checks the bounds).
#[inline(always)]
pub fn blocked_index(x: u32, y: u32, width: u32) -> usize {
    (y / BLOCK_SIDE) as usize * block_row_len(width)
        + (x / BLOCK_SIDE) as usize * BLOCK_TEXELS
        + ((y % BLOCK_SIDE) * BLOCK_SIDE + x % BLOCK_SIDE) as usize
}

/// The texel stored at `index` of a blocked image `width` texels wide:
/// the inverse of [`blocked_index`] (a padding place gives a texel past
/// the image's width or height).
pub fn blocked_position(index: usize, width: u32) -> (u32, u32) {
    let row_len = block_row_len(width);
    let (block_row, within_row) = (index / row_len, index % row_len);
    let (block, within) = (within_row / BLOCK_TEXELS, within_row % BLOCK_TEXELS);
    let side = BLOCK_SIDE as usize;
    (
        (block * side + within % side) as u32,
        (block_row * side + within / side) as u32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every texel of an image, padded or not, has its own place within
    /// the stored length, which gives the texel back, and a block's
    /// texels are contiguous.
    #[test]
    fn every_texel_has_its_own_place_and_blocks_are_contiguous() {
        for (width, height) in [(1, 1), (4, 4), (5, 3), (13, 9), (64, 70)] {
            let len = blocked_len(width, height);
            let mut seen = vec![false; len];
            for y in 0..height {
                for x in 0..width {
                    let i = blocked_index(x, y, width);
                    assert!(i < len && !seen[i], "{width}x{height}: ({x}, {y})");
                    assert_eq!(blocked_position(i, width), (x, y));
                    seen[i] = true;
                }
            }
            let block = |x: u32, y: u32| blocked_index(x, y, width) / BLOCK_TEXELS;
            for y in 0..height {
                for x in 0..width {
                    assert_eq!(block(x, y), block(x & !3, y & !3), "({x}, {y})");
                }
            }
        }
        assert_eq!(blocked_len(5, 3), 2 * 16);
        assert_eq!(blocked_index(4, 1, 5), 16 + 4);
        assert_eq!(blocked_index(1, 4, 5), 32 + 1);
    }
}
