//! The framebuffer: linear colour and depth, stored tile by tile.
//!
//! Pixels are kept in tile-major order: the image is cut into
//! [`TILE_SIZE`]×[`TILE_SIZE`] tiles, each tile's pixels are contiguous
//! (row-major inside the tile), and tiles follow each other row-major. This is
//! what makes tile-parallel rasterization safe without `unsafe`: each tile is
//! a disjoint `&mut` chunk, handed to one worker. Edge tiles are padded to a
//! full tile; the padding is never read back.
//!
//! A clear is deferred, per tile and plane: it records the value, and the
//! tile's pixels are written with it when a draw first reaches the tile,
//! by the worker that draws it, just before it draws (the pixels are in its
//! cache then). Every read sees the cleared value. So a tile no draw
//! reaches — the sky behind a scene — is never written, and the window's
//! encode reads no memory for it.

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
    /// Per tile, the value every pixel of its colour plane holds since
    /// the last clear when no draw has reached it since (its stored
    /// pixels are stale then).
    color_cleared: Vec<Option<Vec4>>,
    /// The same for the depth plane.
    depth_cleared: Vec<Option<f32>>,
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
        let tiles = tiles_x as usize * tiles_y as usize;
        Ok(Self {
            width,
            height,
            tiles_x,
            tiles_y,
            color,
            depth,
            color_cleared: filled_vec(tiles, None)?,
            depth_cleared: filled_vec(tiles, None)?,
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

    /// Sets every pixel's colour: deferred, per tile, to the first draw
    /// that reaches the tile (see the module's documentation), so it costs
    /// one flag per tile.
    pub fn clear_color(&mut self, color: Vec4) {
        self.color_cleared.fill(Some(color));
    }

    /// Sets every pixel's depth, like [`Self::clear_color`].
    pub fn clear_depth(&mut self, depth: f32) {
        self.depth_cleared.fill(Some(depth));
    }

    /// The colour of pixel (`x`, `y`), or `None` outside the image.
    pub fn color(&self, x: u32, y: u32) -> Option<Vec4> {
        self.index(x, y)
            .map(|i| self.color_cleared[i / TILE_AREA].unwrap_or(self.color[i]))
    }

    /// The depth of pixel (`x`, `y`), or `None` outside the image.
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        self.index(x, y)
            .map(|i| self.depth_cleared[i / TILE_AREA].unwrap_or(self.depth[i]))
    }

    /// Copies row `y`'s colours into `out` (left to right; `out.len()` must
    /// be the width). Returns `false` and copies nothing when `y` is outside
    /// the image or `out` has the wrong length.
    pub fn read_color_row(&self, y: u32, out: &mut [Vec4]) -> bool {
        self.read_row(&self.color, &self.color_cleared, y, out)
    }

    /// Copies row `y`'s depths into `out`, like [`Self::read_color_row`].
    pub fn read_depth_row(&self, y: u32, out: &mut [f32]) -> bool {
        self.read_row(&self.depth, &self.depth_cleared, y, out)
    }

    /// The colour plane in row-major order (width × height values).
    pub fn color_rows(&self) -> Vec<Vec4> {
        self.plane_rows(&self.color, &self.color_cleared)
    }

    /// The depth plane in row-major order (width × height values).
    pub fn depth_rows(&self) -> Vec<f32> {
        self.plane_rows(&self.depth, &self.depth_cleared)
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
        let step = |depth: &mut f32| {
            if *depth > clear {
                *depth = next_down(*depth);
            } else if *depth < clear {
                *depth = next_up(*depth);
            }
        };
        self.depth
            .par_chunks_mut(TILE_AREA)
            .zip(self.depth_cleared.par_iter_mut())
            .for_each(|(tile, cleared)| match cleared {
                // A tile still at its cleared value steps that value.
                Some(value) => step(value),
                None => tile.iter_mut().for_each(step),
            });
    }

    /// The number of pixels whose depth is not `clear`: those some
    /// fragment wrote since the plane was cleared to it (with a test that
    /// never writes `clear` itself).
    pub fn count_depth_other_than(&self, clear: f32) -> u64 {
        self.depth
            .par_chunks(TILE_AREA)
            .zip(self.depth_cleared.par_iter())
            .map(|(tile, cleared)| match cleared {
                Some(value) => u64::from(*value != clear) * TILE_AREA as u64,
                None => tile.iter().filter(|&&d| d != clear).count() as u64,
            })
            .sum()
    }

    /// Mutable views of the depth plane's tiles that `wanted` (called
    /// with a tile's index) picks, in tile-major order, as `(index, (x0,
    /// y0, x1, y1), depths)`, for depth-only draws: a deferred clear of
    /// each is carried out first.
    pub(crate) fn depth_tiles_where(
        &mut self,
        wanted: impl Fn(usize) -> bool + Sync + Send,
    ) -> impl ParallelIterator<Item = (usize, (u32, u32, u32, u32), &mut [f32])> {
        let (width, height, tiles_x) = (self.width, self.height, self.tiles_x);
        self.depth
            .par_chunks_exact_mut(TILE_AREA)
            .zip(self.depth_cleared.par_iter_mut())
            .enumerate()
            .filter(move |(index, _)| wanted(*index))
            .map(move |(index, (depth, cleared))| {
                if let Some(value) = cleared.take() {
                    depth.fill(value);
                }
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

    /// Mutable views of the tiles that `wanted` (called with a tile's
    /// index) picks, in tile-major order, for the raster stage: a
    /// deferred clear of each plane of each is carried out first.
    pub(crate) fn tiles_where(
        &mut self,
        wanted: impl Fn(usize) -> bool + Sync + Send,
    ) -> impl ParallelIterator<Item = TileMut<'_>> {
        let (width, height, tiles_x) = (self.width, self.height, self.tiles_x);
        self.color
            .par_chunks_exact_mut(TILE_AREA)
            .zip(self.depth.par_chunks_exact_mut(TILE_AREA))
            .zip(
                self.color_cleared
                    .par_iter_mut()
                    .zip(self.depth_cleared.par_iter_mut()),
            )
            .enumerate()
            .filter(move |(index, _)| wanted(*index))
            .map(
                move |(index, ((color, depth), (color_cleared, depth_cleared)))| {
                    if let Some(value) = color_cleared.take() {
                        color.fill(value);
                    }
                    if let Some(value) = depth_cleared.take() {
                        depth.fill(value);
                    }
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
                },
            )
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
        let tiles_x = self.tiles_x as usize;
        let band_tiles = tiles_x * TILE_AREA;
        out.par_chunks_mut(tile * width)
            .zip(self.color.par_chunks(band_tiles))
            .zip(self.color_cleared.par_chunks(tiles_x))
            .enumerate()
            .for_each(|(ty, ((out_band, color_band), cleared_band))| {
                let rows = (height - ty * tile).min(tile);
                for (tx, tile_colors) in color_band.chunks_exact(TILE_AREA).enumerate() {
                    let x0 = tx * tile;
                    let columns = (width - x0).min(tile);
                    // A tile still at its cleared value: that value, from
                    // a row of it rather than the stale pixels.
                    let cleared_row = cleared_band
                        .get(tx)
                        .copied()
                        .flatten()
                        .map(|value| [value; TILE_SIZE as usize]);
                    for r in 0..rows {
                        let colors = match &cleared_row {
                            Some(row) => &row[..columns],
                            None => &tile_colors[r * tile..r * tile + columns],
                        };
                        convert(
                            colors,
                            &mut out_band[r * width + x0..r * width + x0 + columns],
                        );
                    }
                }
            });
        true
    }

    fn read_row<T: Copy>(&self, plane: &[T], cleared: &[Option<T>], y: u32, out: &mut [T]) -> bool {
        if y >= self.height || out.len() != self.width as usize {
            return false;
        }
        let tile_row = (y / TILE_SIZE) * self.tiles_x;
        let local_row = ((y % TILE_SIZE) * TILE_SIZE) as usize;
        for (tile_col, chunk) in out.chunks_mut(TILE_SIZE as usize).enumerate() {
            let tile = tile_row as usize + tile_col;
            match cleared[tile] {
                Some(value) => chunk.fill(value),
                None => {
                    let start = tile * TILE_AREA + local_row;
                    chunk.copy_from_slice(&plane[start..start + chunk.len()]);
                }
            }
        }
        true
    }

    fn plane_rows<T: Copy + Default>(&self, plane: &[T], cleared: &[Option<T>]) -> Vec<T> {
        let width = self.width as usize;
        let mut rows = vec![T::default(); width * self.height as usize];
        for (y, row) in rows.chunks_exact_mut(width).enumerate() {
            self.read_row(plane, cleared, y as u32, row);
        }
        rows
    }
}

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

    /// A deferred clear reads as done everywhere — in pixels, rows, the
    /// row-major conversion, the depth steps and counts — and is carried
    /// out on a tile's first draw, which then sees the cleared values under
    /// what it writes; a later clear covers drawn tiles again.
    #[test]
    fn deferred_clears_read_as_done_and_land_on_the_first_draw() {
        let mut fb = Framebuffer::new(130, 70).unwrap();
        let (sky, floor) = (Vec4::new(0.1, 0.2, 0.3, 1.0), Vec4::new(0.7, 0.6, 0.5, 1.0));
        fb.clear_color(sky);
        fb.clear_depth(0.25);
        // Draw one pixel of tile 1 (x 64..128, y 0..64): (70, 3).
        let seen: Vec<usize> = fb
            .tiles_where(|index| index == 1)
            .map(|tile| {
                let local = (3 * TILE_SIZE + (70 - tile.x0)) as usize;
                let local_neighbour = local + 1;
                // The tile's other pixels hold the cleared values by now.
                assert_eq!(
                    (tile.color[local_neighbour], tile.depth[local_neighbour]),
                    (sky, 0.25)
                );
                tile.color[local] = floor;
                tile.depth[local] = 0.5;
                tile.index
            })
            .collect();
        assert_eq!(seen, [1]);
        assert_eq!(fb.color(70, 3), Some(floor));
        assert_eq!(fb.color(71, 3), Some(sky));
        assert_eq!(fb.color(0, 0), Some(sky), "an undrawn tile");
        assert_eq!(fb.color(129, 69), Some(sky));
        assert_eq!(fb.depth(70, 3), Some(0.5));
        assert_eq!(fb.depth(3, 66), Some(0.25));
        let rows = fb.color_rows();
        assert_eq!(rows[3 * 130 + 70], floor);
        assert_eq!(rows.iter().filter(|&&c| c == sky).count(), 130 * 70 - 1);
        let mut marks = vec![0u8; 130 * 70];
        fb.convert_colors_into(&mut marks, |colors, out| {
            for (m, c) in out.iter_mut().zip(colors) {
                *m = if *c == floor { 2 } else { u8::from(*c == sky) };
            }
        });
        assert_eq!(marks[3 * 130 + 70], 2);
        assert_eq!(marks.iter().filter(|&&m| m == 1).count(), 130 * 70 - 1);
        // Every stored depth but the one drawn is the clear value (the
        // padding of the edge tiles too, as the planes always held).
        assert_eq!(fb.count_depth_other_than(0.25), 1);
        fb.step_depth_towards(0.0);
        assert_eq!(fb.depth(3, 66), Some(next_down(0.25)));
        assert_eq!(fb.depth(70, 3), Some(next_down(0.5)));
        fb.clear_color(floor);
        assert_eq!(fb.color(71, 3), Some(floor));
        assert_eq!(
            fb.color_rows().iter().filter(|&&c| c == floor).count(),
            130 * 70
        );
    }

    #[test]
    fn rows_read_back_what_was_stored_across_tile_borders() {
        let mut fb = Framebuffer::new(130, 70).unwrap();
        let (w, h) = (fb.width(), fb.height());
        fb.tiles_where(|_| true).for_each(|tile| {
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
