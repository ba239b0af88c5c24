//! The working ring: the caller's points cleaned up into a counter-clockwise
//! doubly linked ring that ear clipping cuts down (docs/MODEL.md §2).
//!
//! Cleaning up means: consecutive repeats (and a last point repeating the
//! first) are merged, zero-width spikes are removed, coordinates are scaled by
//! a power of two, and a clockwise ring is mirrored so the rest of the code
//! only ever sees counter-clockwise input. Mirroring and scaling by a power of
//! two are exact, so every orientation the clipper computes has the same sign
//! it has on the caller's points; the output refers to the caller's indices
//! and so keeps the caller's winding.

use glam::DVec2;

use super::TriangulateError;
use super::predicates::orient;

/// Which way a polygon turns, seen with y up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Winding {
    /// Positive signed area.
    CounterClockwise,
    /// Negative signed area.
    Clockwise,
}

impl Winding {
    /// The winding a nonzero orientation value (or signed area) stands for.
    pub(crate) fn of_sign(value: f64) -> Self {
        if value > 0.0 {
            Self::CounterClockwise
        } else {
            Self::Clockwise
        }
    }
}

/// What a ring vertex is at the moment, for the counter-clockwise ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Corner {
    /// Interior angle below 180°: a candidate ear tip.
    Convex,
    /// Interior angle above 180°: may lie inside another vertex's ear.
    Reflex,
    /// Exactly 180°, inside a collinear run. Never an ear tip (its triangle
    /// has no area), and it never needs to block one either; see
    /// [`Corner::blocks_ears`].
    Straight,
    /// No longer in the ring: cut off as an ear tip, or dropped as a
    /// zero-width spike.
    Removed,
}

impl Corner {
    /// Whether a vertex of this kind must be looked for inside candidate
    /// ears. Only reflex corners: in a simple polygon, if the closed triangle
    /// of a convex corner contains any other vertex, it contains a reflex one
    /// (the contained vertex farthest from the diagonal turns away from it),
    /// with one exception. A straight run lying along the whole diagonal, from
    /// a neighbour of the ear, contains no reflex vertex; cutting that ear
    /// would leave a zero-width spike, and the ear test rejects it by looking
    /// at the ring around the ear instead.
    pub(crate) fn blocks_ears(self) -> bool {
        self == Self::Reflex
    }
}

/// One vertex of the working ring; its index in [`Ring::vertices`] is its
/// index in the caller's points. Kept to 32 bytes: ear clipping is bound by
/// memory traffic over these.
#[derive(Clone, Debug)]
pub(crate) struct Vertex {
    /// Position: scaled, and mirrored if the input was clockwise.
    pub pos: DVec2,
    /// Previous vertex in the ring.
    pub prev: u32,
    /// Next vertex in the ring.
    pub next: u32,
    /// The vertex's slot in the blocker grid, if it has one.
    pub grid_slot: u32,
    /// Bumped each time the vertex is queued as an ear candidate, so the
    /// clipper can tell a current queue entry from a stale one. Wrapping
    /// around is harmless: a stale entry taken for current only costs one
    /// extra ear test.
    pub stamp: u16,
    /// What the vertex is now.
    pub corner: Corner,
    /// Set when the vertex's last ear test failed only because cutting it
    /// would leave a spike. That depends on the vertices two steps away, so
    /// unlike every other reason it can go away without the vertex's own
    /// neighbours changing; the clipper then queues it again.
    pub refused_for_spike: bool,
}

const _: () = assert!(std::mem::size_of::<Vertex>() == 32);

/// Whether a classified ring can take the convex fast path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// Every corner strictly convex and the boundary turns around once: a
    /// fan from the first vertex triangulates it.
    StrictlyConvex,
    /// Anything else; ear clipping handles it.
    General,
}

/// The counter-clockwise working ring.
pub(crate) struct Ring {
    /// One vertex per input point, in input order. Repeats and removed
    /// vertices stay, marked [`Corner::Removed`] and unlinked, so a vertex's
    /// index is always its input index.
    pub vertices: Vec<Vertex>,
    /// A vertex still in the ring, where walks start: the first surviving
    /// input point.
    pub start: u32,
    /// How many vertices are still in the ring.
    pub len: usize,
    /// The largest magnitude of any coordinate (after scaling), for bounding
    /// rounding errors.
    pub coordinate_bound: f64,
}

impl Ring {
    /// Builds the ring from `count` points given by `point(i)`.
    ///
    /// `winding` is the winding to treat the polygon as having; `None` takes
    /// it from the polygon itself (the turn at its lowest-leftmost vertex,
    /// which for a simple polygon is the sign of its area, computed exactly).
    ///
    /// The vertices are built in `storage`, whose allocation the ring takes
    /// over; [`Ring::into_storage`] hands it back. On an error it stays in
    /// `storage`.
    pub(crate) fn new(
        count: usize,
        point: impl Fn(usize) -> DVec2,
        winding: Option<Winding>,
        storage: &mut Vec<Vertex>,
    ) -> Result<Self, TriangulateError> {
        // Link the points into a ring, skipping consecutive repeats. Point 0
        // is always kept, so the ring starts there. Each vertex is pushed
        // linked to its successor in input order; only a repeat (rare) has to
        // move the previous kept vertex's link further on.
        let vertices = storage;
        vertices.clear();
        vertices.reserve(count);
        let mut max_abs = 0.0f64;
        let mut len = 0usize;
        let mut last_kept = 0usize;
        let mut last_pos = DVec2::NAN;
        for i in 0..count {
            let pos = point(i);
            if !pos.is_finite() {
                return Err(TriangulateError::NonFinite { index: i });
            }
            let repeat = pos == last_pos;
            vertices.push(Vertex {
                pos,
                prev: last_kept as u32,
                next: (i + 1) as u32,
                grid_slot: u32::MAX,
                stamp: 0,
                refused_for_spike: false,
                corner: if repeat {
                    Corner::Removed
                } else {
                    Corner::Convex
                },
            });
            if repeat {
                vertices[last_kept].next = (i + 1) as u32;
                continue;
            }
            last_kept = i;
            last_pos = pos;
            len += 1;
            // Plain comparisons: the points are finite, so no NaN handling.
            let largest = if pos.x.abs() > pos.y.abs() {
                pos.x.abs()
            } else {
                pos.y.abs()
            };
            if largest > max_abs {
                max_abs = largest;
            }
        }
        // After merging consecutive repeats, at most one trailing point can
        // repeat the first.
        if len > 1 && vertices[last_kept].pos == vertices[0].pos {
            vertices[last_kept].corner = Corner::Removed;
            last_kept = vertices[last_kept].prev as usize;
            len -= 1;
        }
        if len < 3 {
            return Err(TriangulateError::TooFewPoints { distinct: len });
        }
        vertices[last_kept].next = 0;
        vertices[0].prev = last_kept as u32;
        let scale = safe_scale(max_abs);
        if scale != 1.0 {
            for vertex in vertices.iter_mut() {
                vertex.pos *= scale;
            }
        }

        let mut ring = Ring {
            vertices: std::mem::take(vertices),
            start: 0,
            len,
            coordinate_bound: max_abs * scale,
        };
        let Some(lowest_leftmost) = ring.remove_all_degenerate() else {
            *vertices = ring.into_storage();
            return Err(TriangulateError::ZeroArea);
        };

        // The turn at the lowest-leftmost vertex: that vertex lies on the
        // convex hull, so it is a convex corner of a simple polygon, and once
        // spikes are gone its turn cannot be zero.
        let winding = winding.unwrap_or_else(|| Winding::of_sign(ring.turn(lowest_leftmost)));
        if winding == Winding::Clockwise {
            // Mirroring negates every orientation exactly, so convex and
            // reflex trade places and nothing needs recomputing.
            for vertex in &mut ring.vertices {
                vertex.pos.y = -vertex.pos.y;
                vertex.corner = match vertex.corner {
                    Corner::Convex => Corner::Reflex,
                    Corner::Reflex => Corner::Convex,
                    other => other,
                };
            }
        }
        Ok(ring)
    }

    /// Hands the vertex array back for reuse.
    pub(crate) fn into_storage(self) -> Vec<Vertex> {
        self.vertices
    }

    /// Position of vertex `v`.
    #[inline]
    pub(crate) fn pos(&self, v: u32) -> DVec2 {
        self.vertices[v as usize].pos
    }

    /// Previous vertex of `v`.
    #[inline]
    pub(crate) fn prev(&self, v: u32) -> u32 {
        self.vertices[v as usize].prev
    }

    /// Next vertex of `v`.
    #[inline]
    pub(crate) fn next(&self, v: u32) -> u32 {
        self.vertices[v as usize].next
    }

    /// Twice the signed area of the triangle `v` forms with its neighbours:
    /// positive at a convex corner, negative at a reflex one.
    #[inline]
    pub(crate) fn turn(&self, v: u32) -> f64 {
        orient(self.pos(self.prev(v)), self.pos(v), self.pos(self.next(v)))
    }

    /// Says whether the fan fast path applies, from the corners that
    /// [`Ring::new`] classified.
    ///
    /// Cheap, O(n): all corners strictly convex is not enough on its own (a
    /// pentagram turns left at every corner), so the boundary must also turn
    /// around exactly once. With every turn to the left, the edge direction
    /// rotates monotonically, and the sign of its x component changes exactly
    /// twice per full turn.
    pub(crate) fn shape(&self) -> Shape {
        let mut dx_sign_changes = 0;
        let mut last_dx_sign = 0.0f64;
        let mut first_dx_sign = 0.0f64;
        let mut v = self.start;
        loop {
            let vertex = &self.vertices[v as usize];
            if vertex.corner != Corner::Convex {
                return Shape::General;
            }
            let dx = self.pos(vertex.next).x - vertex.pos.x;
            if dx != 0.0 {
                let sign = dx.signum();
                if last_dx_sign != 0.0 && sign != last_dx_sign {
                    dx_sign_changes += 1;
                }
                if first_dx_sign == 0.0 {
                    first_dx_sign = sign;
                }
                last_dx_sign = sign;
            }
            v = vertex.next;
            if v == self.start {
                break;
            }
        }
        // Close the cycle: the last edge direction against the first.
        if last_dx_sign != first_dx_sign {
            dx_sign_changes += 1;
        }
        if dx_sign_changes == 2 {
            Shape::StrictlyConvex
        } else {
            Shape::General
        }
    }

    /// Fans the ring from [`Ring::start`], the first distinct input point
    /// (docs/MODEL.md §2: convex polygons fan from the first vertex). Only valid for
    /// [`Shape::StrictlyConvex`]; every triangle keeps the ring's winding.
    pub(crate) fn fan(&self, triangles: &mut Vec<[u32; 3]>) {
        let apex = self.start;
        let mut v = self.next(apex);
        while self.next(v) != apex {
            let w = self.next(v);
            triangles.push([apex, v, w]);
            v = w;
        }
    }

    /// Takes `v` out of the ring and returns its former neighbours.
    #[inline]
    pub(crate) fn unlink(&mut self, v: u32) -> (u32, u32) {
        let (prev, next) = (self.prev(v), self.next(v));
        self.vertices[prev as usize].next = next;
        self.vertices[next as usize].prev = prev;
        self.vertices[v as usize].corner = Corner::Removed;
        self.len -= 1;
        if self.start == v {
            self.start = next;
        }
        (prev, next)
    }

    /// What `v` is, or `None` when it contributes nothing but trouble: it
    /// repeats its predecessor (so, as in the input, the first of a run
    /// survives), or it is the tip of a zero-width spike (its neighbours lie
    /// on the same ray from it). Straight corners inside a collinear run are
    /// kept.
    #[inline]
    fn examine(&self, v: u32) -> Option<Corner> {
        let vertex = &self.vertices[v as usize];
        let (prev, here, next) = (self.pos(vertex.prev), vertex.pos, self.pos(vertex.next));
        let turn = orient(prev, here, next);
        if turn != 0.0 {
            // The common case; a repeated point would have made the turn zero.
            return Some(corner_of_turn(turn));
        }
        if here == prev {
            return None;
        }
        if here == next {
            // The successor is the repeat that goes.
            return Some(Corner::Straight);
        }
        // For collinear points the two products of the dot product have the
        // same sign, so its rounded value has the exact sign.
        if (prev - here).dot(next - here) >= 0.0 {
            None
        } else {
            Some(Corner::Straight)
        }
    }

    /// After a removal made `left` and `right` neighbours, removes whichever
    /// of them (and then their new neighbours) became degenerate. Returns the
    /// final pair of neighbours with what each now is (not yet recorded in
    /// [`Vertex::corner`], so the caller can compare), or `None` when fewer
    /// than three vertices remain. Removing degenerate vertices never changes
    /// the enclosed area.
    #[inline]
    pub(crate) fn settle(&mut self, mut left: u32, mut right: u32) -> Option<[(u32, Corner); 2]> {
        loop {
            if self.len < 3 {
                return None;
            }
            let Some(left_corner) = self.examine(left) else {
                left = self.unlink(left).0;
                continue;
            };
            let Some(right_corner) = self.examine(right) else {
                right = self.unlink(right).1;
                continue;
            };
            return Some([(left, left_corner), (right, right_corner)]);
        }
    }

    /// Removes every degenerate vertex and classifies the rest. Returns the
    /// lowest-leftmost vertex, or `None` when the ring collapses below three
    /// vertices, i.e. the polygon has no area. One pass suffices: a vertex
    /// found fine can only go bad when a neighbour is removed, and `settle`
    /// rechecks those.
    fn remove_all_degenerate(&mut self) -> Option<u32> {
        let mut lowest_leftmost = self.start;
        for v in 0..self.vertices.len() as u32 {
            if self.vertices[v as usize].corner == Corner::Removed {
                continue;
            }
            if let Some(corner) = self.examine(v) {
                let vertex = &mut self.vertices[v as usize];
                vertex.corner = corner;
                let lowest = self.vertices[lowest_leftmost as usize].pos;
                let pos = self.vertices[v as usize].pos;
                if pos.y < lowest.y || (pos.y == lowest.y && pos.x < lowest.x) {
                    lowest_leftmost = v;
                }
                continue;
            }
            let (left, right) = self.unlink(v);
            let settled = self.settle(left, right)?;
            for (neighbour, corner) in settled {
                self.vertices[neighbour as usize].corner = corner;
            }
        }
        if self.len < 3 {
            return None;
        }
        // Rarely, the candidate was dropped later as degenerate: search again.
        if self.vertices[lowest_leftmost as usize].corner == Corner::Removed {
            lowest_leftmost = self.start;
            let mut v = self.next(self.start);
            while v != self.start {
                let (pos, lowest) = (self.pos(v), self.pos(lowest_leftmost));
                if pos.y < lowest.y || (pos.y == lowest.y && pos.x < lowest.x) {
                    lowest_leftmost = v;
                }
                v = self.next(v);
            }
        }
        Some(lowest_leftmost)
    }
}

/// The corner a turn (twice the signed area at a vertex) stands for.
#[inline]
pub(crate) fn corner_of_turn(turn: f64) -> Corner {
    if turn > 0.0 {
        Corner::Convex
    } else if turn < 0.0 {
        Corner::Reflex
    } else {
        Corner::Straight
    }
}

/// A power of two to scale the coordinates by, so that no orientation
/// product can overflow and none of a meaningful size underflows: 1 while
/// the largest magnitude `max_abs` lies in [2⁻⁴⁰⁰, 2⁴⁰⁰] (then every product
/// of coordinate differences lies far inside the exponent range), otherwise
/// one that brings `max_abs` into [1, 2) (below 4 at the very top of the
/// exponent range). Multiplying by a power of two is exact.
fn safe_scale(max_abs: f64) -> f64 {
    const SAFE_LOW: f64 = f64::from_bits((1023 - 400) << 52);
    const SAFE_HIGH: f64 = f64::from_bits((1023 + 400) << 52);
    if (SAFE_LOW..=SAFE_HIGH).contains(&max_abs) {
        return 1.0;
    }
    let biased_exponent = ((max_abs.to_bits() >> 52) & 0x7ff) as i32;
    let exponent = (biased_exponent - 1023).max(-1022);
    let inverse_exponent = (-exponent).clamp(-1022, 1023);
    f64::from_bits(((inverse_exponent + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring_of(points: &[(f64, f64)]) -> Result<Ring, TriangulateError> {
        Ring::new(
            points.len(),
            |i| DVec2::new(points[i].0, points[i].1),
            None,
            &mut Vec::new(),
        )
    }

    /// The caller's indices of the ring, walking from the start.
    fn walk(ring: &Ring) -> Vec<u32> {
        let mut indices = vec![];
        let mut v = ring.start;
        loop {
            indices.push(v);
            v = ring.next(v);
            if v == ring.start {
                return indices;
            }
        }
    }

    /// A polygon as coordinate pairs.
    type Coords<'a> = &'a [(f64, f64)];

    #[test]
    fn cleanup_table() {
        // (input, expected surviving input indices in ring order)
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let cases: &[(Coords, &[u32])] = &[
            (&square, &[0, 1, 2, 3]),
            // closing repeat
            (
                &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)],
                &[0, 1, 2, 3],
            ),
            // consecutive repeats keep the first of each run
            (
                &[
                    (0.0, 0.0),
                    (0.0, 0.0),
                    (1.0, 0.0),
                    (1.0, 1.0),
                    (1.0, 1.0),
                    (0.0, 1.0),
                ],
                &[0, 2, 3, 5],
            ),
            // a collinear point on an edge is kept
            (
                &[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)],
                &[0, 1, 2, 3, 4],
            ),
            // a zero-width spike sticking out of an edge is removed
            (
                &[
                    (0.0, 0.0),
                    (1.0, 0.0),
                    (2.0, 0.0),
                    (1.0, 0.0),
                    (1.0, 1.0),
                    (0.0, 1.0),
                ],
                &[0, 1, 4, 5],
            ),
        ];
        for (input, expected) in cases {
            let ring = ring_of(input).expect("valid polygon");
            assert_eq!(walk(&ring), *expected, "{input:?}");
        }
    }

    #[test]
    fn degenerate_inputs_are_rejected() {
        let cases: &[(Coords, TriangulateError)] = &[
            (&[], TriangulateError::TooFewPoints { distinct: 0 }),
            (
                &[(1.0, 1.0); 5],
                TriangulateError::TooFewPoints { distinct: 1 },
            ),
            (
                &[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)],
                TriangulateError::TooFewPoints { distinct: 2 },
            ),
            (
                &[(0.0, 0.0), (1.0, 1.0), (3.0, 3.0)],
                TriangulateError::ZeroArea,
            ),
            (
                &[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0), (1.0, 0.0)],
                TriangulateError::ZeroArea,
            ),
        ];
        for (input, expected) in cases {
            assert_eq!(ring_of(input).err(), Some(expected.clone()), "{input:?}");
        }
    }

    #[test]
    fn clockwise_rings_are_mirrored_to_counter_clockwise() {
        let clockwise = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)];
        let ring = ring_of(&clockwise).expect("valid polygon");
        assert_eq!(ring.shape(), Shape::StrictlyConvex);
        assert!((0..4).all(|v| ring.turn(v) > 0.0));
    }

    #[test]
    fn a_pentagram_is_not_convex() {
        let pentagram: Vec<(f64, f64)> = (0..5)
            .map(|k| {
                let angle = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                (angle.cos(), angle.sin())
            })
            .collect();
        let ring = ring_of(&pentagram).expect("valid polygon");
        assert_eq!(ring.shape(), Shape::General);
    }

    #[test]
    fn scale_is_an_exact_power_of_two() {
        for max_abs in [
            0.0,
            5e-324,
            1e-300,
            1e-125,
            0.75,
            1.0,
            3.0,
            1e125,
            1e300,
            f64::MAX,
        ] {
            let scale = safe_scale(max_abs);
            assert_eq!(scale.to_bits() & ((1 << 52) - 1), 0, "{max_abs}");
            assert!(max_abs * scale <= 2f64.powi(400), "{max_abs}");
        }
        for max_abs in [1e-125, 1e125, 1e300, f64::MAX] {
            assert!(max_abs * safe_scale(max_abs) < 4.0, "{max_abs}");
        }
    }
}
