//! The frame planner: before a frame is drawn, derive from the world the
//! work its image depends on, so that the renderer does only that.
//!
//! [`FramePlan::build`] decides, per drawable entity:
//! - whether it is drawn at all: its world box must meet the view volume
//!   ([`culling`]), and with which cull mode (back faces are culled unless
//!   the entity is [`DoubleSided`]);
//! - which lights it evaluates: each light's bound at the entity's
//!   bounding sphere (0 for a spot whose cone misses it), and the lights
//!   with the smallest bounds are left out while their sum stays below
//!   the draw's budget ([`skip_budget`] of its ambient floor: at most
//!   [`SKIP_BUDGET`] for a dark one; [`light_cull`]);
//! - per 32×32 screen tile, for Phong, which of those lights can reach
//!   the part of the object the tile sees: the same bounds, at the sphere
//!   around the object's box clipped to the tile's view frustum slice,
//!   split the same way over what the object's list left of the budget
//!   ([`tiles`]);
//! - which terms of docs/MODEL.md §6 run ([`DrawTerms`]): no diffuse work where
//!   k_d · O_d = 0, no specular where k_s · O_s = 0, no ambient where
//!   k_a · O_d · I_a = 0, shadow lookups only for a receiver with a listed
//!   shadowed light.
//!
//! Every skip changes each pixel by at most one 8-bit level (terms and
//! culled objects by nothing at all): see [`SKIP_BUDGET`]. With
//! [`RenderOptions::exhaustive`] the plan skips nothing — every entity
//! drawn, every light at every pixel, every term — which is what the tests
//! compare against.

mod culling;
mod light_cull;
mod tiles;

pub use culling::{PixelRect, WorldBounds, screen_rect};
pub use light_cull::{
    SKIP_BUDGET, Sphere, point_bound, reflectance_bound, skip_budget, spot_bound,
};

use glam::{Mat4, Vec3};
use hecs::{Entity, World};
use umbra_raster::{CullMode, Interpolation};
use umbra_scene::{Aabb, Material, Shading};

use crate::lights::{
    LIGHT_TILE_SHIFT, LIGHT_TILE_SIZE, LightList, LightSet, ListRange, TileLights, TileRect,
};
use crate::options::{RenderOptions, View};
use crate::reads::{Drawn, for_each_drawn};
use crate::stats::PlanStats;
use crate::terms::MaterialTerms;
use light_cull::skip_smallest;
use tiles::visible_part;

/// Which terms of docs/MODEL.md §6 one draw evaluates. The renderer picks a shader
/// specialized for exactly these, so a term a draw lacks costs nothing per
/// pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DrawTerms {
    /// C_a (constant over the draw: computed once, not per pixel).
    pub ambient: bool,
    /// C_d,i.
    pub diffuse: bool,
    /// C_s,i.
    pub specular: bool,
    /// Shadow lookups (docs/MODEL.md §8) for the listed shadowed lights.
    pub shadows: bool,
}

/// What the plan decided for one drawable entity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedDraw {
    /// The entity (with a transform, a mesh and a material).
    pub entity: Entity,
    /// Whether it is drawn: false when frustum culling removed it.
    pub visible: bool,
    /// Its shading mode (the override, its own, or Phong).
    pub shading: Shading,
    /// The raster core's cull mode: `None` for a [`DoubleSided`] entity.
    pub cull: CullMode,
    /// Whether it is [`DoubleSided`] (back faces lit with the normal
    /// turned towards the eye).
    pub double_sided: bool,
    /// Whether it receives shadows this frame (its flags allow it and
    /// shadow maps were prepared).
    pub receives: bool,
    /// Which terms run (all off in the debug views).
    pub terms: DrawTerms,
    lights: ListRange,
    tiles: TileRect,
}

/// The plan of one frame: the drawable entities in query order, with what
/// each draw evaluates, and the counters of what was skipped.
///
/// Kept by the renderer from frame to frame, so its arrays are reused.
#[derive(Debug, Default)]
pub struct FramePlan {
    draws: Vec<PlannedDraw>,
    /// Light indices of every object's list and every tile's list.
    indices: Vec<u32>,
    tile_ranges: Vec<ListRange>,
    stats: PlanStats,
    /// Scratch: one object's list while its tile lists are built.
    scratch_indices: Vec<u32>,
    /// Scratch of the budget split: bounds in list order, the order by
    /// bound, and which lights are skipped.
    scratch_bounds: Vec<f32>,
    scratch_order: Vec<(f32, u32)>,
    scratch_skip: Vec<bool>,
}

/// What a plan is built from, besides the world.
#[derive(Debug, Clone, Copy)]
pub struct PlanInput<'a> {
    /// The camera's world → clip matrix for this image.
    pub view_projection: Mat4,
    /// Its inverse (clip → world).
    pub inverse_view_projection: Mat4,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The frame's lights.
    pub lights: &'a LightSet,
    /// The frame's options (view, shading override, interpolation,
    /// exhaustive).
    pub options: &'a RenderOptions,
    /// Whether shadow maps were prepared for this frame (so receivers
    /// look shadows up).
    pub shadows_ready: bool,
}

impl FramePlan {
    /// Plans the frame of `world` described by `input`, replacing the
    /// previous plan.
    pub fn build(&mut self, world: &World, input: &PlanInput<'_>) {
        self.draws.clear();
        self.indices.clear();
        self.tile_ranges.clear();
        let exhaustive = input.options.exhaustive;
        self.stats = PlanStats {
            exhaustive,
            light_budget: 0.0,
            ..PlanStats::default()
        };
        for_each_drawn(world, |drawn| {
            let Drawn {
                entity,
                transform,
                mesh,
                material,
                shading,
                shadow_flags,
                double_sided,
            } = drawn;
            let bounds = mesh
                .bounds()
                .and_then(|local| WorldBounds::new(local, transform));
            let visible = exhaustive
                || bounds.is_none_or(|b| b.aabb.may_meet_clip_volume(input.view_projection));
            let shading = input
                .options
                .shading
                .or_else(|| shading.copied())
                .unwrap_or_default();
            let receives = shadow_flags.is_none_or(|f| f.receives) && input.shadows_ready;
            let mut draw = PlannedDraw {
                entity,
                visible,
                shading,
                cull: if double_sided {
                    CullMode::None
                } else {
                    CullMode::Back
                },
                double_sided,
                receives,
                terms: DrawTerms::default(),
                lights: ListRange::default(),
                tiles: TileRect::whole_image(0),
            };
            if !visible {
                self.stats.objects_culled += 1;
            } else {
                self.stats.objects_drawn += 1;
                if input.options.view == View::Color {
                    self.plan_lighting(&mut draw, bounds, material, receives, input);
                }
            }
            self.draws.push(draw);
        });
    }

    /// The light list, the tile lists and the terms of a drawn object in
    /// the lit view.
    fn plan_lighting(
        &mut self,
        draw: &mut PlannedDraw,
        bounds: Option<WorldBounds>,
        material: &Material,
        receives: bool,
        input: &PlanInput<'_>,
    ) {
        let lights = input.lights;
        let terms = MaterialTerms::new(material);
        let exhaustive = input.options.exhaustive;
        let reflectance = reflectance_bound(&terms);
        // The lowest linear value any channel of the draw can have: its
        // ambient term (docs/MODEL.md §6), which sets its budget.
        let floor = (terms.ambient * lights.ambient()).min_element();
        let budget = if exhaustive {
            0.0
        } else {
            // `skip_budget` moves the output by half a level; the budget
            // scales with the levels the options allow.
            let levels = input.options.skip_levels.max(0.0);
            skip_budget(if floor >= 0.0 { floor } else { 0.0 })
                * (levels / RenderOptions::DEFAULT_SKIP_LEVELS)
        };
        self.stats.light_budget = self.stats.light_budget.max(budget);
        // Nothing is skipped for an object of unknown extent.
        let sphere = bounds.filter(|_| !exhaustive).map(|b| b.sphere);
        let bound_at = |bound: &dyn Fn(&Sphere) -> f32| sphere.map_or(f32::INFINITY, |s| bound(&s));
        self.scratch_bounds.clear();
        for light in lights.directionals() {
            // No distance: only a light too dim for this material goes.
            let bound = light.intensity.max_element() * reflectance;
            self.scratch_bounds.push(bound_at(&|_| bound));
        }
        for light in lights.points() {
            self.scratch_bounds
                .push(bound_at(&|s| point_bound(light, s, reflectance)));
        }
        for light in lights.spots() {
            self.scratch_bounds
                .push(bound_at(&|s| spot_bound(light, s, reflectance)));
        }
        let skipped = skip_smallest(
            &self.scratch_bounds,
            budget,
            &mut self.scratch_order,
            &mut self.scratch_skip,
        );
        let (n_directional, n_point) = (lights.directionals().len(), lights.points().len());
        let start = self.indices.len() as u32;
        for i in 0..n_directional {
            if !self.scratch_skip[i] {
                self.indices.push(i as u32);
            }
        }
        let points_start = self.indices.len() as u32;
        for i in 0..n_point {
            if !self.scratch_skip[n_directional + i] {
                self.indices.push(i as u32);
            }
        }
        let spots_start = self.indices.len() as u32;
        for i in 0..lights.spots().len() {
            if !self.scratch_skip[n_directional + n_point + i] {
                self.indices.push(i as u32);
            }
        }
        draw.lights = ListRange {
            start,
            points: points_start,
            spots: spots_start,
            end: self.indices.len() as u32,
        };

        let listed = draw.lights.list(&self.indices);
        let evaluated = listed.len() as u64;
        self.stats.light_object_pairs_evaluated += evaluated;
        self.stats.light_object_pairs_skipped += lights.len() as u64 - evaluated;

        let any_light = !listed.is_empty();
        let shadowed = listed_shadowed(lights, listed);
        draw.terms = if exhaustive {
            DrawTerms {
                ambient: true,
                diffuse: true,
                specular: true,
                shadows: receives,
            }
        } else {
            DrawTerms {
                ambient: terms.ambient * lights.ambient() != Vec3::ZERO,
                diffuse: any_light && terms.diffuse != Vec3::ZERO,
                specular: any_light && terms.specular != Vec3::ZERO,
                shadows: receives && shadowed,
            }
        };
        let counts = &mut self.stats.terms;
        counts.ambient += u32::from(draw.terms.ambient);
        counts.diffuse += u32::from(draw.terms.diffuse);
        counts.specular += u32::from(draw.terms.specular);
        counts.shadows += u32::from(draw.terms.shadows);

        // Tiles pay off only where lights have a finite reach; affine
        // interpolation puts the lit point off the pixel's own ray, where
        // a screen-space bound no longer holds.
        let tiled = !exhaustive
            && draw.shading == Shading::Phong
            && input.options.interpolation == Interpolation::Perspective
            && (draw.terms.diffuse || draw.terms.specular)
            && listed.points.len() + listed.spots.len() > 0;
        match (tiled, bounds) {
            (true, Some(bounds)) => {
                // What the object's list left of the budget: a pixel misses
                // the object's skipped lights and its tile's together.
                let left = (budget - skipped).max(0.0);
                self.plan_tiles(draw, &bounds.aabb, reflectance, left, input)
            }
            _ => {
                draw.tiles = TileRect::whole_image(self.tile_ranges.len() as u32);
                self.tile_ranges.push(draw.lights);
            }
        }
    }

    /// The tile lists of a tiled draw whose world box is `aabb`, each
    /// leaving out at most `budget` of light.
    fn plan_tiles(
        &mut self,
        draw: &mut PlannedDraw,
        aabb: &Aabb,
        reflectance: f32,
        budget: f32,
        input: &PlanInput<'_>,
    ) {
        let (width, height) = (input.width, input.height);
        let lights = input.lights;
        let object = screen_rect(aabb, input.view_projection, width, height).unwrap_or(PixelRect {
            x0: 0,
            y0: 0,
            x1: width.saturating_sub(1),
            y1: height.saturating_sub(1),
        });
        let rect = TileRect {
            shift: LIGHT_TILE_SHIFT,
            x0: object.x0 >> LIGHT_TILE_SHIFT,
            y0: object.y0 >> LIGHT_TILE_SHIFT,
            x1: object.x1 >> LIGHT_TILE_SHIFT,
            y1: object.y1 >> LIGHT_TILE_SHIFT,
            first_range: self.tile_ranges.len() as u32,
        };
        draw.tiles = rect;

        // The object's list, copied: the tile lists are appended behind it.
        let ListRange {
            start: d0,
            points: p0,
            spots: s0,
            end,
        } = draw.lights;
        let [d0, p0, s0, end] = [d0, p0, s0, end].map(|i| i as usize);
        self.scratch_indices.clear();
        self.scratch_indices
            .extend_from_slice(&self.indices[d0..end]);
        let (p0, s0, end) = (p0 - d0, s0 - d0, end - d0);
        let listed = end as u64;
        let size = LIGHT_TILE_SIZE as f32;
        for ty in rect.y0..=rect.y1 {
            for tx in rect.x0..=rect.x1 {
                // The tile, one pixel wider on each side against rounding.
                let pixels = (
                    tx as f32 * size - 1.0,
                    ty as f32 * size - 1.0,
                    (tx + 1) as f32 * size + 1.0,
                    (ty + 1) as f32 * size + 1.0,
                );
                // No part of the object seen: no fragment here either;
                // the whole list keeps even a stray one exact.
                let sphere =
                    visible_part(aabb, input.inverse_view_projection, (width, height), pixels).map(
                        |part| Sphere {
                            center: part.center(),
                            radius: part.radius(),
                        },
                    );
                // The object's directional lights stay: their bound has no
                // distance, so no tile lowers it.
                self.scratch_bounds.clear();
                for &i in &self.scratch_indices[p0..s0] {
                    let light = &lights.points()[i as usize];
                    self.scratch_bounds.push(
                        sphere.map_or(f32::INFINITY, |s| point_bound(light, &s, reflectance)),
                    );
                }
                for &i in &self.scratch_indices[s0..end] {
                    let light = &lights.spots()[i as usize];
                    self.scratch_bounds
                        .push(sphere.map_or(f32::INFINITY, |s| spot_bound(light, &s, reflectance)));
                }
                skip_smallest(
                    &self.scratch_bounds,
                    budget,
                    &mut self.scratch_order,
                    &mut self.scratch_skip,
                );
                let start = self.indices.len() as u32;
                self.indices.extend_from_slice(&self.scratch_indices[..p0]);
                let points_start = self.indices.len() as u32;
                for (k, &i) in self.scratch_indices[p0..s0].iter().enumerate() {
                    if !self.scratch_skip[k] {
                        self.indices.push(i);
                    }
                }
                let spots_start = self.indices.len() as u32;
                for (k, &i) in self.scratch_indices[s0..end].iter().enumerate() {
                    if !self.scratch_skip[s0 - p0 + k] {
                        self.indices.push(i);
                    }
                }
                let tile_end = self.indices.len() as u32;
                self.tile_ranges.push(ListRange {
                    start,
                    points: points_start,
                    spots: spots_start,
                    end: tile_end,
                });
                let evaluated = u64::from(tile_end - start);
                self.stats.light_tile_pairs_evaluated += evaluated;
                self.stats.light_tile_pairs_skipped += listed - evaluated;
            }
        }
    }

    /// The planned entities, in query order.
    pub fn draws(&self) -> &[PlannedDraw] {
        &self.draws
    }

    /// The counters of this plan.
    pub fn stats(&self) -> &PlanStats {
        &self.stats
    }

    /// The lights `draw` evaluates (at every vertex, for flat and Gouraud).
    pub fn lights_of(&self, draw: &PlannedDraw) -> LightList<'_> {
        draw.lights.list(&self.indices)
    }

    /// The per-tile lights of `draw` (what Phong evaluates per pixel).
    pub fn tiles_of(&self, draw: &PlannedDraw) -> TileLights<'_> {
        TileLights::new(draw.tiles, &self.tile_ranges, &self.indices)
    }
}

/// Whether a light of `list` has its shadows on.
fn listed_shadowed(lights: &LightSet, list: LightList<'_>) -> bool {
    let slot = |shadow: Option<u32>| shadow.is_some();
    list.directionals
        .iter()
        .any(|&i| slot(lights.directionals()[i as usize].shadow))
        || list
            .points
            .iter()
            .any(|&i| slot(lights.points()[i as usize].shadow))
        || list
            .spots
            .iter()
            .any(|&i| slot(lights.spots()[i as usize].shadow))
}
