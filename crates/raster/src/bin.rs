//! Binning: which triangles touch which screen tile.
//!
//! Each tile keeps the indices of the triangles that may cover one of its
//! pixel centres, in submission order, so that a tile replays exactly the
//! draw order and the image is the same for any number of threads.

use crate::framebuffer::TILE_SIZE;
use crate::setup::Triangle;

/// Per-tile triangle lists, reused from draw to draw.
#[derive(Debug, Default)]
pub(crate) struct Bins {
    /// At least one list per tile of the grid; lists past `count` are
    /// kept (empty) for a larger grid, since a frame bins into grids of
    /// several sizes (the screen, every shadow map) and dropping them
    /// would reallocate every draw's lists.
    lists: Vec<Vec<u32>>,
    /// Tiles in the current grid.
    count: usize,
    tiles_x: u32,
}

impl Bins {
    /// Empties every list (keeping capacity) for a grid of
    /// `tiles_x`×`tiles_y` tiles.
    pub fn reset(&mut self, tiles_x: u32, tiles_y: u32) {
        let count = (tiles_x * tiles_y) as usize;
        if self.lists.len() < count {
            self.lists.resize_with(count, Vec::new);
        }
        for list in &mut self.lists[..count.max(self.count)] {
            list.clear();
        }
        self.count = count;
        self.tiles_x = tiles_x;
    }

    /// Adds triangle `index` to every tile its bounding box overlaps, except
    /// tiles that one of its edges excludes entirely.
    pub fn insert(&mut self, index: u32, tri: &Triangle) {
        let (px_min, px_max) = (tri.px_min(), tri.px_max());
        let tx0 = px_min[0] / TILE_SIZE;
        let ty0 = px_min[1] / TILE_SIZE;
        let tx1 = px_max[0] / TILE_SIZE;
        let ty1 = px_max[1] / TILE_SIZE;
        let single = tx0 == tx1 && ty0 == ty1;
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                // The tile's pixel rectangle, clipped to the triangle's box.
                let x0 = (tx * TILE_SIZE).max(px_min[0]);
                let y0 = (ty * TILE_SIZE).max(px_min[1]);
                let x1 = (tx * TILE_SIZE + TILE_SIZE - 1).min(px_max[0]);
                let y1 = (ty * TILE_SIZE + TILE_SIZE - 1).min(px_max[1]);
                if single || tri.may_touch(x0, y0, x1, y1) {
                    self.lists[(ty * self.tiles_x + tx) as usize].push(index);
                }
            }
        }
    }

    /// Tiles per row of the current grid.
    pub fn tiles_x(&self) -> u32 {
        self.tiles_x
    }

    /// The lists, in tile-major order.
    pub fn lists(&self) -> &[Vec<u32>] {
        &self.lists[..self.count]
    }
}
