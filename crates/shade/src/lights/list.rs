//! Light lists: subsets of a frame's lights as index slices, and the
//! per-tile lists a fragment shader reads (tiled light culling, as
//! Forward+ renderers do).
//!
//! The planner writes the lists; the shaders and the vertex lighting only
//! read them. Every index is checked where it is used, so a stale list
//! cannot panic.

/// log2 of the side of a light tile: tiles of 32×32 pixels, small enough
/// that a light reaching a few metres covers few of them at 1280×720,
/// large enough that the lists of a frame stay short to build. (Not the
/// raster core's 64-pixel bin tiles: the two grids are independent.)
pub const LIGHT_TILE_SHIFT: u32 = 5;

/// Side of a light tile in pixels.
pub const LIGHT_TILE_SIZE: u32 = 1 << LIGHT_TILE_SHIFT;

/// The shift of a grid with one tile for the whole image (any pixel
/// coordinate below 2^31 shifts to 0).
pub(crate) const ONE_TILE_SHIFT: u32 = 31;

/// A subset of a frame's non-ambient lights: for each kind, ascending
/// indices into that kind's lights (directional, point, spot, each in
/// gathering order). The planner builds one per object and per screen
/// tile; [`LightSet::for_each_arriving_in`](crate::LightSet::for_each_arriving_in)
/// walks it.
///
/// Indices out of range are ignored, so a stale list cannot panic.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LightList<'a> {
    /// Indices of directional lights.
    pub directionals: &'a [u32],
    /// Indices of point lights.
    pub points: &'a [u32],
    /// Indices of spot lights.
    pub spots: &'a [u32],
}

impl LightList<'_> {
    /// Number of lights in the list.
    pub fn len(&self) -> usize {
        self.directionals.len() + self.points.len() + self.spots.len()
    }

    /// Whether the list holds no light.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Where one light list lies in an index array: directional lights at
/// `start..points`, point lights at `points..spots`, spots at
/// `spots..end`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct ListRange {
    pub start: u32,
    pub points: u32,
    pub spots: u32,
    pub end: u32,
}

impl ListRange {
    /// The list this range marks in `indices` (empty parts where out of
    /// range, which a plan never produces).
    #[inline(always)]
    pub fn list<'a>(&self, indices: &'a [u32]) -> LightList<'a> {
        let part = |a: u32, b: u32| indices.get(a as usize..b as usize).unwrap_or(&[]);
        LightList {
            directionals: part(self.start, self.points),
            points: part(self.points, self.spots),
            spots: part(self.spots, self.end),
        }
    }
}

/// The tiles of one draw: an inclusive rectangle of tiles, one light list
/// per tile in row-major order starting at `first_range` of the plan's
/// tile ranges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TileRect {
    /// log2 of the tile side ([`LIGHT_TILE_SHIFT`], or
    /// [`ONE_TILE_SHIFT`] for one tile over the whole image).
    pub shift: u32,
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
    pub first_range: u32,
}

impl TileRect {
    /// One tile for the whole image, its list the range at `first_range`.
    pub fn whole_image(first_range: u32) -> Self {
        Self {
            shift: ONE_TILE_SHIFT,
            x0: 0,
            y0: 0,
            x1: 0,
            y1: 0,
            first_range,
        }
    }

    /// Number of tiles.
    pub fn count(&self) -> usize {
        self.columns() as usize * (self.y1 - self.y0 + 1) as usize
    }

    /// Number of tile columns.
    pub fn columns(&self) -> u32 {
        self.x1 - self.x0 + 1
    }
}

/// The per-tile light lists of one draw, as its fragment shader reads
/// them: a pixel finds its tile with two shifts, and its list in one
/// lookup.
#[derive(Debug, Clone, Copy)]
pub struct TileLights<'a> {
    rect: TileRect,
    ranges: &'a [ListRange],
    indices: &'a [u32],
}

impl<'a> TileLights<'a> {
    pub(crate) fn new(rect: TileRect, ranges: &'a [ListRange], indices: &'a [u32]) -> Self {
        let first = rect.first_range as usize;
        let ranges = ranges.get(first..first + rect.count()).unwrap_or(&[]);
        Self {
            rect,
            ranges,
            indices,
        }
    }

    /// The lights to evaluate at pixel (`x`, `y`). A pixel outside the
    /// draw's rectangle (which the planner makes cover every pixel the
    /// object can reach) takes the nearest tile's list.
    #[inline(always)]
    pub fn at(&self, x: u32, y: u32) -> LightList<'a> {
        self.list(self.tile(x, y))
    }

    /// The tile of pixel (`x`, `y`), as [`Self::list`] takes it: pixels
    /// with the same tile have the same list.
    #[inline(always)]
    pub fn tile(&self, x: u32, y: u32) -> u32 {
        let r = &self.rect;
        let column = (x >> r.shift).clamp(r.x0, r.x1) - r.x0;
        let row = (y >> r.shift).clamp(r.y0, r.y1) - r.y0;
        row * r.columns() + column
    }

    /// The light list of `tile` (from [`Self::tile`]).
    #[inline(always)]
    pub fn list(&self, tile: u32) -> LightList<'a> {
        match self.ranges.get(tile as usize) {
            Some(range) => range.list(self.indices),
            None => LightList::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_cuts_its_list_by_kind_and_ignores_what_is_out_of_range() {
        let indices = [0, 1, 0, 2, 5, 1];
        let range = ListRange {
            start: 1,
            points: 2,
            spots: 4,
            end: 6,
        };
        let list = range.list(&indices);
        assert_eq!(list.directionals, [1]);
        assert_eq!(list.points, [0, 2]);
        assert_eq!(list.spots, [5, 1]);
        assert_eq!(list.len(), 5);
        let stale = ListRange { end: 9, ..range };
        assert!(stale.list(&indices).spots.is_empty());
    }

    #[test]
    fn pixels_find_their_tile_and_outside_pixels_the_nearest() {
        // Tiles (1..=2, 0..=1) of 32 pixels, lists 0..4 in row-major order:
        // each list holds its own number as one directional index.
        let indices = [0, 1, 2, 3];
        let ranges: Vec<ListRange> = (0..4)
            .map(|i| ListRange {
                start: i,
                points: i + 1,
                spots: i + 1,
                end: i + 1,
            })
            .collect();
        let rect = TileRect {
            shift: LIGHT_TILE_SHIFT,
            x0: 1,
            y0: 0,
            x1: 2,
            y1: 1,
            first_range: 0,
        };
        let tiles = TileLights::new(rect, &ranges, &indices);
        let cases = [
            ((32, 0), 0),
            ((95, 31), 1),
            ((40, 40), 2),
            ((70, 63), 3),
            ((0, 0), 0),     // left of the rectangle: the nearest column
            ((500, 500), 3), // beyond it: the last tile
        ];
        for ((x, y), list) in cases {
            assert_eq!(tiles.at(x, y).directionals, [list], "pixel ({x}, {y})");
        }
        let whole = TileLights::new(TileRect::whole_image(2), &ranges, &indices);
        assert_eq!(whole.at(4000, 3000).directionals, [2]);
    }
}
