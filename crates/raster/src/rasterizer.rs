//! The draw call: clip → divide → viewport → setup → bin → tiles in parallel.

use std::any::Any;

use rayon::prelude::*;

use crate::bin::Bins;
use crate::clip::{ClipPoint, ClipVertex, ClipVolume, MAX_CLIPPED_VERTICES};
use crate::depth::{Always, DepthCompare, Greater, GreaterEqual, Less, LessEqual};
use crate::framebuffer::Framebuffer;
use crate::scanline::{DrawInputs, TileCounts, raster_tile};
use crate::setup::{ScreenVertex, Setup, Triangle, Viewport, setup_triangle};
use crate::shader::FragmentShader;
use crate::state::{CullMode, DepthTest, DrawState, Interpolation};

/// What one draw call did, triangle by triangle and fragment by fragment.
///
/// Every submitted triangle is counted in exactly one of `rejected`,
/// `outside`, `culled`, `empty` or `visible`; `clipped` counts those that
/// went through the clipper (whatever became of them), and `rasterized`
/// the pieces that reached traversal (a clipped triangle may become several).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Triangles in the draw call.
    pub submitted: u64,
    /// Triangles with a NaN or infinite clip-space coordinate: dropped.
    pub rejected: u64,
    /// Triangles entirely outside the clip volume.
    pub outside: u64,
    /// Triangles that crossed a clip plane and were clipped.
    pub clipped: u64,
    /// Triangles removed by back-face culling.
    pub culled: u64,
    /// Triangles with zero area after snapping, or covering no pixel centre.
    pub empty: u64,
    /// Triangles that reached traversal with at least one piece.
    pub visible: u64,
    /// Triangle pieces set up and traversed.
    pub rasterized: u64,
    /// Pixel centres covered, before the depth test.
    pub fragments_covered: u64,
    /// Fragments that passed the depth test and were shaded.
    pub fragments_shaded: u64,
}

impl std::ops::AddAssign for DrawStats {
    fn add_assign(&mut self, o: Self) {
        self.submitted += o.submitted;
        self.rejected += o.rejected;
        self.outside += o.outside;
        self.clipped += o.clipped;
        self.culled += o.culled;
        self.empty += o.empty;
        self.visible += o.visible;
        self.rasterized += o.rasterized;
        self.fragments_covered += o.fragments_covered;
        self.fragments_shaded += o.fragments_shaded;
    }
}

/// Why a draw call was refused. Nothing is drawn when it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawError {
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// Position of the triangle in the triangle list.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// How many vertices the draw call has.
        vertex_count: usize,
    },
}

impl std::fmt::Display for DrawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => write!(
                f,
                "triangle {triangle} uses vertex {index}, but there are only {vertex_count} vertices"
            ),
        }
    }
}

impl std::error::Error for DrawError {}

/// The thread pool could not be started.
#[derive(Debug)]
pub struct ThreadPoolError(rayon::ThreadPoolBuildError);

impl std::fmt::Display for ThreadPoolError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "could not start the raster thread pool: {}", self.0)
    }
}

impl std::error::Error for ThreadPoolError {}

/// Draws triangles into a [`Framebuffer`], tile-parallel.
///
/// Holds the working memory of a draw (set-up triangles, per-tile bins) so
/// that steady-state drawing allocates nothing, and optionally its own
/// thread pool. Output is bit-identical for any thread count: tiles are
/// disjoint and each replays its triangles in submission order.
#[derive(Default)]
pub struct Rasterizer {
    pool: Option<rayon::ThreadPool>,
    scratch: Scratch,
}

/// The working memory of draw calls, kept between them.
#[derive(Default)]
struct Scratch {
    triangles: Vec<Triangle>,
    /// The `AttrStore<N>` of the last draw's `N`.
    attrs: Option<Box<dyn Any + Send>>,
    /// Per-chunk output of parallel setup.
    chunks: Vec<(Vec<Triangle>, DrawStats)>,
    bins: Bins,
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
            pool: Some(pool),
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
        scratch.attrs = Some(Box::new(store));
        Ok(stats)
    }
}

impl Scratch {
    fn draw<const N: usize, S: FragmentShader<N>>(
        &mut self,
        framebuffer: &mut Framebuffer,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        shader: &S,
        store: &mut AttrStore<N>,
    ) -> DrawStats {
        let mut stats = self.set_up(framebuffer, vertices, triangles, state, store);
        self.bins
            .reset(framebuffer.tiles_x(), framebuffer.tiles_y());
        for (index, tri) in self.triangles.iter().enumerate() {
            self.bins.insert(index as u32, tri);
        }
        let inputs = DrawInputs {
            triangles: &self.triangles,
            attrs: &store.attrs,
            shader,
        };
        let counts = raster_all(framebuffer, &self.bins, &inputs, state);
        stats.fragments_covered = counts.covered;
        stats.fragments_shaded = counts.shaded;
        stats
    }

    /// Sets up every triangle into `self.triangles` and `store.attrs`, in
    /// submission order. Large draws are cut into fixed-size chunks set up
    /// in parallel and concatenated in order, so the result does not depend
    /// on the thread count.
    fn set_up<const N: usize>(
        &mut self,
        framebuffer: &Framebuffer,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        state: &DrawState,
        store: &mut AttrStore<N>,
    ) -> DrawStats {
        let mut stats = DrawStats {
            submitted: triangles.len() as u64,
            ..DrawStats::default()
        };
        self.triangles.clear();
        store.attrs.clear();
        let setup = SetupContext::new(framebuffer, state);
        let chunk_count = triangles.len().div_ceil(SETUP_CHUNK);
        if chunk_count <= 1 {
            setup.run(
                vertices,
                triangles,
                0,
                &mut self.triangles,
                &mut store.attrs,
                &mut stats,
            );
        } else {
            self.chunks.resize_with(chunk_count, Default::default);
            store.chunks.resize_with(chunk_count, Vec::new);
            self.chunks[..chunk_count]
                .par_iter_mut()
                .zip(store.chunks[..chunk_count].par_iter_mut())
                .enumerate()
                .for_each(|(c, ((chunk_triangles, chunk_stats), chunk_attrs))| {
                    let first = c * SETUP_CHUNK;
                    let part = &triangles[first..(first + SETUP_CHUNK).min(triangles.len())];
                    chunk_triangles.clear();
                    chunk_attrs.clear();
                    *chunk_stats = DrawStats::default();
                    setup.run(
                        vertices,
                        part,
                        first,
                        chunk_triangles,
                        chunk_attrs,
                        chunk_stats,
                    );
                });
            for ((chunk_triangles, chunk_stats), chunk_attrs) in self.chunks[..chunk_count]
                .iter()
                .zip(&store.chunks[..chunk_count])
            {
                self.triangles.extend_from_slice(chunk_triangles);
                store.attrs.extend_from_slice(chunk_attrs);
                stats += *chunk_stats;
            }
        }
        stats.rasterized = self.triangles.len() as u64;
        stats
    }

    /// The attribute store of the last draw if it had the same `N`.
    fn take_attr_store<const N: usize>(&mut self) -> AttrStore<N> {
        match self.attrs.take().map(|b| b.downcast::<AttrStore<N>>()) {
            Some(Ok(store)) => *store,
            _ => AttrStore::default(),
        }
    }
}

/// Triangles per setup chunk: large enough to amortise a task, small enough
/// to balance two cores on a mesh of a few thousand triangles.
const SETUP_CHUNK: usize = 2048;

/// Per-vertex attributes of the set-up triangles, for one `N`.
struct AttrStore<const N: usize> {
    /// Three attribute vectors per triangle in `Rasterizer::triangles`.
    attrs: Vec<[[f32; N]; 3]>,
    /// Per-chunk output of parallel setup.
    chunks: Vec<Vec<[[f32; N]; 3]>>,
}

impl<const N: usize> Default for AttrStore<N> {
    fn default() -> Self {
        Self {
            attrs: Vec::new(),
            chunks: Vec::new(),
        }
    }
}

fn validate_indices(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), DrawError> {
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

/// What setup needs to know about the target and the draw state.
#[derive(Clone, Copy)]
struct SetupContext {
    volume: ClipVolume,
    viewport: Viewport,
    cull: CullMode,
}

impl SetupContext {
    fn new(framebuffer: &Framebuffer, state: &DrawState) -> Self {
        let (width, height) = (framebuffer.width(), framebuffer.height());
        Self {
            volume: ClipVolume::new(width, height),
            viewport: Viewport { width, height },
            cull: state.cull,
        }
    }

    /// Clips, projects and sets up `triangles` (the first of which is
    /// triangle `first_primitive` of the draw), appending to `out` and
    /// `out_attrs` in order.
    fn run<const N: usize>(
        &self,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        first_primitive: usize,
        out: &mut Vec<Triangle>,
        out_attrs: &mut Vec<[[f32; N]; 3]>,
        stats: &mut DrawStats,
    ) {
        let Viewport { width, height } = self.viewport;
        let mut polygon = [ClipPoint::<N>::ORIGIN; MAX_CLIPPED_VERTICES];
        let mut projected = [None::<ScreenVertex>; MAX_CLIPPED_VERTICES];

        for (offset, tri) in triangles.iter().enumerate() {
            let primitive = (first_primitive + offset) as u32;
            let corners = tri.map(|i| &vertices[i as usize]);
            if !corners.iter().all(|v| v.pos_clip.is_finite()) {
                stats.rejected += 1;
                continue;
            }
            let points = corners.map(ClipPoint::from);
            let codes = points.map(|p| self.volume.outcode(p.pos));
            if codes[0] & codes[1] & codes[2] != 0 {
                stats.outside += 1;
                continue;
            }
            let crossed = codes[0] | codes[1] | codes[2];
            let len = if crossed == 0 {
                polygon[..3].copy_from_slice(&points);
                3
            } else {
                stats.clipped += 1;
                self.volume.clip_triangle(points, crossed, &mut polygon)
            };
            if len < 3 {
                stats.outside += 1;
                continue;
            }
            for (slot, point) in projected.iter_mut().zip(&polygon[..len]) {
                *slot = self.viewport.project(point);
            }
            let before = out.len();
            let mut culled = false;
            // The clipped polygon is convex: a fan from its first vertex.
            for i in 1..len - 1 {
                let (Some(a), Some(b), Some(c)) = (projected[0], projected[i], projected[i + 1])
                else {
                    continue;
                };
                match setup_triangle([a, b, c], self.cull, width, height, primitive) {
                    Setup::Ready(t) => {
                        let mut vertex_attrs =
                            [polygon[0].attrs, polygon[i].attrs, polygon[i + 1].attrs];
                        if t.swapped {
                            vertex_attrs.swap(1, 2);
                        }
                        out.push(t);
                        out_attrs.push(vertex_attrs);
                    }
                    Setup::Culled => culled = true,
                    Setup::Empty => {}
                }
            }
            if out.len() > before {
                stats.visible += 1;
            } else if culled {
                stats.culled += 1;
            } else {
                stats.empty += 1;
            }
        }
    }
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
        .tiles_mut()
        .filter(|tile| !lists[tile.index].is_empty())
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
