//! Phong shading (docs/MODEL.md §7): world normal and world position interpolated,
//! the normal renormalized, docs/MODEL.md §6 evaluated per pixel.

use glam::{Vec3, Vec4};
use umbra_raster::{Fragment, FragmentBatch, FragmentShader};
use umbra_shadow::ShadowsOn;

use super::{MIN_NORMAL_LENGTH_SQUARED, face_normal, renormalized};
use crate::lane_terms::{LaneTerms, SurfaceLanes, illuminate_lanes};
use crate::options::Kernel;
use umbra_raster::dispatch_lanes;
use umbra_raster::lanes::{
    LANES, Simd, SimdBase, SimdFloat, Vec3Lanes, flags, interpolate_lanes, is_finite, lanes_equal,
    splat,
};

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
    shadows: Option<ShadowsOn<'a>>,
    tiles: TileLights<'a>,
    /// Per triangle, 1 when its front faces the eye, −1 when its back does
    /// (read only when `DOUBLE_SIDED`).
    facing: &'a [f32],
    /// How batches of fragments are shaded.
    kernel: Kernel,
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
            kernel: Kernel::default(),
        }
    }

    /// This shader running `kernel` (the SIMD kernel by default).
    pub fn with_kernel(self, kernel: Kernel) -> Self {
        Self { kernel, ..self }
    }

    /// This shader with shadows: the diffuse and specular terms of each
    /// shadowed light are multiplied by its visibility at the pixel
    /// (docs/MODEL.md §8); `None` lights without shadows.
    pub fn with_shadows(self, shadows: Option<ShadowsOn<'a>>) -> Self {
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
    const BATCHED: bool = true;

    /// The SIMD kernel interpolates in `f32` on lanes (docs/MODEL.md
    /// §3.6); the scalar reference takes the exact weights.
    fn interpolates_on_lanes(&self) -> bool {
        self.kernel == Kernel::Simd
    }

    #[inline]
    fn shade(&self, fragment: &Fragment<PHONG_ATTRS>) -> Vec4 {
        let mut point = phong_surface(&fragment.attrs, || {
            face_normal(self.face_normals, fragment.primitive)
        });
        let sign = self.sign(fragment.primitive);
        if DOUBLE_SIDED {
            point.normal_world *= sign;
        }
        let shadows = if SHADOWS { self.shadows } else { None };
        let geometric = match shadows {
            Some(_) => self
                .geometric_normal(fragment.primitive, sign)
                .unwrap_or(point.normal_world),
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

    #[inline]
    fn shade_batch(&self, batch: &FragmentBatch<PHONG_ATTRS>, out: &mut [Vec4; LANES]) {
        match self.kernel {
            Kernel::Simd => {
                let view = PhongView {
                    lights: self.lights,
                    material: &self.material,
                    ambient: self.ambient,
                    eye: &self.eye,
                    face_normals: self.face_normals,
                    shadows: if SHADOWS { self.shadows } else { None },
                    tiles: &self.tiles,
                    facing: if DOUBLE_SIDED { self.facing } else { &[] },
                    terms: LaneTerms {
                        diffuse: DIFFUSE,
                        specular: SPECULAR,
                    },
                };
                dispatch_lanes!(
                    simd => shade_lanes(simd, &view, batch, out),
                    else => self.shade_each(batch, out)
                )
            }
            Kernel::Scalar => self.shade_each(batch, out),
        }
    }
}

impl<const DIFFUSE: bool, const SPECULAR: bool, const SHADOWS: bool, const DOUBLE_SIDED: bool>
    PhongShader<'_, DIFFUSE, SPECULAR, SHADOWS, DOUBLE_SIDED>
{
    /// The batch one fragment at a time, with [`FragmentShader::shade`]
    /// (the scalar kernel).
    #[inline(always)]
    fn shade_each(&self, batch: &FragmentBatch<PHONG_ATTRS>, out: &mut [Vec4; LANES]) {
        for (lane, color) in out.iter_mut().enumerate().take(batch.len) {
            *color = self.shade(&batch.fragment(lane));
        }
    }

    /// 1, or −1 for a double-sided triangle seen from behind.
    #[inline(always)]
    fn sign(&self, primitive: u32) -> f32 {
        if DOUBLE_SIDED {
            self.facing.get(primitive as usize).copied().unwrap_or(1.0)
        } else {
            1.0
        }
    }

    /// The face normal turned by `sign`, the normal shadow lookups offset
    /// along; `None` for a degenerate triangle (the shading normal is
    /// used then).
    #[inline(always)]
    fn geometric_normal(&self, primitive: u32, sign: f32) -> Option<Vec3> {
        let face = face_normal(self.face_normals, primitive) * sign;
        (face != Vec3::ZERO).then_some(face)
    }
}

/// What the SIMD kernel reads of a [`PhongShader`], its compile-time
/// choices turned into values: the kernel is compiled once per SIMD level,
/// not once per combination of terms (a batch reads each choice once).
struct PhongView<'a> {
    lights: &'a LightSet,
    material: &'a MaterialTerms,
    ambient: Vec3,
    eye: &'a Eye,
    face_normals: &'a [Vec3],
    /// `None` where the draw looks no shadows up.
    shadows: Option<ShadowsOn<'a>>,
    tiles: &'a TileLights<'a>,
    /// Empty unless the draw is double-sided.
    facing: &'a [f32],
    terms: LaneTerms,
}

/// [`PhongShader::shade`] for a whole batch on SIMD lanes
/// ([`illuminate_lanes`]), at the SIMD level `simd` (chosen at run time
/// by [`dispatch_lanes!`]).
///
/// Lanes in different light tiles are shaded in one pass per tile (a
/// batch rarely straddles more than one), each pass with its tile's list.
#[inline(always)]
fn shade_lanes<S: Simd>(
    simd: S,
    view: &PhongView<'_>,
    batch: &FragmentBatch<PHONG_ATTRS>,
    out: &mut [Vec4; LANES],
) {
    let [nx, ny, nz, px, py, pz] = interpolate_lanes(simd, batch);
    // 1, or −1 for a double-sided triangle seen from behind (multiplying
    // by 1 changes no bit).
    let sign = view
        .facing
        .get(batch.primitive as usize)
        .copied()
        .unwrap_or(1.0);
    let face = face_normal(view.face_normals, batch.primitive);
    let normal_world = renormalized_lanes(
        simd,
        &Vec3Lanes {
            x: nx,
            y: ny,
            z: nz,
        },
        face,
    )
    .scale(splat(simd, sign));
    let turned_face = face * sign;
    let geometric_normal = match view.shadows {
        Some(_) if turned_face != Vec3::ZERO => Vec3Lanes::splat(simd, turned_face),
        _ => normal_world,
    };
    let surface = SurfaceLanes {
        pos_world: Vec3Lanes {
            x: px,
            y: py,
            z: pz,
        },
        normal_world,
        geometric_normal,
    };
    let mut tiles = [0u32; LANES];
    for (tile, (&x, &y)) in tiles.iter_mut().zip(batch.x.iter().zip(&batch.y)) {
        *tile = view.tiles.tile(x, y);
    }
    let mut done = [false; LANES];
    for first in 0..batch.len {
        if done[first] {
            continue;
        }
        let tile = tiles[first];
        let active = lanes_equal(simd, tiles, tile, batch.len);
        let color = illuminate_lanes(
            simd,
            &surface,
            view.eye,
            view.material,
            view.ambient,
            view.lights,
            view.tiles.list(tile),
            view.shadows,
            view.terms,
            active,
        );
        let [r, g, b]: [[f32; LANES]; 3] = [color.x.into(), color.y.into(), color.z.into()];
        for (i, is_active) in flags(simd, active).into_iter().enumerate() {
            if is_active {
                out[i] = Vec4::new(r[i], g[i], b[i], 1.0);
                done[i] = true;
            }
        }
    }
}

/// [`renormalized`](super::renormalized) per lane.
#[inline(always)]
fn renormalized_lanes<S: Simd>(simd: S, normal: &Vec3Lanes<S>, face: Vec3) -> Vec3Lanes<S> {
    let length_squared = normal.dot(normal);
    let usable = length_squared.simd_gt(MIN_NORMAL_LENGTH_SQUARED) & is_finite(length_squared);
    let inverse = splat(simd, 1.0) / length_squared.sqrt();
    Vec3Lanes::select(
        usable,
        &normal.scale(inverse),
        &Vec3Lanes::splat(simd, face),
    )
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
