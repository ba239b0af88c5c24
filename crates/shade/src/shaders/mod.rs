//! The fragment shaders: flat, Gouraud and Phong shading (docs/MODEL.md §7) and the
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

use umbra_shadow::ShadowsOn;

use crate::lights::{LightList, LightSet};
use crate::terms::{Eye, MaterialTerms, SurfacePoint, ambient_term, illuminate_planned};

/// Squared length below which an interpolated normal counts as cancelled
/// out (opposite vertex normals) and the face normal is used instead.
const MIN_NORMAL_LENGTH_SQUARED: f32 = 1e-12;

/// The vertices of one draw, as vertex lighting reads them.
pub(crate) struct VertexInput<'a> {
    pub pos_world: &'a [Vec3],
    pub normal_world: &'a [Vec3],
    /// Turn each normal that faces away from the eye towards it (a
    /// double-sided surface seen from behind).
    pub double_sided: bool,
}

/// Lights every vertex (docs/MODEL.md §6) into `out`, one colour per vertex — the
/// vertex colours of flat and Gouraud shading — with the lights of `list`
/// and the terms chosen at compile time (see [`PhongShader`]).
///
/// Shadows are looked up at the vertex, with the vertex normal, where
/// `SHADOWS` and `shadows` are given (docs/MODEL.md §8): flat and Gouraud shading
/// interpolate lit vertex colours, so their shadows are per vertex — an
/// edge runs across whole triangles, and a shadow smaller than a triangle
/// can be missed. Phong shading looks shadows up per pixel.
pub(crate) fn light_vertices_planned<
    const DIFFUSE: bool,
    const SPECULAR: bool,
    const SHADOWS: bool,
>(
    vertices: &VertexInput<'_>,
    eye: &Eye,
    material: &MaterialTerms,
    lights: &LightSet,
    list: LightList<'_>,
    shadows: Option<ShadowsOn<'_>>,
    out: &mut Vec<Vec3>,
) {
    let ambient = ambient_term(material, lights.ambient());
    out.clear();
    out.extend(vertices.pos_world.iter().zip(vertices.normal_world).map(
        |(&pos_world, &normal)| {
            let facing_away =
                vertices.double_sided && normal.dot(eye.direction_from(pos_world)) < 0.0;
            let normal_world = if facing_away { -normal } else { normal };
            let point = SurfacePoint {
                pos_world,
                normal_world,
            };
            illuminate_planned::<DIFFUSE, SPECULAR, SHADOWS>(
                &point,
                normal_world,
                eye,
                material,
                ambient,
                lights,
                list,
                shadows,
            )
        },
    ));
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

#[cfg(test)]
mod tests {
    use glam::Vec4;
    use umbra_raster::{Fragment, FragmentShader};

    use super::*;

    #[test]
    fn interpolated_normals_renormalize_or_fall_back_to_the_face() {
        let face = Vec3::new(0.0, 1.0, 0.0);
        // (interpolated normal, expected unit normal)
        let cases: [(Vec3, Vec3); 6] = [
            (Vec3::new(0.0, 0.0, 2.0), Vec3::Z),
            (Vec3::new(0.0, 0.0, 0.5), Vec3::Z),
            (Vec3::new(3.0, 4.0, 0.0), Vec3::new(0.6, 0.8, 0.0)),
            // Opposite vertex normals cancelled out.
            (Vec3::new(1e-7, 0.0, 0.0), face),
            (Vec3::ZERO, face),
            (Vec3::new(f32::NAN, 0.0, 1.0), face),
        ];
        for (normal, expected) in cases {
            let got = renormalized(normal, || face);
            assert!((got - expected).length() < 1e-6, "{normal}: {got}");
        }
        let attrs = phong_attrs(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        let point = phong::phong_surface(&attrs, || face);
        assert_eq!(point.pos_world, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(point.normal_world, face);
        assert_eq!(face_normal(&[face], 7), Vec3::ZERO);
    }

    fn fragment<const N: usize>(primitive: u32, attrs: [f32; N]) -> Fragment<N> {
        Fragment {
            x: 0,
            y: 0,
            depth: 0.5,
            primitive,
            attrs,
        }
    }

    #[test]
    fn shader_outputs_are_finite_whatever_they_are_given() {
        let gouraud = GouraudShader.shade(&fragment(0, [f32::INFINITY, f32::NAN, 0.5]));
        assert_eq!(gouraud, Vec4::new(f32::MAX, 0.0, 0.5, 1.0));
        let colors = [Vec4::new(0.1, 0.2, 0.3, 1.0)];
        let flat = FlatShader::new(&colors);
        assert_eq!(flat.shade(&fragment(0, [])), colors[0]);
        assert_eq!(flat.shade(&fragment(1, [])), Vec4::ZERO);
        let normal = NormalShader::new(&[]).shade(&fragment(0, [0.0, 0.0, 0.0]));
        assert_eq!(normal, Vec4::new(0.5, 0.5, 0.5, 1.0));
    }

    #[test]
    fn overdraw_counts_exactly_and_saturates_at_255() {
        let mut stored = Vec4::new(0.0, 0.0, 0.0, 1.0);
        for count in 1..=300u32 {
            let src = OverdrawShader.shade(&fragment(0, []));
            stored = OverdrawShader.blend(stored, src);
            let byte = (stored.x * 255.0).round() as u32;
            assert_eq!(byte, count.min(255), "after {count} fragments");
        }
        let after_nan = OverdrawShader.blend(Vec4::splat(f32::NAN), Vec4::ZERO);
        assert_eq!(after_nan, Vec4::new(1.0, 1.0, 1.0, 255.0) / 255.0);
    }
}
