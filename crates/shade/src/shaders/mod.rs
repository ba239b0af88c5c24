//! The fragment shaders: flat, Gouraud and Phong shading (SPEC §7) and the
//! debug views.
//!
//! Each is a [`FragmentShader`](umbra_raster::FragmentShader) of the raster
//! core. Whatever has to be computed once per vertex or per triangle is
//! computed before the draw into plain arrays; the per-fragment code only
//! reads them and the frame's [`LightSet`]: it never allocates and never
//! touches the ECS.

mod debug;
mod flat;
mod gouraud;
mod phong;

pub use debug::{DepthShader, LightCountShader, NormalShader, OverdrawShader, ShadowMaskShader};
pub use flat::{FlatShader, flat_triangle_colors};
pub use gouraud::{GOURAUD_ATTRS, GouraudShader, gouraud_attrs};
pub use phong::{PHONG_ATTRS, PhongShader, phong_attrs};

use glam::Vec3;

use crate::illumination::{Eye, MaterialTerms, SurfacePoint, illuminate};
use crate::light_set::LightSet;

/// Squared length below which an interpolated normal counts as cancelled
/// out (opposite vertex normals) and the face normal is used instead.
const MIN_NORMAL_LENGTH_SQUARED: f32 = 1e-12;

/// Lights every vertex (SPEC §6) into `out`, one colour per vertex: the
/// vertex colours of flat and Gouraud shading.
pub fn light_vertices(
    pos_world: &[Vec3],
    normal_world: &[Vec3],
    eye: &Eye,
    material: &MaterialTerms,
    lights: &LightSet,
    out: &mut Vec<Vec3>,
) {
    out.clear();
    out.extend(
        pos_world
            .iter()
            .zip(normal_world)
            .map(|(&pos_world, &normal_world)| {
                let point = SurfacePoint {
                    pos_world,
                    normal_world,
                };
                illuminate(&point, eye, material, lights)
            }),
    );
}

/// An interpolated normal renormalized, or `face_normal()` when it has
/// (nearly) cancelled out or is not finite.
#[inline(always)]
fn renormalized(normal: Vec3, face_normal: impl FnOnce() -> Vec3) -> Vec3 {
    let length_squared = normal.length_squared();
    if length_squared > MIN_NORMAL_LENGTH_SQUARED && length_squared.is_finite() {
        normal * length_squared.sqrt().recip()
    } else {
        face_normal()
    }
}

/// The face normal of `primitive`, zero when there is none.
#[inline(always)]
fn face_normal(face_normals: &[Vec3], primitive: u32) -> Vec3 {
    face_normals
        .get(primitive as usize)
        .copied()
        .unwrap_or(Vec3::ZERO)
}
