//! The nearest and farthest stored distance over square blocks of a map,
//! so that a lookup can tell that none (or all) of its taps are occluded
//! without taking them (docs/MODEL.md §8, phase 2); and per block the one
//! convex caster that can have drawn into it, so that a lookup on that
//! caster can tell that its taps read only its own surface
//! (docs/MODEL.md §8.8).

use rayon::prelude::*;

use umbra_raster::lanes::{
    LANES, Lanes, Mask, Select, Simd, SimdBase, SimdFrom, SimdMask, flags, i32x8, load, splat,
};
use umbra_raster::texel_blocks::{BLOCK_SIDE, BLOCK_TEXELS, block_row_len};

use crate::texels::{FaceTexels, Window, resize_in_parallel};

/// log2 of the side of the finest level's blocks: 8×8 texels. Finer
/// levels cost memory and build time (half the map's size per side would
/// be a third of the map again, twice) and tell little more: a lookup's
/// rectangle of taps spans a few texels, and an 8×8 block around it is
/// as often all lit or all occluded as a smaller one, except along
/// shadow edges, where the taps are taken anyway.
const FINEST_SHIFT: usize = 3;

/// Side of the finest level's blocks, in texels.
const BLOCK: usize = 1 << FINEST_SHIFT;

/// Columns of texels reduced together when the finest level is built: a
/// whole number of blocks, small enough for the stack.
const STRIP: usize = 64;

/// The owner id of nothing: no receiver has it.
pub(crate) const NO_OWNER: u32 = u32::MAX;

/// The owner id of every caster that is not convex: no receiver has it.
pub(crate) const NOT_CONVEX: u32 = u32::MAX - 1;

/// Who can have drawn into a region of a face: the **principal** — the
/// caster with the nearest claim on it ([`NO_OWNER`] when none claimed
/// it) — a lower bound `near` of the distances it drew there, and a lower
/// bound `other` of every distance any other caster drew there (+∞ when
/// none did). So a receiver on a convex principal, whose taps all lie
/// nearer than `other`, can only be shadowed there by itself
/// (docs/MODEL.md §8.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ownership {
    pub owner: u32,
    pub near: f32,
    pub other: f32,
}

impl Ownership {
    /// A region no caster claimed.
    pub const NONE: Self = Self {
        owner: NO_OWNER,
        near: f32::INFINITY,
        other: f32::INFINITY,
    };

    /// A region anyone may have drawn into, at any distance.
    pub const UNKNOWN: Self = Self {
        owner: NOT_CONVEX,
        near: f32::NEG_INFINITY,
        other: f32::NEG_INFINITY,
    };

    /// The ownership of two regions together (or of a region and one
    /// more claim): the nearer principal stays (the first on a tie), and
    /// the other's distances join `other`.
    #[inline(always)]
    fn merge(self, b: Self) -> Self {
        if b.owner == NO_OWNER {
            self
        } else if self.owner == NO_OWNER {
            b
        } else if self.owner == b.owner {
            Self {
                owner: self.owner,
                near: self.near.min(b.near),
                other: self.other.min(b.other),
            }
        } else {
            let (principal, loser) = if b.near < self.near {
                (b, self)
            } else {
                (self, b)
            };
            Self {
                owner: principal.owner,
                near: principal.near,
                other: principal.other.min(loser.other).min(loser.near),
            }
        }
    }
}

/// Per face and block of the pyramid's finest level, who can have drawn
/// into it ([`Ownership`]). Phase 1 fills it; the pyramid keeps it with
/// its coarser levels.
#[derive(Debug, Clone, Default)]
pub(crate) struct OwnerGrid {
    /// Blocks per side of a face.
    side: usize,
    faces: usize,
    /// Whether its memory could be had: if not, nothing is known of any
    /// block.
    known: bool,
    cells: Vec<Ownership>,
}

impl OwnerGrid {
    /// Knows nothing of any block and takes no claim, for a map without
    /// summaries (keeping its memory).
    pub fn disable(&mut self) {
        self.known = false;
        self.faces = 0;
    }

    /// Whether the grid takes claims.
    pub fn active(&self) -> bool {
        self.known
    }

    /// Empties the grid for `faces` faces of `size`² texels (keeping its
    /// memory).
    pub fn reset(&mut self, size: u32, faces: usize) {
        self.side = (size as usize).div_ceil(BLOCK);
        self.faces = faces;
        let len = faces * self.side * self.side;
        self.cells.clear();
        self.known = self.cells.try_reserve_exact(len).is_ok();
        if self.known {
            resize_in_parallel(&mut self.cells, len, Ownership::NONE);
        }
    }

    /// Claims the texels `x0..=x1` × `y0..=y1` of `face` for `owner`
    /// (a receiver id or [`NOT_CONVEX`]), which draws there at distances
    /// of at least `near`.
    #[inline]
    pub fn claim(&mut self, face: usize, [x0, y0, x1, y1]: [u32; 4], owner: u32, near: f32) {
        let claim = Ownership {
            owner,
            near,
            other: f32::INFINITY,
        };
        if !self.known || face >= self.faces {
            return;
        }
        let last = self.side - 1;
        let block = |v: u32| ((v as usize) >> FINEST_SHIFT).min(last);
        let (bx0, by0, bx1, by1) = (block(x0), block(y0), block(x1), block(y1));
        for by in by0..=by1 {
            let row = (face * self.side + by) * self.side;
            for cell in &mut self.cells[row + bx0..=row + bx1] {
                *cell = cell.merge(claim);
            }
        }
    }
}

/// Per face, levels 3, 4, … of a min/max pyramid: level k holds, per
/// block of 2^k × 2^k texels, the smallest and largest stored distance
/// (a block at the map's edge covers what is left); the last level is
/// one block per face.
#[derive(Debug, Clone, Default)]
pub(crate) struct DepthPyramid {
    /// (start in `min`/`max` of face 0, side in blocks) per level k ≥ 3
    /// (index k − 3); face f starts `f · side²` later.
    levels: Vec<(usize, usize)>,
    faces: usize,
    min: Vec<f32>,
    max: Vec<f32>,
    /// Per block, who can have drawn into it.
    owner: Vec<Ownership>,
}

impl DepthPyramid {
    /// Rebuilds the pyramid of `texels` (their faces, of their size) and
    /// of the casters' claims on them, `owners`;
    /// leaves it empty (no early-outs) when its memory cannot be had. The
    /// finest level is built in parallel, one row of blocks per task; a
    /// block outside a face's window holds only +∞, and one that the
    /// window cuts has +∞ as its largest distance.
    pub fn build(&mut self, texels: &FaceTexels, owners: &OwnerGrid) {
        let (size, faces) = (texels.size() as usize, texels.windows().len());
        self.levels.clear();
        self.faces = faces;
        let mut len = 0;
        let mut side = size.div_ceil(1 << FINEST_SHIFT);
        loop {
            self.levels.push((len, side));
            len += faces * side * side;
            if side == 1 {
                break;
            }
            side = side.div_ceil(2);
        }
        if len > self.min.capacity()
            && (self.min.try_reserve_exact(len - self.min.len()).is_err()
                || self.max.try_reserve_exact(len - self.max.len()).is_err()
                || self
                    .owner
                    .try_reserve_exact(len - self.owner.len())
                    .is_err())
        {
            self.levels.clear();
            return;
        }
        // Every entry is written below; the fill only sizes the vectors.
        resize_in_parallel(&mut self.min, len, f32::INFINITY);
        resize_in_parallel(&mut self.max, len, f32::NEG_INFINITY);
        resize_in_parallel(&mut self.owner, len, Ownership::NONE);

        // The finest level from the windows: per row of blocks, the rows'
        // element-wise minimum and maximum over a strip of the window's
        // columns (vector code: no reduction across lanes), then each
        // block's 8 columns.
        let (_, side) = self.levels[0];
        let finest = faces * side * side;
        self.min[..finest]
            .par_chunks_mut(side)
            .zip(self.max[..finest].par_chunks_mut(side))
            .enumerate()
            .for_each(|(row, (row_min, row_max))| {
                row_min.fill(f32::INFINITY);
                row_max.fill(f32::INFINITY);
                let (face, by) = (row / side, row % side);
                let window = texels.window(face);
                let (wx0, wy0) = (window.x0 as usize, window.y0 as usize);
                let (wx1, wy1) = (wx0 + window.width as usize, wy0 + window.height as usize);
                let block_rows = by * BLOCK..((by + 1) * BLOCK).min(size);
                let rows = block_rows.start.max(wy0)..block_rows.end.min(wy1);
                if rows.is_empty() || wx0 >= wx1 {
                    return;
                }
                let rows_whole = rows == block_rows;
                if wx0 % BLOCK == 0 && wy0 % BLOCK == 0 {
                    let bounds = (row_min, row_max);
                    aligned_row(texels.stored(), &window, by, size, rows_whole, bounds);
                    return;
                }
                let mut texel_row = [0.0f32; STRIP];
                // Strips start on block boundaries, so that a strip's
                // blocks are whole blocks of the face.
                let first_block = wx0 / BLOCK;
                for x0 in (first_block * BLOCK..wx1).step_by(STRIP) {
                    let strip_end = (x0 + STRIP).min(wx1);
                    let (from, to) = (x0.max(wx0), strip_end);
                    let (mut lo, mut hi) = ([f32::INFINITY; STRIP], [f32::NEG_INFINITY; STRIP]);
                    for y in rows.clone() {
                        let texel_row = &mut texel_row[..to - from];
                        texels.read_row(&window, (y - wy0) as u32, (from - wx0) as u32, texel_row);
                        let (lo, hi) = (&mut lo[from - x0..], &mut hi[from - x0..]);
                        for ((lo, hi), &d) in lo.iter_mut().zip(hi.iter_mut()).zip(&*texel_row) {
                            *lo = lo.min(d);
                            *hi = hi.max(d);
                        }
                    }
                    for bx in x0 / BLOCK..strip_end.div_ceil(BLOCK) {
                        let face_columns = bx * BLOCK..((bx + 1) * BLOCK).min(size);
                        let columns = face_columns.start.max(from)..face_columns.end.min(to);
                        let strip_columns = columns.start - x0..columns.end - x0;
                        row_min[bx] = lo[strip_columns.clone()]
                            .iter()
                            .fold(f32::INFINITY, |a, &d| a.min(d));
                        let whole = rows_whole && columns == face_columns;
                        row_max[bx] = if whole {
                            hi[strip_columns]
                                .iter()
                                .fold(f32::NEG_INFINITY, |a, &d| a.max(d))
                        } else {
                            // Texels outside the window are +∞.
                            f32::INFINITY
                        };
                    }
                }
            });

        // The finest level's owners, from the claims.
        if owners.known && owners.side == side && owners.faces == faces {
            self.owner[..finest].copy_from_slice(&owners.cells);
        } else {
            self.owner[..finest].fill(Ownership::UNKNOWN);
        }

        // Each coarser block reads its (up to) 2×2 sources directly.
        let mut source_side = side;
        for level in 1..self.levels.len() {
            let (start, side) = self.levels[level];
            let (source_start, _) = self.levels[level - 1];
            let (lower, upper) = (self.min.split_at_mut(start), self.max.split_at_mut(start));
            let owners = self.owner.split_at_mut(start);
            let (source_min, source_max) = (&lower.0[source_start..], &upper.0[source_start..]);
            let source_owner = &owners.0[source_start..];
            let (dst_min, dst_max, dst_owner) = (
                &mut lower.1[..faces * side * side],
                &mut upper.1[..faces * side * side],
                &mut owners.1[..faces * side * side],
            );
            for face in 0..faces {
                let face_source = face * source_side * source_side;
                for by in 0..side {
                    let rows = [2 * by, (2 * by + 1).min(source_side - 1)];
                    for bx in 0..side {
                        let cols = [2 * bx, (2 * bx + 1).min(source_side - 1)];
                        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
                        let mut owner = Ownership::NONE;
                        for y in rows {
                            for x in cols {
                                let i = face_source + y * source_side + x;
                                lo = lo.min(source_min[i]);
                                hi = hi.max(source_max[i]);
                                owner = owner.merge(source_owner[i]);
                            }
                        }
                        let o = (face * side + by) * side + bx;
                        dst_min[o] = lo;
                        dst_max[o] = hi;
                        dst_owner[o] = owner;
                    }
                }
            }
            source_side = side;
        }
    }

    /// Empties the pyramid (keeping its memory): no early-outs.
    pub fn clear(&mut self) {
        self.levels.clear();
        self.faces = 0;
    }

    /// The smallest stored distance of every face (+∞ when nothing is
    /// stored), or `None` when the pyramid is empty.
    pub fn nearest(&self) -> Option<f32> {
        let &(start, side) = self.levels.last()?;
        debug_assert_eq!(side, 1);
        Some(
            self.min[start..start + self.faces]
                .iter()
                .fold(f32::INFINITY, |a, &b| a.min(b)),
        )
    }

    /// The smallest and largest stored distance over the texels
    /// `x0..=x1` × `y0..=y1` of `face` (and possibly a few more around
    /// them); (−∞, +∞) when the pyramid is empty.
    #[cfg(test)]
    pub fn bounds(&self, face: usize, x0: usize, y0: usize, x1: usize, y1: usize) -> (f32, f32) {
        let (lo, hi, _) = self.summary(face, x0, y0, x1, y1);
        (lo, hi)
    }

    /// [`Self::bounds`] and who can have drawn into the blocks that hold
    /// them (nothing known of anyone when
    /// the pyramid is empty).
    #[inline]
    pub fn summary(
        &self,
        face: usize,
        x0: usize,
        y0: usize,
        x1: usize,
        y1: usize,
    ) -> (f32, f32, Ownership) {
        if self.levels.is_empty() || face >= self.faces {
            return (f32::NEG_INFINITY, f32::INFINITY, Ownership::UNKNOWN);
        }
        let level = summary_level(x0, y0, x1, y1).min(self.levels.len() - 1);
        let (start, side) = self.levels[level];
        let shift = level + FINEST_SHIFT;
        let last = side - 1;
        let (bx0, by0) = ((x0 >> shift).min(last), (y0 >> shift).min(last));
        let (bx1, by1) = ((x1 >> shift).min(last), (y1 >> shift).min(last));
        // At most 2 × 2 blocks (the last level is one block per face),
        // read in rows as a loop over them would: where the rectangle
        // spans one block across (or down), that block is read twice,
        // which changes nothing — min, max and `Ownership::merge` are
        // idempotent — and spares the loop's branches.
        let first = start + (face * side + by0) * side + bx0;
        let (across, down) = (usize::from(bx1 > bx0), if by1 > by0 { side } else { 0 });
        let cells = [first, first + across, first + down, first + down + across];
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut owner = Ownership::NONE;
        for i in cells {
            lo = lo.min(self.min[i]);
            hi = hi.max(self.max[i]);
            owner = owner.merge(self.owner[i]);
        }
        (lo, hi, owner)
    }
}

/// [`DepthPyramid::summary`] of a rectangle per lane: the least and
/// largest stored distance, and the merged [`Ownership`]'s principal,
/// `near` and `other` (owner ids as i32 bit patterns).
pub(crate) struct SummaryLanes<S: Simd> {
    pub lo: Lanes<S>,
    pub hi: Lanes<S>,
    pub owner: i32x8<S>,
    pub other: Lanes<S>,
}

/// [`Ownership`] on lanes.
#[derive(Clone, Copy)]
struct OwnershipLanes<S: Simd> {
    owner: i32x8<S>,
    near: Lanes<S>,
    other: Lanes<S>,
}

impl<S: Simd> OwnershipLanes<S> {
    /// The same ownership in every lane.
    #[inline(always)]
    fn splat(simd: S, o: Ownership) -> Self {
        Self {
            owner: i32x8::splat(simd, o.owner as i32),
            near: splat(simd, o.near),
            other: splat(simd, o.other),
        }
    }

    /// [`Ownership::merge`] lane by lane, its branches as selects (its
    /// `min`s are `f32::min`, which `min_precise` is).
    #[inline(always)]
    fn merge(self, b: Self) -> Self {
        let none = NO_OWNER as i32;
        let (a_none, b_none) = (self.owner.simd_eq(none), b.owner.simd_eq(none));
        let same = self.owner.simd_eq(b.owner);
        let b_wins = b.near.simd_lt(self.near);
        let pick = |x: Lanes<S>, y: Lanes<S>| b_wins.select(x, y);
        let (principal_other, loser_other) = (pick(b.other, self.other), pick(self.other, b.other));
        let loser_near = pick(self.near, b.near);
        let apart = Self {
            owner: b_wins.select(b.owner, self.owner),
            near: pick(b.near, self.near),
            other: principal_other
                .min_precise(loser_other)
                .min_precise(loser_near),
        };
        let merged = Self {
            owner: apart.owner,
            near: same.select(self.near.min_precise(b.near), apart.near),
            other: same.select(self.other.min_precise(b.other), apart.other),
        };
        let or_b = |x: Lanes<S>, y: Lanes<S>, z: Lanes<S>| b_none.select(x, a_none.select(y, z));
        Self {
            owner: b_none.select(self.owner, a_none.select(b.owner, merged.owner)),
            near: or_b(self.near, b.near, merged.near),
            other: or_b(self.other, b.other, merged.other),
        }
    }
}

impl DepthPyramid {
    /// [`Self::summary`] per lane where `wanted`, of `face` and the
    /// rectangle `[x0, y0, x1, y1]` (each `x0 ≤ x1`, `y0 ≤ y1`, within
    /// the face), bit for bit; the owners only where `owned` too (elsewhere
    /// they are [`Ownership::NONE`]: a lookup not exempt under §8.8 does
    /// not read them). Lanes not wanted hold the summary of an empty
    /// pyramid (nothing known). The level and the
    /// blocks are found on lanes; a block every lane reads is read once,
    /// others lane by lane (there is no gather in the SIMD vocabulary),
    /// and the bounds are reduced on lanes.
    #[inline(always)]
    pub fn summary_lanes<S: Simd>(
        &self,
        simd: S,
        face: i32x8<S>,
        [x0, y0, x1, y1]: [i32x8<S>; 4],
        wanted: Mask<S>,
        owned: Mask<S>,
    ) -> SummaryLanes<S> {
        let known = wanted & face.simd_lt(self.faces as i32) & face.simd_ge(0);
        let unknown = SummaryLanes {
            lo: splat(simd, f32::NEG_INFINITY),
            hi: splat(simd, f32::INFINITY),
            owner: i32x8::splat(simd, Ownership::UNKNOWN.owner as i32),
            other: splat(simd, Ownership::UNKNOWN.other),
        };
        let Some(&(last_start, last_side)) = self.levels.last() else {
            return unknown;
        };
        // The first level where each lane's rectangle spans at most 2 × 2
        // blocks (`summary_level` as a loop over the levels, on lanes),
        // the last level where none does.
        let last_level = self.levels.len() - 1;
        let (ax, bx) = (x0 >> FINEST_SHIFT as u32, x1 >> FINEST_SHIFT as u32);
        let (ay, by) = (y0 >> FINEST_SHIFT as u32, y1 >> FINEST_SHIFT as u32);
        let mut start = i32x8::splat(simd, last_start as i32);
        let mut side = i32x8::splat(simd, last_side as i32);
        let mut shift = i32x8::splat(simd, (last_level + FINEST_SHIFT) as i32);
        let mut found = !known;
        for (k, &(level_start, level_side)) in self.levels[..last_level].iter().enumerate() {
            let k_bits = k as u32;
            let fits = ((bx >> k_bits) - (ax >> k_bits)).simd_le(1)
                & ((by >> k_bits) - (ay >> k_bits)).simd_le(1);
            let here = fits & !found;
            start = here.select(i32x8::splat(simd, level_start as i32), start);
            side = here.select(i32x8::splat(simd, level_side as i32), side);
            shift = here.select(i32x8::splat(simd, (k + FINEST_SHIFT) as i32), shift);
            found |= fits;
            if found.to_bitmask() == (1 << LANES) - 1 {
                break;
            }
        }
        let last = side - 1;
        let (bx0, by0) = ((x0 >> shift).min(last), (y0 >> shift).min(last));
        let (bx1, by1) = ((x1 >> shift).min(last), (y1 >> shift).min(last));
        let first = start + (face * side + by0) * side + bx0;
        let across = bx1
            .simd_gt(bx0)
            .select(i32x8::splat(simd, 1), i32x8::splat(simd, 0));
        let down = by1.simd_gt(by0).select(side, i32x8::splat(simd, 0));
        let cells: [[i32; LANES]; 4] = [
            first.into(),
            (first + across).into(),
            (first + down).into(),
            (first + down + across).into(),
        ];
        let (known_flags, owned_flags) = (flags(simd, known), flags(simd, known & owned));
        let (mut lo, mut hi) = (splat(simd, f32::INFINITY), splat(simd, f32::NEG_INFINITY));
        let mut owner = OwnershipLanes::splat(simd, Ownership::NONE);
        let Some(first_known) = known_flags.iter().position(|&k| k) else {
            return unknown;
        };
        let all = (1 << LANES) - 1;
        let mine = known & owned;
        let any_owned = mine.to_bitmask() != 0;
        let none = OwnershipLanes::splat(simd, Ownership::NONE);
        for cell in cells {
            // The lanes of a batch are neighbouring pixels, whose
            // rectangles mostly share their blocks: a block every known
            // lane reads is read once (the same values, so the same
            // result as the reads lane by lane).
            let key = cell[first_known];
            let shared = i32x8::simd_from(simd, cell).simd_eq(key) | !known;
            if shared.to_bitmask() == all {
                let i = key as usize;
                if let (Some(&min), Some(&max)) = (self.min.get(i), self.max.get(i)) {
                    lo = lo.min_precise(splat(simd, min));
                    hi = hi.max_precise(splat(simd, max));
                }
                if any_owned && let Some(&o) = self.owner.get(i) {
                    let o = OwnershipLanes::splat(simd, o);
                    owner = owner.merge(OwnershipLanes {
                        owner: mine.select(o.owner, none.owner),
                        near: mine.select(o.near, none.near),
                        other: mine.select(o.other, none.other),
                    });
                }
                continue;
            }
            let (mut cell_lo, mut cell_hi) = ([f32::INFINITY; LANES], [f32::NEG_INFINITY; LANES]);
            let mut cell_owner = [Ownership::NONE.owner as i32; LANES];
            let (mut near, mut other) = ([f32::INFINITY; LANES], [f32::INFINITY; LANES]);
            for l in 0..LANES {
                if !known_flags[l] {
                    continue;
                }
                let i = cell[l] as usize;
                if let (Some(&min), Some(&max)) = (self.min.get(i), self.max.get(i)) {
                    (cell_lo[l], cell_hi[l]) = (min, max);
                }
                if owned_flags[l]
                    && let Some(o) = self.owner.get(i)
                {
                    (cell_owner[l], near[l], other[l]) = (o.owner as i32, o.near, o.other);
                }
            }
            lo = lo.min_precise(load(simd, cell_lo));
            hi = hi.max_precise(load(simd, cell_hi));
            owner = owner.merge(OwnershipLanes {
                owner: i32x8::simd_from(simd, cell_owner),
                near: load(simd, near),
                other: load(simd, other),
            });
        }
        SummaryLanes {
            lo: known.select(lo, unknown.lo),
            hi: known.select(hi, unknown.hi),
            owner: known.select(owner.owner, unknown.owner),
            other: known.select(owner.other, unknown.other),
        }
    }
}

/// The first pyramid level (0 the finest) where the texels `x0..=x1` ×
/// `y0..=y1` (`x0 ≤ x1`, `y0 ≤ y1`) span at most 2 × 2 blocks, with no
/// cap at the number of levels. Per axis, with `a`, `b` the finest blocks
/// of the two ends and `d = b − a`, the rectangle spans at most two
/// blocks at level k when `(b >> k) − (a >> k) ≤ 1`. That holds at
/// `k = bits(d)` (then `d < 2^k`) and fails below `bits(d) − 1`
/// (`(b >> k) − (a >> k) ≥ d >> k ≥ 2` there), so only `bits(d) − 1`
/// needs a test.
#[inline(always)]
fn summary_level(x0: usize, y0: usize, x1: usize, y1: usize) -> usize {
    let axis = |lo: usize, hi: usize| {
        let (a, b) = (lo >> FINEST_SHIFT, hi >> FINEST_SHIFT);
        let d = b.saturating_sub(a);
        if d <= 1 {
            return 0;
        }
        let k = (usize::BITS - d.leading_zeros()) as usize - 1;
        if (b >> k) - (a >> k) <= 1 { k } else { k + 1 }
    };
    axis(x0, x1).max(axis(y0, y1))
}

/// Row `by` of the finest level (each block's least distance, and its
/// largest where the window holds the whole block, +∞ elsewhere) for a
/// face whose window starts on a block corner, as the general strip
/// reduction finds it: each 8 × 8 block is then 2 × 2 of the window's
/// 4 × 4 storage blocks (`umbra_raster::texel_blocks`), read whole. Their
/// padding is +∞, which changes no least distance, and lies only in
/// blocks the window cuts, whose largest is +∞ anyway.
fn aligned_row(
    stored: &[f32],
    window: &Window,
    by: usize,
    size: usize,
    rows_whole: bool,
    (row_min, row_max): (&mut [f32], &mut [f32]),
) {
    let side = BLOCK_SIDE as usize;
    let (wx0, wy0) = (window.x0 as usize, window.y0 as usize);
    let wx1 = wx0 + window.width as usize;
    let row_len = block_row_len(window.width);
    let storage_rows = (window.height as usize).div_ceil(side);
    let storage_columns = (window.width as usize).div_ceil(side);
    let r0 = (by * BLOCK - wy0) / side;
    for bx in wx0 / BLOCK..wx1.div_ceil(BLOCK) {
        let c0 = (bx * BLOCK - wx0) / side;
        // Element-wise over the storage blocks (vector code), then across.
        let (mut lo, mut hi) = (
            [f32::INFINITY; BLOCK_TEXELS],
            [f32::NEG_INFINITY; BLOCK_TEXELS],
        );
        for r in r0..(r0 + BLOCK / side).min(storage_rows) {
            for c in c0..(c0 + BLOCK / side).min(storage_columns) {
                let at = window.start + r * row_len + c * BLOCK_TEXELS;
                let Some(texels) = stored.get(at..at + BLOCK_TEXELS) else {
                    continue;
                };
                for ((lo, hi), &d) in lo.iter_mut().zip(hi.iter_mut()).zip(texels) {
                    *lo = lo.min(d);
                    *hi = hi.max(d);
                }
            }
        }
        let lo = lo.iter().fold(f32::INFINITY, |a, &d| a.min(d));
        let hi = hi.iter().fold(f32::NEG_INFINITY, |a, &d| a.max(d));
        let face_columns = bx * BLOCK..((bx + 1) * BLOCK).min(size);
        let whole = rows_whole && face_columns.end <= wx1;
        row_min[bx] = lo;
        row_max[bx] = if whole { hi } else { f32::INFINITY };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_raster::texel_blocks::blocked_index;

    /// The closed form of the summary's level is the first level where
    /// a loop over the levels finds the rectangle within 2 × 2 blocks,
    /// for every rectangle of a 2048-texel face with its ends up to 600
    /// texels apart, and for ends far apart.
    #[test]
    fn summary_level_is_the_first_level_within_two_by_two_blocks() {
        let looped = |lo: usize, hi: usize| {
            (0..)
                .find(|&k| (hi >> (k + FINEST_SHIFT)) - (lo >> (k + FINEST_SHIFT)) <= 1)
                .unwrap()
        };
        let mut checked = 0;
        for lo in (0..2048).step_by(3) {
            for hi in lo..(lo + 600).min(2048) {
                let expected = looped(lo, hi);
                assert_eq!(summary_level(lo, 0, hi, 0), expected, "{lo}..={hi}");
                assert_eq!(summary_level(0, lo, 0, hi), expected, "{lo}..={hi}");
                assert_eq!(summary_level(lo, lo, hi, lo), expected);
                checked += 1;
            }
        }
        assert!(checked > 300_000);
        for (lo, hi) in [(0, usize::MAX), (1, 1 << 40), (7, 8), (8, 23), (8, 24)] {
            assert_eq!(summary_level(lo, 5, hi, 5), looped(lo, hi), "{lo}..={hi}");
        }
    }

    /// Bounds over every rectangle of a small odd-sized three-face map
    /// contain the exact min and max of the rectangle: a face stored
    /// whole, one whose window cuts blocks, and one with nothing stored.
    #[test]
    fn bounds_contain_every_rectangle() {
        let size = 13u32;
        let value = |i: usize| {
            if i % 7 == 3 {
                f32::INFINITY
            } else {
                ((i * 37) % 101) as f32
            }
        };
        let mut texels = FaceTexels::default();
        texels.reset(size);
        // Each texel of a window by its place, the padding left +∞.
        let mut fill = |(x0, y0, x1, y1): (u32, u32, u32, u32), offset: usize| {
            let stored = texels.push_face((x0, y0, x1, y1)).unwrap();
            let width = x1 - x0;
            for y in 0..y1 - y0 {
                for x in 0..width {
                    let i = blocked_index(x, y, width);
                    stored[i] = value(i + offset);
                }
            }
        };
        fill((0, 0, size, size), 0);
        fill((3, 5, 12, 11), 1);
        texels.push_face((0, 0, 0, 0)).unwrap();
        let mut pyramid = DepthPyramid::default();
        pyramid.build(&texels, &OwnerGrid::default());
        let mut rectangles = vec![(0, 0, 12, 12), (3, 4, 5, 4), (11, 0, 12, 9), (6, 6, 6, 6)];
        for y in 0..13 {
            for x in 0..13 {
                rectangles.push((x, y, x, y));
                rectangles.push((x, y, (x + 5).min(12), (y + 3).min(12)));
            }
        }
        for face in 0..3 {
            for &(x0, y0, x1, y1) in &rectangles {
                let (lo, hi) = pyramid.bounds(face, x0, y0, x1, y1);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let d = texels.get(face, x as u32, y as u32);
                        assert!(
                            lo <= d && d <= hi,
                            "{face} ({x}, {y}): {d} not in [{lo}, {hi}]"
                        );
                    }
                }
            }
        }
        assert_eq!(
            pyramid.bounds(2, 0, 0, 12, 12),
            (f32::INFINITY, f32::INFINITY)
        );
        // Each finest block holds exactly its least stored distance, and
        // its largest where the window holds it whole (+∞ elsewhere),
        // through the aligned window (face 0) and the other (face 1).
        for face in 0..2 {
            let window = texels.window(face);
            for by in 0..2 {
                for bx in 0..2 {
                    let (x0, y0) = (bx * BLOCK, by * BLOCK);
                    let (x1, y1) = ((x0 + BLOCK).min(13) - 1, (y0 + BLOCK).min(13) - 1);
                    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
                    for y in y0..=y1 {
                        for x in x0..=x1 {
                            let d = texels.get(face, x as u32, y as u32);
                            (lo, hi) = (lo.min(d), hi.max(d));
                        }
                    }
                    let inside = |v: usize, start: u32, len: u32| {
                        (start as usize..(start + len) as usize).contains(&v)
                    };
                    let whole = inside(x0, window.x0, window.width)
                        && inside(x1, window.x0, window.width)
                        && inside(y0, window.y0, window.height)
                        && inside(y1, window.y0, window.height);
                    let expected = (lo, if whole { hi } else { f32::INFINITY });
                    assert_eq!(
                        pyramid.bounds(face, x0, y0, x1, y1),
                        expected,
                        "face {face}, block ({bx}, {by})"
                    );
                }
            }
        }
    }

    /// Claims merge into each block's principal — the caster of the
    /// nearest claim — with a lower bound of the others' distances, at
    /// every level: a block only the floor claims is the floor's; where a
    /// nearer object claims too, the object is principal and the floor's
    /// distance bounds the others; a farther caster leaves the floor
    /// principal and bounds the others by its own distance.
    #[test]
    fn ownership_keeps_the_nearest_caster_and_bounds_the_others() {
        let size = 64u32;
        let mut texels = FaceTexels::default();
        texels.reset(size);
        texels.push_face((0, 0, size, size)).unwrap().fill(5.0);
        let mut owners = OwnerGrid::default();
        owners.reset(size, 1);
        owners.claim(0, [0, 0, 63, 63], 7, 4.0);
        owners.claim(0, [20, 20, 27, 27], 9, 2.0);
        owners.claim(0, [40, 8, 47, 15], NOT_CONVEX, 6.0);
        let mut pyramid = DepthPyramid::default();
        pyramid.build(&texels, &owners);
        let own = |x0, y0, x1, y1| pyramid.summary(0, x0, y0, x1, y1).2;
        let ownership = |owner, near, other| Ownership { owner, near, other };
        assert_eq!(own(0, 0, 7, 7), ownership(7, 4.0, f32::INFINITY));
        assert_eq!(own(20, 20, 27, 27), ownership(9, 2.0, 4.0));
        assert_eq!(own(40, 8, 47, 15), ownership(7, 4.0, 6.0));
        assert_eq!(own(0, 0, 63, 63), ownership(9, 2.0, 4.0));
        // A grid whose memory was not had knows nothing.
        pyramid.build(&texels, &OwnerGrid::default());
        assert_eq!(pyramid.summary(0, 0, 0, 7, 7).2, Ownership::UNKNOWN);
    }
}
