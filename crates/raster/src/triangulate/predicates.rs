//! The orientation predicate, with an exactly correct sign.
//!
//! Ear clipping decides everything (convex or reflex corner, is a vertex inside
//! an ear) from the sign of one determinant. Plain `f64` evaluation gets that
//! sign wrong for nearly collinear points, and the collinear runs docs/MODEL.md §2 asks
//! for are exactly the case where the true value is zero. So the determinant is
//! evaluated in `f64` with Shewchuk's error bound ("Adaptive Precision
//! Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997), and
//! only when the bound cannot vouch for the sign is it recomputed exactly with
//! floating-point expansions. The exact path is rare and allocation-free.
//!
//! Exactness assumes no product overflows or underflows; `ring` scales
//! input with extreme coordinates by a power of two (exact), which rules out
//! overflow. Underflow needs coordinate differences below about 1e-154,
//! beside coordinates of 1e-121 or more: far below anything meaningful.

use glam::DVec2;

/// Unit roundoff of `f64` (2⁻⁵³).
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Shewchuk's bound on the error of the plain `f64` determinant, relative to
/// the sum of the magnitudes of its two products.
const ORIENT_ERROR_BOUND: f64 = (3.0 + 16.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF;

/// Twice the signed area of the triangle `(a, b, c)`.
///
/// The sign is exact: positive when `a → b → c` turns counter-clockwise
/// (y up), negative when clockwise, zero exactly when the points are
/// collinear. The magnitude is the `f64` estimate (exact to within rounding of
/// the largest expansion component on the slow path).
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let det_left = (a.x - c.x) * (b.y - c.y);
    let det_right = (a.y - c.y) * (b.x - c.x);
    let det = det_left - det_right;

    // When the two products have opposite signs (or one is zero) there is no
    // cancellation and the rounded result has the right sign.
    let det_sum = if det_left > 0.0 {
        if det_right <= 0.0 {
            return det;
        }
        det_left + det_right
    } else if det_left < 0.0 {
        if det_right >= 0.0 {
            return det;
        }
        -det_left - det_right
    } else {
        return det;
    };

    let error_bound = ORIENT_ERROR_BOUND * det_sum;
    if det >= error_bound || -det >= error_bound {
        return det;
    }
    orient_exact(a, b, c)
}

/// Exact point-in-closed-triangle tests of many points against one
/// counter-clockwise triangle, the inner loop of every ear test.
///
/// Each edge's side test is the orientation determinant in edge-function
/// form, `edge × (p − corner)`, with the edge vectors computed once. Its
/// rounding error is below 4ε·(|edge.x|·height + |edge.y|·width) for any
/// point in the triangle's bounding box; beyond twice that, the sign is
/// certain, and only points closer to an edge line than that go to
/// [`orient`]. That keeps the common case (a point clearly outside) to two
/// multiplications per edge.
pub(crate) struct ClosedTriangle {
    corners: [DVec2; 3],
    edges: [DVec2; 3],
    error_bounds: [f64; 3],
}

impl ClosedTriangle {
    /// The triangle `(a, b, c)`, which must be counter-clockwise.
    #[inline]
    pub(crate) fn new(a: DVec2, b: DVec2, c: DVec2) -> Self {
        let size = a.max(b).max(c) - a.min(b).min(c);
        let corners = [a, b, c];
        let edges = [b - a, c - b, a - c];
        let error_bounds =
            edges.map(|edge| 8.0 * UNIT_ROUNDOFF * (edge.x.abs() * size.y + edge.y.abs() * size.x));
        Self {
            corners,
            edges,
            error_bounds,
        }
    }

    /// Whether `p`, which must lie in the triangle's bounding box, lies in
    /// the closed triangle. Exact.
    #[inline]
    pub(crate) fn contains(&self, p: DVec2) -> bool {
        for i in 0..3 {
            let (corner, edge) = (self.corners[i], self.edges[i]);
            let side = edge.x * (p.y - corner.y) - edge.y * (p.x - corner.x);
            if side < -self.error_bounds[i] {
                return false;
            }
            if side <= self.error_bounds[i] && orient(corner, self.corners[(i + 1) % 3], p) < 0.0 {
                return false;
            }
        }
        true
    }
}

/// The exact determinant, as the largest component of a floating-point
/// expansion (whose sign is the sign of the exact sum).
#[cold]
fn orient_exact(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    // Each difference is represented exactly as head + tail.
    let (acx, acx_tail) = two_diff(a.x, c.x);
    let (bcx, bcx_tail) = two_diff(b.x, c.x);
    let (acy, acy_tail) = two_diff(a.y, c.y);
    let (bcy, bcy_tail) = two_diff(b.y, c.y);

    // (acx + acx_tail)(bcy + bcy_tail) − (acy + acy_tail)(bcx + bcx_tail),
    // multiplied out into eight exact products.
    let products = [
        (acx, bcy),
        (acx, bcy_tail),
        (acx_tail, bcy),
        (acx_tail, bcy_tail),
        (-acy, bcx),
        (-acy, bcx_tail),
        (-acy_tail, bcx),
        (-acy_tail, bcx_tail),
    ];
    let mut sum = Expansion::default();
    for (p, q) in products {
        let (high, low) = two_product(p, q);
        sum.add(low);
        sum.add(high);
    }
    sum.most_significant()
}

/// A nonoverlapping floating-point expansion, smallest component first: the
/// exact sum of its components. Sixteen slots hold the sum of the sixteen
/// terms `orient_exact` adds (growing by one term adds at most one component).
#[derive(Default)]
struct Expansion {
    components: [f64; 16],
    len: usize,
}

impl Expansion {
    /// Adds `value` exactly (Shewchuk's Grow-Expansion with zero elimination).
    fn add(&mut self, value: f64) {
        let mut carry = value;
        let mut kept = 0;
        for i in 0..self.len {
            let (sum, error) = two_sum(carry, self.components[i]);
            carry = sum;
            if error != 0.0 {
                self.components[kept] = error;
                kept += 1;
            }
        }
        if carry != 0.0 && kept < self.components.len() {
            self.components[kept] = carry;
            kept += 1;
        }
        self.len = kept;
    }

    /// The largest component; it carries the sign of the whole sum.
    fn most_significant(&self) -> f64 {
        if self.len == 0 {
            0.0
        } else {
            self.components[self.len - 1]
        }
    }
}

/// `a + b` as a rounded sum and its exact error (Knuth's Two-Sum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let sum = a + b;
    let b_virtual = sum - a;
    let a_virtual = sum - b_virtual;
    (sum, (a - a_virtual) + (b - b_virtual))
}

/// `a − b` as a rounded difference and its exact error (Two-Diff).
#[inline]
fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let difference = a - b;
    let b_virtual = a - difference;
    let a_virtual = difference + b_virtual;
    (difference, (a - a_virtual) + (b_virtual - b))
}

/// `a · b` as a rounded product and its exact error; the fused multiply-add
/// computes `a · b − product` with a single rounding, which is exact here.
#[inline]
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let product = a * b;
    (product, a.mul_add(b, -product))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact orientation of points with integer coordinates, for reference.
    fn orient_i128(a: (i64, i64), b: (i64, i64), c: (i64, i64)) -> i128 {
        let (ax, ay, bx, by, cx, cy) = (
            a.0 as i128,
            a.1 as i128,
            b.0 as i128,
            b.1 as i128,
            c.0 as i128,
            c.1 as i128,
        );
        (ax - cx) * (by - cy) - (ay - cy) * (bx - cx)
    }

    fn sign(value: f64) -> i8 {
        (value > 0.0) as i8 - (value < 0.0) as i8
    }

    fn v(p: (i64, i64)) -> DVec2 {
        DVec2::new(p.0 as f64, p.1 as f64)
    }

    #[test]
    fn sign_matches_integer_arithmetic_on_large_integers() {
        // Coordinates near 2^52 make every product inexact in f64, so the
        // plain determinant is useless and the exact path decides.
        let base = 1i64 << 52;
        let cases = [
            ((base, base), (base + 1, base + 1), (base + 2, base + 2)),
            ((base, base), (base + 1, base + 1), (base + 2, base + 3)),
            ((base, base), (base + 3, base + 1), (base + 6, base + 2)),
            ((base, base + 1), (base + 3, base + 1), (base + 6, base + 2)),
            ((-base, base), (base, -base), (0, 0)),
            ((-base, base), (base, -base), (1, 0)),
            ((-base, base), (base, -base), (0, -1)),
        ];
        for (a, b, c) in cases {
            let expected = orient_i128(a, b, c).signum() as i8;
            assert_eq!(
                sign(orient(v(a), v(b), v(c))),
                expected,
                "{a:?} {b:?} {c:?}"
            );
            // The predicate is antisymmetric under swapping two points.
            assert_eq!(sign(orient(v(b), v(a), v(c))), -expected);
        }
    }

    #[test]
    fn nearly_collinear_grid_is_consistent() {
        // Shewchuk's classic failure case for naive evaluation: points
        // (0.5 + i·ε, 0.5 + j·ε) against the line through (12, 12) and (24, 24).
        // The exact sign is the sign of (j − i) (points above y = x are left).
        let ulp = f64::EPSILON / 2.0;
        let a = DVec2::new(12.0, 12.0);
        let b = DVec2::new(24.0, 24.0);
        for i in 0..64 {
            for j in 0..64 {
                let p = DVec2::new(0.5 + i as f64 * ulp, 0.5 + j as f64 * ulp);
                let expected = (j as i64 - i as i64).signum() as i8;
                assert_eq!(sign(orient(a, b, p)), expected, "i={i} j={j}");
            }
        }
    }

    #[test]
    fn closed_triangle_agrees_with_orient() {
        // Points on, near and off the edges of a few triangles, including
        // ones whose edges pass within an ulp of the points.
        let triangles = [
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(4.0, 0.0),
                DVec2::new(0.0, 4.0),
            ],
            [
                DVec2::new(0.1, 0.2),
                DVec2::new(0.7, 0.3),
                DVec2::new(0.3, 0.9),
            ],
            [
                DVec2::new(1e-3, 1e-3),
                DVec2::new(3.0, 1e-3 + 1e-16),
                DVec2::new(1.5, 2.0),
            ],
        ];
        let ulp = f64::EPSILON;
        for [a, b, c] in triangles {
            let triangle = ClosedTriangle::new(a, b, c);
            let min = a.min(b).min(c);
            let max = a.max(b).max(c);
            let mut probes = vec![
                a,
                b,
                c,
                (a + b) / 2.0,
                (b + c) / 2.0,
                (c + a) / 2.0,
                (a + b + c) / 3.0,
            ];
            for t in 0..=40 {
                let f = t as f64 / 40.0;
                for (p, q) in [(a, b), (b, c), (c, a)] {
                    let on = p.lerp(q, f);
                    probes.extend([
                        on,
                        on + DVec2::splat(ulp),
                        on - DVec2::splat(ulp),
                        on * (1.0 + ulp),
                    ]);
                }
            }
            for p in probes
                .into_iter()
                .filter(|p| p.cmpge(min).all() && p.cmple(max).all())
            {
                let expected =
                    orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0;
                assert_eq!(triangle.contains(p), expected, "{p} in {a} {b} {c}");
            }
        }
    }

    #[test]
    fn expansion_sums_exactly() {
        let mut sum = Expansion::default();
        for value in [1e30, 1.0, -1e30, 1e-30, -1.0] {
            sum.add(value);
        }
        assert_eq!(sum.most_significant(), 1e-30);
    }
}
