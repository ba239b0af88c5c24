//! The debug views' shaders: depth, normals, overdraw, light count and
//! shadow mask. None of them lights anything except the light count, which
//! only counts.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentShader};

use super::phong::{PHONG_ATTRS, phong_surface};
use super::{face_normal, renormalized};
use umbra_shadow::ShadowsOn;

use crate::lights::LightSet;
use crate::terms::{Eye, MaterialTerms, count_contributing_lights, opaque, shadow_visibility};

/// Grey = the stored depth `z_clip / w_clip`. Umbra's depth is reversed-Z,
/// so near surfaces are bright (the near plane is 1) and far ones dark
/// (with an infinite far plane, depth is `near / distance`).
#[derive(Debug, Clone, Copy, Default)]
pub struct DepthShader;

impl FragmentShader<0> for DepthShader {
    #[inline(always)]
    fn shade(&self, fragment: &Fragment<0>) -> Vec4 {
        opaque(Vec3::splat(fragment.depth))
    }
}

/// The interpolated, renormalized world normal `n` as the colour
/// `0.5 + 0.5 n`; the face normal where the interpolated one cancels out.
/// Attributes: `normal_world` (x, y, z).
#[derive(Debug, Clone, Copy)]
pub struct NormalShader<'a> {
    face_normals: &'a [Vec3],
}

impl<'a> NormalShader<'a> {
    /// A shader for a draw whose triangle `i` has world face normal
    /// `face_normals[i]`.
    pub fn new(face_normals: &'a [Vec3]) -> Self {
        Self { face_normals }
    }
}

impl FragmentShader<3> for NormalShader<'_> {
    #[inline(always)]
    fn shade(&self, fragment: &Fragment<3>) -> Vec4 {
        let normal = renormalized(Vec3::from_array(fragment.attrs), || {
            face_normal(self.face_normals, fragment.primitive)
        });
        opaque(0.5 + 0.5 * normal)
    }
}

/// Counts the fragments the rasterizer produces per pixel: every fragment
/// adds 1/255 to the grey value, saturating at 1 (255 fragments or more).
///
/// Meant for a draw without depth test into a framebuffer cleared to
/// black, and for linear encoding, where the byte is the count. The count
/// is recovered exactly from the stored value (`k/255` rounds back to `k`),
/// so no error accumulates.
#[derive(Debug, Clone, Copy, Default)]
pub struct OverdrawShader;

impl FragmentShader<0> for OverdrawShader {
    #[inline(always)]
    fn shade(&self, _: &Fragment<0>) -> Vec4 {
        Vec4::new(1.0, 1.0, 1.0, 1.0) / 255.0
    }

    #[inline(always)]
    fn blend(&self, dst: Vec4, _src: Vec4) -> Vec4 {
        // Written so that a NaN already stored counts as 0.
        let before = (dst.x * 255.0).round();
        let before = if before > 0.0 { before.min(254.0) } else { 0.0 };
        let grey = (before + 1.0) / 255.0;
        Vec4::new(grey, grey, grey, 1.0)
    }
}

/// Grey = `n / total`: n the number of non-ambient lights whose diffuse or
/// specular term at the fragment is non-zero, total the number of
/// non-ambient lights in the frame (0 when there are none). Attributes as
/// [`PhongShader`](super::PhongShader)'s.
#[derive(Debug, Clone, Copy)]
pub struct LightCountShader<'a> {
    lights: &'a LightSet,
    material: MaterialTerms,
    eye: Eye,
    face_normals: &'a [Vec3],
}

impl<'a> LightCountShader<'a> {
    /// A shader counting the lights of `lights` that reach `material`, seen
    /// from `eye`; `face_normals[i]` is the face normal of triangle `i`.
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
        }
    }
}

impl FragmentShader<PHONG_ATTRS> for LightCountShader<'_> {
    #[inline]
    fn shade(&self, fragment: &Fragment<PHONG_ATTRS>) -> Vec4 {
        let total = self.lights.len();
        if total == 0 {
            return Vec4::new(0.0, 0.0, 0.0, 1.0);
        }
        let point = phong_surface(&fragment.attrs, || {
            face_normal(self.face_normals, fragment.primitive)
        });
        let count = count_contributing_lights(&point, &self.eye, &self.material, self.lights);
        opaque(Vec3::splat(count as f32 / total as f32))
    }
}

/// The visibility of the shadowed lights: grey = the mean over the
/// shadowed lights of their visibility at the fragment, 1 (white) = lit by
/// all, 0 = in the shadow of all (docs/MODEL.md §8); white without shadowed lights
/// or for an entity that does not receive shadows. Attributes as
/// [`PhongShader`](super::PhongShader)'s.
#[derive(Debug, Clone, Copy)]
pub struct ShadowMaskShader<'a> {
    lights: &'a LightSet,
    shadows: Option<ShadowsOn<'a>>,
    face_normals: &'a [Vec3],
}

impl<'a> ShadowMaskShader<'a> {
    /// A shader showing the visibility of `lights`' shadowed lights from
    /// `shadows` (`None`: everything lit); `face_normals[i]` is the face
    /// normal of triangle `i`.
    pub fn new(
        lights: &'a LightSet,
        shadows: Option<ShadowsOn<'a>>,
        face_normals: &'a [Vec3],
    ) -> Self {
        Self {
            lights,
            shadows,
            face_normals,
        }
    }
}

impl FragmentShader<PHONG_ATTRS> for ShadowMaskShader<'_> {
    #[inline]
    fn shade(&self, fragment: &Fragment<PHONG_ATTRS>) -> Vec4 {
        let Some(shadows) = self.shadows else {
            return Vec4::ONE;
        };
        let mut point = phong_surface(&fragment.attrs, || {
            face_normal(self.face_normals, fragment.primitive)
        });
        // Shadows are looked up with the geometric normal, as in shading.
        let face = face_normal(self.face_normals, fragment.primitive);
        if face != Vec3::ZERO {
            point.normal_world = face;
        }
        opaque(Vec3::splat(shadow_visibility(&point, self.lights, shadows)))
    }
}
