//! The framebuffer: linear colour and depth, stored tile by tile.
//!
//! Pixels are kept in tile-major order: the image is cut into
//! [`TILE_SIZE`]×[`TILE_SIZE`] tiles, each tile's pixels are contiguous
//! (row-major inside the tile), and tiles follow each other row-major. This is
//! what makes tile-parallel rasterization safe without `unsafe`: each tile is
//! a disjoint `&mut` chunk, handed to one worker. Edge tiles are padded to a
//! full tile; the padding is never written and never read back.

use glam::Vec4;
use rayon::prelude::*;

/// Width and height of a screen tile, in pixels.
pub const TILE_SIZE: u32 = 64;

/// Pixels in one (padded) tile.
pub const TILE_AREA: usize = (TILE_SIZE * TILE_SIZE) as usize;

/// Largest width or height a framebuffer may have, in pixels.
pub const MAX_FRAMEBUFFER_SIZE: u32 = 8192;

/// Why a framebuffer or depth target could not be made or used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FramebufferError {
    /// Width or height is zero.
    ZeroSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// Width or height exceeds [`MAX_FRAMEBUFFER_SIZE`].
    TooLarge {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// The allocator refused the colour or depth plane.
    OutOfMemory {
        /// Bytes that were requested.
        bytes: usize,
    },
    /// Storage handed to a [`DepthTarget`](crate::DepthTarget) does not
    /// hold exactly one depth per pixel.
    StorageLength {
        /// Pixels of the target.
        expected: usize,
        /// Length of the storage.
        actual: usize,
    },
    /// A rectangle handed to a [`DepthTarget`](crate::DepthTarget) lies
    /// outside it, does not start and end on tile boundaries, or leaves
    /// out a tile that was drawn into.
    Region {
        /// `(x0, y0, x1, y1)`, ends exclusive.
        rect: (u32, u32, u32, u32),
        /// The target's width.
        width: u32,
        /// The target's height.
        height: u32,
    },
}

impl std::fmt::Display for FramebufferError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::ZeroSize { width, height } => {
                write!(f, "framebuffer size {width}x{height} has a zero side")
            }
            Self::TooLarge { width, height } => write!(
                f,
                "framebuffer size {width}x{height} exceeds the limit of \
                 {MAX_FRAMEBUFFER_SIZE}x{MAX_FRAMEBUFFER_SIZE}"
            ),
            Self::OutOfMemory { bytes } => {
                write!(f, "could not allocate {bytes} bytes for the framebuffer")
            }
            Self::StorageLength { expected, actual } => write!(
                f,
                "a depth target of {expected} pixels was given storage of {actual} values"
            ),
            Self::Region {
                rect: (x0, y0, x1, y1),
                width,
                height,
            } => write!(
                f,
                "the region ({x0}, {y0})..({x1}, {y1}) of a {width}x{height} depth target \
                 is outside it, off the tile grid, or leaves out a drawn tile"
            ),
        }
    }
}

impl std::error::Error for FramebufferError {}

/// Colour (linear RGBA, `f32`) and depth (`f32`) planes of one image.
///
/// Depth convention: the stored value is `z_clip / w_clip`, whatever the
/// projection made of it. Umbra's renderer uses reversed-Z (near plane 1,
/// far plane or infinity 0, nearer is greater, cleared to 0), which keeps
/// `f32` depth precise far away; the raster core itself only compares.
#[derive(Clone)]
pub struct Framebuffer {
    width: u32,
    height: u32,
    tiles_x: u32,
    tiles_y: u32,
    color: Vec<Vec4>,
    depth: Vec<f32>,
}

impl std::fmt::Debug for Framebuffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Framebuffer")
            .field("width", &self.width)
            .field("height", &self.height)
            .finish_non_exhaustive()
    }
}

impl Framebuffer {
    /// A framebuffer of `width`×`height` pixels, colour cleared to
    /// transparent black and depth to 0 (reversed-Z far).
    pub fn new(width: u32, height: u32) -> Result<Self, FramebufferError> {
        if width == 0 || height == 0 {
            return Err(FramebufferError::ZeroSize { width, height });
        }
        if width > MAX_FRAMEBUFFER_SIZE || height > MAX_FRAMEBUFFER_SIZE {
            return Err(FramebufferError::TooLarge { width, height });
        }
        let tiles_x = width.div_ceil(TILE_SIZE);
        let tiles_y = height.div_ceil(TILE_SIZE);
        let pixels = tiles_x as usize * tiles_y as usize * TILE_AREA;
        let color = filled_vec(pixels, Vec4::ZERO)?;
        let depth = filled_vec(pixels, 0.0f32)?;
        Ok(Self {
            width,
            height,
            tiles_x,
            tiles_y,
            color,
            depth,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of tile columns.
    pub fn tiles_x(&self) -> u32 {
        self.tiles_x
    }

    /// Number of tile rows.
    pub fn tiles_y(&self) -> u32 {
        self.tiles_y
    }

    /// Sets every pixel's colour, bands of tiles in parallel on the
    /// current rayon pool.
    pub fn clear_color(&mut self, color: Vec4) {
        self.color
            .par_chunks_mut(CLEAR_CHUNK)
            .for_each(|chunk| chunk.fill(color));
    }

    /// Sets every pixel's depth, like [`Self::clear_color`].
    pub fn clear_depth(&mut self, depth: f32) {
        self.depth
            .par_chunks_mut(CLEAR_CHUNK)
            .for_each(|chunk| chunk.fill(depth));
    }

    /// The colour of pixel (`x`, `y`), or `None` outside the image.
    pub fn color(&self, x: u32, y: u32) -> Option<Vec4> {
        self.index(x, y).map(|i| self.color[i])
    }

    /// The depth of pixel (`x`, `y`), or `None` outside the image.
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        self.index(x, y).map(|i| self.depth[i])
    }

    /// Copies row `y`'s colours into `out` (left to right; `out.len()` must
    /// be the width). Returns `false` and copies nothing when `y` is outside
    /// the image or `out` has the wrong length.
    pub fn read_color_row(&self, y: u32, out: &mut [Vec4]) -> bool {
        self.read_row(&self.color, y, out)
    }

    /// Copies row `y`'s depths into `out`, like [`Self::read_color_row`].
    pub fn read_depth_row(&self, y: u32, out: &mut [f32]) -> bool {
        self.read_row(&self.depth, y, out)
    }

    /// The colour plane in row-major order (width × height values).
    pub fn color_rows(&self) -> Vec<Vec4> {
        self.plane_rows(&self.color)
    }

    /// The depth plane in row-major order (width × height values).
    pub fn depth_rows(&self) -> Vec<f32> {
        self.plane_rows(&self.depth)
    }

    /// Readies the depth plane, after a depth pre-pass, for the full draws
    /// of the same triangles: every stored depth other than `clear` moves
    /// one `f32` step towards `clear` (the far value of the draws' depth
    /// test). A fragment then passes a strict test (`Greater`, `Less`)
    /// exactly when its depth is the pixel's final one, and, since it
    /// writes that depth back, only the first such fragment in draw order
    /// passes: the one a single pass would have left. So each pixel is
    /// shaded once, the colour is that of a single pass bit for bit, and
    /// the depth plane ends as a single pass leaves it (docs/MODEL.md §3.5).
    ///
    /// With a non-strict test (`GreaterEqual`, `LessEqual`) the last
    /// fragment at the final depth wins, as in a single pass; a fragment
    /// exactly one step nearer the clear value may be shaded and then
    /// covered. NaN depths are left as they are.
    pub fn step_depth_towards(&mut self, clear: f32) {
        self.depth.par_chunks_mut(CLEAR_CHUNK).for_each(|chunk| {
            for depth in chunk {
                if *depth > clear {
                    *depth = next_down(*depth);
                } else if *depth < clear {
                    *depth = next_up(*depth);
                }
            }
        });
    }

    /// The number of pixels whose depth is not `clear`: those some
    /// fragment wrote since the plane was cleared to it (with a test that
    /// never writes `clear` itself).
    pub fn count_depth_other_than(&self, clear: f32) -> u64 {
        self.depth
            .par_chunks(CLEAR_CHUNK)
            .map(|chunk| chunk.iter().filter(|&&d| d != clear).count() as u64)
            .sum()
    }

    /// Mutable views of the depth plane's tiles, in tile-major order, as
    /// `(index, (x0, y0, x1, y1), depths)`, for depth-only draws.
    pub(crate) fn depth_tiles_mut(
        &mut self,
    ) -> impl IndexedParallelIterator<Item = (usize, (u32, u32, u32, u32), &mut [f32])> {
        let (width, height, tiles_x) = (self.width, self.height, self.tiles_x);
        self.depth
            .par_chunks_exact_mut(TILE_AREA)
            .enumerate()
            .map(move |(index, depth)| {
                let x0 = (index as u32 % tiles_x) * TILE_SIZE;
                let y0 = (index as u32 / tiles_x) * TILE_SIZE;
                let rect = (
                    x0,
                    y0,
                    (x0 + TILE_SIZE).min(width),
                    (y0 + TILE_SIZE).min(height),
                );
                (index, rect, depth)
            })
    }

    /// Mutable views of all tiles, in tile-major order, for the raster stage.
    pub(crate) fn tiles_mut(&mut self) -> impl IndexedParallelIterator<Item = TileMut<'_>> {
        let (width, height, tiles_x) = (self.width, self.height, self.tiles_x);
        self.color
            .par_chunks_exact_mut(TILE_AREA)
            .zip(self.depth.par_chunks_exact_mut(TILE_AREA))
            .enumerate()
            .map(move |(index, (color, depth))| {
                let x0 = (index as u32 % tiles_x) * TILE_SIZE;
                let y0 = (index as u32 / tiles_x) * TILE_SIZE;
                TileMut {
                    index,
                    x0,
                    y0,
                    x1: (x0 + TILE_SIZE).min(width),
                    y1: (y0 + TILE_SIZE).min(height),
                    color,
                    depth,
                }
            })
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let tile = (y / TILE_SIZE) * self.tiles_x + x / TILE_SIZE;
        let local = (y % TILE_SIZE) * TILE_SIZE + x % TILE_SIZE;
        Some(tile as usize * TILE_AREA + local as usize)
    }

    /// Writes one value per pixel into `out` (`width · height` of them,
    /// row-major, top row first) from the colours: `convert(colours,
    /// out)` gets a part of a row that lies in one tile and the matching
    /// part of `out`. Bands of [`TILE_SIZE`] rows run in parallel on the
    /// current rayon pool; which thread converts which part does not
    /// change the result. False (and nothing written) when `out` has the
    /// wrong length.
    pub fn convert_colors_into<T: Send>(
        &self,
        out: &mut [T],
        convert: impl Fn(&[Vec4], &mut [T]) + Sync,
    ) -> bool {
        let (width, height) = (self.width as usize, self.height as usize);
        if out.len() != width * height {
            return false;
        }
        let tile = TILE_SIZE as usize;
        let band_tiles = self.tiles_x as usize * TILE_AREA;
        out.par_chunks_mut(tile * width)
            .zip(self.color.par_chunks(band_tiles))
            .enumerate()
            .for_each(|(ty, (out_band, color_band))| {
                let rows = (height - ty * tile).min(tile);
                for (tx, tile_colors) in color_band.chunks_exact(TILE_AREA).enumerate() {
                    let x0 = tx * tile;
                    let columns = (width - x0).min(tile);
                    for r in 0..rows {
                        convert(
                            &tile_colors[r * tile..r * tile + columns],
                            &mut out_band[r * width + x0..r * width + x0 + columns],
                        );
                    }
                }
            });
        true
    }

    fn read_row<T: Copy>(&self, plane: &[T], y: u32, out: &mut [T]) -> bool {
        if y >= self.height || out.len() != self.width as usize {
            return false;
        }
        let tile_row = (y / TILE_SIZE) * self.tiles_x;
        let local_row = ((y % TILE_SIZE) * TILE_SIZE) as usize;
        for (tile_col, chunk) in out.chunks_mut(TILE_SIZE as usize).enumerate() {
            let start = (tile_row as usize + tile_col) * TILE_AREA + local_row;
            chunk.copy_from_slice(&plane[start..start + chunk.len()]);
        }
        true
    }

    fn plane_rows<T: Copy + Default>(&self, plane: &[T]) -> Vec<T> {
        let width = self.width as usize;
        let mut rows = vec![T::default(); width * self.height as usize];
        for (y, row) in rows.chunks_exact_mut(width).enumerate() {
            self.read_row(plane, y as u32, row);
        }
        rows
    }
}

/// Pixels per task of a parallel clear: 16 tiles (a 1280×720 frame is
/// 15 tasks), large enough to amortise a task.
const CLEAR_CHUNK: usize = 16 * TILE_AREA;

/// One tile's pixels, borrowed mutably for rasterization.
pub(crate) struct TileMut<'a> {
    /// Index of the tile in tile-major order.
    pub index: usize,
    /// First pixel column of the tile.
    pub x0: u32,
    /// First pixel row of the tile.
    pub y0: u32,
    /// One past the last pixel column inside the image.
    pub x1: u32,
    /// One past the last pixel row inside the image.
    pub y1: u32,
    /// Colour, row-major inside the tile, row stride [`TILE_SIZE`].
    pub color: &'a mut [Vec4],
    /// Depth, laid out like `color`.
    pub depth: &'a mut [f32],
}

/// A vector of `len` copies of `value`, or an error instead of an abort when
/// the allocation fails.
fn filled_vec<T: Clone>(len: usize, value: T) -> Result<Vec<T>, FramebufferError> {
    let mut plane = Vec::new();
    plane
        .try_reserve_exact(len)
        .map_err(|_| FramebufferError::OutOfMemory {
            bytes: len.saturating_mul(std::mem::size_of::<T>()),
        })?;
    plane.resize(len, value);
    Ok(plane)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_at_and_past_the_limits() {
        let cases: &[(u32, u32, bool)] = &[
            (1, 1, true),
            (65, 1, true),
            (MAX_FRAMEBUFFER_SIZE, 1, true),
            (1, MAX_FRAMEBUFFER_SIZE, true),
            (0, 1, false),
            (1, 0, false),
            (MAX_FRAMEBUFFER_SIZE + 1, 1, false),
            (1, MAX_FRAMEBUFFER_SIZE + 1, false),
            (u32::MAX, u32::MAX, false),
        ];
        for &(w, h, ok) in cases {
            assert_eq!(Framebuffer::new(w, h).is_ok(), ok, "{w}x{h}");
        }
    }

    #[test]
    fn the_largest_framebuffer_allocates_and_addresses_its_corners() {
        let n = MAX_FRAMEBUFFER_SIZE;
        let fb = Framebuffer::new(n, n).expect("8192x8192 fits in memory here");
        assert_eq!(fb.depth(n - 1, n - 1), Some(0.0));
        assert_eq!(fb.depth(n, 0), None);
    }

    #[test]
    fn rows_read_back_what_was_stored_across_tile_borders() {
        let mut fb = Framebuffer::new(130, 70).unwrap();
        let (w, h) = (fb.width(), fb.height());
        fb.tiles_mut().for_each(|tile| {
            for y in tile.y0..tile.y1 {
                for x in tile.x0..tile.x1 {
                    let local = ((y - tile.y0) * TILE_SIZE + (x - tile.x0)) as usize;
                    tile.depth[local] = (y * w + x) as f32;
                }
            }
        });
        let rows = fb.depth_rows();
        assert_eq!(rows.len(), (w * h) as usize);
        for (i, &d) in rows.iter().enumerate() {
            assert_eq!(d, i as f32);
        }
        assert_eq!(fb.depth(129, 69), Some((69 * w + 129) as f32));
    }
}

/// The largest `f32` below `x` (`x` not NaN, not −∞): `f32::next_down`,
/// which is newer than the crate's minimum Rust version.
fn next_down(x: f32) -> f32 {
    if x == 0.0 {
        -f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() - 1)
    } else {
        f32::from_bits(x.to_bits() + 1)
    }
}

/// The smallest `f32` above `x` (`x` not NaN, not +∞).
fn next_up(x: f32) -> f32 {
    -next_down(-x)
}

#[cfg(test)]
mod next_float_tests {
    use super::{next_down, next_up};

    /// Each is one step away, on the right side, across zero and up to
    /// the largest finite values.
    #[test]
    fn steps_are_one_float_each_way() {
        for x in [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            0.5,
            1e-40,
            -1e-40,
            f32::MAX,
            -f32::MAX,
            3.7e-3,
        ] {
            let (down, up) = (next_down(x), next_up(x));
            assert!(down < x && up > x, "{x}");
            // Nothing lies between.
            assert_eq!(next_up(down), x, "{x}");
            assert_eq!(next_down(up), x, "{x}");
            assert!(!(down < (down + x) / 2.0 && (down + x) / 2.0 < x), "{x}");
        }
        assert_eq!(next_down(f32::INFINITY), f32::MAX);
        assert_eq!(next_up(f32::NEG_INFINITY), -f32::MAX);
        assert_eq!(next_down(f32::from_bits(1)), 0.0);
    }
}
