//! Primitive assembly: a draw's triangle list turned into set-up
//! triangles. Each triangle is checked, clipped, projected and set up, in
//! submission order.

use crate::clip::{ClipPoint, ClipVertex, ClipVolume, MAX_CLIPPED_VERTICES};
use crate::setup::{ScreenVertex, Setup, Triangle, Viewport, setup_triangle};
use crate::state::{CullMode, DrawState};
use crate::stats::DrawStats;

/// Triangles per setup chunk: large enough to amortise a task, small enough
/// to balance two cores on a mesh of a few thousand triangles.
pub(crate) const SETUP_CHUNK: usize = 2048;

/// Bits of a [`SetUpIndex`] that hold a triangle's place in its chunk.
const LOCAL_BITS: u32 = 14;

// Clipping turns one triangle into at most `MAX_CLIPPED_VERTICES - 2`.
const _: () = assert!(SETUP_CHUNK * (MAX_CLIPPED_VERTICES - 2) <= 1 << LOCAL_BITS);

/// The most triangles one draw may submit: every chunk's index must fit
/// in the bits above [`LOCAL_BITS`] (2^29, half a billion).
pub(crate) const MAX_DRAW_TRIANGLES: usize = SETUP_CHUNK << (32 - LOCAL_BITS);

/// Where a set-up triangle is kept: its chunk in the high bits, its place
/// in the chunk's output in the low [`LOCAL_BITS`]. Ordered as the
/// triangles were submitted.
pub(crate) fn set_up_index(chunk: usize, local: usize) -> u32 {
    ((chunk << LOCAL_BITS) | local) as u32
}

/// A draw's set-up triangles (or their attributes) as setup left them:
/// one vector per chunk, read through [`set_up_index`]es. The tiles
/// read them in place, so a draw does not copy every chunk into one list
/// first (a copy and as much fresh memory again, per draw).
#[derive(Debug)]
pub(crate) struct Chunked<'a, T>(pub &'a [Vec<T>]);

impl<T> Clone for Chunked<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Chunked<'_, T> {}

impl<'a, T> Chunked<'a, T> {
    /// The entry at `index` (a [`set_up_index`] of an entry that exists).
    #[inline(always)]
    pub fn get(self, index: u32) -> &'a T {
        let local = (index & ((1 << LOCAL_BITS) - 1)) as usize;
        &self.0[(index >> LOCAL_BITS) as usize][local]
    }

    /// Every entry, with its index, in submission order.
    pub fn iter(self) -> impl Iterator<Item = (u32, &'a T)> {
        self.0.iter().enumerate().flat_map(|(chunk, entries)| {
            (entries.iter().enumerate())
                .map(move |(local, entry)| (set_up_index(chunk, local), entry))
        })
    }

    /// How many entries there are.
    pub fn len(self) -> usize {
        self.0.iter().map(Vec::len).sum()
    }
}

/// A vertex as every triangle that has it as a corner sees it before
/// clipping: its outcode and, inside the clip volume, its projection —
/// computed once per vertex rather than once per corner. Only a triangle
/// with every corner inside uses the projection (any other is clipped and
/// its polygon projected), and inside the guard band the snapped
/// coordinates lie below 2^24, so they are kept as `i32`: 32 bytes a
/// vertex.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Corner {
    x: i32,
    y: i32,
    depth: f64,
    inv_w: f64,
    code: u8,
    /// Whether the fields above hold the projection.
    projected: bool,
}

impl Corner {
    /// The projection of a corner inside the clip volume.
    #[inline(always)]
    fn screen(&self) -> Option<ScreenVertex> {
        self.projected.then_some(ScreenVertex {
            x: i64::from(self.x),
            y: i64::from(self.y),
            depth: self.depth,
            inv_w: self.inv_w,
        })
    }
}

/// What setup needs to know about the target and the draw state.
#[derive(Clone, Copy)]
pub(crate) struct SetupContext {
    volume: ClipVolume,
    viewport: Viewport,
    cull: CullMode,
}

impl SetupContext {
    /// The context of a draw with `state` into a `width × height` target.
    pub fn new(width: u32, height: u32, state: &DrawState) -> Self {
        Self {
            volume: ClipVolume::new(width, height),
            viewport: Viewport { width, height },
            cull: state.cull,
        }
    }

    /// `vertex` as a corner: its outcode against the clip volume and its
    /// projection, exactly as [`Self::run`] would compute them for each
    /// triangle it is a corner of.
    #[inline]
    pub fn corner<const N: usize>(&self, vertex: &ClipVertex<N>) -> Corner {
        let pos = vertex.pos_clip.as_dvec4();
        let code = self.volume.outcode(pos);
        let screen = (code == 0)
            .then(|| self.viewport.project_pos(pos))
            .flatten();
        let fits = |v: i64| i32::try_from(v).ok();
        match screen.and_then(|s| Some((fits(s.x)?, fits(s.y)?, s))) {
            Some((x, y, s)) => Corner {
                x,
                y,
                depth: s.depth,
                inv_w: s.inv_w,
                code,
                projected: true,
            },
            // Never inside the volume (clipping bounds the coordinates);
            // were it so, `run` would project the corner itself.
            None => Corner {
                x: 0,
                y: 0,
                depth: 0.0,
                inv_w: 0.0,
                code,
                projected: false,
            },
        }
    }

    /// Clips, projects and sets up `triangles` (the first of which is
    /// triangle `first_primitive` of the draw), appending to `out` and
    /// `out_attrs` in order. `corners` holds [`Self::corner`] of each of
    /// `vertices`.
    #[allow(clippy::too_many_arguments)] // one chunk of a draw's setup
    pub fn run<const N: usize>(
        &self,
        vertices: &[ClipVertex<N>],
        corners: &[Corner],
        triangles: &[[u32; 3]],
        first_primitive: usize,
        out: &mut Vec<Triangle>,
        out_attrs: &mut Vec<[[f32; N]; 3]>,
        stats: &mut DrawStats,
    ) {
        let Viewport { width, height } = self.viewport;
        let mut polygon = [ClipPoint::<N>::ORIGIN; MAX_CLIPPED_VERTICES];
        let mut projected = [None::<ScreenVertex>; MAX_CLIPPED_VERTICES];

        for (offset, tri) in triangles.iter().enumerate() {
            let primitive = (first_primitive + offset) as u32;
            let corners_of = tri.map(|i| &vertices[i as usize]);
            if !corners_of.iter().all(|v| v.pos_clip.is_finite()) {
                stats.rejected += 1;
                continue;
            }
            let seen = tri.map(|i| corners[i as usize]);
            let codes = seen.map(|c| c.code);
            if codes[0] & codes[1] & codes[2] != 0 {
                stats.outside += 1;
                continue;
            }
            let points = corners_of.map(ClipPoint::from);
            let crossed = codes[0] | codes[1] | codes[2];
            let len = if crossed == 0 {
                polygon[..3].copy_from_slice(&points);
                for ((slot, corner), point) in projected.iter_mut().zip(seen).zip(&points) {
                    *slot = match corner.screen() {
                        Some(screen) => Some(screen),
                        None => self.viewport.project(point),
                    };
                }
                3
            } else {
                stats.clipped += 1;
                let len = self.volume.clip_triangle(points, crossed, &mut polygon);
                for (slot, point) in projected.iter_mut().zip(&polygon[..len]) {
                    *slot = self.viewport.project(point);
                }
                len
            };
            if len < 3 {
                stats.outside += 1;
                continue;
            }
            let before = out.len();
            let mut culled = false;
            // The clipped polygon is convex: a fan from its first vertex.
            for i in 1..len - 1 {
                let (Some(a), Some(b), Some(c)) = (projected[0], projected[i], projected[i + 1])
                else {
                    continue;
                };
                match setup_triangle([a, b, c], self.cull, width, height, primitive) {
                    Setup::Ready { triangle, swapped } => {
                        let mut vertex_attrs =
                            [polygon[0].attrs, polygon[i].attrs, polygon[i + 1].attrs];
                        if swapped {
                            vertex_attrs.swap(1, 2);
                        }
                        out.push(triangle);
                        out_attrs.push(vertex_attrs);
                    }
                    Setup::Culled => culled = true,
                    Setup::Empty => {}
                }
            }
            if out.len() > before {
                stats.visible += 1;
            } else if culled {
                stats.culled += 1;
            } else {
                stats.empty += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries come back in submission order, chunk after chunk, each at
    /// the index it is listed under; an empty chunk lists nothing.
    #[test]
    fn chunked_entries_are_read_back_where_they_were_listed() {
        let chunks = vec![vec![10, 11], vec![], vec![20, 21, 22]];
        let chunked = Chunked(&chunks);
        let listed: Vec<(u32, i32)> = chunked.iter().map(|(i, &v)| (i, v)).collect();
        let values: Vec<i32> = listed.iter().map(|&(_, v)| v).collect();
        assert_eq!(values, [10, 11, 20, 21, 22]);
        assert_eq!(chunked.len(), 5);
        for (index, value) in listed {
            assert_eq!(*chunked.get(index), value);
        }
        assert_eq!(set_up_index(2, 1), (2 << LOCAL_BITS) | 1);
        // The last chunk a draw of the most triangles can have still fits.
        let last_chunk = MAX_DRAW_TRIANGLES.div_ceil(SETUP_CHUNK) - 1;
        let last = set_up_index(last_chunk, SETUP_CHUNK * (MAX_CLIPPED_VERTICES - 2) - 1);
        assert_eq!((last >> LOCAL_BITS) as usize, last_chunk);
    }
}
