//! The fragment callback: what the raster core hands to the layer above.

use glam::Vec4;

/// One covered pixel of one triangle, with its interpolated attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fragment<const N: usize> {
    /// Pixel column (0 is the left edge).
    pub x: u32,
    /// Pixel row (0 is the top edge).
    pub y: u32,
    /// Interpolated `z_clip / w_clip` at the pixel centre.
    pub depth: f32,
    /// Index of the source triangle in the draw call's triangle list (shared
    /// by all pieces clipping made of it).
    pub primitive: u32,
    /// The vertex attributes interpolated at the pixel centre, in the
    /// draw's [`Interpolation`](crate::Interpolation) mode.
    pub attrs: [f32; N],
}

/// Fragments per [`FragmentBatch`]: eight, the f32 lanes of one AVX2
/// register.
pub const LANES: usize = 8;

/// Up to [`LANES`] covered pixels of one triangle that passed the depth
/// test, in structure-of-arrays form, for shaders that shade several
/// fragments at once ([`FragmentShader::shade_batch`]).
///
/// The pixels are distinct (one triangle covers a pixel once), so their
/// order within a batch does not matter. Lanes `len..` hold copies of lane
/// 0, so that vector code reading every lane computes on ordinary values;
/// their results are dropped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FragmentBatch<const N: usize> {
    /// Number of fragments, `1..=LANES`.
    pub len: usize,
    /// Index of the source triangle in the draw call's triangle list,
    /// the same for every lane.
    pub primitive: u32,
    /// Pixel columns.
    pub x: [u32; LANES],
    /// Pixel rows.
    pub y: [u32; LANES],
    /// Interpolated `z_clip / w_clip` at each pixel centre.
    pub depth: [f32; LANES],
    /// The interpolated attributes: `attrs[c][lane]` is attribute `c` of
    /// fragment `lane`.
    pub attrs: [[f32; LANES]; N],
}

impl<const N: usize> FragmentBatch<N> {
    /// An empty batch of triangle `primitive`.
    pub fn new(primitive: u32) -> Self {
        Self {
            len: 0,
            primitive,
            x: [0; LANES],
            y: [0; LANES],
            depth: [0.0; LANES],
            attrs: [[0.0; LANES]; N],
        }
    }

    /// Fragment `lane` on its own.
    #[inline(always)]
    pub fn fragment(&self, lane: usize) -> Fragment<N> {
        Fragment {
            x: self.x[lane],
            y: self.y[lane],
            depth: self.depth[lane],
            primitive: self.primitive,
            attrs: std::array::from_fn(|c| self.attrs[c][lane]),
        }
    }

    /// Appends `fragment` (of this batch's triangle) to a batch that is
    /// not full; returns whether it is full now.
    #[inline(always)]
    pub fn push(&mut self, fragment: &Fragment<N>) -> bool {
        let lane = self.len;
        self.x[lane] = fragment.x;
        self.y[lane] = fragment.y;
        self.depth[lane] = fragment.depth;
        for (column, value) in self.attrs.iter_mut().zip(fragment.attrs) {
            column[lane] = value;
        }
        self.len += 1;
        self.len == LANES
    }

    /// Fills lanes `len..` with copies of lane 0.
    #[inline(always)]
    pub fn pad(&mut self) {
        for lane in self.len.max(1)..LANES {
            self.x[lane] = self.x[0];
            self.y[lane] = self.y[0];
            self.depth[lane] = self.depth[0];
            for column in &mut self.attrs {
                column[lane] = column[0];
            }
        }
    }
}

/// Computes the colour of fragments that passed the depth test.
///
/// Called from several threads at once (one per tile), hence `Sync`; the
/// call order within a pixel is the draw order, so blending is
/// deterministic.
pub trait FragmentShader<const N: usize>: Sync {
    /// Whether the raster core gathers fragments into batches for
    /// [`Self::shade_batch`]; otherwise it calls [`Self::shade`] for each
    /// fragment as it passes the depth test. Only shaders with a batch
    /// kernel set it: batching costs a little per fragment.
    const BATCHED: bool = false;

    /// The colour of `fragment`, in linear light.
    fn shade(&self, fragment: &Fragment<N>) -> Vec4;

    /// The colours of the first `batch.len` fragments of `batch` into
    /// `out[..batch.len]` (what is left in the other lanes is ignored).
    ///
    /// The raster core calls this, not [`Self::shade`], when
    /// [`Self::BATCHED`]: a shader that can shade several fragments at once
    /// (on SIMD lanes) overrides both. The default shades them one by one
    /// with [`Self::shade`].
    #[inline(always)]
    fn shade_batch(&self, batch: &FragmentBatch<N>, out: &mut [Vec4; LANES]) {
        for (lane, color) in out.iter_mut().enumerate().take(batch.len) {
            *color = self.shade(&batch.fragment(lane));
        }
    }

    /// Combines the shaded colour `src` with the stored colour `dst`.
    /// Replaces by default.
    #[inline(always)]
    fn blend(&self, dst: Vec4, src: Vec4) -> Vec4 {
        let _ = dst;
        src
    }
}
