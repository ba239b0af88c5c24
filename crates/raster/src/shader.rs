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

/// Computes the colour of fragments that passed the depth test.
///
/// Called from several threads at once (one per tile), hence `Sync`; the
/// call order within a pixel is the draw order, so blending is
/// deterministic.
pub trait FragmentShader<const N: usize>: Sync {
    /// The colour of `fragment`, in linear light.
    fn shade(&self, fragment: &Fragment<N>) -> Vec4;

    /// Combines the shaded colour `src` with the stored colour `dst`.
    /// Replaces by default.
    #[inline(always)]
    fn blend(&self, dst: Vec4, src: Vec4) -> Vec4 {
        let _ = dst;
        src
    }
}
