//! Rays and triangles in `f64`.

use glam::DVec3;

/// A world-space triangle of the scene, wound counter-clockwise seen from
/// its front (a mirroring transform already re-wound), with its vertex
/// normals and the object it belongs to.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Triangle {
    pub p: [DVec3; 3],
    /// World vertex normals, unit or zero.
    pub n: [DVec3; 3],
    /// The unit face normal `(p1 − p0) × (p2 − p0)`, zero for a triangle
    /// of no area.
    pub face: DVec3,
    /// Index of the object in the scene's surfaces.
    pub object: u32,
}

/// Where a ray meets a triangle: the ray parameter, the barycentric
/// weights of the second and third corner, and whether the ray met the
/// front (the side the face normal points to).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hit {
    pub t: f64,
    pub b1: f64,
    pub b2: f64,
    pub front: bool,
}

/// Barycentric slack: a ray through a shared edge meets both triangles
/// (whichever is found first is as good as the other) rather than
/// slipping between them through rounding.
const EDGE_SLACK: f64 = 1e-12;

impl Triangle {
    /// Where `origin + t · dir` meets the triangle for `t` in
    /// (`t_min`, `t_max`), if it does (Möller and Trumbore, "Fast, minimum
    /// storage ray/triangle intersection", 1997). A ray in the triangle's
    /// plane, or a triangle of no area, meets nothing.
    #[inline]
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        let e1 = self.p[1] - self.p[0];
        let e2 = self.p[2] - self.p[0];
        let pvec = dir.cross(e2);
        // det = e1 · (dir × e2) = −dir · (e1 × e2): positive when the ray
        // travels against the face normal, i.e. meets the front.
        let det = e1.dot(pvec);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let tvec = origin - self.p[0];
        let b1 = tvec.dot(pvec) * inv;
        if !(-EDGE_SLACK..=1.0 + EDGE_SLACK).contains(&b1) {
            return None;
        }
        let qvec = tvec.cross(e1);
        let b2 = dir.dot(qvec) * inv;
        if b2 < -EDGE_SLACK || b1 + b2 > 1.0 + EDGE_SLACK {
            return None;
        }
        let t = e2.dot(qvec) * inv;
        (t > t_min && t < t_max).then_some(Hit {
            t,
            b1,
            b2,
            front: det > 0.0,
        })
    }

    /// The point with barycentric weights (1 − b1 − b2, b1, b2).
    #[inline]
    pub fn point(&self, b1: f64, b2: f64) -> DVec3 {
        self.p[0] * (1.0 - b1 - b2) + self.p[1] * b1 + self.p[2] * b2
    }

    /// The vertex normals interpolated with the same weights (not
    /// renormalized).
    #[inline]
    pub fn normal(&self, b1: f64, b2: f64) -> DVec3 {
        self.n[0] * (1.0 - b1 - b2) + self.n[1] * b1 + self.n[2] * b2
    }

    /// The smallest box around the triangle.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let lo = self.p[0].min(self.p[1]).min(self.p[2]);
        let hi = self.p[0].max(self.p[1]).max(self.p[2]);
        (lo, hi)
    }
}

/// Whether the ray `origin + t · dir`, `t` in [`t_min`, `t_max`], meets
/// the box `lo..hi` (the slab test; a zero direction component is an
/// infinite reciprocal, which the min/max handle).
#[inline]
pub(crate) fn ray_meets_box(
    origin: DVec3,
    inv_dir: DVec3,
    t_min: f64,
    t_max: f64,
    lo: DVec3,
    hi: DVec3,
) -> bool {
    let a = (lo - origin) * inv_dir;
    let b = (hi - origin) * inv_dir;
    let (mut near, mut far) = (t_min, t_max);
    for k in 0..3 {
        // 0 · ∞ (a ray in a slab's plane, along it) is NaN: that slab
        // does not limit the ray.
        if a[k].is_nan() || b[k].is_nan() {
            continue;
        }
        near = near.max(a[k].min(b[k]));
        far = far.min(a[k].max(b[k]));
    }
    near <= far
}

/// A unit vector `w`'s two companions: `(e1, e2, w)` right-handed and
/// orthonormal (Duff et al., "Building an Orthonormal Basis, Revisited",
/// 2017).
pub(crate) fn frame(w: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(w.z);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    (
        DVec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x),
        DVec3::new(b, sign + w.y * w.y * a, -w.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_triangle() -> Triangle {
        Triangle {
            p: [DVec3::ZERO, DVec3::X, DVec3::Y],
            n: [DVec3::Z; 3],
            face: DVec3::Z,
            object: 0,
        }
    }

    /// A ray down the z axis meets the triangle at the expected point and
    /// weights, from the front; from below, it meets the back.
    #[test]
    fn rays_meet_the_triangle_where_they_should() {
        let tri = unit_triangle();
        let hit = tri
            .intersect(DVec3::new(0.25, 0.5, 2.0), -DVec3::Z, 0.0, 10.0)
            .unwrap();
        assert!((hit.t - 2.0).abs() < 1e-15 && hit.front);
        assert!((hit.b1 - 0.25).abs() < 1e-15 && (hit.b2 - 0.5).abs() < 1e-15);
        assert_eq!(tri.point(hit.b1, hit.b2), DVec3::new(0.25, 0.5, 0.0));
        let back = tri
            .intersect(DVec3::new(0.25, 0.5, -1.0), DVec3::Z, 0.0, 10.0)
            .unwrap();
        assert!(!back.front);
        // Outside, beyond t_max, and in the plane.
        assert!(
            tri.intersect(DVec3::new(0.8, 0.8, 1.0), -DVec3::Z, 0.0, 10.0)
                .is_none()
        );
        assert!(
            tri.intersect(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z, 0.0, 0.5)
                .is_none()
        );
        assert!(
            tri.intersect(DVec3::new(-1.0, 0.2, 0.0), DVec3::X, 0.0, 10.0)
                .is_none()
        );
    }

    /// A ray through the shared edge of two triangles meets at least one.
    #[test]
    fn no_ray_slips_through_a_shared_edge() {
        let a = unit_triangle();
        let b = Triangle {
            p: [DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            ..a
        };
        for k in 1..1000 {
            let s = k as f64 / 1000.0;
            // Aimed from aside at the point of the edge, so that rounding
            // puts it on either side.
            let target = DVec3::new(s, 1.0 - s, 0.0);
            let start = target + DVec3::new(0.3, -0.2, 2.0);
            let dir = target - start;
            let met = [a, b]
                .iter()
                .any(|t| t.intersect(start, dir, 0.0, 100.0).is_some());
            assert!(met, "edge point {s}");
        }
    }

    /// The slab test accepts rays through the box and rejects the rest,
    /// axis-parallel rays included.
    #[test]
    fn the_slab_test_sees_the_box() {
        let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
        let inv = |d: DVec3| d.recip();
        let o = DVec3::new(0.0, 0.0, 5.0);
        assert!(ray_meets_box(o, inv(-DVec3::Z), 0.0, 10.0, lo, hi));
        assert!(!ray_meets_box(o, inv(DVec3::Z), 0.0, 10.0, lo, hi));
        assert!(!ray_meets_box(o, inv(-DVec3::Z), 0.0, 3.0, lo, hi));
        let beside = DVec3::new(2.0, 0.0, 5.0);
        assert!(!ray_meets_box(beside, inv(-DVec3::Z), 0.0, 10.0, lo, hi));
        // On a face's plane, along it.
        let on = DVec3::new(1.0, 0.0, 5.0);
        assert!(ray_meets_box(on, inv(-DVec3::Z), 0.0, 10.0, lo, hi));
    }

    /// The frame is orthonormal and right-handed for any unit vector.
    #[test]
    fn the_frame_is_orthonormal() {
        for w in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            DVec3::new(1.0, -2.0, 0.3).normalize(),
        ] {
            let (e1, e2) = frame(w);
            assert!((e1.length() - 1.0).abs() < 1e-14 && (e2.length() - 1.0).abs() < 1e-14);
            assert!(e1.dot(e2).abs() < 1e-14 && e1.dot(w).abs() < 1e-14);
            assert!((e1.cross(e2) - w).length() < 1e-14);
        }
    }
}
