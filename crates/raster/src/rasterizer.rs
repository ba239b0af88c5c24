//! The draw call: clip → divide → viewport → setup → bin → tiles in parallel.

use std::any::Any;
use std::sync::Arc;

use rayon::prelude::*;

use crate::assembly::{Chunked, Corner, MAX_DRAW_TRIANGLES, SETUP_CHUNK, SetupContext};
use crate::bin::Bins;
use crate::clip::ClipVertex;
use crate::depth::{Always, DepthCompare, Greater, GreaterEqual, Less, LessEqual};
use crate::depth_bins::DepthBins;
use crate::depth_target::{DepthTarget, Order, ResolveGrid};
use crate::error::{DrawError, ThreadPoolError};
use crate::framebuffer::{Framebuffer, FramebufferError, MAX_FRAMEBUFFER_SIZE, TILE_SIZE};
use crate::scanline::{DrawInputs, TileCounts, raster_depth_tile, raster_tile};
use crate::setup::Triangle;
use crate::shader::FragmentShader;
use crate::state::{DepthTest, DrawState, Interpolation};
use crate::stats::DrawStats;

/// Draws triangles into a [`Framebuffer`], tile-parallel.
///
/// Holds the working memory of a draw (set-up triangles, per-tile bins) so
/// that steady-state drawing allocates nothing, and optionally its own
/// thread pool. Output is bit-identical for any thread count: tiles are
/// disjoint and each replays its triangles in submission order.
#[derive(Default)]
pub struct Rasterizer {
    pool: Option<Arc<rayon::ThreadPool>>,
    scratch: Scratch,
}

/// The working memory of draw calls, kept between them.
#[derive(Default)]
struct Scratch {
    /// The set-up triangles of the draw, per setup chunk: the first
    /// `chunk_count` vectors (the others keep their memory for larger
    /// draws).
    chunks: Vec<Vec<Triangle>>,
    chunk_count: usize,
    /// One `AttrStore<N>` per `N` drawn with so far: a frame draws with
    /// several (Phong, Gouraud, depth only), and each keeps its memory.
    attr_stores: Vec<Box<dyn Any + Send>>,
    bins: Bins,
    /// The draw's vertices as triangle corners see them
    /// ([`SetupContext::corner`]), kept between draws.
    corners: Vec<Corner>,
}

impl std::fmt::Debug for Rasterizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rasterizer")
            .field("threads", &self.threads())
            .finish_non_exhaustive()
    }
}

impl Rasterizer {
    /// A rasterizer that runs on its own pool of `threads` threads (0 picks
    /// one per core).
    pub fn with_threads(threads: usize) -> Result<Self, ThreadPoolError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("umbra-raster-{i}"))
            .build()
            .map_err(ThreadPoolError)?;
        Ok(Self {
            pool: Some(Arc::new(pool)),
            ..Self::default()
        })
    }

    /// How many threads draw calls run on.
    pub fn threads(&self) -> usize {
        match &self.pool {
            Some(pool) => pool.current_num_threads(),
            None => rayon::current_num_threads(),
        }
    }

    /// Runs `work` on the rasterizer's threads: its own pool when it has
    /// one, else rayon's global pool. Work that goes with the draws (a
    /// shadow map's conversion pass, say) then uses as many threads as
    /// they do.
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(work),
            None => work(),
        }
    }

    /// A handle on the rasterizer's threads, to run more than one draw on
    /// them at once ([`Workers::install`]).
    pub fn workers(&self) -> Workers {
        Workers(self.pool.clone())
    }

    /// Draws `triangles` (indices into `vertices`) with `state`, calling
    /// `shader` for every fragment that passes the depth test.
    pub fn draw<const N: usize, S: FragmentShader<N>>(
        &mut self,
        framebuffer: &mut Framebuffer,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        shader: &S,
    ) -> Result<DrawStats, DrawError> {
        validate_indices(vertices.len(), triangles)?;
        let scratch = &mut self.scratch;
        let mut store = scratch.take_attr_store::<N>();
        let stats = match &self.pool {
            Some(pool) => pool.install(|| {
                scratch.draw(framebuffer, vertices, triangles, state, shader, &mut store)
            }),
            None => scratch.draw(framebuffer, vertices, triangles, state, shader, &mut store),
        };
        scratch.attr_stores.push(store);
        Ok(stats)
    }

    /// Draws `triangles` (indices into `vertices`) into the depth plane of
    /// `framebuffer` only, as [`Self::draw_depth`] draws into a depth-only
    /// target (colours are left alone): the depth pre-pass of a frame. The
    /// fragments that pass, and the depths they write, are those of
    /// [`Self::draw`] with the same vertex positions, triangles and state;
    /// [`Framebuffer::step_depth_towards`] then readies the depth plane
    /// for the full draws.
    pub fn draw_depth_only(
        &mut self,
        framebuffer: &mut Framebuffer,
        vertices: &[ClipVertex<0>],
        triangles: &[[u32; 3]],
        state: &DrawState,
    ) -> Result<DrawStats, DrawError> {
        validate_indices(vertices.len(), triangles)?;
        Ok(self.run_depth_only(|scratch, store| {
            scratch.draw_depth_into(framebuffer, vertices, triangles, state, store)
        }))
    }

    /// Draws `triangles` (indices into `vertices`) into a depth-only
    /// `target` with `state`: clipping, setup, culling and the depth test
    /// as [`Self::draw`] does them — the same fragments pass — but no
    /// attributes, no shader and no colour. Every fragment that passes
    /// writes its depth (`state.depth_write` is implied);
    /// `state.interpolation` is irrelevant.
    ///
    /// Rows of tiles run in parallel; each tile replays its triangles in
    /// submission order, so the result is the same for any thread count.
    pub fn draw_depth(
        &mut self,
        target: &mut DepthTarget,
        vertices: &[ClipVertex<0>],
        triangles: &[[u32; 3]],
        state: &DrawState,
    ) -> Result<DrawStats, DrawError> {
        validate_indices(vertices.len(), triangles)?;
        Ok(self.run_depth_only(|scratch, store| {
            scratch.draw_depth(target, vertices, triangles, state, store)
        }))
    }

    /// Sets up and bins a depth-only draw of a `width × height` target
    /// that is never stored whole, as [`Self::draw_depth`] would draw it
    /// (the same fragments pass, the same depths are kept):
    /// [`BinnedDepth::resolve_into_blocks`] then draws it tile by tile,
    /// each tile in a buffer of its own, and converts it out at once. A
    /// target read once after one draw — a shadow map's face — so costs
    /// no memory of its own and stays in the cache.
    pub fn bin_depth(
        &mut self,
        (width, height): (u32, u32),
        vertices: &[ClipVertex<0>],
        triangles: &[[u32; 3]],
        state: &DrawState,
    ) -> Result<BinnedDepth<'_>, DrawError> {
        validate_indices(vertices.len(), triangles)?;
        let size_error = if width == 0 || height == 0 {
            Some(FramebufferError::ZeroSize { width, height })
        } else if width > MAX_FRAMEBUFFER_SIZE || height > MAX_FRAMEBUFFER_SIZE {
            Some(FramebufferError::TooLarge { width, height })
        } else {
            None
        };
        let stats = match size_error {
            Some(_) => {
                self.scratch.bins.reset(0, 0);
                self.scratch.chunk_count = 0;
                DrawStats::default()
            }
            None => self.run_depth_only(|scratch, store| {
                scratch.set_up_binned((width, height), vertices, triangles, state, store)
            }),
        };
        Ok(BinnedDepth {
            rasterizer: self,
            size: (width, height),
            test: state.depth_test,
            stats,
            size_error,
        })
    }

    /// Runs a depth-only draw on the rasterizer's threads with the
    /// attribute store of no attributes.
    fn run_depth_only(
        &mut self,
        draw: impl FnOnce(&mut Scratch, &mut AttrStore<0>) -> DrawStats + Send,
    ) -> DrawStats {
        let scratch = &mut self.scratch;
        let mut store = scratch.take_attr_store::<0>();
        let stats = match &self.pool {
            Some(pool) => pool.install(|| draw(scratch, &mut store)),
            None => draw(scratch, &mut store),
        };
        scratch.attr_stores.push(store);
        stats
    }
}

/// A depth-only draw set up and binned by [`Rasterizer::bin_depth`],
/// waiting to be drawn and resolved.
#[derive(Debug)]
pub struct BinnedDepth<'r> {
    rasterizer: &'r mut Rasterizer,
    size: (u32, u32),
    test: DepthTest,
    stats: DrawStats,
    /// The target's size was not one a target can have.
    size_error: Option<FramebufferError>,
}

impl BinnedDepth<'_> {
    /// Runs `work` on the rasterizer's threads ([`Rasterizer::install`]).
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        self.rasterizer.install(work)
    }

    /// The smallest rectangle of whole tiles, `(x0, y0, x1, y1)` in pixels
    /// (ends exclusive, clipped to the target), that holds every tile some
    /// triangle may reach; `None` when none does — as
    /// [`DepthTarget::touched_rect`] after the same draw.
    pub fn rect(&self) -> Option<(u32, u32, u32, u32)> {
        self.bins().rect()
    }

    /// The draw's bins.
    fn bins(&self) -> DepthBins<'_> {
        let scratch = &self.rasterizer.scratch;
        DepthBins {
            lists: scratch.bins.lists(),
            tiles_x: scratch.bins.tiles_x() as usize,
            size: self.size,
            triangles: scratch.triangles(),
        }
    }

    /// Draws the binned triangles tile by tile, each tile's depths
    /// starting at `clear`, and writes `rect` of the result into `out` as
    /// [`DepthTarget::resolve_rect_into_blocks`] writes it after the same
    /// draw into a target cleared to `clear`: through `convert` for a tile
    /// some triangle reached, `untouched` for the others. `rect` must hold
    /// [`Self::rect`] (a [`FramebufferError::Region`] otherwise, with
    /// nothing written). Returns the draw's counts, as
    /// [`Rasterizer::draw_depth`] would.
    pub fn resolve_into_blocks(
        self,
        rect: (u32, u32, u32, u32),
        out: &mut [f32],
        clear: f32,
        untouched: f32,
        convert: impl Fn(u32, u32, &[f32], &mut [f32]) + Sync,
    ) -> Result<DrawStats, FramebufferError> {
        if let Some(error) = self.size_error {
            return Err(error);
        }
        let grid = ResolveGrid::new(rect, self.size, Order::Blocks)?;
        let bins = self.bins();
        let drawn = bins.lists.iter().map(|list| !list.is_empty());
        if (drawn.enumerate()).any(|(index, drawn)| drawn && grid.outside(index, bins.tiles_x)) {
            return Err(grid.region_error());
        }
        grid.check_len(out.len())?;
        let (grid, convert) = (&grid, &convert);
        let counts = self.rasterizer.install(|| match self.test {
            DepthTest::Off => bins.resolve::<Always>(grid, out, clear, untouched, convert),
            DepthTest::Less => bins.resolve::<Less>(grid, out, clear, untouched, convert),
            DepthTest::LessEqual => bins.resolve::<LessEqual>(grid, out, clear, untouched, convert),
            DepthTest::Greater => bins.resolve::<Greater>(grid, out, clear, untouched, convert),
            DepthTest::GreaterEqual => {
                bins.resolve::<GreaterEqual>(grid, out, clear, untouched, convert)
            }
        });
        let mut stats = self.stats;
        stats.fragments_covered = counts.covered;
        stats.fragments_shaded = counts.shaded;
        Ok(stats)
    }
}

/// The threads of a [`Rasterizer`]: its own pool, or rayon's global one.
#[derive(Debug, Clone, Default)]
pub struct Workers(Option<Arc<rayon::ThreadPool>>);

impl Workers {
    /// Runs `work` on these threads. A frame's draws and passes called
    /// inside it run on the calling worker at once instead of each being
    /// handed to the pool from outside, which costs a wake-up and, now
    /// and then, a block of the pool's job queue: a whole frame run
    /// inside one `install` allocates nothing in the steady state.
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        match &self.0 {
            Some(pool) => pool.install(work),
            None => work(),
        }
    }
}

impl Scratch {
    /// The binned triangles into the depth tiles `tiles`, in parallel,
    /// with comparison `test`.
    fn raster_depth_tiles<'t>(
        &self,
        test: DepthTest,
        tiles: impl ParallelIterator<Item = (usize, (u32, u32, u32, u32), &'t mut [f32])>,
    ) -> TileCounts {
        match test {
            DepthTest::Off => self.raster_depth::<Always>(tiles),
            DepthTest::Less => self.raster_depth::<Less>(tiles),
            DepthTest::LessEqual => self.raster_depth::<LessEqual>(tiles),
            DepthTest::Greater => self.raster_depth::<Greater>(tiles),
            DepthTest::GreaterEqual => self.raster_depth::<GreaterEqual>(tiles),
        }
    }

    fn draw<const N: usize, S: FragmentShader<N>>(
        &mut self,
        framebuffer: &mut Framebuffer,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        shader: &S,
        store: &mut AttrStore<N>,
    ) -> DrawStats {
        let size = (framebuffer.width(), framebuffer.height());
        let mut stats = self.set_up_binned(size, vertices, triangles, state, store);
        let inputs = DrawInputs {
            triangles: self.triangles(),
            attrs: Chunked(&store.chunks[..self.chunk_count]),
            shader,
        };
        let counts = raster_all(framebuffer, &self.bins, &inputs, state);
        stats.fragments_covered = counts.covered;
        stats.fragments_shaded = counts.shaded;
        stats
    }

    fn draw_depth(
        &mut self,
        target: &mut DepthTarget,
        vertices: &[ClipVertex<0>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        store: &mut AttrStore<0>,
    ) -> DrawStats {
        let size = (target.width(), target.height());
        let mut stats = self.set_up_binned(size, vertices, triangles, state, store);
        let lists = self.bins.lists();
        let tiles = (target.tiles_mut())
            .filter(|(index, _, _)| !lists[*index].is_empty())
            .map(|(index, rect, tile)| (index, rect, tile.begin()));
        let counts = self.raster_depth_tiles(state.depth_test, tiles);
        stats.fragments_covered = counts.covered;
        stats.fragments_shaded = counts.shaded;
        stats
    }

    fn draw_depth_into(
        &mut self,
        framebuffer: &mut Framebuffer,
        vertices: &[ClipVertex<0>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        store: &mut AttrStore<0>,
    ) -> DrawStats {
        let size = (framebuffer.width(), framebuffer.height());
        let mut stats = self.set_up_binned(size, vertices, triangles, state, store);
        let lists = self.bins.lists();
        let counts = self.raster_depth_tiles(
            state.depth_test,
            framebuffer.depth_tiles_where(|index| !lists[index].is_empty()),
        );
        stats.fragments_covered = counts.covered;
        stats.fragments_shaded = counts.shaded;
        stats
    }

    /// The binned triangles into the depth tiles `tiles` (those with no
    /// triangle are skipped), in parallel.
    fn raster_depth<'t, D: DepthCompare>(
        &self,
        tiles: impl ParallelIterator<Item = (usize, (u32, u32, u32, u32), &'t mut [f32])>,
    ) -> TileCounts {
        let lists = self.bins.lists();
        let triangles = self.triangles();
        tiles
            .filter(|(index, _, _)| !lists[*index].is_empty())
            .map(|(index, rect, depth)| {
                raster_depth_tile::<D>(depth, rect, &lists[index], triangles)
            })
            .reduce(TileCounts::default, |a, b| a + b)
    }

    /// [`Self::set_up`], then every set-up triangle into the bins of the
    /// tile grid of a `width`×`height` target, in submission order.
    fn set_up_binned<const N: usize>(
        &mut self,
        (width, height): (u32, u32),
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        store: &mut AttrStore<N>,
    ) -> DrawStats {
        let stats = self.set_up((width, height), vertices, triangles, state, store);
        self.bins
            .reset(width.div_ceil(TILE_SIZE), height.div_ceil(TILE_SIZE));
        let triangles = Chunked(&self.chunks[..self.chunk_count]);
        for (index, tri) in triangles.iter() {
            self.bins.insert(index, tri);
        }
        stats
    }

    /// The set-up triangles of the draw.
    fn triangles(&self) -> Chunked<'_, Triangle> {
        Chunked(&self.chunks[..self.chunk_count])
    }

    /// Sets up every triangle into `self.chunks` and `store.chunks`, in
    /// submission order: the draw is cut into fixed-size chunks, set up in
    /// parallel where there are several and read in chunk order
    /// ([`Chunked`]), so the result does not depend on the thread count.
    fn set_up<const N: usize>(
        &mut self,
        (width, height): (u32, u32),
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        store: &mut AttrStore<N>,
    ) -> DrawStats {
        let setup = SetupContext::new(width, height, state);
        // Each vertex's outcode and projection once, not once per corner
        // (a mesh's vertex is the corner of about six triangles).
        self.corners.clear();
        if vertices.len() < SETUP_CHUNK {
            self.corners
                .extend(vertices.iter().map(|v| setup.corner(v)));
        } else {
            self.corners
                .par_extend(vertices.par_iter().map(|v| setup.corner(v)));
        }
        let corners = &self.corners[..];
        let chunk_count = triangles.len().div_ceil(SETUP_CHUNK);
        // Grown, never shrunk: the vectors keep their memory between draws.
        if self.chunks.len() < chunk_count {
            self.chunks.resize_with(chunk_count, Vec::new);
        }
        if store.chunks.len() < chunk_count {
            store.chunks.resize_with(chunk_count, Vec::new);
        }
        self.chunk_count = chunk_count;
        // Sets up chunk `c` and returns its counts: whole numbers, whose
        // sum is the same in any order, on any number of threads.
        let set_up_chunk = |c: usize,
                            (chunk_triangles, chunk_attrs): (
            &mut Vec<Triangle>,
            &mut Vec<[[f32; N]; 3]>,
        )| {
            let first = c * SETUP_CHUNK;
            let part = &triangles[first..(first + SETUP_CHUNK).min(triangles.len())];
            chunk_triangles.clear();
            chunk_attrs.clear();
            let mut chunk_stats = DrawStats::default();
            setup.run(
                vertices,
                corners,
                part,
                first,
                chunk_triangles,
                chunk_attrs,
                &mut chunk_stats,
            );
            chunk_stats
        };
        let sum = |mut a: DrawStats, b: DrawStats| {
            a += b;
            a
        };
        let chunks = &mut self.chunks[..chunk_count];
        let attrs = &mut store.chunks[..chunk_count];
        let mut stats = if chunk_count <= 1 {
            (chunks.iter_mut().zip(attrs).enumerate())
                .map(|(c, chunk)| set_up_chunk(c, chunk))
                .fold(DrawStats::default(), sum)
        } else {
            (chunks.par_iter_mut().zip(attrs.par_iter_mut()).enumerate())
                .map(|(c, chunk)| set_up_chunk(c, chunk))
                .reduce(DrawStats::default, sum)
        };
        stats.submitted = triangles.len() as u64;
        stats.rasterized = self.triangles().len() as u64;
        stats
    }

    /// The attribute store for `N`, taken out until the draw puts it back
    /// (a new one the first time).
    fn take_attr_store<const N: usize>(&mut self) -> Box<AttrStore<N>> {
        match (self.attr_stores.iter()).position(|store| store.is::<AttrStore<N>>()) {
            Some(i) => self
                .attr_stores
                .swap_remove(i)
                .downcast()
                .unwrap_or_default(),
            None => Box::default(),
        }
    }
}

/// Per-vertex attributes of the set-up triangles, for one `N`.
struct AttrStore<const N: usize> {
    /// Three attribute vectors per set-up triangle, per setup chunk as
    /// `Scratch::chunks` holds the triangles.
    chunks: Vec<Vec<[[f32; N]; 3]>>,
}

impl<const N: usize> Default for AttrStore<N> {
    fn default() -> Self {
        Self { chunks: Vec::new() }
    }
}

fn validate_indices(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), DrawError> {
    if triangles.len() > MAX_DRAW_TRIANGLES {
        return Err(DrawError::TooManyTriangles {
            count: triangles.len(),
            max: MAX_DRAW_TRIANGLES,
        });
    }
    for (triangle, tri) in triangles.iter().enumerate() {
        for &index in tri {
            if index as usize >= vertex_count {
                return Err(DrawError::IndexOutOfRange {
                    triangle,
                    index,
                    vertex_count,
                });
            }
        }
    }
    Ok(())
}

/// Rasterizes every tile, in parallel, with the inner loop specialised for
/// the draw's depth and interpolation state.
fn raster_all<const N: usize, S: FragmentShader<N>>(
    framebuffer: &mut Framebuffer,
    bins: &Bins,
    inputs: &DrawInputs<'_, N, S>,
    state: &DrawState,
) -> TileCounts {
    match state.depth_test {
        DepthTest::Off => raster_with::<N, S, Always>(framebuffer, bins, inputs, state),
        DepthTest::Less => raster_with::<N, S, Less>(framebuffer, bins, inputs, state),
        DepthTest::LessEqual => raster_with::<N, S, LessEqual>(framebuffer, bins, inputs, state),
        DepthTest::Greater => raster_with::<N, S, Greater>(framebuffer, bins, inputs, state),
        DepthTest::GreaterEqual => {
            raster_with::<N, S, GreaterEqual>(framebuffer, bins, inputs, state)
        }
    }
}

fn raster_with<const N: usize, S: FragmentShader<N>, D: DepthCompare>(
    framebuffer: &mut Framebuffer,
    bins: &Bins,
    inputs: &DrawInputs<'_, N, S>,
    state: &DrawState,
) -> TileCounts {
    let perspective = state.interpolation == Interpolation::Perspective;
    let lists = bins.lists();
    framebuffer
        .tiles_where(|index| !lists[index].is_empty())
        .map(|tile| {
            let bin = &lists[tile.index];
            match (state.depth_write, perspective) {
                (true, true) => raster_tile::<N, S, D, true, true>(tile, bin, inputs),
                (true, false) => raster_tile::<N, S, D, true, false>(tile, bin, inputs),
                (false, true) => raster_tile::<N, S, D, false, true>(tile, bin, inputs),
                (false, false) => raster_tile::<N, S, D, false, false>(tile, bin, inputs),
            }
        })
        .reduce(TileCounts::default, |a, b| a + b)
}
