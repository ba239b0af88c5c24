//! A depth-only render target: one `f32` per pixel, no colour plane.
//!
//! Stored tile-major like the [`Framebuffer`](crate::Framebuffer)'s depth
//! plane, so a tile is one contiguous 16 KiB chunk: a triangle's rows in a
//! tile stay within a few pages (row-major storage 2048 texels wide put
//! every row of a tile on another page, and the depth loop waited on the
//! memory). [`DepthTarget::resolve_into`] hands the depths out row-major
//! (or, [`DepthTarget::resolve_rect_into_blocks`], in
//! [`texel_blocks`](crate::texel_blocks)' order), through a conversion,
//! and clears them for the next use in the same pass, so a target that is
//! always resolved never needs a clear of its own.

use rayon::prelude::*;

use crate::framebuffer::{FramebufferError, MAX_FRAMEBUFFER_SIZE, TILE_AREA, TILE_SIZE};
use crate::texel_blocks::{BLOCK_SIDE, BLOCK_TEXELS, block_row_len, blocked_len};

/// How a resolve lays its values out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Order {
    RowMajor,
    /// [`crate::texel_blocks`]' order.
    Blocks,
}

/// `width × height` depths, tile-major.
///
/// Same depth convention as [`Framebuffer`](crate::Framebuffer): the
/// stored value is `z_clip / w_clip`.
/// [`Rasterizer::draw_depth`](crate::Rasterizer::draw_depth) depth-tests
/// and writes it and nothing else.
#[derive(Debug, Clone, Default)]
pub struct DepthTarget {
    width: u32,
    height: u32,
    tiles_x: u32,
    depth: Vec<f32>,
    /// Per tile: whether a draw or [`Self::set_depth`] may have changed it
    /// since the last clear. An untouched tile holds `cleared_to` in every
    /// pixel, so [`Self::resolve_into`] writes it out without converting
    /// it (half the faces of a cube map often see no caster).
    touched: Vec<bool>,
    /// Per tile: whether its memory has been written since it was
    /// allocated. A tile of a zeroed allocation is not: its pages are the
    /// operating system's zero page until written, and a draw that read
    /// them first (the depth test) would then write into a copy-on-write
    /// page — a second fault and a TLB flush on every core, which doubled
    /// the cost of a one-shot shadow pass. The draw writes such a tile's
    /// clear value first, so its pages are faulted in once, for writing.
    resident: Vec<bool>,
    /// The value of every pixel of an untouched tile.
    cleared_to: f32,
}

impl DepthTarget {
    /// A target of `width × height` pixels, every depth `clear`.
    pub fn new(width: u32, height: u32, clear: f32) -> Result<Self, FramebufferError> {
        let mut target = Self::default();
        target.resize(width, height, clear)?;
        Ok(target)
    }

    /// Makes the target `width × height` pixels, keeping its memory when
    /// the size is unchanged (the depths are then kept too); a new size
    /// clears every depth to `clear`.
    pub fn resize(&mut self, width: u32, height: u32, clear: f32) -> Result<(), FramebufferError> {
        if width == 0 || height == 0 {
            return Err(FramebufferError::ZeroSize { width, height });
        }
        if width > MAX_FRAMEBUFFER_SIZE || height > MAX_FRAMEBUFFER_SIZE {
            return Err(FramebufferError::TooLarge { width, height });
        }
        if (width, height) == (self.width, self.height) {
            return Ok(());
        }
        let tiles_x = width.div_ceil(TILE_SIZE);
        let tiles = tiles_x as usize * height.div_ceil(TILE_SIZE) as usize;
        let len = tiles * TILE_AREA;
        let out_of_memory = FramebufferError::OutOfMemory { bytes: len * 4 };
        self.depth = Vec::new();
        if clear.to_bits() == 0 {
            // Zeroed memory from the allocator is the operating system's
            // zero pages, mapped on first touch: a tile no caster reaches
            // (most of a cube map's) never costs a page fault.
            self.depth = bytemuck::allocation::try_zeroed_vec(len).map_err(|()| out_of_memory)?;
        } else {
            self.depth
                .try_reserve_exact(len)
                .map_err(|_| out_of_memory)?;
            self.depth.resize(len, clear);
        }
        self.touched.clear();
        self.touched.resize(tiles, false);
        self.resident.clear();
        self.resident.resize(tiles, clear.to_bits() != 0);
        self.cleared_to = clear;
        (self.width, self.height, self.tiles_x) = (width, height, tiles_x);
        Ok(())
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Sets every depth to `value` (0 is the reversed-Z far plane).
    pub fn clear(&mut self, value: f32) {
        self.depth.fill(value);
        self.touched.fill(false);
        self.resident.fill(true);
        self.cleared_to = value;
    }

    /// The depth of pixel (`x`, `y`), `None` outside the target.
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        (x < self.width && y < self.height).then(|| self.depth[self.index(x, y)])
    }

    /// Sets the depth of pixel (`x`, `y`); false (and nothing written)
    /// outside the target.
    pub fn set_depth(&mut self, x: u32, y: u32, depth: f32) -> bool {
        let inside = x < self.width && y < self.height;
        if inside {
            let index = self.index(x, y);
            let tile = index / TILE_AREA;
            self.make_resident(tile);
            self.depth[index] = depth;
            self.touched[tile] = true;
        }
        inside
    }

    /// The smallest rectangle of whole tiles, `(x0, y0, x1, y1)` in pixels
    /// (ends exclusive, clipped to the target), that holds every tile a
    /// draw or [`Self::set_depth`] may have changed since the last clear;
    /// `None` when no tile was touched. Every pixel outside it holds the
    /// value the target was last cleared to.
    pub fn touched_rect(&self) -> Option<(u32, u32, u32, u32)> {
        let size = (self.width, self.height);
        tile_bounds(self.touched.iter().copied(), self.tiles_x as usize, size)
    }

    /// Writes every depth out row-major into `out` (`width · height`
    /// values) through `convert`, and sets it to `clear` for the next
    /// draw: [`Self::resolve_rect_into`] of the whole target.
    pub fn resolve_into(
        &mut self,
        out: &mut [f32],
        clear: f32,
        untouched: f32,
        convert: impl Fn(u32, u32, &[f32], &mut [f32]) + Sync,
    ) -> Result<(), FramebufferError> {
        let rect = (0, 0, self.width, self.height);
        self.resolve_rect_into(rect, out, clear, untouched, convert)
    }

    /// Writes the depths of `rect` (`(x0, y0, x1, y1)`, ends exclusive,
    /// corners on tile boundaries or the target's edges, as
    /// [`Self::touched_rect`] gives) out row-major into `out` (its `(x1 −
    /// x0) · (y1 − y0)` values) through `convert`, and sets them to `clear`
    /// for the next draw, in one pass, in parallel on the current rayon
    /// pool. `convert(row, first_column, depths, out)` gets one tile's part
    /// of a row: `depths[i]` is pixel (`first_column + i`, `row`) and is
    /// written to `out[i]`. Which thread converts which part does not
    /// change the result.
    ///
    /// A tile no draw reached since the target was last cleared to `clear`
    /// is written as `untouched` without calling `convert` (nor reading
    /// its memory): the caller states what `clear` converts to (a far
    /// plane: +∞ distance), and pays nothing for empty tiles. `rect` must
    /// hold every touched tile (a [`FramebufferError::Region`] otherwise,
    /// with nothing written), so that every tile is cleared afterwards.
    pub fn resolve_rect_into(
        &mut self,
        rect: (u32, u32, u32, u32),
        out: &mut [f32],
        clear: f32,
        untouched: f32,
        convert: impl Fn(u32, u32, &[f32], &mut [f32]) + Sync,
    ) -> Result<(), FramebufferError> {
        self.resolve(rect, out, Order::RowMajor, clear, untouched, convert)
    }

    /// [`Self::resolve_rect_into`], written in
    /// [`texel_blocks`](crate::texel_blocks)' order instead of row-major:
    /// `out` holds [`blocked_len`]`(x1 − x0, y1 − y0)` values, and
    /// texel (`x`, `y`) of the rectangle lands at `blocked_index(x, y, x1
    /// − x0)`; the padding is left as it was.
    pub fn resolve_rect_into_blocks(
        &mut self,
        rect: (u32, u32, u32, u32),
        out: &mut [f32],
        clear: f32,
        untouched: f32,
        convert: impl Fn(u32, u32, &[f32], &mut [f32]) + Sync,
    ) -> Result<(), FramebufferError> {
        self.resolve(rect, out, Order::Blocks, clear, untouched, convert)
    }

    /// The resolve of `rect` into `out` in `order`.
    fn resolve(
        &mut self,
        rect: (u32, u32, u32, u32),
        out: &mut [f32],
        order: Order,
        clear: f32,
        untouched: f32,
        convert: impl Fn(u32, u32, &[f32], &mut [f32]) + Sync,
    ) -> Result<(), FramebufferError> {
        let grid = ResolveGrid::new(rect, (self.width, self.height), order)?;
        let tiles_x = self.tiles_x as usize;
        if (self.touched.iter().enumerate())
            .any(|(index, &touched)| touched && grid.outside(index, tiles_x))
        {
            return Err(grid.region_error());
        }
        grid.check_len(out.len())?;
        // Untouched tiles hold `clear` only if that is what they were
        // cleared to.
        let skip_untouched = self.cleared_to.to_bits() == clear.to_bits();
        if !skip_untouched {
            // A new clear value: the (untouched) tiles outside `rect` take
            // it too, so that every untouched tile holds it afterwards.
            for (index, depths) in self.depth.chunks_exact_mut(TILE_AREA).enumerate() {
                if grid.outside(index, tiles_x) {
                    depths.fill(clear);
                }
            }
        }
        if !grid.is_empty() {
            let band_tiles = tiles_x * TILE_AREA;
            out.par_chunks_mut(grid.band_len)
                .zip(self.depth.par_chunks_mut(band_tiles).skip(grid.ty0))
                .zip(self.touched.par_chunks_mut(tiles_x).skip(grid.ty0))
                .enumerate()
                .for_each(|(band, ((out_band, depth_band), touched_band))| {
                    for tx in grid.tx0..grid.tx1 {
                        let depths = &mut depth_band[tx * TILE_AREA..(tx + 1) * TILE_AREA];
                        let drawn = !skip_untouched || touched_band[tx];
                        let tile = grid.tile(band, tx);
                        let depths = drawn.then_some(depths);
                        tile.resolve(depths, Some(clear), out_band, untouched, &convert);
                        touched_band[tx] = false;
                    }
                });
        }
        self.cleared_to = clear;
        Ok(())
    }

    /// Writes tile `tile`'s clear value into its memory if it was never
    /// written ([`Self::resident`]'s reason).
    fn make_resident(&mut self, tile: usize) {
        let start = tile * TILE_AREA;
        let depths = &mut self.depth[start..start + TILE_AREA];
        make_resident(depths, &mut self.resident[tile], self.cleared_to);
    }

    /// Tile-major index of pixel (`x`, `y`).
    fn index(&self, x: u32, y: u32) -> usize {
        let (tx, ty) = (x / TILE_SIZE, y / TILE_SIZE);
        let tile = (ty * self.tiles_x + tx) as usize;
        tile * TILE_AREA + ((y % TILE_SIZE) * TILE_SIZE + x % TILE_SIZE) as usize
    }

    /// The tiles as disjoint mutable chunks, with their pixel rectangles
    /// `(x0, y0, x1, y1)` (ends exclusive, clipped to the image), each
    /// with its [`TileDraw`] to call before drawing into it.
    pub(crate) fn tiles_mut(
        &mut self,
    ) -> impl IndexedParallelIterator<Item = (usize, (u32, u32, u32, u32), TileDraw<'_>)> {
        let (width, height, tiles_x) = (self.width, self.height, self.tiles_x);
        let cleared_to = self.cleared_to;
        self.depth
            .par_chunks_mut(TILE_AREA)
            .zip(self.touched.par_iter_mut())
            .zip(self.resident.par_iter_mut())
            .enumerate()
            .map(move |(index, ((depth, touched), resident))| {
                let (tx, ty) = (index as u32 % tiles_x, index as u32 / tiles_x);
                let (x0, y0) = (tx * TILE_SIZE, ty * TILE_SIZE);
                let rect = (
                    x0,
                    y0,
                    (x0 + TILE_SIZE).min(width),
                    (y0 + TILE_SIZE).min(height),
                );
                let draw = TileDraw {
                    depth,
                    touched,
                    resident,
                    cleared_to,
                };
                (index, rect, draw)
            })
    }
}

/// One tile of a [`DepthTarget`] a draw may take.
pub(crate) struct TileDraw<'t> {
    depth: &'t mut [f32],
    touched: &'t mut bool,
    resident: &'t mut bool,
    cleared_to: f32,
}

impl<'t> TileDraw<'t> {
    /// The tile's depths, for drawing into: it is flagged touched, and
    /// made resident ([`DepthTarget::resident`]'s reason) first.
    pub(crate) fn begin(self) -> &'t mut [f32] {
        make_resident(self.depth, self.resident, self.cleared_to);
        *self.touched = true;
        self.depth
    }
}

/// Writes `cleared_to` into a tile's `depths` unless it is `resident`
/// ([`DepthTarget::resident`]'s reason), which it is afterwards.
fn make_resident(depths: &mut [f32], resident: &mut bool, cleared_to: f32) {
    if !*resident {
        depths.fill(cleared_to);
        *resident = true;
    }
}

/// The smallest rectangle of whole tiles, `(x0, y0, x1, y1)` in pixels
/// (ends exclusive, clipped to a target of `size`), that holds every tile
/// `flags` marks, in tile-major order over a grid `tiles_x` tiles wide;
/// `None` when it marks none.
pub(crate) fn tile_bounds(
    flags: impl Iterator<Item = bool>,
    tiles_x: usize,
    (width, height): (u32, u32),
) -> Option<(u32, u32, u32, u32)> {
    let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0, 0));
    for (index, _) in flags.enumerate().filter(|&(_, flag)| flag) {
        let (tx, ty) = (index % tiles_x, index / tiles_x);
        lo = (lo.0.min(tx), lo.1.min(ty));
        hi = (hi.0.max(tx + 1), hi.1.max(ty + 1));
    }
    (lo.0 != usize::MAX).then(|| {
        let pixels = |tiles: usize, limit: u32| (tiles as u32 * TILE_SIZE).min(limit);
        (
            pixels(lo.0, width),
            pixels(lo.1, height),
            pixels(hi.0, width),
            pixels(hi.1, height),
        )
    })
}

/// A resolve's rectangle, checked, as tiles and bands of tile rows of
/// its output.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ResolveGrid {
    rect: (u32, u32, u32, u32),
    size: (u32, u32),
    order: Order,
    /// The tiles of the rectangle, `tx0..tx1` × `ty0..ty1`.
    pub tx0: usize,
    pub ty0: usize,
    pub tx1: usize,
    pub ty1: usize,
    /// The output's values per band of tile rows.
    pub band_len: usize,
}

impl ResolveGrid {
    /// The grid of `rect` (`(x0, y0, x1, y1)`, ends exclusive, corners on
    /// tile boundaries or the target's edges) in a target of `size`,
    /// written in `order`: a [`FramebufferError::Region`] for a rectangle
    /// off the grid or the target.
    pub fn new(
        rect: (u32, u32, u32, u32),
        (width, height): (u32, u32),
        order: Order,
    ) -> Result<Self, FramebufferError> {
        let (x0, y0, x1, y1) = rect;
        let tile = TILE_SIZE;
        let aligned = |v: u32, limit: u32| v == limit || v % tile == 0;
        let within = x0 <= x1 && y0 <= y1 && x1 <= width && y1 <= height;
        let on_grid = [(x0, width), (y0, height), (x1, width), (y1, height)]
            .into_iter()
            .all(|(v, limit)| aligned(v, limit));
        if !(within && on_grid) {
            return Err(FramebufferError::Region {
                rect,
                width,
                height,
            });
        }
        // An empty rectangle holds no tile, even at the target's edge.
        let empty = x0 == x1 || y0 == y1;
        let (tx0, ty0) = ((x0 / tile) as usize, (y0 / tile) as usize);
        let (tx1, ty1) = if empty {
            (tx0, ty0)
        } else {
            (x1.div_ceil(tile) as usize, y1.div_ceil(tile) as usize)
        };
        let columns = (x1 - x0) as usize;
        // A band of tile rows is a whole number of block rows (the tile
        // side is a multiple of the block side), so the bands are disjoint
        // chunks in either order.
        const _: () = assert!(TILE_SIZE % BLOCK_SIDE == 0);
        let band_len = match order {
            Order::RowMajor => TILE_SIZE as usize * columns,
            Order::Blocks => (TILE_SIZE / BLOCK_SIDE) as usize * block_row_len(x1 - x0),
        };
        Ok(Self {
            rect,
            size: (width, height),
            order,
            tx0,
            ty0,
            tx1,
            ty1,
            band_len,
        })
    }

    /// A [`FramebufferError::StorageLength`] unless an output of
    /// `out_len` values is the rectangle's.
    pub fn check_len(&self, out_len: usize) -> Result<(), FramebufferError> {
        let (x0, y0, x1, y1) = self.rect;
        let expected = match self.order {
            Order::RowMajor => (x1 - x0) as usize * (y1 - y0) as usize,
            Order::Blocks => blocked_len(x1 - x0, y1 - y0),
        };
        match out_len == expected {
            true => Ok(()),
            false => Err(FramebufferError::StorageLength {
                expected,
                actual: out_len,
            }),
        }
    }

    /// Whether the rectangle holds no tile.
    pub fn is_empty(&self) -> bool {
        self.tx0 == self.tx1 || self.ty0 == self.ty1
    }

    /// Whether tile `index` of a grid `tiles_x` tiles wide lies outside
    /// the rectangle.
    pub fn outside(&self, index: usize, tiles_x: usize) -> bool {
        let (tx, ty) = (index % tiles_x, index / tiles_x);
        !((self.tx0..self.tx1).contains(&tx) && (self.ty0..self.ty1).contains(&ty))
    }

    /// The error of a rectangle that leaves a drawn tile out.
    pub fn region_error(&self) -> FramebufferError {
        FramebufferError::Region {
            rect: self.rect,
            width: self.size.0,
            height: self.size.1,
        }
    }

    /// Tile `tx` of band `band` (the band's tile row, from `ty0`).
    pub fn tile(&self, band: usize, tx: usize) -> ResolveTile {
        let tile = TILE_SIZE as usize;
        let (x0, _, x1, y1) = self.rect;
        let ty = self.ty0 + band;
        let first = tx * tile;
        ResolveTile {
            row0: ty * tile,
            first,
            at: first - x0 as usize,
            rows: (y1 as usize - ty * tile).min(tile),
            columns: (x1 as usize - first).min(tile),
            width: x1 - x0,
            order: self.order,
        }
    }
}

/// Where one tile of a resolve lands in its band of the output.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ResolveTile {
    /// The tile's first row and column in the target.
    row0: usize,
    first: usize,
    /// Its first column within the rectangle.
    at: usize,
    /// Its rows and columns within the rectangle.
    rows: usize,
    columns: usize,
    /// The rectangle's width.
    width: u32,
    order: Order,
}

impl ResolveTile {
    /// Writes the tile's part of `out_band`: through `convert` from its
    /// tile-major `depths` (each row set to `refill` afterwards, when
    /// given), or `untouched` everywhere where `depths` is `None`.
    #[inline(always)]
    pub fn resolve(
        &self,
        mut depths: Option<&mut [f32]>,
        refill: Option<f32>,
        out_band: &mut [f32],
        untouched: f32,
        convert: &impl Fn(u32, u32, &[f32], &mut [f32]),
    ) {
        let (tile, width) = (TILE_SIZE as usize, self.width as usize);
        let (at, columns) = (self.at, self.columns);
        let mut part = [0.0f32; TILE_SIZE as usize];
        for r in 0..self.rows {
            let out_row = match self.order {
                Order::RowMajor => &mut out_band[r * width + at..r * width + at + columns],
                Order::Blocks => &mut part[..columns],
            };
            match depths.as_deref_mut() {
                None => out_row.fill(untouched),
                Some(depths) => {
                    let row = &mut depths[r * tile..r * tile + columns];
                    convert((self.row0 + r) as u32, self.first as u32, row, out_row);
                    if let Some(refill) = refill {
                        row.fill(refill);
                    }
                }
            }
            if self.order == Order::Blocks {
                scatter_row(&part[..columns], r, at, self.width, out_band);
            }
        }
    }
}

/// Writes `values`, texels `at..at + values.len()` of row `row` of a band
/// of tile rows, into the band's blocks (`width` texels wide). `at` is a
/// tile's first column, so the values fall into whole runs of a block
/// row but for a last partial block.
#[inline(always)]
fn scatter_row(values: &[f32], row: usize, at: usize, width: u32, band: &mut [f32]) {
    let side = BLOCK_SIDE as usize;
    let base = (row / side) * block_row_len(width) + (row % side) * side;
    let whole = values.chunks_exact(side);
    let rest = whole.remainder();
    let block = |k: usize| base + (at / side + k) * BLOCK_TEXELS;
    let runs = whole.len();
    for (k, run) in whole.enumerate() {
        // A run of a constant length is a move, not a call to `memcpy`.
        let start = block(k);
        band[start..start + BLOCK_SIDE as usize].copy_from_slice(run);
    }
    if !rest.is_empty() {
        let start = block(runs);
        for (out, &value) in band[start..start + rest.len()].iter_mut().zip(rest) {
            *out = value;
        }
    }
}
