//! Umbra's shading: the illumination model of SPEC §6, flat, Gouraud and
//! Phong shading (SPEC §7) and the frame renderer.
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
//! - [`illumination`](illuminate) evaluates SPEC §6 at one point, in world
//!   space, from a [`LightSet`] gathered once per frame.
//! - The [`shaders`](FlatShader) are raster-core fragment shaders; flat and
//!   Gouraud light the vertices before the draw, Phong lights every pixel.
//! - Shadows (SPEC §8, `umbra-shadow`): Phong multiplies each shadowed
//!   light's diffuse and specular terms by its visibility per pixel
//!   ([`illuminate_shadowed`]); flat and Gouraud look shadows up at the
//!   vertices ([`light_vertices_shadowed`]), so their shadow edges follow
//!   the triangles.
//! - The planner ([`FramePlan`]) decides before each frame what the image
//!   depends on: frustum culling, back-face culling unless
//!   [`DoubleSided`](umbra_scene::DoubleSided), per-object and per-tile
//!   light lists under [`SKIP_BUDGET`] (a skipped light cannot move an
//!   8-bit pixel by more than one level), and the terms each draw runs
//!   ([`DrawTerms`]), each combination its own monomorphized inner loop.
//!   [`RenderOptions::exhaustive`] turns every skip off; [`PlanStats`]
//!   counts what was skipped.
//! - [`Renderer`] draws a whole frame and reports [`FrameStats`];
//!   [`RenderOptions`] override shading, pick the interpolation and a
//!   debug [`View`].
//! - [`encode_rgba8`] and friends write the framebuffer out (SPEC §6's
//!   clamp happens there).
//!
//! Invariants: lighting is computed in world coordinates only; no NaN or
//! infinity reaches a pixel (every shader's output is made finite, lit
//! colours by [`finite_rgb`]); the per-fragment code neither allocates nor
//! queries the ECS; the image is bit-identical for any thread count; the
//! planned image is within one 8-bit level of the exhaustive one.
#![warn(missing_docs)]

mod encode;
mod frame_inputs;
mod illumination;
mod light_set;
mod options;
mod planner;
mod renderer;
mod shaders;
mod stats;
mod world_mesh;

pub use encode::{
    encode_channel, encode_rgb8, encode_rgb8_into, encode_rgba8, encode_rgba8_into,
    encode_xrgb8888_into,
};
pub use frame_inputs::FrameInputs;
pub use illumination::{
    Eye, MaterialTerms, SurfacePoint, ambient_term, count_contributing_lights, diffuse_term,
    finite_rgb, illuminate, illuminate_shadowed, shadow_visibility, specular_term,
};
pub use light_set::{LightList, LightSet, MIN_LIGHT_DISTANCE, point_intensity, spot_factor};
pub use options::{RenderOptions, ShadowOverrides, ShadowQuality, View};
pub use planner::{
    DrawTerms, FramePlan, PixelRect, PlanInput, PlannedDraw, SKIP_BUDGET, Sphere, TILE_SIZE,
    TileLights, WorldBounds, box_in_view, light_budget, reach, screen_rect,
};
pub use renderer::{Renderer, render};
pub use shaders::{
    DepthShader, FlatShader, GOURAUD_ATTRS, GouraudShader, LightCountShader, NormalShader,
    OverdrawShader, PHONG_ATTRS, PhongShader, ShadowMaskShader, flat_triangle_colors,
    gouraud_attrs, light_vertices, light_vertices_shadowed, phong_attrs,
};
pub use stats::{FrameStats, Pass, PassStats, PlanStats, Stage, StageTimings, TermCounts};
