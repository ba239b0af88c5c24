//! Phong shading (docs/MODEL.md §7): world normal and world position interpolated,
//! the normal renormalized, docs/MODEL.md §6 evaluated per pixel.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentShader};

use super::{face_normal, renormalized};
use umbra_shadow::ShadowMaps;

use crate::lights::{LightSet, TileLights};
use crate::terms::{Eye, MaterialTerms, SurfacePoint, ambient_term, illuminate_planned};

/// Attributes of a Phong vertex: `normal_world` (x, y, z), then
/// `pos_world` (x, y, z).
pub const PHONG_ATTRS: usize = 6;

/// Lights every fragment at its interpolated world position with its
/// interpolated, renormalized world normal.
///
/// Where the interpolated normal cancels out (opposite vertex normals) the
/// triangle's face normal is used; where that is zero too (a degenerate
/// triangle), the point gets ambient light only.
///
/// The const parameters are the terms the draw evaluates (the frame
/// planner's [`DrawTerms`](crate::DrawTerms)), so each combination is its
/// own inner loop: `DIFFUSE` and `SPECULAR` terms of docs/MODEL.md §6, `SHADOWS`
/// lookups (docs/MODEL.md §8), and `DOUBLE_SIDED`, where a triangle seen from
/// behind is lit with its normals turned towards the eye.
#[derive(Debug, Clone, Copy)]
pub struct PhongShader<
    'a,
    const DIFFUSE: bool = true,
    const SPECULAR: bool = true,
    const SHADOWS: bool = true,
    const DOUBLE_SIDED: bool = false,
> {
    lights: &'a LightSet,
    material: MaterialTerms,
    /// C_a, the same at every point of the draw.
    ambient: Vec3,
    eye: Eye,
    face_normals: &'a [Vec3],
    shadows: Option<&'a ShadowMaps>,
    tiles: TileLights<'a>,
    /// Per triangle, 1 when its front faces the eye, −1 when its back does
    /// (read only when `DOUBLE_SIDED`).
    facing: &'a [f32],
}

impl<'a, const DIFFUSE: bool, const SPECULAR: bool, const SHADOWS: bool, const DOUBLE_SIDED: bool>
    PhongShader<'a, DIFFUSE, SPECULAR, SHADOWS, DOUBLE_SIDED>
{
    /// A shader evaluating, at each pixel, the lights `tiles` lists for
    /// the pixel's tile.
    pub fn new(
        lights: &'a LightSet,
        material: MaterialTerms,
        eye: Eye,
        face_normals: &'a [Vec3],
        tiles: TileLights<'a>,
    ) -> Self {
        Self {
            lights,
            material,
            ambient: ambient_term(&material, lights.ambient()),
            eye,
            face_normals,
            shadows: None,
            tiles,
            facing: &[],
        }
    }

    /// This shader with shadows: the diffuse and specular terms of each
    /// shadowed light are multiplied by its visibility at the pixel
    /// (docs/MODEL.md §8); `None` lights without shadows.
    pub fn with_shadows(self, shadows: Option<&'a ShadowMaps>) -> Self {
        Self { shadows, ..self }
    }

    /// This shader with the facing of each triangle (1 front, −1 back),
    /// used by the double-sided variant.
    pub fn with_facing(self, facing: &'a [f32]) -> Self {
        Self { facing, ..self }
    }
}

impl<const DIFFUSE: bool, const SPECULAR: bool, const SHADOWS: bool, const DOUBLE_SIDED: bool>
    FragmentShader<PHONG_ATTRS> for PhongShader<'_, DIFFUSE, SPECULAR, SHADOWS, DOUBLE_SIDED>
{
    #[inline]
    fn shade(&self, fragment: &Fragment<PHONG_ATTRS>) -> Vec4 {
        let mut point = phong_surface(&fragment.attrs, || {
            face_normal(self.face_normals, fragment.primitive)
        });
        let sign = if DOUBLE_SIDED {
            self.facing
                .get(fragment.primitive as usize)
                .copied()
                .unwrap_or(1.0)
        } else {
            1.0
        };
        if DOUBLE_SIDED {
            point.normal_world *= sign;
        }
        let shadows = if SHADOWS { self.shadows } else { None };
        let geometric = match shadows {
            Some(_) => {
                let face = face_normal(self.face_normals, fragment.primitive) * sign;
                if face == Vec3::ZERO {
                    point.normal_world
                } else {
                    face
                }
            }
            None => point.normal_world,
        };
        let list = self.tiles.at(fragment.x, fragment.y);
        illuminate_planned::<DIFFUSE, SPECULAR, SHADOWS>(
            &point,
            geometric,
            &self.eye,
            &self.material,
            self.ambient,
            self.lights,
            list,
            shadows,
        )
        .extend(1.0)
    }
}

/// The attributes of a vertex at `pos_world` with normal `normal_world`.
#[inline(always)]
pub fn phong_attrs(normal_world: Vec3, pos_world: Vec3) -> [f32; PHONG_ATTRS] {
    [
        normal_world.x,
        normal_world.y,
        normal_world.z,
        pos_world.x,
        pos_world.y,
        pos_world.z,
    ]
}

/// The surface point of interpolated Phong attributes.
#[inline(always)]
pub(super) fn phong_surface(
    attrs: &[f32; PHONG_ATTRS],
    face_normal: impl FnOnce() -> Vec3,
) -> SurfacePoint {
    let [nx, ny, nz, px, py, pz] = *attrs;
    SurfacePoint {
        pos_world: Vec3::new(px, py, pz),
        normal_world: renormalized(Vec3::new(nx, ny, nz), face_normal),
    }
}
