//! The true surfaces of the built-in shapes — sphere, plane, cube, torus —
//! that their triangles approximate: a ray meets the surface itself, and
//! the normal is the surface's own (docs/MODEL.md §12.2).
//!
//! Each shape is intersected in its object space, where it is centred on
//! the origin. An affine map keeps the ray parameter (`M(o + t·d) = Mo +
//! t·Md`), so the `t` found there is the world's; normals go back by the
//! inverse transpose, and the side a ray meets keeps its sign under a
//! mirroring transform (`d_world · M⁻ᵀn = d_local · n`).

use glam::{DMat3, DMat4, DVec3};
use umbra_scene::Shape;

use crate::geometry::Hit;

/// A shape's surface in its object space.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Sphere { radius: f64 },
    Plane { half: f64 },
    Cube { half: f64 },
    Torus { major: f64, minor: f64 },
}

/// A built-in shape placed in the world.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AnalyticShape {
    kind: Kind,
    to_local: DMat4,
    normal_to_world: DMat3,
    /// Index of the object in the scene's surfaces.
    pub object: u32,
}

impl AnalyticShape {
    /// `shape` placed by the model matrix `model`, or `None` where the
    /// matrix has no inverse (a flattened shape: its triangles stand in).
    pub fn new(shape: &Shape, model: DMat4, object: u32) -> Option<Self> {
        let kind = match *shape {
            Shape::Sphere { radius, .. } => Kind::Sphere {
                radius: f64::from(radius),
            },
            Shape::Plane { size, .. } => Kind::Plane {
                half: f64::from(size) / 2.0,
            },
            Shape::Cube { size } => Kind::Cube {
                half: f64::from(size) / 2.0,
            },
            Shape::Torus {
                major_radius,
                minor_radius,
                ..
            } => Kind::Torus {
                major: f64::from(major_radius),
                minor: f64::from(minor_radius),
            },
        };
        let linear = DMat3::from_mat4(model);
        let det = linear.determinant();
        if !(det.is_finite() && det.abs() > f64::MIN_POSITIVE) {
            return None;
        }
        let to_local = model.inverse();
        to_local.is_finite().then(|| Self {
            kind,
            to_local,
            normal_to_world: linear.inverse().transpose(),
            object,
        })
    }

    /// The world box around the shape: its object-space box's corners
    /// placed by the inverse of `to_local`.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let half = match self.kind {
            Kind::Sphere { radius } => DVec3::splat(radius),
            Kind::Plane { half } => DVec3::new(half, 0.0, half),
            Kind::Cube { half } => DVec3::splat(half),
            Kind::Torus { major, minor } => DVec3::new(major + minor, minor, major + minor),
        };
        let model = self.to_local.inverse();
        let mut lo = DVec3::INFINITY;
        let mut hi = DVec3::NEG_INFINITY;
        for k in 0..8 {
            let corner = DVec3::new(
                if k & 1 == 0 { -half.x } else { half.x },
                if k & 2 == 0 { -half.y } else { half.y },
                if k & 4 == 0 { -half.z } else { half.z },
            );
            let p = model.transform_point3(corner);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }

    /// The nearest point where `origin + t · dir` meets the surface for
    /// `t` in (`t_min`, `t_max`), and whether it meets the outside.
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        let o = self.to_local.transform_point3(origin);
        let d = self.to_local.transform_vector3(dir);
        let (t, front) = match self.kind {
            Kind::Sphere { radius } => sphere(o, d, radius, t_min, t_max)?,
            Kind::Plane { half } => plane(o, d, half, t_min, t_max)?,
            Kind::Cube { half } => cube(o, d, half, t_min, t_max)?,
            Kind::Torus { major, minor } => torus(o, d, major, minor, t_min, t_max)?,
        };
        Some(Hit {
            t,
            b1: 0.0,
            b2: 0.0,
            front,
        })
    }

    /// The unit world normal, pointing out, at the world point `x` on the
    /// surface (zero where it has none, as at the torus's axis).
    pub fn normal(&self, x: DVec3) -> DVec3 {
        let p = self.to_local.transform_point3(x);
        let n = match self.kind {
            Kind::Sphere { .. } => p,
            Kind::Plane { .. } => DVec3::Y,
            Kind::Cube { .. } => {
                // The face whose plane the point lies nearest.
                let a = p.abs();
                if a.x >= a.y && a.x >= a.z {
                    DVec3::new(p.x.signum(), 0.0, 0.0)
                } else if a.y >= a.z {
                    DVec3::new(0.0, p.y.signum(), 0.0)
                } else {
                    DVec3::new(0.0, 0.0, p.z.signum())
                }
            }
            Kind::Torus { major, .. } => {
                // From the tube's centre circle to the point.
                let rho = (p.x * p.x + p.z * p.z).sqrt();
                if rho > 0.0 {
                    let k = 1.0 - major / rho;
                    DVec3::new(p.x * k, p.y, p.z * k)
                } else {
                    DVec3::ZERO
                }
            }
        };
        (self.normal_to_world * n).normalize_or_zero()
    }
}

/// The ray's interval inside the sphere of `radius` about the origin, as
/// parameters of the ray `o + t·d`, if it meets it: the roots of
/// `a t² + 2b t + c` with `a = d·d`, `b = o·d`, `c = |o|² − r²`.
fn sphere_interval(o: DVec3, d: DVec3, radius: f64) -> Option<(f64, f64)> {
    let a = d.length_squared();
    if !(a > 0.0 && a.is_finite()) {
        return None;
    }
    let b = o.dot(d);
    // b² − ac = a (r² − |o − d b/a|²): through the ray's nearest point to
    // the centre, which keeps its precision far from the sphere.
    let nearest = o - d * (b / a);
    let disc = a * (radius * radius - nearest.length_squared());
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    // The root of larger magnitude by the sum, the other by Vieta: no
    // cancellation between −b and the square root.
    let q = -(b + b.signum() * disc.sqrt());
    if q == 0.0 {
        // Tangent at the ray's origin.
        return Some((0.0, 0.0));
    }
    let (x, y) = (q / a, (o.length_squared() - radius * radius) / q);
    Some((x.min(y), x.max(y)))
}

fn sphere(o: DVec3, d: DVec3, radius: f64, t_min: f64, t_max: f64) -> Option<(f64, bool)> {
    let (t0, t1) = sphere_interval(o, d, radius)?;
    if t0 > t_min && t0 < t_max {
        Some((t0, true))
    } else if t1 > t_min && t1 < t_max {
        Some((t1, false))
    } else {
        None
    }
}

fn plane(o: DVec3, d: DVec3, half: f64, t_min: f64, t_max: f64) -> Option<(f64, bool)> {
    if d.y == 0.0 || !d.y.is_finite() {
        return None;
    }
    let t = -o.y / d.y;
    if !(t > t_min && t < t_max) {
        return None;
    }
    let p = o + d * t;
    (p.x.abs() <= half && p.z.abs() <= half).then_some((t, d.y < 0.0))
}

fn cube(o: DVec3, d: DVec3, half: f64, t_min: f64, t_max: f64) -> Option<(f64, bool)> {
    let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        if d[k] == 0.0 {
            // Parallel to this slab: inside it or never.
            if o[k].abs() > half {
                return None;
            }
            continue;
        }
        let a = (-half - o[k]) / d[k];
        let b = (half - o[k]) / d[k];
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    if near.is_nan() || far.is_nan() || near > far {
        return None;
    }
    if near > t_min && near < t_max {
        Some((near, true))
    } else if far > t_min && far < t_max {
        Some((far, false))
    } else {
        None
    }
}

/// The torus `(√(x² + z²) − R)² + y² = r²`: the first root of the quartic
/// `(|p|² + R² − r²)² − 4R²(x² + z²)` along the ray within its bounding
/// sphere, found by isolating the roots between those of its derivatives
/// and bisecting each sign change — slow, but certain to find the first
/// crossing (only a ray that touches the surface without crossing it can
/// be missed, a set of no area).
fn torus(
    o: DVec3,
    d: DVec3,
    major: f64,
    minor: f64,
    t_min: f64,
    t_max: f64,
) -> Option<(f64, bool)> {
    let (enter, exit) = sphere_interval(o, d, major + minor)?;
    let scale = d.length();
    // From a little before the bounding sphere, strictly outside the
    // torus, so that a crossing at the sphere itself (the outer equator)
    // is a sign change inside the interval.
    let margin = 1e-6 * (major + minor) / scale;
    let (lo, hi) = ((enter - margin).max(t_min), exit.min(t_max));
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return None;
    }
    // In a unit direction from the interval's start, so the coefficients
    // are of the torus's own size.
    let u = d / scale;
    let start = o + d * lo;
    let length = (hi - lo) * scale;
    let b = start.dot(u);
    let k = start.length_squared() + major * major - minor * minor;
    let four_r2 = 4.0 * major * major;
    let a2 = u.x * u.x + u.z * u.z;
    let a1 = start.x * u.x + start.z * u.z;
    let a0 = start.x * start.x + start.z * start.z;
    // Coefficients of s⁰ … s⁴, s the distance along u from `start`.
    let quartic = [
        k * k - four_r2 * a0,
        4.0 * b * k - 2.0 * four_r2 * a1,
        4.0 * b * b + 2.0 * k - four_r2 * a2,
        4.0 * b,
        1.0,
    ];
    // The first crossing strictly after the interval's start.
    let s = first_root(&quartic, 0.0, length)?;
    let t = lo + s / scale;
    if !(t > t_min && t < t_max) {
        return None;
    }
    // Outside the torus the polynomial is positive: a crossing from
    // positive to negative enters it.
    let slope = eval(&derivative(&quartic), s);
    Some((t, slope < 0.0))
}

/// `p(x)` for coefficients of x⁰, x¹, … (Horner).
fn eval(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

/// The coefficients of `p′`.
fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(i, &c)| c * i as f64)
        .collect()
}

/// The points in [`lo`, `hi`] where `p` changes sign, in order: the roots
/// of `p′` split the interval into pieces on which `p` is monotone, and
/// each piece whose ends differ in sign holds one root, bisected to the
/// precision of `f64`.
fn roots(p: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    if p.len() <= 1 {
        return Vec::new();
    }
    let mut ends = vec![lo];
    ends.extend(roots(&derivative(p), lo, hi));
    ends.push(hi);
    let mut out = Vec::new();
    for pair in ends.windows(2) {
        if let Some(root) = bisect(p, pair[0], pair[1]) {
            out.push(root);
        }
    }
    out
}

/// The first root of `p` in (`lo`, `hi`] at which it changes sign, if
/// any (a root at `lo` itself does not count).
fn first_root(p: &[f64], lo: f64, hi: f64) -> Option<f64> {
    let mut ends = vec![lo];
    ends.extend(roots(&derivative(p), lo, hi));
    ends.push(hi);
    ends.windows(2)
        .find_map(|pair| bisect(p, pair[0], pair[1]).filter(|&r| r > lo))
}

/// The root of `p` in [`a`, `b`] if `p(a)` and `p(b)` differ in sign (or
/// one is zero), by bisection until the interval stops shrinking.
fn bisect(p: &[f64], mut a: f64, mut b: f64) -> Option<f64> {
    let (mut fa, fb) = (eval(p, a), eval(p, b));
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if fa.signum() == fb.signum() || fa.is_nan() || fb.is_nan() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        let fm = eval(p, mid);
        if fm == 0.0 {
            return Some(mid);
        }
        if fm.signum() == fa.signum() {
            a = mid;
            fa = fm;
        } else {
            b = mid;
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(shape: Shape, model: DMat4) -> AnalyticShape {
        AnalyticShape::new(&shape, model, 0).unwrap()
    }

    /// A ray down the x axis meets each shape where its equation says,
    /// from the outside, and from the inside at the far side.
    #[test]
    fn rays_meet_each_surface_where_its_equation_says() {
        let origin = DVec3::new(-10.0, 0.0, 0.0);
        let cases = [
            (
                Shape::Sphere {
                    radius: 2.0,
                    segments: 3,
                },
                8.0,
            ),
            (Shape::Cube { size: 3.0 }, 8.5),
            (
                Shape::Torus {
                    major_radius: 2.0,
                    minor_radius: 0.5,
                    segments: 3,
                    sides: 3,
                },
                7.5,
            ),
        ];
        for (s, expected) in cases {
            let placed = shape(s, DMat4::IDENTITY);
            let hit = placed
                .intersect(origin, DVec3::X, 0.0, f64::INFINITY)
                .unwrap();
            assert!((hit.t - expected).abs() < 1e-12, "{s:?}: {}", hit.t);
            assert!(hit.front, "{s:?}");
            let x = origin + DVec3::X * hit.t;
            assert!((placed.normal(x) - DVec3::NEG_X).length() < 1e-12, "{s:?}");
        }
        // The torus's second crossing is the tube's inner wall, from inside.
        let torus = shape(cases[2].0, DMat4::IDENTITY);
        let hit = torus
            .intersect(origin, DVec3::X, 7.5 + 1e-9, f64::INFINITY)
            .unwrap();
        assert!((hit.t - 8.5).abs() < 1e-12 && !hit.front, "{}", hit.t);
        // Through the hole: the next is the far tube, from outside.
        let hit = torus
            .intersect(origin, DVec3::X, 8.5 + 1e-9, f64::INFINITY)
            .unwrap();
        assert!((hit.t - 11.5).abs() < 1e-12 && hit.front, "{}", hit.t);
        // Straight down the axis the torus is missed.
        assert!(
            torus
                .intersect(DVec3::new(0.0, 10.0, 0.0), DVec3::NEG_Y, 0.0, 100.0)
                .is_none()
        );
    }

    /// A scaled, turned and moved torus is met where the world's copy of
    /// its equation is zero, with the gradient's direction as normal.
    #[test]
    fn placed_shapes_keep_the_ray_parameter_and_the_normal() {
        let model = DMat4::from_scale_rotation_translation(
            DVec3::new(1.5, 0.7, 1.2),
            glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.8, 1.1),
            DVec3::new(0.4, -1.0, 2.0),
        );
        let torus = shape(
            Shape::Torus {
                major_radius: 1.0,
                minor_radius: 0.3,
                segments: 3,
                sides: 3,
            },
            model,
        );
        let implicit = |x: DVec3| {
            let p = model.inverse().transform_point3(x);
            let rho = (p.x * p.x + p.z * p.z).sqrt();
            (rho - 1.0).powi(2) + p.y * p.y - 0.09
        };
        let mut hits = 0;
        for k in 0..400 {
            let a = k as f64 * 0.0157;
            let origin = DVec3::new(5.0 * a.cos(), 3.0 * (0.7 * a).sin(), 5.0 * a.sin());
            let dir = DVec3::new(0.4, -1.0, 2.0) - origin + DVec3::new(0.3 * a.sin(), 0.0, 0.0);
            let Some(hit) = torus.intersect(origin, dir, 0.0, f64::INFINITY) else {
                continue;
            };
            hits += 1;
            let x = origin + dir * hit.t;
            // Grazing rays meet the quartic near a double root, where its
            // root is known to about √ε of the torus's size.
            assert!(implicit(x).abs() < 1e-7, "{k}: {}", implicit(x));
            // The normal is the implicit function's gradient, outward.
            let h = 1e-6;
            let n = torus.normal(x);
            let grad = DVec3::new(
                implicit(x + DVec3::X * h) - implicit(x - DVec3::X * h),
                implicit(x + DVec3::Y * h) - implicit(x - DVec3::Y * h),
                implicit(x + DVec3::Z * h) - implicit(x - DVec3::Z * h),
            )
            .normalize();
            assert!((n - grad).length() < 1e-5, "{k}: {n} vs {grad}");
            assert_eq!(hit.front, dir.dot(n) < 0.0, "{k}");
            // Nothing nearer: the implicit function keeps its sign before.
            let before = implicit(origin);
            for step in 1..50 {
                let y = origin + dir * (hit.t * step as f64 / 50.0);
                assert_eq!(implicit(y).signum(), before.signum(), "{k} at {step}");
            }
        }
        assert!(hits > 100, "{hits}");
    }

    /// A shadow ray leaving the surface outward finds no second crossing
    /// of a convex shape, and the torus's own far side where it is there.
    #[test]
    fn rays_leaving_a_surface_do_not_meet_it_again() {
        let sphere = shape(
            Shape::Sphere {
                radius: 1.0,
                segments: 3,
            },
            DMat4::IDENTITY,
        );
        let x = DVec3::new(0.6, 0.8, 0.0);
        assert!(
            sphere
                .intersect(x, DVec3::new(0.3, 1.0, 0.2), 1e-9, f64::INFINITY)
                .is_none()
        );
        let torus = shape(
            Shape::Torus {
                major_radius: 1.0,
                minor_radius: 0.25,
                segments: 3,
                sides: 3,
            },
            DMat4::IDENTITY,
        );
        // From the inner equator towards the axis: across the hole, the
        // tube on the other side.
        let inner = DVec3::new(0.75, 0.0, 0.0);
        let hit = torus
            .intersect(inner, DVec3::NEG_X, 1e-9, f64::INFINITY)
            .unwrap();
        assert!((hit.t - 1.5).abs() < 1e-12 && hit.front, "{}", hit.t);
        // From the top, straight up: nothing.
        let top = DVec3::new(1.0, 0.25, 0.0);
        assert!(
            torus
                .intersect(top, DVec3::Y, 1e-9, f64::INFINITY)
                .is_none()
        );
    }

    #[test]
    fn roots_are_found_in_order() {
        // (x − 1)(x − 2)(x − 3)(x − 4) = x⁴ − 10x³ + 35x² − 50x + 24.
        let p = [24.0, -50.0, 35.0, -10.0, 1.0];
        let found = roots(&p, 0.0, 10.0);
        assert_eq!(found.len(), 4);
        for (r, expected) in found.iter().zip([1.0, 2.0, 3.0, 4.0]) {
            assert!((r - expected).abs() < 1e-12, "{found:?}");
        }
        // A root at the start does not count.
        assert!((first_root(&p, 1.0, 10.0).unwrap() - 2.0).abs() < 1e-12);
        assert!(first_root(&p, 4.5, 10.0).is_none());
    }
}
