//! Gouraud shading (docs/MODEL.md §7): lit vertices, colours interpolated across the
//! triangle.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentShader};

use crate::terms::opaque;

/// Attributes of a Gouraud vertex: its lit linear RGB colour.
pub const GOURAUD_ATTRS: usize = 3;

/// Writes out the interpolated vertex colour.
///
/// With [`Interpolation::Affine`](umbra_raster::Interpolation) the weights
/// are docs/MODEL.md §7's screen-space formulas (down the edges by y, across the
/// span by x); with `Perspective` (the default) they are
/// perspective-correct.
#[derive(Debug, Clone, Copy, Default)]
pub struct GouraudShader;

impl FragmentShader<GOURAUD_ATTRS> for GouraudShader {
    #[inline(always)]
    fn shade(&self, fragment: &Fragment<GOURAUD_ATTRS>) -> Vec4 {
        opaque(Vec3::from_array(fragment.attrs))
    }
}

/// The attributes of a vertex of colour `color`.
#[inline(always)]
pub fn gouraud_attrs(color: Vec3) -> [f32; GOURAUD_ATTRS] {
    color.to_array()
}
