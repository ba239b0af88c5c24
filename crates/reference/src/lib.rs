//! Umbra's reference renderer: the image docs/MODEL.md defines, computed
//! in `f64` at every pixel centre by ray tracing, with none of the
//! approximations the rasterizer makes — so that an image's error can be
//! measured, not guessed (docs/MODEL.md §12).
//!
//! - **Visibility**: the ray through each pixel centre meets the nearest
//!   surface within the camera's near and far planes, back faces culled
//!   but for double-sided objects. A surface is a mesh's triangles, or
//!   with [`Geometry::Analytic`] a built-in shape's exact surface (the
//!   sphere, plane, cube or torus its triangles approximate).
//! - **Shading**: docs/MODEL.md §6.1 at the hit point with the mesh's
//!   interpolated normal, renormalized (what Phong shading approximates
//!   per pixel, and flat and Gouraud shading per vertex), or the exact
//!   shape's own normal.
//! - **Shadows**: a shadowed light of radius 0 is seen or not along one
//!   shadow ray; one of radius R > 0 is a sphere (a directional light a
//!   cone of directions of angular radius atan R), and its visibility is
//!   the fraction of `n × n` stratified rays, uniform in solid angle,
//!   that reach it. Where no caster's box meets the cone of those rays
//!   the light is wholly seen, without sampling.
//! - **Determinism**: each sample is jittered by a hash of the seed, the
//!   pixel, the light and the stratum, so the image is the same bit for
//!   bit for any thread count and any run.
//!
//! Modules, lowest layer first (each uses only those above it):
//! - `random`, `geometry`, `light`, `image`, `error`, `edges`: hashed
//!   jitter, rays and triangles, the lights, the image, its error and its
//!   shadow edges' error — no dependency inside the crate;
//! - `analytic`: the built-in shapes' exact surfaces;
//! - `index`: the primitives and the tree that finds which a ray meets;
//! - `scene`: the scene gathered from a hecs world;
//! - `trace`: one pixel.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod analytic;
mod edges;
mod error;
mod geometry;
mod image;
mod index;
mod light;
mod random;
mod scene;
mod trace;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

pub use edges::shadow_edge_error;
pub use error::{
    FALSE_COLOUR_STOPS, ImageError, false_colour, false_colour_of, false_colour_pixel,
    pixel_difference,
};
pub use image::{ReferenceImage, encode};
pub use scene::ReferenceScene;

/// Which shadows the reference casts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum ShadowMode {
    /// None: every light reaches every point it faces.
    Off,
    /// The scene's shadowed lights, each as a point (radius 0).
    Hard,
    /// The scene's shadowed lights with their own radius.
    #[default]
    Scene,
    /// The scene's shadowed lights with their own radius where it is
    /// above 0, else `radius` (a directional light `directional_radius`).
    Soft {
        /// For a point or spot light, in world units.
        radius: f32,
        /// For a directional light, at unit distance.
        directional_radius: f32,
    },
}

/// What the reference traces for an object built from a built-in shape
/// (one with a [`Shape`](umbra_scene::Shape) component); every other
/// object is its mesh either way.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Geometry {
    /// The mesh's triangles with their interpolated normals: the image
    /// Umbra's rasterizer approximates at the scene's tessellation.
    #[default]
    Mesh,
    /// The exact surface the shape's triangles approximate: the image of
    /// the geometry itself, against which tessellation has an error.
    Analytic,
}

/// How the reference is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReferenceOptions {
    /// Strata per side for a light of radius > 0: `n²` shadow rays per
    /// point where a caster may block part of the light.
    pub samples_per_side: u32,
    /// The jitter's seed.
    pub seed: u64,
}

impl ReferenceOptions {
    /// The default strata per side: 32, 1 024 rays. Where an edge cuts the
    /// light, the visibility's standard deviation over seeds is about
    /// `√(2n) / (2n²)` (the strata the edge crosses, each off by at most
    /// one sample's weight): 0.39 % for n = 32, and 0.31 % measured in a
    /// penumbra (crate tests). On the showcase (320 × 180) two seeds give
    /// images at most one 8-bit level apart, on 0.29 % of the pixels; at
    /// 16² 2 levels, at 64² 0.10 % of the pixels one level.
    pub const DEFAULT_SAMPLES_PER_SIDE: u32 = 32;

    /// The most strata per side.
    pub const MAX_SAMPLES_PER_SIDE: u32 = 256;
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        Self {
            samples_per_side: Self::DEFAULT_SAMPLES_PER_SIDE,
            seed: 0,
        }
    }
}

/// Renders `scene`, its rows in parallel on the current rayon pool,
/// adding one to `rows_done` as each row is finished (for a progress
/// display; its final value is the image's height more than before).
pub fn render(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    rows_done: &AtomicUsize,
) -> ReferenceImage {
    let options = clamped(options);
    let (width, height) = (scene.width(), scene.height());
    let rows: Vec<Vec<([f64; 3], Option<f64>)>> = (0..height)
        .into_par_iter()
        .map_init(Vec::new, |candidates, j| {
            let row = trace_row(scene, &options, j, candidates);
            rows_done.fetch_add(1, Ordering::Relaxed);
            row
        })
        .collect();
    let (linear, shadow_mask) = rows.into_iter().flatten().unzip();
    ReferenceImage {
        width,
        height,
        linear,
        shadow_mask,
    }
}

/// The linear colours of rows `rows` of `scene`'s image, in that order,
/// traced in parallel on the current rayon pool — each the same as
/// [`render`] gives it — or `None` once `cancel` is set (rows already
/// started finish first; no new one starts). A row outside the image is
/// empty. For a reference computed a few rows at a time, as the window's
/// accuracy panel does, in the order of [`progressive_rows`].
pub fn render_rows(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    rows: &[u32],
    cancel: &AtomicBool,
) -> Option<Vec<Vec<[f64; 3]>>> {
    let options = clamped(options);
    rows.par_iter()
        .map_init(Vec::new, |candidates, &j| {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            if j >= scene.height() {
                return Some(Vec::new());
            }
            let row = trace_row(scene, &options, j, candidates);
            Some(row.into_iter().map(|(color, _)| color).collect())
        })
        .collect()
}

/// Every row of an image `height` rows high, once each, in an order that
/// spreads the first rows over the whole image: every 8th row from row
/// 0, then every 8th from row 4, every 4th from row 2, then the odd
/// rows. The error over any prefix of it is then an estimate of the
/// whole image's (a coarse one at first), not of its top.
pub fn progressive_rows(height: u32) -> Vec<u32> {
    let passes = [(0, 8), (4, 8), (2, 4), (1, 2)];
    passes
        .into_iter()
        .flat_map(|(first, step)| (first..height).step_by(step))
        .collect()
}

/// `options` with the strata per side within their range.
fn clamped(options: &ReferenceOptions) -> ReferenceOptions {
    ReferenceOptions {
        samples_per_side: options
            .samples_per_side
            .clamp(1, ReferenceOptions::MAX_SAMPLES_PER_SIDE),
        ..*options
    }
}

/// Row `j` of the image: each pixel's linear colour and shadow mask.
fn trace_row(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    j: u32,
    candidates: &mut Vec<u32>,
) -> Vec<([f64; 3], Option<f64>)> {
    (0..scene.width())
        .map(|i| {
            let value = trace::pixel(scene, options, i, j, candidates);
            (value.color.to_array(), value.shadow_mask)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row once, whatever the height.
    #[test]
    fn progressive_rows_visit_every_row_once() {
        for height in [0, 1, 2, 7, 8, 9, 54, 720] {
            let mut rows = progressive_rows(height);
            assert_eq!(rows.len(), height as usize);
            if height >= 9 {
                assert_eq!(&rows[..2], &[0, 8]);
            }
            rows.sort_unstable();
            assert!(rows.iter().copied().eq(0..height), "{height}");
        }
    }
}
