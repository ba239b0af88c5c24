//! Umbra's raster core: the tail of the viewing pipeline.
//!
//! Clip-space vertices with attributes go in ([`ClipVertex`]); covered
//! pixels come out through a [`FragmentShader`] callback. In between, a
//! [`Rasterizer`] clips in homogeneous space, divides by w, maps to the
//! viewport, snaps to 1/256 pixel, culls, bins triangles into 64×64 tiles and
//! rasterizes the tiles in parallel, each row by row with exact integer edge
//! functions and the top-left fill rule (docs/MODEL.md §1, §3). Polygons become
//! triangles through [`triangulate_polygon_2d`] and
//! [`triangulate_polygon_3d`] (docs/MODEL.md §2).
//!
//! This crate knows nothing of lights, materials or the ECS, and does no I/O.
//!
//! Modules, lowest layer first (each uses only those above it):
//! - `error`, `state`, `stats`, `shader`, `depth`, `texel_blocks`: errors,
//!   the draw state, counters, the fragment-shader interface, depth tests,
//!   the blocked texel order — no dependency inside the crate;
//! - `lanes`: arithmetic on SIMD lanes, with run-time dispatch (public:
//!   the shaders and shadow lookups above compute on it);
//! - `framebuffer`: colour and depth, stored tile-major;
//! - `depth_target`: a depth-only target, tile-major, resolved row-major
//!   or in blocks;
//! - `clip`: homogeneous clipping;
//! - `setup`: projection, snapping, edge functions, culling;
//! - `assembly`: a draw's triangles clipped and set up, in order;
//! - `bin`: triangles listed per 64×64 tile;
//! - `scanline`: one tile's triangles, row by row;
//! - `depth_bins`: a binned depth-only draw, resolved tile by tile;
//! - `rasterizer`: a draw, end to end, over the thread pool;
//! - `triangulate`: polygons to triangles (on its own: used by loaders).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod assembly;
mod bin;
mod clip;
mod depth;
mod depth_bins;
mod depth_target;
mod error;
mod framebuffer;
pub mod lanes;
mod rasterizer;
mod scanline;
mod setup;
mod shader;
mod state;
mod stats;
pub mod texel_blocks;
mod triangulate;

pub use clip::ClipVertex;
pub use depth_target::DepthTarget;
pub use error::{DrawError, ThreadPoolError};
pub use framebuffer::{Framebuffer, FramebufferError, MAX_FRAMEBUFFER_SIZE, TILE_SIZE};
pub use rasterizer::{BinnedDepth, Rasterizer, Workers};
pub use setup::SUBPIXEL_BITS;
pub use shader::{AttrPlanes, Fragment, FragmentBatch, FragmentShader, LANES};
pub use state::{CullMode, DepthTest, DrawState, Interpolation};
pub use stats::DrawStats;
pub use triangulate::{
    FaceTriangles, TriangulateError, triangulate_face_3d, triangulate_polygon_2d,
    triangulate_polygon_3d,
};
