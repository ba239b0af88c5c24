//! Phong shading (SPEC §7): world normal and world position interpolated,
//! the normal renormalized, SPEC §6 evaluated per pixel.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentShader};

use super::{face_normal, renormalized};
use umbra_shadow::ShadowMaps;

use crate::illumination::{Eye, MaterialTerms, SurfacePoint, illuminate, illuminate_shadowed};
use crate::light_set::LightSet;

/// Attributes of a Phong vertex: `normal_world` (x, y, z), then
/// `pos_world` (x, y, z).
pub const PHONG_ATTRS: usize = 6;

/// Lights every fragment at its interpolated world position with its
/// interpolated, renormalized world normal.
///
/// Where the interpolated normal cancels out (opposite vertex normals) the
/// triangle's face normal is used; where that is zero too (a degenerate
/// triangle), the point gets ambient light only.
#[derive(Debug, Clone, Copy)]
pub struct PhongShader<'a> {
    lights: &'a LightSet,
    material: MaterialTerms,
    eye: Eye,
    face_normals: &'a [Vec3],
    shadows: Option<&'a ShadowMaps>,
}

impl<'a> PhongShader<'a> {
    /// A shader lighting `material` with `lights` seen from `eye`;
    /// `face_normals[i]` is the world face normal of the draw's triangle `i`.
    pub fn new(
        lights: &'a LightSet,
        material: MaterialTerms,
        eye: Eye,
        face_normals: &'a [Vec3],
    ) -> Self {
        Self {
            lights,
            material,
            eye,
            face_normals,
            shadows: None,
        }
    }

    /// This shader with shadows: each fragment is lit with
    /// [`illuminate_shadowed`] (per pixel visibility of each shadowed
    /// light); `None` lights without shadows.
    pub fn with_shadows(self, shadows: Option<&'a ShadowMaps>) -> Self {
        Self { shadows, ..self }
    }
}

impl FragmentShader<PHONG_ATTRS> for PhongShader<'_> {
    #[inline]
    fn shade(&self, fragment: &Fragment<PHONG_ATTRS>) -> Vec4 {
        let point = phong_surface(&fragment.attrs, || {
            face_normal(self.face_normals, fragment.primitive)
        });
        match self.shadows {
            Some(shadows) => {
                let face = face_normal(self.face_normals, fragment.primitive);
                let geometric = if face == Vec3::ZERO {
                    point.normal_world
                } else {
                    face
                };
                illuminate_shadowed(
                    &point,
                    geometric,
                    &self.eye,
                    &self.material,
                    self.lights,
                    shadows,
                )
            }
            None => illuminate(&point, &self.eye, &self.material, self.lights),
        }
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
