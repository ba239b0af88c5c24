//! Faces in 3D: the plane of the Newell normal (docs/MODEL.md §2).
//!
//! The Newell normal of a face is the sum of the cross products of its
//! consecutive corners, twice the face's vector area. It is defined for any
//! face, planar or not, and for a planar face it is the face's normal with
//! the length of twice its area. Its component along an axis is twice the
//! signed area of the face projected along that axis.
//!
//! A face is triangulated in projection along the axis where that component
//! is largest: the projection that shrinks the face least. Dropping a
//! coordinate is exact (no rounding, unlike projecting onto an orthonormal
//! basis), so corners that are collinear in 3D stay exactly collinear. The
//! projected polygon is then triangulated with the winding the normal's sign
//! gives it, so every output triangle's normal points the same way as the
//! Newell normal: triangles keep the face's front side.

use glam::{DVec2, DVec3, Vec3};

use super::TriangulateError;
use super::ring::Winding;

/// The coordinate a face's projection drops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DroppedAxis {
    X,
    Y,
    Z,
}

/// How to project a face into the plane of its Newell normal.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NewellProjection {
    dropped: DroppedAxis,
    /// The winding of the projected face; counter-clockwise when the Newell
    /// normal points along the positive dropped axis.
    pub winding: Winding,
}

impl NewellProjection {
    /// Checks the face and picks its projection. The checks come in the same
    /// order as for 2D input: non-finite coordinates, too few distinct
    /// corners, then zero area (a zero Newell normal).
    pub(crate) fn new(points: &[Vec3]) -> Result<Self, TriangulateError> {
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(TriangulateError::NonFinite { index });
        }
        let distinct = distinct_corners(points);
        if distinct < 3 {
            return Err(TriangulateError::TooFewPoints { distinct });
        }

        let normal = newell_normal(points);
        let magnitude = normal.abs();
        let (dropped, along_dropped) = if magnitude.z >= magnitude.x && magnitude.z >= magnitude.y {
            (DroppedAxis::Z, normal.z)
        } else if magnitude.x >= magnitude.y {
            (DroppedAxis::X, normal.x)
        } else {
            (DroppedAxis::Y, normal.y)
        };
        if along_dropped == 0.0 {
            return Err(TriangulateError::ZeroArea);
        }
        Ok(Self {
            dropped,
            winding: Winding::of_sign(along_dropped),
        })
    }

    /// The face corner `p` in the projection plane. The two kept coordinates
    /// are taken in cyclic order (y, z), (z, x), (x, y), so the projected
    /// signed area is the Newell normal's dropped component over two.
    #[inline]
    pub(crate) fn project(&self, p: Vec3) -> DVec2 {
        let p = p.as_dvec3();
        match self.dropped {
            DroppedAxis::X => DVec2::new(p.y, p.z),
            DroppedAxis::Y => DVec2::new(p.z, p.x),
            DroppedAxis::Z => DVec2::new(p.x, p.y),
        }
    }
}

/// Distinct corners once consecutive repeats (and a last corner repeating
/// the first) are merged.
fn distinct_corners(points: &[Vec3]) -> usize {
    let mut count = 0;
    let mut last: Option<Vec3> = None;
    for &p in points {
        if last != Some(p) {
            count += 1;
            last = Some(p);
        }
    }
    if count > 1 && last == points.first().copied() {
        count -= 1;
    }
    count
}

/// The Newell normal, Σ qᵢ × qᵢ₊₁, in `f64`. Taking corners relative to the
/// first one changes nothing in exact arithmetic but avoids cancellation for
/// faces far from the origin; products of `f32` values are exact in `f64`.
pub(crate) fn newell_normal(points: &[Vec3]) -> DVec3 {
    let origin = points[0].as_dvec3();
    let mut normal = DVec3::ZERO;
    let mut previous = points[points.len() - 1].as_dvec3() - origin;
    for p in points {
        let current = p.as_dvec3() - origin;
        normal += previous.cross(current);
        previous = current;
    }
    normal
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_table() {
        // (face, dropped axis, winding in the projection)
        let square =
            |f: fn(f32, f32) -> Vec3| vec![f(0.0, 0.0), f(1.0, 0.0), f(1.0, 1.0), f(0.0, 1.0)];
        let cases = [
            (
                square(|u, v| Vec3::new(u, v, 5.0)),
                DroppedAxis::Z,
                Winding::CounterClockwise,
            ),
            (
                square(|u, v| Vec3::new(v, u, 5.0)),
                DroppedAxis::Z,
                Winding::Clockwise,
            ),
            (
                square(|u, v| Vec3::new(2.0, u, v)),
                DroppedAxis::X,
                Winding::CounterClockwise,
            ),
            (
                square(|u, v| Vec3::new(v, -1.0, u)),
                DroppedAxis::Y,
                Winding::CounterClockwise,
            ),
            (
                square(|u, v| Vec3::new(u, -1.0, v)),
                DroppedAxis::Y,
                Winding::Clockwise,
            ),
        ];
        for (face, dropped, winding) in cases {
            let projection = NewellProjection::new(&face).expect("valid face");
            assert_eq!(projection.dropped, dropped, "{face:?}");
            assert_eq!(projection.winding, winding, "{face:?}");
        }
    }

    #[test]
    fn newell_normal_is_twice_the_vector_area() {
        let face = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 3.0, 0.0),
            Vec3::new(0.0, 3.0, 0.0),
        ];
        assert_eq!(newell_normal(&face), DVec3::new(0.0, 0.0, 12.0));
    }

    #[test]
    fn degenerate_faces_are_rejected() {
        let collinear = [Vec3::ZERO, Vec3::ONE, Vec3::splat(2.0)];
        let repeated = [Vec3::ZERO, Vec3::X, Vec3::ZERO];
        let nan = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::NAN, 0.0)];
        assert_eq!(
            NewellProjection::new(&collinear).err(),
            Some(TriangulateError::ZeroArea)
        );
        assert_eq!(
            NewellProjection::new(&repeated).err(),
            Some(TriangulateError::TooFewPoints { distinct: 2 })
        );
        assert_eq!(
            NewellProjection::new(&nan).err(),
            Some(TriangulateError::NonFinite { index: 2 })
        );
    }
}
