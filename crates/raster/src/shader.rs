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
    /// fragment `lane`. Not filled when [`Self::planes`] is set.
    pub attrs: [[f32; LANES]; N],
    /// Set for a shader that [interpolates on
    /// lanes](FragmentShader::interpolates_on_lanes): what the attributes
    /// are computed from, with [`Self::span_weights`] and
    /// [`Self::span_offset`], by [`Self::attrs_of`] (and, on SIMD lanes,
    /// [`interpolate_lanes`](crate::lanes::interpolate_lanes)); `attrs` is
    /// then left unfilled.
    pub planes: Option<AttrPlanes<N>>,
    /// With [`Self::planes`]: the screen-space weights `λ_k` at the first
    /// pixel of each fragment's span (its row within the tile), exact
    /// from the integer edge values and rounded to `f32`;
    /// `span_weights[k][lane]`.
    pub span_weights: [[f32; LANES]; 3],
    /// With [`Self::planes`]: each fragment's distance in pixels from the
    /// first pixel of its span.
    pub span_offset: [f32; LANES],
}

/// What a batch's attributes are computed from in `f32` (docs/MODEL.md
/// §3.6), in place of the exact per-fragment weights: the slopes of a
/// triangle's screen-space weights along a row, its vertices' `1/w` and
/// attributes.
///
/// A fragment `d` pixels right of the start of its span, where the
/// weights are `λ_k⁰` ([`FragmentBatch::span_weights`]), has the weights
/// `λ_k = max(λ_k⁰ + per_x[k] · d, 0)`; perspective-correct ones are then
/// `μ_k = (λ_k / w_k) / Σ_j (λ_j / w_j)`, affine ones `μ_k = λ_k`, and the
/// attributes `Σ μ_k a_k`. Every value depends only on the triangle and
/// the pixel (not on which fragments share a batch), and the offsets stay
/// within a tile row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttrPlanes<const N: usize> {
    /// `∂λ_k/∂x` per pixel.
    pub per_x: [f32; 3],
    /// `1/w_k` per vertex for perspective-correct weights (scaled by a
    /// common factor, which cancels), `None` for affine ones.
    pub inv_w: Option<[f32; 3]>,
    /// The attributes of the triangle's three vertices.
    pub vertex_attrs: [[f32; N]; 3],
}

impl<const N: usize> AttrPlanes<N> {
    /// The attributes of a fragment `offset` pixels right of a span start
    /// with weights `span_weights`: the formula of [`AttrPlanes`],
    /// operation for operation as
    /// [`interpolate_lanes`](crate::lanes::interpolate_lanes) computes it
    /// on lanes (a multiply and an add, never fused), so the two agree bit
    /// for bit.
    #[inline(always)]
    pub fn attrs_at(&self, span_weights: [f32; 3], offset: f32) -> [f32; N] {
        let lambda: [f32; 3] =
            std::array::from_fn(|k| (span_weights[k] + self.per_x[k] * offset).max(0.0));
        let mu = match self.inv_w {
            Some(inv_w) => {
                let q: [f32; 3] = std::array::from_fn(|k| lambda[k] * inv_w[k]);
                let inverse_sum = 1.0 / (q[0] + q[1] + q[2]);
                q.map(|q| q * inverse_sum)
            }
            None => lambda,
        };
        let a = &self.vertex_attrs;
        std::array::from_fn(|c| a[0][c] * mu[0] + a[1][c] * mu[1] + a[2][c] * mu[2])
    }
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
            planes: None,
            span_weights: [[0.0; LANES]; 3],
            span_offset: [0.0; LANES],
        }
    }

    /// The attributes of fragment `lane`: from [`Self::planes`] where set,
    /// else as stored.
    #[inline(always)]
    pub fn attrs_of(&self, lane: usize) -> [f32; N] {
        match &self.planes {
            Some(planes) => planes.attrs_at(
                std::array::from_fn(|k| self.span_weights[k][lane]),
                self.span_offset[lane],
            ),
            None => std::array::from_fn(|c| self.attrs[c][lane]),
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
            attrs: self.attrs_of(lane),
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

    /// Appends the pixel `(x, y)` at `depth` to a batch that is not full,
    /// `offset` pixels right of the start of its span, where the weights
    /// are `span_weights`, leaving its attributes to [`Self::planes`];
    /// returns whether it is full now.
    #[inline(always)]
    pub fn push_on_span(
        &mut self,
        (x, y, depth): (u32, u32, f32),
        span_weights: [f32; 3],
        offset: f32,
    ) -> bool {
        let lane = self.len;
        self.x[lane] = x;
        self.y[lane] = y;
        self.depth[lane] = depth;
        for (column, weight) in self.span_weights.iter_mut().zip(span_weights) {
            column[lane] = weight;
        }
        self.span_offset[lane] = offset;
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
            if self.planes.is_none() {
                for column in &mut self.attrs {
                    column[lane] = column[0];
                }
            } else {
                for column in &mut self.span_weights {
                    column[lane] = column[0];
                }
                self.span_offset[lane] = self.span_offset[0];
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

    /// Whether this shader's batches carry their attributes as
    /// [`AttrPlanes`] ([`FragmentBatch::planes`]) instead of values: the
    /// raster core then skips the exact per-fragment interpolation and the
    /// shader computes the attributes, in `f32` on SIMD lanes
    /// ([`interpolate_lanes`](crate::lanes::interpolate_lanes)) or with
    /// [`FragmentBatch::attrs_of`]. Read only for [`Self::BATCHED`]
    /// shaders.
    fn interpolates_on_lanes(&self) -> bool {
        false
    }

    /// The colour of `fragment`, in linear light.
    fn shade(&self, fragment: &Fragment<N>) -> Vec4;

    /// The one colour [`Self::shade`] gives every fragment of triangle
    /// `primitive`, for a shader whose colour does not vary over a
    /// triangle (flat shading); `None`, the default, for the others. The
    /// raster core then fills the triangle's spans with it — depth test,
    /// depth write and [`Self::blend`] on whole runs of pixels, in vector
    /// code — instead of calling the shader per fragment: the same
    /// pixels, for a fraction of the time.
    #[inline(always)]
    fn triangle_color(&self, primitive: u32) -> Option<Vec4> {
        let _ = primitive;
        None
    }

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
