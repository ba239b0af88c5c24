//! Frustum culling and screen footprints: whether an object's box can
//! meet the view volume, and which pixels a box can cover.

use glam::{Mat4, Vec3};
use umbra_scene::{Aabb, Transform};

use super::light_cull::Sphere;

/// An object's bounds in world space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldBounds {
    /// The box around the transformed corners of the mesh's box.
    pub aabb: Aabb,
    /// The sphere around that box.
    pub sphere: Sphere,
}

impl WorldBounds {
    /// The bounds of a mesh with local box `local` placed by `transform`;
    /// `None` when they are not finite (a NaN or infinite transform), in
    /// which case nothing may be skipped for the object.
    pub fn new(local: Aabb, transform: &Transform) -> Option<Self> {
        let model = transform.matrix();
        let aabb = Aabb::around(local.corners().map(|c| model.transform_point3(c)))?;
        let sphere = Sphere {
            center: aabb.center(),
            radius: aabb.radius(),
        };
        (aabb.min.is_finite() && aabb.max.is_finite() && sphere.radius.is_finite())
            .then_some(Self { aabb, sphere })
    }
}

/// A rectangle of pixels, inclusive, or empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left column.
    pub x0: u32,
    /// Top row.
    pub y0: u32,
    /// Right column (inclusive).
    pub x1: u32,
    /// Bottom row (inclusive).
    pub y1: u32,
}

/// Pixels of margin around a projected footprint, against the snapping
/// of vertices to 1/256 pixel and rounding in the projection.
const MARGIN_PX: f32 = 2.0;

/// The pixels of a `width`×`height` image that points of `aabb` can
/// project to: the bounding rectangle of its projected corners, widened
/// by a margin. The whole image when a corner is at or behind the eye
/// plane (its projection is unbounded) or anything is not finite; `None`
/// when the footprint lies outside the image.
pub fn screen_rect(
    aabb: &Aabb,
    view_projection: Mat4,
    width: u32,
    height: u32,
) -> Option<PixelRect> {
    let full = PixelRect {
        x0: 0,
        y0: 0,
        x1: width.saturating_sub(1),
        y1: height.saturating_sub(1),
    };
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for corner in aabb.corners() {
        let clip = view_projection * corner.extend(1.0);
        // The raster core clips at w = 1e-5; anything nearer the eye
        // plane projects anywhere.
        if clip.w <= 1e-5 || !clip.is_finite() {
            return Some(full);
        }
        let ndc = clip.truncate() / clip.w;
        min = min.min(ndc);
        max = max.max(ndc);
    }
    // NDC to pixels, y flipped (ARCHITECTURE.md, conventions).
    let (w, h) = (width as f32, height as f32);
    let left = (min.x + 1.0) * 0.5 * w - MARGIN_PX;
    let right = (max.x + 1.0) * 0.5 * w + MARGIN_PX;
    let top = (1.0 - max.y) * 0.5 * h - MARGIN_PX;
    let bottom = (1.0 - min.y) * 0.5 * h + MARGIN_PX;
    if !(left.is_finite() && right.is_finite() && top.is_finite() && bottom.is_finite()) {
        return Some(full);
    }
    if right < 0.0 || bottom < 0.0 || left > w || top > h {
        return None;
    }
    let clamp = |v: f32, limit: u32| (v.max(0.0) as u32).min(limit);
    Some(PixelRect {
        x0: clamp(left.floor(), full.x1),
        y0: clamp(top.floor(), full.y1),
        x1: clamp(right.ceil(), full.x1),
        y1: clamp(bottom.ceil(), full.y1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::{Camera, Projection};

    fn camera(projection: Projection) -> Mat4 {
        Camera::new(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            projection,
            0.1,
            100.0,
        )
        .unwrap()
        .view_projection(1.0)
    }

    fn cube(center: Vec3, half: f32) -> Aabb {
        Aabb {
            min: center - half,
            max: center + half,
        }
    }

    #[test]
    fn boxes_in_and_out_of_view() {
        let perspective = camera(Projection::Perspective { fov_y_deg: 60.0 });
        let ortho = camera(Projection::Orthographic { height: 4.0 });
        // (view-projection, box, in view)
        let cases = [
            (perspective, cube(Vec3::ZERO, 1.0), true),
            (perspective, cube(Vec3::new(0.0, 0.0, 10.0), 1.0), false), // behind
            (perspective, cube(Vec3::new(0.0, 0.0, 5.0), 1.0), true),   // eye inside
            (perspective, cube(Vec3::new(20.0, 0.0, 0.0), 1.0), false),
            (perspective, cube(Vec3::new(0.0, 0.0, -200.0), 1.0), false), // past far
            (ortho, cube(Vec3::new(2.5, 0.0, 0.0), 0.6), true),           // straddles the edge
            (ortho, cube(Vec3::new(2.7, 0.0, 0.0), 0.6), false),
        ];
        for (i, (vp, aabb, expected)) in cases.into_iter().enumerate() {
            assert_eq!(aabb.may_meet_clip_volume(vp), expected, "case {i}");
        }
    }

    #[test]
    fn footprints_cover_the_projection() {
        let vp = camera(Projection::Orthographic { height: 4.0 });
        // The unit box spans NDC [−0.5, 0.5]: pixels 25..75 of 100.
        let rect = screen_rect(&cube(Vec3::ZERO, 1.0), vp, 100, 100).unwrap();
        assert_eq!(
            rect,
            PixelRect {
                x0: 23,
                y0: 23,
                x1: 77,
                y1: 77
            }
        );
        assert_eq!(
            screen_rect(&cube(Vec3::new(10.0, 0.0, 0.0), 1.0), vp, 100, 100),
            None
        );
        let perspective = camera(Projection::Perspective { fov_y_deg: 60.0 });
        let around_eye = screen_rect(&cube(Vec3::new(0.0, 0.0, 5.0), 1.0), perspective, 64, 32);
        assert_eq!(
            around_eye,
            Some(PixelRect {
                x0: 0,
                y0: 0,
                x1: 63,
                y1: 31
            })
        );
    }
}
