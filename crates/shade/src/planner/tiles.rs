//! Tiled light culling (as Forward+ renderers do): the screen is cut into
//! square tiles, and per tile an object keeps only the lights whose reach
//! can cover a pixel of it, so that a large floor under many short-reach
//! lights evaluates at each pixel only the few that get there.

use glam::{Mat4, Vec3};
use umbra_scene::Aabb;

use crate::light_set::LightList;

/// log2 of the tile size: tiles of 32×32 pixels, small enough that a
/// light reaching a few metres covers few of them at 1280×720, large
/// enough that the lists of a frame stay short to build.
pub const TILE_SHIFT: u32 = 5;

/// Tile side in pixels.
pub const TILE_SIZE: u32 = 1 << TILE_SHIFT;

/// The shift of a grid with one tile for the whole image (any pixel
/// coordinate below 2^31 shifts to 0).
pub(crate) const ONE_TILE_SHIFT: u32 = 31;

/// The tiles of one draw: an inclusive rectangle of tiles, one light list
/// per tile in row-major order starting at `first_range` of the plan's
/// tile ranges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct TileRect {
    pub shift: u32,
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
    pub first_range: u32,
}

impl TileRect {
    /// One tile for the whole image, its list the first range.
    pub fn one() -> Self {
        Self {
            shift: ONE_TILE_SHIFT,
            ..Self::default()
        }
    }

    /// Number of tiles.
    pub fn count(&self) -> usize {
        self.columns() as usize * (self.y1 - self.y0 + 1) as usize
    }

    pub fn columns(&self) -> u32 {
        self.x1 - self.x0 + 1
    }
}

/// Boundaries of a light list inside the plan's index array: directional
/// lights `[0]..[1]`, point lights `[1]..[2]`, spots `[2]..[3]`.
pub(crate) type ListRange = [u32; 4];

/// The list of `range` in `indices` (empty where out of range, which a
/// plan never produces).
#[inline(always)]
pub(crate) fn list_of<'a>(indices: &'a [u32], range: &ListRange) -> LightList<'a> {
    let part = |a: u32, b: u32| indices.get(a as usize..b as usize).unwrap_or(&[]);
    LightList {
        directionals: part(range[0], range[1]),
        points: part(range[1], range[2]),
        spots: part(range[2], range[3]),
    }
}

/// The per-tile light lists of one draw, as its fragment shader reads
/// them: a pixel finds its tile with two shifts, and its list in one
/// lookup.
#[derive(Debug, Clone, Copy)]
pub struct TileLights<'a> {
    rect: TileRect,
    ranges: &'a [ListRange],
    indices: &'a [u32],
}

impl<'a> TileLights<'a> {
    pub(crate) fn new(rect: TileRect, ranges: &'a [ListRange], indices: &'a [u32]) -> Self {
        let first = rect.first_range as usize;
        let ranges = ranges.get(first..first + rect.count()).unwrap_or(&[]);
        Self {
            rect,
            ranges,
            indices,
        }
    }

    /// The lights to evaluate at pixel (`x`, `y`). A pixel outside the
    /// draw's rectangle (which the planner makes cover every pixel the
    /// object can reach) takes the nearest tile's list.
    #[inline(always)]
    pub fn at(&self, x: u32, y: u32) -> LightList<'a> {
        let r = &self.rect;
        let column = (x >> r.shift).clamp(r.x0, r.x1) - r.x0;
        let row = (y >> r.shift).clamp(r.y0, r.y1) - r.y0;
        match self.ranges.get((row * r.columns() + column) as usize) {
            Some(range) => list_of(self.indices, range),
            None => LightList::default(),
        }
    }
}

/// The part of a world box that a rectangle of pixels can see: the
/// bounding box of the box's intersection with the rectangle's view
/// frustum slice (the pyramid of rays through the rectangle, or the prism
/// of an orthographic camera).
///
/// A fragment of an object in the tile is lit at a point of this part
/// (perspective-correct interpolation puts the lit point on the pixel's
/// ray), so a light that cannot reach it cannot reach the fragment.
pub(crate) fn visible_part(
    aabb: &Aabb,
    inverse_view_projection: Mat4,
    (width, height): (u32, u32),
    (left, top, right, bottom): (f32, f32, f32, f32),
) -> Option<Aabb> {
    let unproject = |px: f32, py: f32, depth: f32| {
        let ndc = Vec3::new(
            px / width as f32 * 2.0 - 1.0,
            1.0 - py / height as f32 * 2.0,
            depth,
        );
        inverse_view_projection.project_point3(ndc)
    };
    // The corner rays, counter-clockwise on screen: origin on the near
    // plane (depth 1 in reversed-Z), direction towards depth 0.5.
    let corners = [(left, top), (left, bottom), (right, bottom), (right, top)];
    let rays = corners.map(|(x, y)| {
        let origin = unproject(x, y, 1.0);
        (origin, unproject(x, y, 0.5) - origin)
    });
    let inside_point = unproject(0.5 * (left + right), 0.5 * (top + bottom), 0.75);
    if !rays.iter().all(|(o, d)| o.is_finite() && d.is_finite()) || !inside_point.is_finite() {
        return Some(*aabb);
    }
    // The four side planes, oriented so the inside is positive.
    let planes: [(Vec3, Vec3); 4] = std::array::from_fn(|k| {
        let (origin, direction) = rays[k];
        let next = rays[(k + 1) % 4].0;
        let mut normal = direction.cross(next - origin);
        if normal.dot(inside_point - origin) < 0.0 {
            normal = -normal;
        }
        (origin, normal)
    });
    let inside = |p: Vec3| {
        planes.iter().all(|&(origin, normal)| {
            let offset = p - origin;
            // Relative tolerance: rounding in the plane test must never
            // drop a point on the boundary.
            normal.dot(offset) >= -1e-4 * normal.length() * (offset.length() + 1.0)
        })
    };

    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let mut add = |p: Vec3| {
        min = min.min(p);
        max = max.max(p);
    };
    // Where the corner rays (as whole lines: a superset) cross the box.
    for &(origin, direction) in &rays {
        if let Some((t0, t1)) = clip_line(origin, direction, aabb) {
            add(origin + t0 * direction);
            add(origin + t1 * direction);
        }
    }
    // Box corners inside the slice.
    let box_corners = aabb.corners();
    for &corner in &box_corners {
        if inside(corner) {
            add(corner);
        }
    }
    // Where the box's edges cross a side plane inside the slice.
    for a in 0..8 {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b == a {
                continue;
            }
            let (p0, p1) = (box_corners[a], box_corners[b]);
            for &(origin, normal) in &planes {
                let (s0, s1) = (normal.dot(p0 - origin), normal.dot(p1 - origin));
                if (s0 < 0.0) != (s1 < 0.0) {
                    let p = p0 + (s0 / (s0 - s1)) * (p1 - p0);
                    if inside(p) {
                        add(p);
                    }
                }
            }
        }
    }
    (min.cmple(max).all()).then(|| Aabb {
        min: min.max(aabb.min),
        max: max.min(aabb.max),
    })
}

/// The parameter range where the line `origin + t · direction` lies in
/// `aabb` (slab method), `None` when it misses it.
fn clip_line(origin: Vec3, direction: Vec3, aabb: &Aabb) -> Option<(f32, f32)> {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    for axis in 0..3 {
        let (o, d) = (origin[axis], direction[axis]);
        let (lo, hi) = (aabb.min[axis], aabb.max[axis]);
        if d.abs() < 1e-30 {
            if o < lo || o > hi {
                return None;
            }
        } else {
            let (a, b) = ((lo - o) / d, (hi - o) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    (t0 <= t1 && t0.is_finite() && t1.is_finite()).then_some((t0, t1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::{Camera, Projection};

    /// The visible part of a floor under a tile must contain every floor
    /// point that projects into the tile, for both projections.
    #[test]
    fn the_visible_part_holds_every_point_seen_through_the_tile() {
        let floor = Aabb {
            min: Vec3::new(-10.0, -0.01, -10.0),
            max: Vec3::new(10.0, 0.01, 10.0),
        };
        let (width, height) = (320u32, 180u32);
        for projection in [
            Projection::Perspective { fov_y_deg: 50.0 },
            Projection::Orthographic { height: 12.0 },
        ] {
            let camera = Camera::new(
                Vec3::new(0.0, 6.0, 9.0),
                Vec3::ZERO,
                Vec3::Y,
                projection,
                0.1,
                100.0,
            )
            .unwrap();
            let vp = camera.view_projection(width as f32 / height as f32);
            let inverse = vp.inverse();
            let mut smaller = 0;
            for ty in 0..(height / TILE_SIZE + 1) {
                for tx in 0..(width / TILE_SIZE) {
                    let rect = (
                        (tx * TILE_SIZE) as f32,
                        (ty * TILE_SIZE) as f32,
                        ((tx + 1) * TILE_SIZE) as f32,
                        ((ty + 1) * TILE_SIZE) as f32,
                    );
                    let part = visible_part(&floor, inverse, (width, height), rect);
                    // Sample the floor; each point that lands in the tile
                    // must be in the part.
                    for i in 0..=200 {
                        for j in 0..=200 {
                            let p = Vec3::new(-10.0 + 0.1 * i as f32, 0.0, -10.0 + 0.1 * j as f32);
                            let clip = vp * p.extend(1.0);
                            let px = (clip.x / clip.w + 1.0) * 0.5 * width as f32;
                            let py = (1.0 - clip.y / clip.w) * 0.5 * height as f32;
                            if clip.w > 0.0
                                && px >= rect.0
                                && px < rect.2
                                && py >= rect.1
                                && py < rect.3
                            {
                                let part = part.expect("a point is seen: the part is not empty");
                                let grown = Aabb {
                                    min: part.min - 1e-3,
                                    max: part.max + 1e-3,
                                };
                                assert!(
                                    p.cmpge(grown.min).all() && p.cmple(grown.max).all(),
                                    "{projection:?} tile ({tx}, {ty}): {p} outside {part:?}"
                                );
                            }
                        }
                    }
                    if part.is_some_and(|b| (b.max - b.min).length() < 10.0) {
                        smaller += 1;
                    }
                }
            }
            assert!(
                smaller > 10,
                "{projection:?}: the parts are not tighter than the floor"
            );
        }
    }
}
