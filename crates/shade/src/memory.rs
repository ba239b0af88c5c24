//! What rendering a world will allocate, estimated before anything is
//! allocated: the memory budget's side of the renderer.
//!
//! [`estimate`] adds up, from the world and the frame's size and options
//! alone, every allocation that grows with the scene:
//!
//! - the meshes (each shared mesh once);
//! - the framebuffer (colour and depth on padded tiles, the tiles' flags)
//!   and the 8-bit image it is encoded into;
//! - every shadowed light's map at its full size — texels, the min/max
//!   pyramid, the cache key's casters — plus the scratch one map pass
//!   shares (a face's depth target, the owner grid, the casters' world
//!   positions): a map stores only the window its casters cover, but the
//!   camera can move until that is the whole map, so the budget takes it
//!   whole;
//! - the per-draw buffers, which are reused from draw to draw and so cost
//!   what the largest mesh instance needs;
//! - the planner's per-tile light lists, at their bound: every object
//!   over every tile with every light.
//!
//! It is an upper bound of the renderer's own peak (tested against the
//! allocator's count on real scenes), not of the process's: thread stacks
//! and the loader's transient buffers are not in it.

use std::collections::HashSet;
use std::fmt;
use std::sync::Arc;

use hecs::World;
use umbra_raster::TILE_SIZE;
use umbra_scene::{Bytes, DirectionalLight, LightShadows, Mesh, MeshData, PointLight, SpotLight};

use crate::options::RenderOptions;

/// Bytes per framebuffer pixel: linear RGBA colour (16) and depth (4), on
/// tiles padded to whole [`TILE_SIZE`] squares.
const FRAMEBUFFER_BYTES_PER_PIXEL: u64 = 20;

/// Bytes per framebuffer tile: its colour and depth cleared flags.
const FRAMEBUFFER_BYTES_PER_TILE: u64 = 40;

/// Bytes per pixel of the encoded 8-bit image.
const ENCODED_BYTES_PER_PIXEL: u64 = 4;

/// Bytes per shadow-map texel: one `f32` depth.
const TEXEL_BYTES: u64 = 4;

/// Bytes per cell of the min/max depth pyramid (min, max and the owner
/// record), whose finest level has one cell per 8×8 texels.
const PYRAMID_BYTES_PER_CELL: u64 = 20;

/// Bytes per 8×8 block of the owner grid a map pass shares.
const OWNER_GRID_BYTES_PER_BLOCK: u64 = 12;

/// Bytes per caster in a map's cache key (entity, transform, mesh).
const CACHE_KEY_BYTES_PER_CASTER: u64 = 64;

/// Bytes per caster vertex a map pass holds in world space, for all of one
/// light's casters at once.
const CASTER_BYTES_PER_VERTEX: u64 = 12;

/// Bytes per vertex of one draw's reused buffers, in the worst pipeline
/// and with every pipeline's buffers kept at their peak: world position
/// and normal (24), clip position (16), the clip vertices of all three
/// attribute counts (16 + 32 + 48), vertex colours (12), the set-up corner
/// (32), the shadow pass's own vertex, outcode and texel position (29).
const DRAW_BYTES_PER_VERTEX: u64 = 209;

/// Bytes per triangle of one draw's reused buffers: the set-up triangle
/// (104), its attributes in the 3- and 6-attribute stores (36 + 72), the
/// face normal (12), a rewound copy of the indices (12), flat colour (16),
/// facing (4), a bin entry (4) and the shadow pass's face triangles (12).
const DRAW_BYTES_PER_TRIANGLE: u64 = 272;

/// Bytes per (object, light tile, light) of the planner's per-tile lists,
/// and per light tile of their ranges.
const LIST_BYTES_PER_ENTRY: u64 = 4;
const LIST_BYTES_PER_TILE: u64 = 16;

/// Side of the planner's light tiles, in pixels.
const LIGHT_TILE: u64 = 32;

/// One part of an estimate: what it is and how many bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MemoryItem {
    /// What it is, for a message: "shadow maps (64 point lights, 4096²
    /// texels × 6 faces)".
    pub what: String,
    /// Its bytes.
    pub bytes: u64,
}

/// What rendering a world will allocate, part by part, largest first.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct MemoryEstimate {
    /// The parts, largest first.
    pub items: Vec<MemoryItem>,
}

impl MemoryEstimate {
    /// The sum of the parts.
    pub fn total(&self) -> u64 {
        self.items
            .iter()
            .fold(0, |sum, i| sum.saturating_add(i.bytes))
    }

    /// `Ok` if the estimate fits `limit` bytes; otherwise what is too big
    /// and by how much.
    pub fn check(&self, limit: u64) -> Result<(), OverBudget> {
        let needed = self.total();
        if needed <= limit {
            return Ok(());
        }
        Err(OverBudget {
            needed,
            limit,
            items: self.items.clone(),
        })
    }

    fn push(&mut self, what: String, bytes: u64) {
        if bytes > 0 {
            self.items.push(MemoryItem { what, bytes });
        }
    }
}

/// A world whose rendering would need more memory than the limit allows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OverBudget {
    /// The estimated total.
    pub needed: u64,
    /// The limit.
    pub limit: u64,
    /// The estimate's parts, largest first.
    pub items: Vec<MemoryItem>,
}

/// Most parts an [`OverBudget`] message names.
const NAMED_ITEMS: usize = 3;

impl fmt::Display for OverBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rendering needs {}, over the {} memory limit by {}:",
            Bytes(self.needed),
            Bytes(self.limit),
            Bytes(self.needed - self.limit)
        )?;
        for (i, item) in self.items.iter().take(NAMED_ITEMS).enumerate() {
            let sep = if i == 0 { " " } else { ", " };
            write!(f, "{sep}{} {}", item.what, Bytes(item.bytes))?;
        }
        if self.items.len() > NAMED_ITEMS {
            let rest: u64 = self.items[NAMED_ITEMS..].iter().map(|i| i.bytes).sum();
            write!(f, ", the rest {}", Bytes(rest))?;
        }
        Ok(())
    }
}

impl std::error::Error for OverBudget {}

/// The shadow map of one light: its kind's name, faces and texels a side.
struct MapShape {
    kind: &'static str,
    faces: u64,
    size: u64,
}

/// What rendering `world` at `width` × `height` with `options` will
/// allocate (see the module's documentation for what is counted).
pub fn estimate(world: &World, width: u32, height: u32, options: &RenderOptions) -> MemoryEstimate {
    let mut estimate = MemoryEstimate::default();

    // Meshes, each shared mesh once; the largest instance sizes the
    // per-draw buffers.
    let mut seen: HashSet<*const MeshData> = HashSet::new();
    let (mut mesh_bytes, mut meshes, mut objects) = (0u64, 0u64, 0u64);
    let (mut all_vertices, mut largest_draw) = (0u64, 0u64);
    for mesh in world.query::<&Mesh>().iter() {
        objects += 1;
        let size = mesh.size();
        all_vertices = all_vertices.saturating_add(size.vertices);
        largest_draw = largest_draw.max(
            size.vertices
                .saturating_mul(DRAW_BYTES_PER_VERTEX)
                .saturating_add(size.triangles.saturating_mul(DRAW_BYTES_PER_TRIANGLE)),
        );
        if seen.insert(Arc::as_ptr(&mesh.0)) {
            meshes += 1;
            mesh_bytes = mesh_bytes.saturating_add(mesh.heap_bytes());
        }
    }
    estimate.push(
        format!("meshes ({meshes} for {objects} objects)"),
        mesh_bytes,
    );
    estimate.push("per-draw buffers (the largest object)".into(), largest_draw);

    // The framebuffer and the encoded image.
    let (w, h) = (u64::from(width), u64::from(height));
    let tile = u64::from(TILE_SIZE);
    let tiles = w.div_ceil(tile) * h.div_ceil(tile);
    estimate.push(
        format!("framebuffer ({width}×{height})"),
        tiles * tile * tile * FRAMEBUFFER_BYTES_PER_PIXEL
            + tiles * FRAMEBUFFER_BYTES_PER_TILE
            + w * h * ENCODED_BYTES_PER_PIXEL,
    );

    // Shadow maps, each whole; the pass's scratch at the largest.
    // Every non-ambient light: its kind, map faces and authored shadows.
    let mut lights: Vec<(&'static str, u64, LightShadows)> = Vec::new();
    lights.extend(
        world
            .query::<&DirectionalLight>()
            .iter()
            .map(|l| ("directional", 1, l.shadows)),
    );
    lights.extend(
        world
            .query::<&PointLight>()
            .iter()
            .map(|l| ("point", 6, l.shadows)),
    );
    lights.extend(
        world
            .query::<&SpotLight>()
            .iter()
            .map(|l| ("spot", 1, l.shadows)),
    );
    let maps: Vec<MapShape> = lights
        .iter()
        .filter_map(|&(kind, faces, authored)| {
            let s = options.shadows.apply(authored, kind == "directional");
            s.enabled.then(|| MapShape {
                kind,
                faces,
                size: u64::from(s.map_size),
            })
        })
        .collect();
    if !maps.is_empty() {
        let mut bytes = 0u64;
        let mut scratch = 0u64;
        for map in &maps {
            let blocked = map.size.div_ceil(4) * 4;
            let per_face =
                blocked * blocked * TEXEL_BYTES + pyramid_cells(map.size) * PYRAMID_BYTES_PER_CELL;
            bytes = bytes
                .saturating_add(map.faces * per_face)
                .saturating_add(objects.saturating_mul(CACHE_KEY_BYTES_PER_CASTER));
            let padded = map.size.div_ceil(tile) * tile;
            scratch = scratch.max(
                padded * padded * TEXEL_BYTES
                    + padded.div_ceil(tile).pow(2)
                    + map.faces * map.size.div_ceil(8).pow(2) * OWNER_GRID_BYTES_PER_BLOCK,
            );
        }
        scratch = scratch.saturating_add(all_vertices.saturating_mul(CASTER_BYTES_PER_VERTEX));
        // Each face checks for a moment that it leaves this much free.
        scratch = scratch.saturating_add(umbra_shadow::MAP_HEADROOM_BYTES as u64);
        estimate.push(shadow_maps_name(&maps), bytes);
        estimate.push("shadow pass scratch".into(), scratch);
    }

    // The planner's per-tile light lists, at their bound.
    let lights = lights.len() as u64;
    let light_tiles = w.div_ceil(LIGHT_TILE) * h.div_ceil(LIGHT_TILE);
    estimate.push(
        "light lists".into(),
        objects
            .saturating_mul(light_tiles)
            .saturating_mul(lights)
            .saturating_mul(LIST_BYTES_PER_ENTRY)
            .saturating_add(light_tiles * LIST_BYTES_PER_TILE),
    );

    estimate
        .items
        .sort_by(|a, b| b.bytes.cmp(&a.bytes).then_with(|| a.what.cmp(&b.what)));
    estimate
}

/// Cells of the min/max pyramid over one face of `size` texels a side:
/// levels of 8×8, 16×16, … texels a cell, down to a single cell.
fn pyramid_cells(size: u64) -> u64 {
    let mut cells = 0;
    let mut side = size.div_ceil(8);
    loop {
        cells += side * side;
        if side <= 1 {
            return cells;
        }
        side = side.div_ceil(2);
    }
}

/// "shadow maps (2 point lights, 2048² × 6 faces; 1 directional, 4096²)".
fn shadow_maps_name(maps: &[MapShape]) -> String {
    let mut groups: Vec<(&str, u64, u64, u64)> = Vec::new();
    for map in maps {
        match groups
            .iter_mut()
            .find(|(kind, size, _, _)| *kind == map.kind && *size == map.size)
        {
            Some(group) => group.3 += 1,
            None => groups.push((map.kind, map.size, map.faces, 1)),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|&(kind, size, faces, count)| {
            let lights = if count == 1 { "light" } else { "lights" };
            let faces = if faces > 1 {
                format!(" × {faces} faces")
            } else {
                String::new()
            };
            format!("{count} {kind} {lights}, {size}²{faces}")
        })
        .collect();
    format!("shadow maps ({})", parts.join("; "))
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use umbra_scene::{Attenuation, Transform, shapes};

    use super::*;

    #[test]
    fn the_pyramid_has_a_third_of_its_finest_level_again() {
        assert_eq!(pyramid_cells(8), 1);
        assert_eq!(pyramid_cells(16), 4 + 1);
        assert_eq!(
            pyramid_cells(2048),
            256 * 256 + 128 * 128 + 64 * 64 + 1024 + 256 + 64 + 16 + 4 + 1
        );
    }

    #[test]
    fn shared_meshes_count_once_and_every_shadowed_light_counts_whole() {
        let mut world = World::new();
        let mesh = Mesh::new(shapes::sphere(1.0, 64).unwrap());
        for i in 0..10 {
            world.spawn((
                Transform::from_translation(Vec3::X * i as f32),
                mesh.clone(),
            ));
        }
        let shadowed = LightShadows::new(true, 0.0)
            .unwrap()
            .with_map_size(1024)
            .unwrap();
        for _ in 0..3 {
            let mut light = PointLight::new(Vec3::Y, Vec3::ONE, Attenuation::default()).unwrap();
            light.shadows = shadowed;
            world.spawn((light,));
        }
        let options = RenderOptions::default();
        let estimate = estimate(&world, 640, 480, &options);
        let item = |prefix: &str| {
            estimate
                .items
                .iter()
                .find(|i| i.what.starts_with(prefix))
                .unwrap_or_else(|| panic!("no {prefix} in {estimate:?}"))
                .clone()
        };
        assert_eq!(item("meshes").what, "meshes (1 for 10 objects)");
        assert_eq!(item("meshes").bytes, mesh.heap_bytes());
        let maps = item("shadow maps");
        assert_eq!(maps.what, "shadow maps (3 point lights, 1024² × 6 faces)");
        let per_face = 1024 * 1024 * 4 + pyramid_cells(1024) * 20;
        assert_eq!(maps.bytes, 3 * (6 * per_face + 10 * 64));
        // Sorted, largest first, and the total is their sum.
        assert!(estimate.items.windows(2).all(|w| w[0].bytes >= w[1].bytes));
        assert_eq!(
            estimate.total(),
            estimate.items.iter().map(|i| i.bytes).sum::<u64>()
        );
        // Shadows off: no map at all.
        let mut off = options;
        off.shadows.quality = crate::ShadowQuality::Off;
        let without = super::estimate(&world, 640, 480, &off);
        assert!(without.items.iter().all(|i| !i.what.starts_with("shadow")));
    }

    #[test]
    fn over_the_limit_says_what_is_too_big_and_by_how_much() {
        let estimate = MemoryEstimate {
            items: vec![
                MemoryItem {
                    what: "shadow maps (64 point lights, 4096² × 6 faces)".into(),
                    bytes: 27 << 30,
                },
                MemoryItem {
                    what: "framebuffer (640×480)".into(),
                    bytes: 7 << 20,
                },
                MemoryItem {
                    what: "meshes (1 for 1 objects)".into(),
                    bytes: 3 << 20,
                },
                MemoryItem {
                    what: "light lists".into(),
                    bytes: 1 << 10,
                },
                MemoryItem {
                    what: "per-draw buffers".into(),
                    bytes: 1 << 10,
                },
            ],
        };
        assert!(estimate.check(estimate.total()).is_ok());
        let error = estimate.check(4 << 30).unwrap_err();
        assert_eq!(
            error.to_string(),
            "rendering needs 27.0 GiB, over the 4.0 GiB memory limit by 23.0 GiB: shadow maps \
             (64 point lights, 4096² × 6 faces) 27.0 GiB, framebuffer (640×480) 7.0 MiB, \
             meshes (1 for 1 objects) 3.0 MiB, the rest 2.0 KiB"
        );
    }
}
