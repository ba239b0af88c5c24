//! A shadow map's stored distances: per face, only the window of texels
//! its casters reached (docs/MODEL.md §8.2).
//!
//! A texel no caster reaches holds +∞, and most texels of a cube map are
//! such: a sphere seen from a light covers parts of one or two faces of
//! six. So each face stores the rectangle of raster tiles a caster was
//! drawn into (its window), and every texel outside it reads as +∞
//! without being stored, written or paged in. A lookup finds the same
//! distance either way, bit for bit: the window only decides where the
//! +∞ comes from.
//!
//! A window is stored in 4 × 4 blocks of texels, one cache line each
//! (`umbra_raster::texel_blocks`): the lookups of neighbouring pixels
//! read neighbouring texels in whatever direction the map runs across
//! the screen, and in blocks they share lines either way (row-major, a
//! step down the map was a new line every time: a third of the hard
//! lookups' texel reads missed the first-level cache).

use rayon::prelude::*;
use umbra_raster::FramebufferError;
use umbra_raster::texel_blocks::{BLOCK_SIDE, blocked_index, blocked_len};

/// Resizes `values` to `len`, new entries `value`, written by the calling
/// pool's threads: in a fresh process (`umbra render`), the first write
/// to a page costs the kernel more than the fill, and on every thread at
/// once it costs the frame a fraction of that.
pub(crate) fn resize_in_parallel<T: Copy + Send + Sync>(values: &mut Vec<T>, len: usize, value: T) {
    values.truncate(len);
    let extra = len - values.len();
    values.par_extend(rayon::iter::repeat_n(value, extra));
}

/// One face's stored texels: the face texels `x0..x0 + width` ×
/// `y0..y0 + height`, in blocks from `start` in the stored distances
/// (texel (`x0 + dx`, `y0 + dy`) at `start + blocked_index(dx, dy,
/// width)`). An empty window (width or height 0) stores nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Window {
    pub start: usize,
    pub x0: u32,
    pub y0: u32,
    pub width: u32,
    pub height: u32,
}

impl Window {
    /// A window covering a whole face of `size`² texels, stored first.
    #[cfg(test)]
    pub fn whole(size: u32) -> Self {
        Self {
            start: 0,
            x0: 0,
            y0: 0,
            width: size,
            height: size,
        }
    }

    /// Start, first column and row, width and height as `i32`, as the lane
    /// code indexes with them (for maps whose indices fit an i32:
    /// `plane_lanes::indexable`).
    #[inline(always)]
    pub fn lane_fields(&self) -> [i32; 5] {
        [
            self.start as i32,
            self.x0 as i32,
            self.y0 as i32,
            self.width as i32,
            self.height as i32,
        ]
    }

    /// Where the face texel (`x`, `y`) is stored, `None` outside the
    /// window (its distance is +∞).
    #[inline(always)]
    pub fn index(&self, x: u32, y: u32) -> Option<usize> {
        // Wrapping: a texel left of or above the window becomes a large
        // offset, outside like one to its right or below.
        let (dx, dy) = (x.wrapping_sub(self.x0), y.wrapping_sub(self.y0));
        (dx < self.width && dy < self.height)
            .then(|| self.start + blocked_index(dx, dy, self.width))
    }
}

/// The distances of every face of a map of `size`² texels per face, each
/// face stored as its [`Window`].
///
/// The storage outlives a render: a map rendered again (every frame, for
/// a moving light) writes its faces over the last render's distances
/// rather than clearing them first, since every texel of a window is
/// written anyway — a 2048² face is 16 MB that need not be filled twice.
#[derive(Debug, Clone, Default)]
pub(crate) struct FaceTexels {
    size: u32,
    windows: Vec<Window>,
    /// The windows' texels, `..used`; past it, an earlier render's.
    stored: Vec<f32>,
    used: usize,
}

impl FaceTexels {
    /// Empties the map and makes it one of `size`² texels per face, keeping
    /// its memory for the faces [`Self::push_face`] adds.
    pub fn reset(&mut self, size: u32) {
        self.size = size;
        self.windows.clear();
        self.used = 0;
    }

    /// Adds the next face, storing the texels `x0..x1` × `y0..y1` (ends
    /// exclusive, within the face), and returns their storage (in blocks,
    /// as [`Window`] says), which the caller must write whole: it holds
    /// what an earlier render left there (or +∞ where nothing did), but
    /// for the padding of partial blocks, which is +∞ and must stay so
    /// (the pyramid reads blocks whole). New memory is filled on the
    /// calling pool's threads.
    pub fn push_face(
        &mut self,
        (x0, y0, x1, y1): (u32, u32, u32, u32),
    ) -> Result<&mut [f32], FramebufferError> {
        let (width, height) = (x1.saturating_sub(x0), y1.saturating_sub(y0));
        let start = self.used;
        let len = blocked_len(width, height);
        let end = start + len;
        if end > self.stored.len() {
            // Exact: the memory budget counts a map at its texels, not at
            // an amortized doubling of them.
            let more = end - self.stored.len();
            self.stored
                .try_reserve_exact(more)
                .map_err(|_| FramebufferError::OutOfMemory { bytes: more * 4 })?;
            if !headroom_left() {
                // The map got its memory but left too little for the rest
                // of the frame: give it back, and the light goes
                // unshadowed rather than the process aborting on a later
                // allocation.
                self.stored.truncate(start);
                self.stored.shrink_to(start);
                return Err(FramebufferError::OutOfMemory { bytes: more * 4 });
            }
            resize_in_parallel(&mut self.stored, end, f32::INFINITY);
        }
        let window = Window {
            start,
            x0,
            y0,
            width,
            height,
        };
        self.windows.push(window);
        self.used = end;
        let texels = &mut self.stored[start..end];
        fill_padding(texels, width, height);
        Ok(texels)
    }

    /// Texels per side of a face.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The window of `face` (empty for a face not added).
    #[inline(always)]
    pub fn window(&self, face: usize) -> Window {
        self.windows.get(face).copied().unwrap_or_default()
    }

    /// The windows of the faces, in order.
    pub fn windows(&self) -> &[Window] {
        &self.windows
    }

    /// Every stored distance, window after window.
    pub fn stored(&self) -> &[f32] {
        &self.stored[..self.used]
    }

    /// The distance of `face`'s texel (`x`, `y`): +∞ outside its window
    /// (and for a texel outside the face).
    #[inline(always)]
    pub fn get(&self, face: usize, x: u32, y: u32) -> f32 {
        self.window(face)
            .index(x, y)
            .and_then(|i| self.stored().get(i).copied())
            .unwrap_or(f32::INFINITY)
    }

    /// Copies texels `dx..dx + out.len()` of row `dy` of `window` (all
    /// within it) into `out`, a block's run at a time (the pyramid's path
    /// for a window that does not start on one of its blocks' corners).
    pub fn read_row(&self, window: &Window, dy: u32, dx: u32, out: &mut [f32]) {
        let stored = &self.stored()[window.start..];
        let mut k = 0;
        while k < out.len() {
            let x = dx + k as u32;
            let at = blocked_index(x, dy, window.width);
            let run = ((BLOCK_SIDE - x % BLOCK_SIDE) as usize).min(out.len() - k);
            out[k..k + run].copy_from_slice(&stored[at..at + run]);
            k += run;
        }
    }

    /// The distance at `index` in [`Self::stored`], +∞ past the end.
    #[inline(always)]
    pub fn at(&self, index: usize) -> f32 {
        self.stored().get(index).copied().unwrap_or(f32::INFINITY)
    }
}

/// Sets to +∞ the padding of a `width × height` window's blocks
/// ([`blocked_len`]): the texels past its last column and below its last
/// row that its partial blocks hold.
fn fill_padding(texels: &mut [f32], width: u32, height: u32) {
    let (padded_width, padded_height) = (
        width.next_multiple_of(BLOCK_SIDE),
        height.next_multiple_of(BLOCK_SIDE),
    );
    for dy in 0..padded_height {
        let columns = if dy < height { width } else { 0 };
        for dx in columns..padded_width {
            texels[blocked_index(dx, dy, width)] = f32::INFINITY;
        }
    }
}

/// Bytes a shadow map must leave free for the rest of the frame (its
/// pyramid, the raster's scratch, the output of a frame up to about
/// 1920 × 1080): a map whose memory leaves less is not kept. Each face's
/// check allocates it for a moment, so the memory estimate counts it.
pub const MAP_HEADROOM_BYTES: usize = 16 << 20;

/// Whether [`MAP_HEADROOM_BYTES`] could still be allocated (tried, then given
/// back at once).
fn headroom_left() -> bool {
    let mut probe: Vec<u8> = Vec::new();
    probe.try_reserve_exact(MAP_HEADROOM_BYTES).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Texels inside a window read what was stored; every other texel of
    /// the face, and of a face with an empty window, reads +∞.
    #[test]
    fn outside_the_window_every_texel_is_infinitely_far() {
        let mut texels = FaceTexels::default();
        texels.reset(8);
        // 4 × 3 texels: one block, its last row padding.
        let window = texels.push_face((2, 4, 6, 7)).unwrap();
        assert_eq!(window.len(), 16);
        for dy in 0..3 {
            for dx in 0..4 {
                window[blocked_index(dx, dy, 4)] = (dy * 4 + dx) as f32;
            }
        }
        texels.push_face((0, 0, 0, 0)).unwrap();
        for y in 0..8 {
            for x in 0..8 {
                let inside = (2..6).contains(&x) && (4..7).contains(&y);
                let expected = if inside {
                    ((y - 4) * 4 + (x - 2)) as f32
                } else {
                    f32::INFINITY
                };
                assert_eq!(texels.get(0, x, y), expected, "({x}, {y})");
                assert_eq!(texels.get(1, x, y), f32::INFINITY);
            }
        }
        assert_eq!(texels.get(2, 3, 5), f32::INFINITY, "a face not added");
    }

    /// A map rendered again writes over its last render's texels rather
    /// than filling them first: a face pushed after a reset holds the old
    /// values where its texels lie (for the caller to overwrite) and +∞
    /// in the padding of its partial blocks, whatever was there; the
    /// stored texels end where the faces pushed since the reset end.
    #[test]
    fn a_face_pushed_again_keeps_old_texels_but_not_in_its_padding() {
        let mut texels = FaceTexels::default();
        texels.reset(16);
        texels.push_face((0, 0, 16, 16)).unwrap().fill(1.0);
        texels.reset(16);
        // 5 × 3 texels: partial blocks across and down.
        let (width, height) = (5, 3);
        let face = texels.push_face((3, 2, 3 + width, 2 + height)).unwrap();
        assert_eq!(face.len(), blocked_len(width, height));
        for (i, &value) in face.iter().enumerate() {
            let (x, y) = umbra_raster::texel_blocks::blocked_position(i, width);
            let expected = if x < width && y < height {
                1.0
            } else {
                f32::INFINITY
            };
            assert_eq!(value, expected, "({x}, {y})");
        }
        assert_eq!(texels.stored().len(), blocked_len(width, height));
        assert_eq!(texels.get(0, 15, 15), f32::INFINITY, "outside the window");
        // A face past the old texels gets new memory, +∞.
        let wide = texels.push_face((0, 0, 16, 16)).unwrap();
        assert!(wide[..256 - 32].iter().all(|&v| v == 1.0));
        assert!(wide[256 - 32..].iter().all(|&v| v == f32::INFINITY));
    }

    /// A row read across partial blocks gives the texels of the row.
    #[test]
    fn a_row_read_gives_the_row_across_its_blocks() {
        let mut texels = FaceTexels::default();
        texels.reset(16);
        let (width, height) = (11, 6);
        let stored = texels.push_face((1, 2, 1 + width, 2 + height)).unwrap();
        for dy in 0..height {
            for dx in 0..width {
                stored[blocked_index(dx, dy, width)] = (dy * 100 + dx) as f32;
            }
        }
        let window = texels.window(0);
        for dy in 0..height {
            for dx in 0..width {
                let mut out = vec![0.0; (width - dx) as usize];
                texels.read_row(&window, dy, dx, &mut out);
                let expected: Vec<f32> = (dx..width).map(|x| (dy * 100 + x) as f32).collect();
                assert_eq!(out, expected, "row {dy} from {dx}");
            }
        }
    }
}
