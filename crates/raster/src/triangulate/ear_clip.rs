//! Ear clipping for concave polygons (docs/MODEL.md §2).
//!
//! An ear is a convex corner `b` whose triangle `(a, b, c)` with its two
//! neighbours contains no other vertex; cutting it off leaves a polygon with
//! one corner fewer. Every simple polygon with more than three corners has
//! an ear, so cutting n − 3 of them and keeping the last triangle gives n − 2
//! triangles.
//!
//! Which vertices to test, and how often:
//!
//! * Only reflex vertices can block an ear (if any vertex lies in the
//!   triangle, a reflex one does, see [`Corner::blocks_ears`]), and they are
//!   found through [`BlockerGrid`], so one ear test looks only at nearby
//!   blockers. Straight vertices need no index: the one way they can spoil
//!   an ear (a collinear run along its whole diagonal) shows in the ring
//!   next to the ear.
//! * Cutting `b` changes only the triangles of its neighbours `a` and `c`,
//!   and a refused ear stays refused while its triangle stands (a blocker
//!   turning convex leaves another reflex vertex inside). So every convex
//!   vertex is tested once up front, and after each cut only the two
//!   neighbours are tested again, plus, rarely, the two beyond them: a
//!   refusal for leaving a spike depends on the vertices two steps away.
//!   That is O(n) ear tests in all, against earcut's walk around the ring,
//!   which may retest the same failing vertices on every lap.
//! * Candidates wait in a first-in, first-out queue. A vertex queued again
//!   gets a new stamp and moves to the back, its older entry going stale. On
//!   a convex stretch this cuts every other vertex per round, like a binary
//!   reduction, instead of one long fan of ever-thinner triangles.
//!
//! All working memory (the ring, the grid, the queue) is sized before the
//! loop, and reused from call to call; the loop itself only pushes to the
//! preallocated output.
//!
//! When no ear is left but more than three vertices are — which a simple
//! polygon never produces, since every predicate is exact, but a
//! self-intersecting or self-touching one can — the fallback cuts a convex
//! corner regardless of what lies inside it (of the next few convex corners,
//! the one with the smallest triangle), and clipping resumes. Each fallback
//! cut removes a vertex, so the loop always ends. If no convex corner is left
//! at all, what remains turns the other way (it has negative area for the
//! polygon's winding) and is dropped: it cannot be covered by triangles of the
//! polygon's winding.

use super::blocker_grid::{BlockerGrid, GridBuffers};
use super::predicates::{ClosedTriangle, orient};
use super::ring::{Corner, Ring, corner_of_turn};

/// A queued ear candidate: current while `stamp` matches the vertex's stamp.
#[derive(Clone, Copy)]
pub(crate) struct Candidate {
    vertex: u32,
    stamp: u16,
}

/// First-in, first-out queue of ear candidates. Never reallocates: each
/// vertex is queued once up front and only the two neighbours of a removed
/// vertex (and the two beyond them, after a spike refusal) are queued again,
/// so it never holds more than five entries per vertex.
struct CandidateQueue {
    candidates: Vec<Candidate>,
    head: usize,
}

impl CandidateQueue {
    /// An empty queue for a ring of `len` vertices, reusing `buffer`.
    fn new(mut buffer: Vec<Candidate>, len: usize) -> Self {
        buffer.clear();
        buffer.reserve(5 * len);
        Self {
            candidates: buffer,
            head: 0,
        }
    }

    /// Queues `v` at the back, making any earlier entry for it stale.
    fn push(&mut self, ring: &mut Ring, v: u32) {
        let vertex = &mut ring.vertices[v as usize];
        vertex.stamp = vertex.stamp.wrapping_add(1);
        self.candidates.push(Candidate {
            vertex: v,
            stamp: vertex.stamp,
        });
    }

    /// The next current candidate that is still a convex corner.
    fn pop(&mut self, ring: &Ring) -> Option<u32> {
        while let Some(&candidate) = self.candidates.get(self.head) {
            self.head += 1;
            let vertex = &ring.vertices[candidate.vertex as usize];
            if vertex.stamp == candidate.stamp && vertex.corner == Corner::Convex {
                return Some(candidate.vertex);
            }
        }
        None
    }
}

/// The clipper's working arrays, kept between triangulations to be reused.
#[derive(Default)]
pub(crate) struct ClipBuffers {
    pub grid: GridBuffers,
    pub queue: Vec<Candidate>,
}

impl ClipBuffers {
    /// No arrays yet.
    pub(crate) const fn new() -> Self {
        Self {
            grid: GridBuffers::new(),
            queue: Vec::new(),
        }
    }

    /// The bytes the arrays hold on to.
    pub(crate) fn retained_bytes(&self) -> usize {
        self.grid.retained_bytes() + self.queue.capacity() * std::mem::size_of::<Candidate>()
    }
}

/// Triangulates `ring` (classified, counter-clockwise) by ear clipping,
/// appending index triples into the caller's points to `triangles`. Returns
/// how many cuts the fallback had to force: none for a simple polygon.
///
/// The grid and the queue live in `buffers`, which are reused.
pub(crate) fn clip_ears(
    ring: &mut Ring,
    triangles: &mut Vec<[u32; 3]>,
    buffers: &mut ClipBuffers,
) -> usize {
    let grid_buffers = std::mem::take(&mut buffers.grid);
    let mut grid = BlockerGrid::new(&mut ring.vertices, ring.coordinate_bound, grid_buffers);
    let mut queue = CandidateQueue::new(std::mem::take(&mut buffers.queue), ring.len);
    let forced_cuts = clip_queued(ring, triangles, &mut grid, &mut queue);
    buffers.grid = grid.into_buffers();
    buffers.queue = queue.candidates;
    forced_cuts
}

/// The clipping loop proper, for [`clip_ears`].
fn clip_queued(
    ring: &mut Ring,
    triangles: &mut Vec<[u32; 3]>,
    grid: &mut BlockerGrid,
    queue: &mut CandidateQueue,
) -> usize {
    // The ring runs in index order, so this queues the convex corners in
    // ring order.
    for v in 0..ring.vertices.len() as u32 {
        if ring.vertices[v as usize].corner == Corner::Convex {
            queue.push(ring, v);
        }
    }

    // Where the fallback's search for a corner to force starts: where the
    // last forced cut was, so repeated fallbacks sweep the ring instead of
    // rescanning it.
    let mut fallback_from = ring.start;
    let mut forced_cuts = 0;
    while ring.len > 3 {
        let (tip, turns_after) = match queue.pop(ring) {
            Some(candidate) => match test_ear(ring, grid, candidate) {
                EarTest::Ear(turns) => (candidate, Some(turns)),
                EarTest::Blocked => {
                    ring.vertices[candidate as usize].refused_for_spike = false;
                    continue;
                }
                EarTest::LeavesSpike => {
                    ring.vertices[candidate as usize].refused_for_spike = true;
                    continue;
                }
            },
            None => match smallest_convex_corner_near(ring, fallback_from) {
                Some(corner) => {
                    fallback_from = ring.prev(corner);
                    forced_cuts += 1;
                    (corner, None)
                }
                None => return forced_cuts,
            },
        };
        cut(ring, grid, queue, tip, turns_after, triangles);
    }

    if ring.len == 3 {
        let b = ring.start;
        if ring.turn(b) > 0.0 {
            let (a, c) = (ring.prev(b), ring.next(b));
            triangles.push([a, b, c]);
        }
    }
    forced_cuts
}

/// Whether the convex corner `tip` is an ear: no reflex vertex lies in the
/// closed triangle it forms with its neighbours `a` and `c`, and cutting it
/// leaves no zero-width spike at `a` or `c`. An ear comes with the turns `a`
/// and `c` will have after the cut (the spike test needs them, and so does
/// the cut).
///
/// Points on the triangle's boundary block too: a vertex on the diagonal
/// `a–c` would leave a zero-width sliver behind. A vertex at the same position
/// as `a` or `c` (a polygon touching itself there, e.g. at a keyhole bridge)
/// does not block: its own edges leave from that corner, and whatever they
/// reach inside the triangle is tested in its own right.
#[inline]
fn test_ear(ring: &Ring, grid: &mut BlockerGrid, tip: u32) -> EarTest {
    let vertices = &ring.vertices;
    let here = &vertices[tip as usize];
    let (a, c) = (here.prev, here.next);
    let (before, after) = (&vertices[a as usize], &vertices[c as usize]);
    let (pa, pb, pc) = (before.pos, here.pos, after.pos);
    // A spike would be left when the vertex before `a` lies on the ray from
    // `a` through `c` (or the one after `c` on the ray from `c` through `a`):
    // the collinear run along the diagonal that no reflex vertex reveals.
    let (before_a, after_c) = (
        vertices[before.prev as usize].pos,
        vertices[after.next as usize].pos,
    );
    let turn_a = orient(before_a, pa, pc);
    let turn_c = orient(pa, pc, after_c);
    if (turn_a == 0.0 && (before_a - pa).dot(pc - pa) > 0.0)
        || (turn_c == 0.0 && (after_c - pc).dot(pa - pc) > 0.0)
    {
        return EarTest::LeavesSpike;
    }
    // Set up on the first candidate that needs it: most queries offer none
    // but the reflex neighbours.
    let mut triangle: Option<ClosedTriangle> = None;
    let blocked = grid.any_in_triangle([pa, pb, pc], |blocker| {
        let p = blocker.pos;
        // The neighbours themselves come first: a reflex neighbour sits on a
        // corner of the triangle and is offered by every query.
        blocker.vertex != a
            && blocker.vertex != c
            && p != pa
            && p != pc
            && triangle
                .get_or_insert_with(|| ClosedTriangle::new(pa, pb, pc))
                .contains(p)
            && ring.vertices[blocker.vertex as usize].corner.blocks_ears()
    });
    if blocked {
        EarTest::Blocked
    } else {
        EarTest::Ear([turn_a, turn_c])
    }
}

/// The outcome of an ear test.
enum EarTest {
    /// An ear; the turns its two neighbours will have once it is cut.
    Ear([f64; 2]),
    /// A reflex vertex lies in the triangle.
    Blocked,
    /// Cutting it would leave a zero-width spike next to it.
    LeavesSpike,
}

/// Cuts off the ear at `tip`, emitting its triangle, and requeues the
/// neighbours whose triangles changed. `turns_after` are the neighbours'
/// turns after the cut, when [`test_ear`] already computed them.
fn cut(
    ring: &mut Ring,
    grid: &mut BlockerGrid,
    queue: &mut CandidateQueue,
    tip: u32,
    turns_after: Option<[f64; 2]>,
    triangles: &mut Vec<[u32; 3]>,
) {
    let (a, c) = ring.unlink(tip);
    triangles.push([a, tip, c]);
    let settled = match turns_after {
        // A nonzero turn cannot be a repeat or a spike: no settling needed.
        Some([turn_a, turn_c]) if turn_a != 0.0 && turn_c != 0.0 => {
            [(a, corner_of_turn(turn_a)), (c, corner_of_turn(turn_c))]
        }
        // Vertices `settle` drops as degenerate keep their grid slots; the
        // ear test skips them by their state. Rare, so not worth eager
        // deletion.
        _ => match ring.settle(a, c) {
            Some(settled) => settled,
            None => return,
        },
    };
    // The vertices beyond the new neighbours see a new vertex two steps
    // away, which can lift a spike refusal.
    let [(a, _), (c, _)] = settled;
    for beyond in [ring.prev(a), ring.next(c)] {
        let vertex = &mut ring.vertices[beyond as usize];
        if vertex.refused_for_spike {
            vertex.refused_for_spike = false;
            if vertex.corner == Corner::Convex {
                queue.push(ring, beyond);
            }
        }
    }
    for (neighbour, corner) in settled {
        // Queue first, then store the corner: the stamp and the corner share
        // a word, and reading the stamp right after a byte store into that
        // word stalls store forwarding.
        if corner == Corner::Convex {
            queue.push(ring, neighbour);
        }
        let vertex = &mut ring.vertices[neighbour as usize];
        if vertex.corner.blocks_ears() && !corner.blocks_ears() {
            grid.remove(vertex.grid_slot);
        }
        // A neighbour that was convex and turns reflex (possible only for
        // non-simple input) is not in the grid and will not block; that is
        // part of "any triangulation" for such input.
        vertex.corner = corner;
    }
}

/// How many convex corners the fallback compares before forcing the one
/// with the smallest triangle. Bounded, so that input that needs the
/// fallback all the time (a random, heavily self-intersecting polygon) stays
/// close to linear instead of rescanning the whole ring each time.
const FALLBACK_CANDIDATES: usize = 64;

/// Fallback when no ear is left: among the first [`FALLBACK_CANDIDATES`]
/// convex corners from `from` on, the one with the smallest triangle (the
/// cut that can do the least damage), or `None` when the ring has no convex
/// corner at all.
#[cold]
fn smallest_convex_corner_near(ring: &Ring, from: u32) -> Option<u32> {
    let start = if ring.vertices[from as usize].corner == Corner::Removed {
        ring.start
    } else {
        from
    };
    let mut best: Option<(u32, f64)> = None;
    let mut seen = 0;
    let mut v = start;
    loop {
        if ring.vertices[v as usize].corner == Corner::Convex {
            let area = ring.turn(v);
            if best.is_none_or(|(_, best_area)| area < best_area) {
                best = Some((v, area));
            }
            seen += 1;
        }
        v = ring.next(v);
        if v == start || seen == FALLBACK_CANDIDATES {
            return best.map(|(v, _)| v);
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;
    use crate::triangulate::ring::Shape;

    /// Clips a polygon, returning its triangles and the number of forced
    /// cuts.
    fn clip_counting(points: &[(f64, f64)]) -> (Vec<[u32; 3]>, usize) {
        let mut ring = Ring::new(
            points.len(),
            |i| DVec2::new(points[i].0, points[i].1),
            None,
            &mut Vec::new(),
        )
        .expect("valid polygon");
        assert_eq!(ring.shape(), Shape::General);
        let mut triangles = vec![];
        let forced = clip_ears(&mut ring, &mut triangles, &mut ClipBuffers::default());
        (triangles, forced)
    }

    fn clip(points: &[(f64, f64)]) -> Vec<[u32; 3]> {
        clip_counting(points).0
    }

    /// Every unit step of a rectilinear outline as a vertex: collinear runs
    /// everywhere. `steps` are (dx, dy, length) moves.
    fn unit_steps(steps: &[(f64, f64, usize)]) -> Vec<(f64, f64)> {
        let mut at = (0.0, 0.0);
        let mut points = vec![];
        for &(dx, dy, length) in steps {
            for _ in 0..length {
                points.push(at);
                at = (at.0 + dx, at.1 + dy);
            }
        }
        points
    }

    /// Simple polygons never need the fallback, in particular not those
    /// full of collinear runs, where cuts are refused for leaving spikes.
    #[test]
    fn simple_polygons_never_force_a_cut() {
        let mut comb = vec![(1.0, 0.0, 12), (0.0, 1.0, 6)];
        for _ in 0..4 {
            comb.extend([
                (-1.0, 0.0, 1),
                (0.0, -1.0, 4),
                (-1.0, 0.0, 1),
                (0.0, 1.0, 4),
            ]);
        }
        comb.extend([(-1.0, 0.0, 4), (0.0, -1.0, 6)]);
        let stairs = [
            (1.0, 0.0, 8),
            (0.0, 1.0, 2),
            (-2.0, 0.0, 1),
            (0.0, 1.0, 2),
            (-2.0, 0.0, 1),
            (0.0, 1.0, 2),
            (-2.0, 0.0, 1),
            (0.0, 1.0, 2),
            (-2.0, 0.0, 1),
            (0.0, -8.0, 1),
        ];
        let u_turns = [
            (1.0, 0.0, 9),
            (0.0, 1.0, 9),
            (-1.0, 0.0, 3),
            (0.0, -1.0, 6),
            (-1.0, 0.0, 3),
            (0.0, 1.0, 6),
            (-1.0, 0.0, 3),
            (0.0, -1.0, 9),
        ];
        for steps in [comb.as_slice(), &stairs, &u_turns] {
            for reversed in [false, true] {
                let mut points = unit_steps(steps);
                if reversed {
                    points.reverse();
                }
                let (triangles, forced) = clip_counting(&points);
                assert_eq!(forced, 0, "{points:?}");
                assert_eq!(triangles.len(), points.len() - 2, "{points:?}");
            }
        }
    }

    /// A triangle with collinear points along one side: the only cut that
    /// keeps them as corners is a fan from the opposite tip; cutting a tip
    /// whose diagonal is that side would leave a spike, and is refused.
    #[test]
    fn collinear_side_is_fanned_not_spiked() {
        let triangles = clip(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (2.0, 0.0),
            (3.0, 0.0),
            (4.0, 0.0),
            (2.0, 3.0),
        ]);
        assert_eq!(triangles.len(), 4);
        assert!(triangles.iter().all(|t| t.contains(&5)), "{triangles:?}");
    }

    /// A convex stretch is cut every other vertex per round, not as one fan
    /// from a single corner: no vertex ends up in most of the triangles.
    #[test]
    fn convex_stretches_are_not_fanned() {
        let mut points: Vec<(f64, f64)> = (0..64)
            .map(|k| {
                let angle = std::f64::consts::PI * k as f64 / 63.0;
                (angle.cos(), angle.sin())
            })
            .collect();
        // One reflex notch keeps the polygon off the convex fast path.
        points.push((0.0, 0.5));
        let triangles = clip(&points);
        assert_eq!(triangles.len(), points.len() - 2);
        let most_shared = (0..points.len() as u32)
            .map(|v| triangles.iter().filter(|t| t.contains(&v)).count())
            .max()
            .expect("vertices");
        assert!(most_shared < 16, "a vertex is in {most_shared} triangles");
    }

    /// An ear refused because cutting it would leave a spike (the vertex
    /// before its neighbour lies on its diagonal) becomes an ear once that
    /// vertex is cut; it must be tested again although its own neighbours
    /// did not change.
    #[test]
    fn spike_refusals_are_lifted() {
        let shapes: [&[(f64, f64)]; 2] = [
            &[
                (1.0, 0.0),
                (0.0, 0.0),
                (2.0, 2.0),
                (4.0, 0.0),
                (4.0, -2.0),
                (1.0, -2.0),
            ],
            &[
                (3.0, 0.0),
                (0.0, 0.0),
                (2.0, 2.0),
                (4.0, 0.0),
                (4.0, -2.0),
                (3.0, -1.0),
                (1.0, -2.0),
            ],
        ];
        for shape in shapes {
            for reversed in [false, true] {
                let mut points = shape.to_vec();
                if reversed {
                    points.reverse();
                }
                let triangles = clip(&points);
                assert_eq!(triangles.len(), points.len() - 2, "{points:?}");
            }
        }
    }

    /// With no ear left (a self-intersecting ring), the fallback still cuts
    /// until three vertices remain, or stops when nothing convex is left.
    #[test]
    fn fallback_terminates_on_self_intersecting_rings() {
        let figure_eight = [
            (0.0, 0.0),
            (2.0, 2.0),
            (4.0, 0.0),
            (4.0, 2.0),
            (2.0, 0.0),
            (0.0, 2.0),
        ];
        let triangles = clip(&figure_eight);
        assert!(triangles.len() <= figure_eight.len() - 2);
    }
}
