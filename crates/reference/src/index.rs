//! Which primitives — triangles, and in analytic mode the built-in
//! shapes' true surfaces — a ray meets: an R*-tree (the `rstar` crate)
//! over their boxes, searched with the ray's slab test, nearest hit or
//! any hit.

use std::cell::Cell;

use glam::DVec3;
use rstar::{AABB, RTree, RTreeObject, SelectionFunction};

use crate::analytic::AnalyticShape;
use crate::geometry::{Hit, Triangle, ray_meets_box};

/// What a ray can meet.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Primitive {
    /// A mesh triangle.
    Triangle(Triangle),
    /// A built-in shape's exact surface.
    Shape(AnalyticShape),
}

impl Primitive {
    /// Index of its object in the scene's surfaces.
    pub fn object(&self) -> u32 {
        match self {
            Primitive::Triangle(t) => t.object,
            Primitive::Shape(s) => s.object,
        }
    }

    /// Whether it is flat, so that no ray from a point on it can meet it
    /// again (a curved surface can shadow itself).
    pub fn is_flat(&self) -> bool {
        matches!(self, Primitive::Triangle(_))
    }

    /// Where `origin + t · dir` meets it for `t` in (`t_min`, `t_max`).
    #[inline]
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        match self {
            Primitive::Triangle(t) => t.intersect(origin, dir, t_min, t_max),
            Primitive::Shape(s) => s.intersect(origin, dir, t_min, t_max),
        }
    }

    /// The smallest box around it (or one around that).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            Primitive::Triangle(t) => t.bounds(),
            Primitive::Shape(s) => s.bounds(),
        }
    }

    /// The unit normal of the surface itself at its point `x` (the face
    /// normal of a triangle, a shape's own), on its front side.
    pub fn geometric_normal(&self, x: DVec3) -> DVec3 {
        match self {
            Primitive::Triangle(t) => t.face,
            Primitive::Shape(s) => s.normal(x),
        }
    }

    /// The point `hit` of the ray `origin + t · dir` found on it, and the
    /// unit normal there on its front side (docs/MODEL.md §7.3: a
    /// triangle's interpolated normal renormalized, else its face normal;
    /// a shape's own normal).
    pub fn surface_at(&self, origin: DVec3, dir: DVec3, hit: &Hit) -> (DVec3, DVec3) {
        match self {
            Primitive::Triangle(t) => {
                let x = t.point(hit.b1, hit.b2);
                let n = t.normal(hit.b1, hit.b2);
                let length2 = n.length_squared();
                let n = if length2 > 1e-12 && length2.is_finite() {
                    n / length2.sqrt()
                } else {
                    t.face
                };
                (x, n)
            }
            Primitive::Shape(s) => {
                let x = origin + dir * hit.t;
                (x, s.normal(x))
            }
        }
    }
}

/// One primitive's box in the tree.
#[derive(Debug, Clone, Copy)]
struct Leaf {
    primitive: u32,
    lo: [f64; 3],
    hi: [f64; 3],
}

impl RTreeObject for Leaf {
    type Envelope = AABB<[f64; 3]>;

    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners(self.lo, self.hi)
    }
}

/// The scene's primitives and the tree over them.
#[derive(Debug)]
pub(crate) struct SceneIndex {
    primitives: Vec<Primitive>,
    tree: RTree<Leaf>,
}

/// A ray as the searches take it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ray {
    pub origin: DVec3,
    pub dir: DVec3,
    pub t_min: f64,
    pub t_max: f64,
}

/// The search for the nearest hit: a node is opened only if the ray meets
/// its box before the nearest hit so far, so the search narrows as it
/// goes.
struct Nearest<'a, F> {
    ray: Ray,
    inv_dir: DVec3,
    primitives: &'a [Primitive],
    accept: F,
    best: Cell<Option<(Hit, u32)>>,
}

impl<F: Fn(&Primitive, &Hit) -> bool> SelectionFunction<Leaf> for &Nearest<'_, F> {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 3]>) -> bool {
        let t_max = self.best.get().map_or(self.ray.t_max, |(hit, _)| hit.t);
        let (lo, hi) = (envelope.lower(), envelope.upper());
        ray_meets_box(
            self.ray.origin,
            self.inv_dir,
            self.ray.t_min,
            t_max,
            DVec3::from(lo),
            DVec3::from(hi),
        )
    }

    fn should_unpack_leaf(&self, leaf: &Leaf) -> bool {
        let best = self.best.get();
        let t_max = best.map_or(self.ray.t_max, |(hit, _)| hit.t);
        let primitive = &self.primitives[leaf.primitive as usize];
        let Some(hit) = primitive.intersect(self.ray.origin, self.ray.dir, self.ray.t_min, t_max)
        else {
            return false;
        };
        if !(self.accept)(primitive, &hit) {
            return false;
        }
        // On a tie the primitive drawn first (the lower index: objects in
        // query order, triangles in mesh order) stays, as the depth test
        // keeps the first of two equal depths.
        let better = match best {
            None => true,
            Some((b, index)) => hit.t < b.t || (hit.t == b.t && leaf.primitive < index),
        };
        if better {
            self.best.set(Some((hit, leaf.primitive)));
        }
        false
    }
}

/// The search for any hit: stops at the first triangle `accept` takes.
struct Any<'a, F> {
    ray: Ray,
    inv_dir: DVec3,
    primitives: &'a [Primitive],
    accept: F,
}

impl<F: Fn(u32, &Primitive) -> bool> SelectionFunction<Leaf> for Any<'_, F> {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 3]>) -> bool {
        let (lo, hi) = (envelope.lower(), envelope.upper());
        ray_meets_box(
            self.ray.origin,
            self.inv_dir,
            self.ray.t_min,
            self.ray.t_max,
            DVec3::from(lo),
            DVec3::from(hi),
        )
    }

    fn should_unpack_leaf(&self, leaf: &Leaf) -> bool {
        let primitive = &self.primitives[leaf.primitive as usize];
        (self.accept)(leaf.primitive, primitive)
            && primitive
                .intersect(
                    self.ray.origin,
                    self.ray.dir,
                    self.ray.t_min,
                    self.ray.t_max,
                )
                .is_some()
    }
}

/// The search for every primitive whose box meets a region, given as a
/// test on boxes.
struct Within<F> {
    meets: F,
}

impl<F: Fn(DVec3, DVec3) -> bool> SelectionFunction<Leaf> for Within<F> {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 3]>) -> bool {
        (self.meets)(DVec3::from(envelope.lower()), DVec3::from(envelope.upper()))
    }

    fn should_unpack_leaf(&self, leaf: &Leaf) -> bool {
        (self.meets)(DVec3::from(leaf.lo), DVec3::from(leaf.hi))
    }
}

impl SceneIndex {
    /// The index of `primitives` (those whose box is not finite, as a
    /// triangle with a non-finite corner, are left out: no ray meets
    /// them).
    pub fn new(primitives: Vec<Primitive>) -> Self {
        let leaves = primitives
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let (lo, hi) = p.bounds();
                (lo.is_finite() && hi.is_finite()).then(|| Leaf {
                    primitive: i as u32,
                    lo: lo.to_array(),
                    hi: hi.to_array(),
                })
            })
            .collect();
        Self {
            primitives,
            tree: RTree::bulk_load(leaves),
        }
    }

    /// The primitives, by index.
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    /// The nearest hit of `ray` that `accept` takes, and its primitive.
    pub fn nearest(
        &self,
        ray: Ray,
        accept: impl Fn(&Primitive, &Hit) -> bool,
    ) -> Option<(Hit, u32)> {
        let search = Nearest {
            ray,
            inv_dir: ray.dir.recip(),
            primitives: &self.primitives,
            accept,
            best: Cell::new(None),
        };
        // The leaves do the work; none is returned.
        self.tree
            .locate_with_selection_function(&search)
            .for_each(drop);
        search.best.get()
    }

    /// Whether `ray` meets any primitive that `accept` takes (by index).
    pub fn any(&self, ray: Ray, accept: impl Fn(u32, &Primitive) -> bool) -> bool {
        let search = Any {
            ray,
            inv_dir: ray.dir.recip(),
            primitives: &self.primitives,
            accept,
        };
        self.tree
            .locate_with_selection_function(search)
            .next()
            .is_some()
    }

    /// Appends to `out` the index of every primitive whose box passes
    /// `meets` (a test that must hold for a box whenever it holds for a
    /// box inside it).
    pub fn gather(&self, meets: impl Fn(DVec3, DVec3) -> bool, out: &mut Vec<u32>) {
        out.extend(
            self.tree
                .locate_with_selection_function(Within { meets })
                .map(|leaf| leaf.primitive),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row of unit squares (two triangles each) along x at depth z = k.
    fn wall(count: usize) -> Vec<Primitive> {
        let mut out = Vec::new();
        for k in 0..count {
            let z = -(k as f64) - 1.0;
            let p = |x: f64, y: f64| DVec3::new(x, y, z);
            for corners in [
                [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)],
                [p(-1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)],
            ] {
                out.push(Primitive::Triangle(Triangle {
                    p: corners,
                    n: [DVec3::Z; 3],
                    face: DVec3::Z,
                    object: k as u32,
                }));
            }
        }
        out
    }

    /// The nearest hit is the nearest square, whatever the tree's order;
    /// an acceptance test can pass it over; `any` and `gather` agree with
    /// brute force.
    #[test]
    fn the_nearest_hit_is_the_nearest_triangle() {
        let index = SceneIndex::new(wall(50));
        let ray = Ray {
            origin: DVec3::new(0.1, 0.2, 0.0),
            dir: -DVec3::Z,
            t_min: 0.0,
            t_max: f64::INFINITY,
        };
        let (hit, triangle) = index.nearest(ray, |_, _| true).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-15);
        assert_eq!(index.primitives()[triangle as usize].object(), 0);
        let (hit, triangle) = index.nearest(ray, |t, _| t.object() >= 7).unwrap();
        assert!((hit.t - 8.0).abs() < 1e-15);
        assert_eq!(index.primitives()[triangle as usize].object(), 7);
        assert!(index.any(ray, |_, _| true));
        assert!(!index.any(Ray { t_max: 0.5, ..ray }, |_, _| true));
        assert!(!index.any(
            Ray {
                dir: DVec3::Z,
                ..ray
            },
            |_, _| true
        ));
        let mut found = Vec::new();
        index.gather(|_, hi| hi.z > -10.5, &mut found);
        found.sort_unstable();
        assert_eq!(found, (0..20).collect::<Vec<u32>>());
    }
}
