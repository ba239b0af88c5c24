//! A uniform grid over the vertices that can block an ear (docs/MODEL.md §2).
//!
//! An ear test asks: does any reflex vertex lie in this triangle?
//! Scanning every such vertex makes ear clipping O(n²); the grid answers from
//! the cells the triangle covers instead. Three choices keep a query close to
//! the number of blockers actually near the triangle:
//!
//! * Cells are stored row-major in one flat array (a counting sort), so the
//!   cells of one row that a triangle covers are one contiguous slice.
//! * For an ear taller than a few rows, each row's slice is cut to the
//!   triangle's own extent within that row, not its bounding box: the ears
//!   of a random star polygon are long thin slivers in every direction, whose
//!   bounding boxes are mostly empty space full of other blockers.
//! * A vertex that stops blocking (it turned convex or straight) is deleted
//!   at once, by a skip pointer over its slot. Without that, a fan of long
//!   thin ears along a run of former blockers rescans every dead one, which
//!   is quadratic.
//!
//! The grid never needs an insertion: while ears are cut from a simple
//! polygon, a corner's angle only shrinks, so no corner turns reflex.

use glam::DVec2;

use super::ring::Vertex;

/// Grid cells per indexed vertex. Finer cells follow thin ears more closely
/// but cost more rows per query; measured on stars, combs and spirals.
const CELLS_PER_BLOCKER: f64 = 1.0;

/// A triangle spanning fewer rows than this is scanned over its bounding box;
/// cutting each row to the triangle's extent only pays for taller ones.
const SLICED_ROWS: usize = 3;

/// Marks a vertex that has no slot in the grid.
pub(crate) const NO_SLOT: u32 = u32::MAX;

/// An indexed vertex, with its position copied in so a scan touches only the
/// grid's own memory.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blocker {
    /// Position of the vertex.
    pub pos: DVec2,
    /// The vertex, as an index into `Ring::vertices`.
    pub vertex: u32,
}

/// The grid's arrays, kept between triangulations to be reused.
#[derive(Default)]
pub(crate) struct GridBuffers {
    cell_starts: Vec<u32>,
    blockers: Vec<Blocker>,
    next_live: Vec<u32>,
}

impl GridBuffers {
    /// No arrays yet.
    pub(crate) const fn new() -> Self {
        Self {
            cell_starts: Vec::new(),
            blockers: Vec::new(),
            next_live: Vec::new(),
        }
    }

    /// The bytes the arrays hold on to.
    pub(crate) fn retained_bytes(&self) -> usize {
        self.cell_starts.capacity() * 4
            + self.blockers.capacity() * std::mem::size_of::<Blocker>()
            + self.next_live.capacity() * 4
    }
}

/// Reflex vertices, bucketed by position.
pub(crate) struct BlockerGrid {
    /// Lower corner of the indexed vertices' bounding box.
    min: DVec2,
    /// Upper corner of the indexed vertices' bounding box.
    max: DVec2,
    cell_size: f64,
    inverse_cell_size: f64,
    columns: usize,
    /// `columns - 1` and `rows - 1`, as floats for clamping before the
    /// conversion to an index.
    last_column: f64,
    last_row: f64,
    /// How far each row's strip and extent are widened to absorb rounding
    /// in the binning and extent arithmetic; far above the worst case.
    margin: f64,
    /// Where each cell's entries start in `blockers` (row-major), plus one
    /// final element: the total.
    cell_starts: Vec<u32>,
    /// Indexed vertices, grouped by cell.
    blockers: Vec<Blocker>,
    /// Skip pointers: `next_live[i] == i` when slot `i` holds a live blocker,
    /// otherwise it points further on towards the next live slot (union-find
    /// with path halving). The extra last slot is an always-live sentinel.
    next_live: Vec<u32>,
}

impl BlockerGrid {
    /// Indexes every vertex whose corner can block an ear, recording each
    /// one's slot in [`Vertex::grid_slot`] (the others keep theirs, which
    /// must be [`NO_SLOT`]). `coordinate_bound` bounds every coordinate's
    /// magnitude. The grid's arrays reuse `buffers`.
    pub(crate) fn new(
        vertices: &mut [Vertex],
        coordinate_bound: f64,
        buffers: GridBuffers,
    ) -> Self {
        let mut count = 0usize;
        let mut min = DVec2::splat(f64::INFINITY);
        let mut max = DVec2::splat(f64::NEG_INFINITY);
        for vertex in vertices.iter() {
            let pos = vertex.pos;
            if vertex.corner.blocks_ears() {
                count += 1;
                min = DVec2::new(min2(min.x, pos.x), min2(min.y, pos.y));
                max = DVec2::new(max2(max.x, pos.x), max2(max.y, pos.y));
            }
        }

        let extent = (max - min).max(DVec2::ZERO);
        let target_cells = (count as f64 * CELLS_PER_BLOCKER).max(1.0);
        let area = extent.x * extent.y;
        let square_cell = if area > 0.0 {
            (area / target_cells).sqrt()
        } else {
            0.0
        };
        // Never more than `target_cells` cells along either side, so a very
        // thin bounding box cannot ask for an enormous grid.
        let cell_size = square_cell
            .max(extent.x / target_cells)
            .max(extent.y / target_cells);
        // A cell too small to invert (blockers within 1e-308 of each other)
        // gets a single cell: correct, merely slower.
        let inverse_cell_size = if cell_size > 0.0 && (1.0 / cell_size).is_finite() {
            1.0 / cell_size
        } else {
            0.0
        };
        let columns = min2(extent.x * inverse_cell_size, target_cells) as usize + 1;
        let rows = min2(extent.y * inverse_cell_size, target_cells) as usize + 1;

        let mut grid = Self {
            min,
            max,
            cell_size,
            inverse_cell_size,
            columns,
            last_column: (columns - 1) as f64,
            last_row: (rows - 1) as f64,
            // Every rounding error involved is a few ulps of a coordinate.
            margin: 64.0 * f64::EPSILON * coordinate_bound,
            cell_starts: buffers.cell_starts,
            blockers: buffers.blockers,
            next_live: buffers.next_live,
        };
        grid.cell_starts.clear();
        grid.cell_starts.resize(columns * rows + 1, 0);
        grid.blockers.clear();
        grid.next_live.clear();
        grid.next_live.extend(0..=count as u32);

        // Counting sort. Count each cell's entries one slot ahead, so the
        // prefix sums leave `cell_starts[c]` at the start of cell `c`; placing
        // then uses that as a cursor, which moves it to the start of `c + 1`;
        // one shift by a slot restores the starts. No scratch array needed.
        for vertex in vertices.iter().filter(|v| v.corner.blocks_ears()) {
            let cell = grid.cell_index(vertex.pos);
            grid.cell_starts[cell + 1] += 1;
        }
        for cell in 1..grid.cell_starts.len() {
            grid.cell_starts[cell] += grid.cell_starts[cell - 1];
        }
        let placeholder = Blocker {
            pos: DVec2::ZERO,
            vertex: u32::MAX,
        };
        grid.blockers.resize(count, placeholder);
        for (index, vertex) in vertices.iter_mut().enumerate() {
            if !vertex.corner.blocks_ears() {
                continue;
            }
            let cell = grid.cell_index(vertex.pos);
            let slot = grid.cell_starts[cell];
            grid.cell_starts[cell] += 1;
            grid.blockers[slot as usize] = Blocker {
                pos: vertex.pos,
                vertex: index as u32,
            };
            vertex.grid_slot = slot;
        }
        grid.cell_starts.copy_within(..columns * rows, 1);
        grid.cell_starts[0] = 0;
        grid
    }

    /// Hands the arrays back for reuse.
    pub(crate) fn into_buffers(self) -> GridBuffers {
        GridBuffers {
            cell_starts: self.cell_starts,
            blockers: self.blockers,
            next_live: self.next_live,
        }
    }

    /// Deletes the blocker in `slot` (a vertex that no longer blocks ears).
    #[inline]
    pub(crate) fn remove(&mut self, slot: u32) {
        if slot != NO_SLOT {
            self.next_live[slot as usize] = slot + 1;
        }
    }

    /// The first live slot at or after `slot`.
    #[inline]
    fn live_from(&mut self, mut slot: usize) -> usize {
        while self.next_live[slot] as usize != slot {
            let next = self.next_live[slot] as usize;
            let next_next = self.next_live[next];
            self.next_live[slot] = next_next;
            slot = next_next as usize;
        }
        slot
    }

    /// Column of an x coordinate, clamped into the grid. Monotone in `x`
    /// (rounded subtraction and multiplication are), so a point inside a box
    /// always falls in a column between the box's end columns.
    #[inline]
    fn column(&self, x: f64) -> usize {
        cell_coordinate((x - self.min.x) * self.inverse_cell_size, self.last_column)
    }

    /// Row of a y coordinate, clamped into the grid.
    #[inline]
    fn row(&self, y: f64) -> usize {
        cell_coordinate((y - self.min.y) * self.inverse_cell_size, self.last_row)
    }

    #[inline]
    fn cell_index(&self, pos: DVec2) -> usize {
        self.row(pos.y) * self.columns + self.column(pos.x)
    }

    /// Whether `hit` holds for some live blocker in the cells that the
    /// triangle `(a, b, c)` covers and inside its bounding box. Every blocker
    /// inside the closed triangle is offered; others may be too. Stops at the
    /// first hit.
    #[inline]
    pub(crate) fn any_in_triangle(
        &mut self,
        [a, b, c]: [DVec2; 3],
        mut hit: impl FnMut(&Blocker) -> bool,
    ) -> bool {
        let min = DVec2::new(min3(a.x, b.x, c.x), min3(a.y, b.y, c.y));
        let max = DVec2::new(max3(a.x, b.x, c.x), max3(a.y, b.y, c.y));
        if self.blockers.is_empty()
            || max.x < self.min.x
            || max.y < self.min.y
            || min.x > self.max.x
            || min.y > self.max.y
        {
            return false;
        }
        let (first_row, last_row) = (self.row(min.y), self.row(max.y));
        if last_row - first_row < SLICED_ROWS {
            let (first, last) = (self.column(min.x), self.column(max.x));
            for row in first_row..=last_row {
                if self.scan_row(row, first, last, min, max, &mut hit) {
                    return true;
                }
            }
            return false;
        }

        let outline = Outline::new(a, b, c);
        for row in first_row..=last_row {
            // The row's strip of the plane, widened by the margin and cut to
            // the triangle. The first and last rows need no lower or upper
            // bound: the triangle's own bounds serve.
            let low = if row == first_row {
                min.y
            } else {
                max2(
                    self.min.y + row as f64 * self.cell_size - self.margin,
                    min.y,
                )
            };
            let high = if row == last_row {
                max.y
            } else {
                min2(
                    self.min.y + (row + 1) as f64 * self.cell_size + self.margin,
                    max.y,
                )
            };
            let (extent_low, extent_high) = outline.x_extent(low, high);
            let row_min = DVec2::new(max2(extent_low - self.margin, min.x), min.y);
            let row_max = DVec2::new(min2(extent_high + self.margin, max.x), max.y);
            let (first, last) = (self.column(row_min.x), self.column(row_max.x));
            if self.scan_row(row, first, last, row_min, row_max, &mut hit) {
                return true;
            }
        }
        false
    }

    /// Offers `hit` the live blockers of cells `first..=last` of `row` that
    /// lie in the box `[min, max]`.
    #[inline(always)]
    fn scan_row(
        &mut self,
        row: usize,
        first: usize,
        last: usize,
        min: DVec2,
        max: DVec2,
        hit: &mut impl FnMut(&Blocker) -> bool,
    ) -> bool {
        let row_start = row * self.columns;
        let end = self.cell_starts[row_start + last + 1] as usize;
        let mut slot = self.live_from(self.cell_starts[row_start + first] as usize);
        while slot < end {
            let blocker = self.blockers[slot];
            let pos = blocker.pos;
            if pos.x >= min.x && pos.x <= max.x && pos.y >= min.y && pos.y <= max.y && hit(&blocker)
            {
                return true;
            }
            slot = self.live_from(slot + 1);
        }
        false
    }
}

/// A triangle's outline as two x-of-y chains, for cutting horizontal strips:
/// the long edge from the lowest to the highest vertex, and the two-edge
/// chain through the middle vertex.
struct Outline {
    bottom: DVec2,
    middle: DVec2,
    /// dx/dy along the long edge, the lower and the upper short edge (zero
    /// for a horizontal edge, which is never interpolated along).
    long_slope: f64,
    lower_slope: f64,
    upper_slope: f64,
}

impl Outline {
    #[inline]
    fn new(a: DVec2, b: DVec2, c: DVec2) -> Self {
        let mut by_y = [a, b, c];
        if by_y[1].y < by_y[0].y {
            by_y.swap(0, 1);
        }
        if by_y[2].y < by_y[1].y {
            by_y.swap(1, 2);
        }
        if by_y[1].y < by_y[0].y {
            by_y.swap(0, 1);
        }
        let [bottom, middle, top] = by_y;
        let slope = |from: DVec2, to: DVec2| {
            let dy = to.y - from.y;
            if dy != 0.0 { (to.x - from.x) / dy } else { 0.0 }
        };
        Self {
            bottom,
            middle,
            long_slope: slope(bottom, top),
            lower_slope: slope(bottom, middle),
            upper_slope: slope(middle, top),
        }
    }

    /// The triangle's x extent within `low <= y <= high`, a range inside its
    /// y span. The triangle's part of a strip is a convex polygon whose
    /// corners lie on the strip's two bounding lines or at the middle vertex,
    /// so the extremes of those few x values are its extent. Rounding of the
    /// interpolation is a few ulps; the caller's margin absorbs it.
    #[inline(always)]
    fn x_extent(&self, low: f64, high: f64) -> (f64, f64) {
        let long_at = |y: f64| self.bottom.x + (y - self.bottom.y) * self.long_slope;
        let chain_at = |y: f64| {
            if y <= self.middle.y {
                self.bottom.x + (y - self.bottom.y) * self.lower_slope
            } else {
                self.middle.x + (y - self.middle.y) * self.upper_slope
            }
        };
        let (x0, x1, x2, x3) = (long_at(low), long_at(high), chain_at(low), chain_at(high));
        let mut extent_low = min2(min2(x0, x1), min2(x2, x3));
        let mut extent_high = max2(max2(x0, x1), max2(x2, x3));
        if low <= self.middle.y && self.middle.y <= high {
            extent_low = min2(extent_low, self.middle.x);
            extent_high = max2(extent_high, self.middle.x);
        }
        (extent_low, extent_high)
    }
}

/// `scaled` (a coordinate in cell units) rounded down and clamped to
/// `0..count`. Converting to `i64` and clamping as integers is much cheaper
/// than the saturating conversion to `usize`; `as i64` saturates too, so
/// huge values still clamp correctly.
#[inline(always)]
fn cell_coordinate(scaled: f64, last: f64) -> usize {
    min2(max2(scaled, 0.0), last) as u32 as usize
}

// Minimum and maximum of values that are never NaN: a plain comparison is a
// single instruction, where `f64::min` also has to handle NaN.

#[inline(always)]
fn min2(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

#[inline(always)]
fn max2(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

#[inline(always)]
fn min3(a: f64, b: f64, c: f64) -> f64 {
    min2(min2(a, b), c)
}

#[inline(always)]
fn max3(a: f64, b: f64, c: f64) -> f64 {
    max2(max2(a, b), c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangulate::predicates::orient;
    use crate::triangulate::ring::Corner;

    fn vertex(x: f64, y: f64, corner: Corner) -> Vertex {
        Vertex {
            pos: DVec2::new(x, y),
            prev: 0,
            next: 0,
            stamp: 0,
            grid_slot: NO_SLOT,
            corner,
            refused_for_spike: false,
        }
    }

    fn inside_closed(t: [DVec2; 3], p: DVec2) -> bool {
        let [a, b, c] = t;
        let sign = orient(a, b, c).signum();
        orient(a, b, p) * sign >= 0.0
            && orient(b, c, p) * sign >= 0.0
            && orient(c, a, p) * sign >= 0.0
    }

    /// Every query must offer every live blocker inside the triangle,
    /// whatever the grid's shape (square, thin, a single point, empty) and
    /// after deletions.
    #[test]
    fn triangle_queries_offer_every_blocker_inside() {
        let mut layouts: Vec<Vec<Vertex>> = vec![
            (0..400)
                .map(|i| {
                    let corner = if i % 3 == 0 {
                        Corner::Convex
                    } else {
                        Corner::Reflex
                    };
                    vertex(
                        ((i * 37) % 101) as f64 * 0.1,
                        ((i * 53) % 97) as f64 * 0.1,
                        corner,
                    )
                })
                .collect(),
            (0..50)
                .map(|i| vertex(i as f64, 1e-300 * i as f64, Corner::Reflex))
                .collect(),
            (0..50)
                .map(|i| vertex(0.5 * i as f64, 3.0, Corner::Reflex))
                .collect(),
            vec![vertex(2.0, 2.0, Corner::Reflex); 3],
            vec![
                vertex(1e-310, 0.0, Corner::Reflex),
                vertex(2e-310, 1e-311, Corner::Reflex),
            ],
            vec![vertex(2.0, 2.0, Corner::Convex)],
        ];
        let triangles = [
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(10.0, 0.0),
                DVec2::new(0.0, 10.0),
            ],
            [
                DVec2::new(2.05, 3.0),
                DVec2::new(2.75, 8.15),
                DVec2::new(2.1, 8.0),
            ],
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(9.7, 9.3),
                DVec2::new(9.6, 9.4),
            ],
            [
                DVec2::new(-5.0, -5.0),
                DVec2::new(-1.0, -1.0),
                DVec2::new(-1.0, -3.0),
            ],
            [
                DVec2::new(2.0, 2.0),
                DVec2::new(3.0, 2.0),
                DVec2::new(2.0, 3.0),
            ],
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(60.0, 3.0),
                DVec2::new(59.0, 3.0),
            ],
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(60.0, 0.0),
                DVec2::new(0.0, 1e-300),
            ],
        ];
        for vertices in &mut layouts {
            let mut grid = BlockerGrid::new(vertices, 100.0, GridBuffers::default());
            for round in 0..2 {
                for triangle in triangles {
                    let mut offered = vec![];
                    grid.any_in_triangle(triangle, |blocker| {
                        offered.push(blocker.vertex);
                        false
                    });
                    for (i, v) in vertices.iter().enumerate() {
                        if v.corner.blocks_ears() && inside_closed(triangle, v.pos) {
                            assert!(
                                offered.contains(&(i as u32)),
                                "vertex {i} at {} missed by {triangle:?}",
                                v.pos
                            );
                        }
                    }
                }
                // Second round: every other blocker deleted.
                if round == 0 {
                    for (i, v) in vertices.iter_mut().enumerate() {
                        if i % 2 == 0 && v.corner.blocks_ears() {
                            grid.remove(v.grid_slot);
                            v.corner = Corner::Convex;
                        }
                    }
                }
            }
        }
    }
}
