//! Umbra's shading: the illumination model of docs/MODEL.md §6, flat, Gouraud and
//! Phong shading (docs/MODEL.md §7) and the frame renderer.
//!
//! ```text
//! hecs World ──gather──► LightSet (flat arrays, once per frame)
//!     │            └──► ShadowMaps::update (phase 1 per shadowed light, maps kept between frames)
//!     │
//!     ├─ FramePlan::build: visible objects, cull modes, per-object and per-tile light lists, terms
//!     │
//!     └─ planned (Transform, Mesh, Material[, Shading]) ──vertex stage──► world + clip space
//!                                                     │
//!                         Rasterizer::draw ◄──────────┘  with Flat/Gouraud/PhongShader
//!                                │
//!                          Framebuffer (linear f32) ──encode──► 8-bit sRGB or linear
//! ```
//!
//! - The [`terms`](illuminate) of docs/MODEL.md §6 at one point, in world space,
//!   from a [`LightSet`] gathered once per frame.
//! - The [`shaders`](FlatShader) are raster-core fragment shaders; flat and
//!   Gouraud light the vertices before the draw, Phong lights every pixel.
//! - Shadows (docs/MODEL.md §8, `umbra-shadow`): Phong multiplies each shadowed
//!   light's diffuse and specular terms by its visibility per pixel; flat
//!   and Gouraud look shadows up at the vertices, so their shadow edges
//!   follow the triangles.
//! - The planner ([`FramePlan`]) decides before each frame what the image
//!   depends on: frustum culling, back-face culling unless
//!   [`DoubleSided`](umbra_scene::DoubleSided), per-object and per-tile
//!   light lists under each draw's [`skip_budget`] (the skipped lights
//!   together cannot move an 8-bit pixel by more than one level), and the
//!   terms each draw runs
//!   ([`DrawTerms`]), each combination its own monomorphized inner loop.
//!   [`RenderOptions::exhaustive`] turns every skip off; [`PlanStats`]
//!   counts what was skipped.
//! - [`Renderer`] draws a whole frame and reports [`FrameStats`];
//!   [`RenderOptions`] override shading, pick the interpolation and a
//!   debug [`View`].
//! - [`encode_rgba8`] and friends write the framebuffer out (docs/MODEL.md §6's
//!   clamp happens there).
//!
//! Invariants: lighting is computed in world coordinates only; no NaN or
//! infinity reaches a pixel (every shader's output is made finite, lit
//! colours by [`finite_rgb`]); the per-fragment code neither allocates nor
//! queries the ECS; the image is bit-identical for any thread count; the
//! planned image is within one 8-bit level of the exhaustive one.
//!
//! Modules, lowest layer first (each uses only those above it in this
//! list):
//! - `options`, `stats`, `encode_lanes`: render options, frame
//!   statistics, the sRGB table lookup on SIMD lanes — no dependency
//!   inside the crate;
//! - `encode`: the output encoding;
//! - `memory`: what rendering a world will allocate, estimated first;
//! - `reads`: what a frame reads of a world (the one definition);
//! - `frame_inputs`: the capture of those reads, to detect a change;
//! - `lights`: the light set, its kinds, light lists and tile lists;
//! - `terms`: material terms, the term functions of docs/MODEL.md §6 and their sum;
//! - `lane_terms`: the same sum for a batch of points on SIMD lanes;
//! - `planner`: culling, light lists, tile lists and terms per draw;
//! - `world_mesh`: a mesh's vertices and normals in world space;
//! - `shaders`: the fragment shaders and vertex lighting;
//! - `renderer`: the frame, end to end.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod encode;
mod encode_lanes;
mod frame_inputs;
mod lane_terms;
mod lights;
mod memory;
mod options;
mod planner;
mod reads;
mod renderer;
mod shaders;
mod stats;
mod terms;
mod world_mesh;

pub use encode::{
    encode_channel, encode_rgb8, encode_rgb8_into, encode_rgba8, encode_rgba8_into,
    encode_xrgb8888_into,
};
pub use frame_inputs::FrameInputs;
pub use lights::{
    LIGHT_TILE_SIZE, LightList, LightSet, MIN_LIGHT_DISTANCE, TileLights, point_intensity,
    spot_factor,
};
pub use memory::{MemoryEstimate, MemoryItem, OverBudget, estimate as estimate_memory};
pub use options::{DepthPrepass, Kernel, RenderOptions, ShadowOverrides, ShadowQuality, View};
pub use planner::{
    DrawTerms, FramePlan, PixelRect, PlanInput, PlannedDraw, SKIP_BUDGET, Sphere, WorldBounds,
    screen_rect, skip_budget,
};
pub use reads::{
    Drawn, DrawnQuery, LightSink, READ_COMPONENTS, for_each_drawn, read_lights, with_drawn,
};
pub use renderer::{Renderer, render};
pub use shaders::{
    DepthShader, FlatShader, GOURAUD_ATTRS, GouraudShader, LightCountShader, NormalShader,
    OverdrawShader, PHONG_ATTRS, PhongShader, ShadowMaskShader, flat_triangle_colors,
    gouraud_attrs, phong_attrs,
};
pub use stats::{
    FrameStats, Pass, PassReason, PassStats, PlanStats, Stage, StageTimings, TermCounts,
};
pub use terms::{
    Eye, MaterialTerms, SurfacePoint, ambient_term, count_contributing_lights, diffuse_term,
    finite_rgb, illuminate, shadow_visibility, specular_term,
};
/// What a light's shadow pass did ([`PassReason::Map`]).
pub use umbra_shadow::PassOutcome;
