//! Phase 1 (docs/MODEL.md §8): the casters' distances from the light, rendered by
//! the raster core into a shadow map.

use glam::{Mat4, Vec3, Vec4};
use umbra_raster::{
    ClipVertex, CullMode, DepthTest, DrawState, Fragment, FragmentShader, Framebuffer,
    FramebufferError, Interpolation, Rasterizer,
};

use crate::fitting::SceneObject;

/// The working memory of phase 1, kept between maps.
#[derive(Debug, Default)]
pub(crate) struct DepthPass {
    framebuffer: Option<Framebuffer>,
    vertices: Vec<ClipVertex<3>>,
    row: Vec<Vec4>,
}

/// Writes the fragment's distance from the light into the red channel:
/// along `axis` (a directional light: the position attributes are world
/// positions) or from the light (attributes relative to it). The raster
/// core's depth test keeps the nearest fragment per texel, so its distance
/// is what remains.
struct LightDistanceShader {
    axis: Option<Vec3>,
}

impl FragmentShader<3> for LightDistanceShader {
    #[inline(always)]
    fn shade(&self, fragment: &Fragment<3>) -> Vec4 {
        let relative = Vec3::from_array(fragment.attrs);
        let distance = match self.axis {
            Some(axis) => relative.dot(axis),
            None => relative.length(),
        };
        Vec4::new(distance, 0.0, 0.0, 1.0)
    }
}

impl DepthPass {
    /// Renders `casters` of `objects` with `view_projection` into `out`
    /// (`size`² distances, row-major): distances along `axis`, or from
    /// `origin` when `axis` is `None`; +∞ where nothing was drawn. Both
    /// faces are drawn (open meshes such as planes cast too).
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        rasterizer: &mut Rasterizer,
        size: u32,
        view_projection: Mat4,
        origin: Vec3,
        axis: Option<Vec3>,
        objects: &[SceneObject],
        casters: &[usize],
        out: &mut [f32],
    ) -> Result<(), FramebufferError> {
        let framebuffer = match &mut self.framebuffer {
            Some(fb) if fb.width() == size && fb.height() == size => fb,
            slot => slot.insert(Framebuffer::new(size, size)?),
        };
        framebuffer.clear_color(Vec4::new(f32::INFINITY, 0.0, 0.0, 1.0));
        framebuffer.clear_depth(0.0);
        let state = DrawState {
            cull: CullMode::None,
            depth_test: DepthTest::Greater,
            depth_write: true,
            interpolation: Interpolation::Perspective,
        };
        let shader = LightDistanceShader { axis };
        for &c in casters {
            let object = &objects[c];
            let model = object.transform.matrix();
            self.vertices.clear();
            self.vertices
                .extend(object.mesh.positions().iter().map(|&p| {
                    let world = model.transform_point3(p);
                    ClipVertex::new(
                        view_projection * world.extend(1.0),
                        (world - origin).to_array(),
                    )
                }));
            // Indices come from validated mesh data: a draw error cannot
            // happen, and would only leave this caster out.
            let _ = rasterizer.draw(
                framebuffer,
                &self.vertices,
                object.mesh.triangles(),
                &state,
                &shader,
            );
        }
        let width = size as usize;
        self.row.resize(width, Vec4::ZERO);
        for (y, out_row) in out.chunks_exact_mut(width).enumerate() {
            framebuffer.read_color_row(y as u32, &mut self.row);
            for (texel, color) in out_row.iter_mut().zip(&self.row) {
                *texel = color.x;
            }
        }
        Ok(())
    }
}
