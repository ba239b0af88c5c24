//! A depth-only draw resolved tile by tile, never stored whole.
//!
//! A shadow map's face is drawn once and read once: its depths only pass
//! through on their way to the distances the lookups compare against. So
//! each tile of the draw is drawn into a buffer of its own (16 KiB, in the
//! core's first-level cache), converted out at once, and the buffer is
//! reused for the next tile. A full-size depth target (16 MiB at 2048²)
//! was read and written three times per face — cleared, depth-tested,
//! converted — from main memory, and its first use in a process faulted
//! every page in: a third of a one-shot shadow pass. The depths and the
//! fragments that pass are those of drawing into a
//! [`DepthTarget`](crate::DepthTarget) cleared to the same value: the
//! same triangles, in the same order, through the same tile raster.

use rayon::prelude::*;

use crate::assembly::Chunked;
use crate::depth::DepthCompare;
use crate::depth_target::{ResolveGrid, tile_bounds};
use crate::framebuffer::{TILE_AREA, TILE_SIZE};
use crate::scanline::{TileCounts, raster_depth_tile};
use crate::setup::Triangle;

/// The binned triangles of a depth-only draw of a `size` target: a list
/// per tile of a grid `tiles_x` tiles wide, indexing `triangles`.
#[derive(Clone, Copy)]
pub(crate) struct DepthBins<'a> {
    pub lists: &'a [Vec<u32>],
    pub tiles_x: usize,
    pub size: (u32, u32),
    pub triangles: Chunked<'a, Triangle>,
}

impl DepthBins<'_> {
    /// The rectangle of whole tiles that holds every tile with a triangle
    /// ([`tile_bounds`]).
    pub fn rect(&self) -> Option<(u32, u32, u32, u32)> {
        let flags = self.lists.iter().map(|list| !list.is_empty());
        tile_bounds(flags, self.tiles_x, self.size)
    }

    /// The draw, tile by tile, into a buffer cleared to `clear`, written
    /// into `out` as `grid` lays it out: through `convert` for a tile some
    /// triangle reached, `untouched` for the others. Bands of tile rows
    /// run in parallel; each tile replays its list in order, so the result
    /// is the same for any thread count.
    pub fn resolve<D: DepthCompare>(
        &self,
        grid: &ResolveGrid,
        out: &mut [f32],
        clear: f32,
        untouched: f32,
        convert: &(impl Fn(u32, u32, &[f32], &mut [f32]) + Sync),
    ) -> TileCounts {
        if grid.is_empty() {
            return TileCounts::default();
        }
        let (width, height) = self.size;
        out.par_chunks_mut(grid.band_len)
            .enumerate()
            .map(|(band, out_band)| {
                let mut depths = [0.0f32; TILE_AREA];
                let mut counts = TileCounts::default();
                let ty = grid.ty0 + band;
                for tx in grid.tx0..grid.tx1 {
                    let list = &self.lists[ty * self.tiles_x + tx];
                    let tile = grid.tile(band, tx);
                    if list.is_empty() {
                        tile.resolve(None, None, out_band, untouched, convert);
                        continue;
                    }
                    depths.fill(clear);
                    let (x0, y0) = (tx as u32 * TILE_SIZE, ty as u32 * TILE_SIZE);
                    let rect = (
                        x0,
                        y0,
                        (x0 + TILE_SIZE).min(width),
                        (y0 + TILE_SIZE).min(height),
                    );
                    counts =
                        counts + raster_depth_tile::<D>(&mut depths, rect, list, self.triangles);
                    tile.resolve(Some(&mut depths), None, out_band, untouched, convert);
                }
                counts
            })
            .reduce(TileCounts::default, |a, b| a + b)
    }
}
