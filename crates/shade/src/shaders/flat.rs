//! Flat shading (docs/MODEL.md §7): one colour per triangle, the mean of its three
//! lit vertices.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentShader};

use crate::terms::opaque;

/// Fills each triangle with its precomputed colour, looked up by the
/// fragment's primitive index: no attributes, no per-pixel lighting.
#[derive(Debug, Clone, Copy)]
pub struct FlatShader<'a> {
    triangle_colors: &'a [Vec4],
}

impl<'a> FlatShader<'a> {
    /// A shader for a draw whose triangle `i` has colour
    /// `triangle_colors[i]` (see [`flat_triangle_colors`]).
    pub fn new(triangle_colors: &'a [Vec4]) -> Self {
        Self { triangle_colors }
    }
}

impl FragmentShader<0> for FlatShader<'_> {
    #[inline(always)]
    fn shade(&self, fragment: &Fragment<0>) -> Vec4 {
        self.color(fragment.primitive)
    }

    #[inline(always)]
    fn triangle_color(&self, primitive: u32) -> Option<Vec4> {
        Some(self.color(primitive))
    }
}

impl FlatShader<'_> {
    /// Triangle `primitive`'s colour (black past the end: never drawn).
    #[inline(always)]
    fn color(&self, primitive: u32) -> Vec4 {
        (self.triangle_colors.get(primitive as usize))
            .copied()
            .unwrap_or(Vec4::ZERO)
    }
}

/// The colour of each triangle, `C = (C_A + C_B + C_C) / 3` (docs/MODEL.md §7), from
/// the colours of its lit vertices, into `out` (opaque, finite).
///
/// The vertices are lit with their own normals, so these are the very
/// colours Gouraud shading interpolates.
pub fn flat_triangle_colors(vertex_colors: &[Vec3], triangles: &[[u32; 3]], out: &mut Vec<Vec4>) {
    out.clear();
    out.extend(triangles.iter().map(|tri| {
        let [a, b, c] = tri.map(|i| vertex_colors.get(i as usize).copied().unwrap_or(Vec3::ZERO));
        opaque((a + b + c) / 3.0)
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Mat4;
    use umbra_raster::{ClipVertex, DrawState, Framebuffer, Rasterizer};
    use umbra_scene::Encoding;

    use crate::encode::encode_rgb8;

    /// docs/MODEL.md §7's example: vertex colours [240, 24, 24], [200, 20, 20] and
    /// [160, 16, 16] (as linear values /255) give [200, 20, 20] in every
    /// pixel of the triangle, written out linearly.
    #[test]
    fn the_spec_example_fills_the_triangle_with_200_20_20() {
        let linear = |rgb: [u8; 3]| Vec3::from_array(rgb.map(|c| f32::from(c) / 255.0));
        let vertex_colors = [[240, 24, 24], [200, 20, 20], [160, 16, 16]].map(linear);
        let mut colors = Vec::new();
        flat_triangle_colors(&vertex_colors, &[[0, 1, 2]], &mut colors);

        let mut framebuffer = Framebuffer::new(32, 32).unwrap();
        let vertices = [
            Vec4::new(-0.9, -0.9, 0.5, 1.0),
            Vec4::new(0.9, -0.9, 0.5, 1.0),
            Vec4::new(0.0, 0.9, 0.5, 1.0),
        ]
        .map(|p| ClipVertex::new(Mat4::IDENTITY * p, []));
        let stats = Rasterizer::default()
            .draw(
                &mut framebuffer,
                &vertices,
                &[[0, 1, 2]],
                &DrawState::default(),
                &FlatShader::new(&colors),
            )
            .unwrap();
        assert!(stats.fragments_shaded > 200);
        let rgb = encode_rgb8(&framebuffer, Encoding::Linear);
        let covered: Vec<&[u8]> = rgb.chunks_exact(3).filter(|p| *p != [0, 0, 0]).collect();
        assert_eq!(covered.len() as u64, stats.fragments_shaded);
        assert!(
            covered.iter().all(|p| *p == [200, 20, 20]),
            "{:?}",
            covered[0]
        );
    }
}
