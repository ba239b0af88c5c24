//! Tiled light culling (as Forward+ renderers do): the screen is cut into
//! square tiles, and per tile an object keeps only the lights whose reach
//! can cover a pixel of it, so that a large floor under many short-reach
//! lights evaluates at each pixel only the few that get there. This module
//! finds the part of an object a tile can see; the lists themselves are
//! [`TileLights`](crate::TileLights).

use glam::{Mat4, Vec3};
use umbra_scene::Aabb;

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
    use crate::lights::LIGHT_TILE_SIZE as TILE_SIZE;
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
