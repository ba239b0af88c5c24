//! Faces in 3D: the plane of the Newell normal (docs/MODEL.md §2).
//!
//! The Newell normal of a face is the sum of the cross products of its
//! consecutive corners, twice the face's vector area. It is defined for any
//! face, planar or not, and for a planar face it is the face's normal with
//! the length of twice its area. Its component along an axis is twice the
//! signed area of the face projected along that axis.
//!
//! A face is first triangulated in projection along the axis where that
//! component is largest: the projection that shrinks the face least.
//! Dropping a coordinate is exact (no rounding, unlike projecting onto an
//! orthonormal basis), so corners that are collinear in 3D stay exactly
//! collinear. The projected polygon is then triangulated with the winding
//! the normal's sign gives it, so every output triangle's normal points the
//! same way as the Newell normal: triangles keep the face's front side.
//!
//! A planar face projects along any axis it does not contain without
//! folding, but a face that is not planar can fold: the projection along an
//! axis keeps each triangle's area along that axis, and a triangle tilted
//! far from the Newell normal (the fold of a bent quad, as a scan's quads
//! are) can have that area of the opposite sign. The fold then makes the
//! projected polygon cross itself, and part of the face would be lost — or
//! merely turn a corner the wrong way, and give a triangle that faces
//! against the normal. So a face whose axis projection does not give its
//! full n − 2 triangles, all facing along the normal, is projected again
//! onto the plane at right angles to the Newell normal itself
//! ([`FaceProjection::Normal`]), which keeps each triangle's area along
//! that normal: a bent face that is simple seen from its normal comes out
//! whole, every triangle facing its way. That projection rounds (in
//! `f64`), which only matters where the exact one failed.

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
    /// The Newell normal, for [`FaceProjection::Normal`].
    normal: DVec3,
}

/// One of the two projections of a face ([`NewellProjection`]).
#[derive(Clone, Copy, Debug)]
pub(crate) enum FaceProjection {
    /// Along the axis of the Newell normal's largest component: exact.
    Axis,
    /// Onto the plane at right angles to the Newell normal, in the
    /// orthonormal basis `(u, v)` with `u × v` along the normal, taken
    /// from `origin` (a corner of the face, so that far-off faces keep
    /// their precision): rounded, but it does not fold a bent face.
    Normal { origin: DVec3, u: DVec3, v: DVec3 },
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
            normal,
        })
    }

    /// The basis of [`FaceProjection::Normal`]: `u`, `v` orthonormal and at
    /// right angles to the Newell normal, `u × v` along it, so that the
    /// projected face winds counter-clockwise; coordinates taken from
    /// `origin`.
    pub(crate) fn normal_basis(&self, origin: Vec3) -> FaceProjection {
        let n = self.normal.normalize();
        // Any vector not along n: the axis of its smallest component.
        let a = n.abs();
        let helper = if a.x <= a.y && a.x <= a.z {
            DVec3::X
        } else if a.y <= a.z {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let u = helper.cross(n).normalize();
        let v = n.cross(u);
        FaceProjection::Normal {
            origin: origin.as_dvec3(),
            u,
            v,
        }
    }

    /// How many of `triangles` (indices into `points`) face against the
    /// Newell normal: their own normal's component along it is not
    /// positive (in `f64`, where the corners' differences are exact).
    pub(crate) fn facing_away(&self, points: &[Vec3], triangles: &[[u32; 3]]) -> usize {
        triangles
            .iter()
            .filter(|t| {
                let [a, b, c] = t.map(|i| points[i as usize].as_dvec3());
                (b - a).cross(c - a).dot(self.normal) <= 0.0
            })
            .count()
    }

    /// The two triangles of a quad `points` split along the diagonal whose
    /// triangle facing least along the Newell normal faces it most (0–2,
    /// on a tie), in the quad's order.
    pub(crate) fn folded_quad(&self, points: &[Vec3]) -> [[u32; 3]; 2] {
        let along = |[a, b, c]: [u32; 3]| {
            let [a, b, c] = [a, b, c].map(|i| points[i as usize].as_dvec3());
            (b - a).cross(c - a).normalize_or_zero().dot(self.normal)
        };
        let first = [[0, 1, 2], [0, 2, 3]];
        let second = [[0, 1, 3], [1, 2, 3]];
        let worst = |pair: &[[u32; 3]; 2]| along(pair[0]).min(along(pair[1]));
        if worst(&second) > worst(&first) {
            second
        } else {
            first
        }
    }

    /// The face corner `p` in the plane of `projection`; the winding of
    /// the projected face is [`Self::winding`] along the axis and
    /// counter-clockwise on the normal's plane.
    #[inline]
    pub(crate) fn project_by(&self, projection: &FaceProjection, p: Vec3) -> DVec2 {
        match projection {
            FaceProjection::Axis => self.project(p),
            FaceProjection::Normal { origin, u, v } => {
                let p = p.as_dvec3() - *origin;
                DVec2::new(p.dot(*u), p.dot(*v))
            }
        }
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
