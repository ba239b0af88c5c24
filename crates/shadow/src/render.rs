//! Phase 1 (docs/MODEL.md §8): the casters' distances from the light, rendered by
//! the raster core's depth-only path straight into a shadow map's texels.
//!
//! Per face, every caster whose box meets the face's view volume is drawn
//! depth only — no colour plane, no attributes, no shader — in one draw,
//! tile by tile ([`Rasterizer::bin_depth`]): each tile starts at depth 0
//! (the reversed-Z far plane) in a buffer of its own, and once drawn each
//! texel's depth becomes the distance the lookups compare against (along
//! the light's direction, or from the light), once per texel rather than
//! once per fragment. The depth test keeps the nearest surface per texel,
//! so converting the kept depth gives its distance.

use glam::{Mat4, Vec3};
use umbra_raster::dispatch_lanes;
use umbra_raster::lanes::{LANES, Select, Simd, SimdBase, SimdFloat, f32x8, splat};
use umbra_raster::{
    ClipVertex, CullMode, DepthTarget, DepthTest, DrawState, FramebufferError, Interpolation,
    Rasterizer,
};

use crate::fitting::{DistanceFromDepth, Measure, RadialDepth, SceneObject};
use crate::pyramid::{NOT_CONVEX, OwnerGrid};
use crate::texels::FaceTexels;

/// The working memory of phase 1, kept between maps.
#[derive(Debug, Default)]
pub(crate) struct DepthPass {
    /// World positions of every caster's vertices, caster after caster:
    /// transformed once per map, projected once per face.
    pos_world: Vec<Vec3>,
    /// Where each caster's positions start in `pos_world`.
    starts: Vec<usize>,
    /// Clip-space positions of the casters drawn together into one face.
    vertices: Vec<ClipVertex<0>>,
    /// The [`side_outcode`]s of one caster's vertices.
    outcodes: Vec<u8>,
    /// Their [`texel_pos`]itions.
    texel_pos: Vec<Option<(f32, f32)>>,
    /// The caster's triangles that can reach the face.
    face_triangles: Vec<[u32; 3]>,
    /// The face's triangles of every caster so far, indexing `vertices`.
    batch_triangles: Vec<[u32; 3]>,
    /// The triangles of solid casters that face the light, caster after
    /// caster, found once per map.
    facing: Vec<[u32; 3]>,
    /// Per caster, its range in `facing`, or `None` to draw every
    /// triangle.
    facing_ranges: Vec<Option<(usize, usize)>>,
    /// `(x_ndc · sx)²` per column of a radial face.
    column_terms: Vec<f32>,
    /// The depth of one face drawn in more than one draw (the reference's
    /// one per caster, or vertices past u32 indices), kept (and left
    /// cleared) between faces and maps; unallocated until such a face.
    target: DepthTarget,
    /// Draw each caster on its own, the back faces of solids included:
    /// the reference that the one draw per face of front faces is tested
    /// against.
    pub reference_draws: bool,
    /// Store every face whole rather than its window of drawn tiles: the
    /// reference the windows are tested against.
    pub whole_faces: bool,
}

impl DepthPass {
    /// How many front faces of solid casters the last map drew in place
    /// of their whole meshes.
    #[cfg(test)]
    pub fn facing_triangles(&self) -> usize {
        self.facing.len()
    }

    /// Renders `casters` of `objects` into `out` (reset to `size`² texels
    /// per face), one face after another as `faces` project them, each
    /// stored as the window of tiles some caster reached; +∞ where nothing
    /// was drawn. Both sides of every triangle are drawn (open meshes such
    /// as planes cast too). `owners` (reset to the map's faces) gets, per
    /// face and triangle drawn, the texels it can have reached and whose
    /// they are (its caster's receiver id where the caster is convex), and
    /// a lower bound of its distances in the map's `measure`.
    ///
    /// Of a solid caster ([`SceneObject::outward`]) whose box lies farther
    /// from the light than `100 × near` (the near plane's distance), only
    /// the triangles that face the light are drawn: along every ray from a
    /// light outside a solid, the nearest point of its surface lies on a
    /// front face, so the back faces change no texel (docs/MODEL.md
    /// §8.2), and they are half its triangles. The margin keeps the near
    /// plane from cutting a front face away from a back face behind it.
    #[allow(clippy::too_many_arguments)] // one pass: its inputs and its two outputs
    pub fn render(
        &mut self,
        rasterizer: &mut Rasterizer,
        size: u32,
        faces: impl Iterator<Item = (Mat4, DistanceFromDepth)>,
        measure: Measure,
        near: f32,
        objects: &[SceneObject],
        casters: &[usize],
        out: &mut FaceTexels,
        owners: &mut OwnerGrid,
    ) -> Result<(), FramebufferError> {
        self.pos_world.clear();
        self.starts.clear();
        for &c in casters {
            let object = &objects[c];
            let model = object.transform.matrix();
            self.starts.push(self.pos_world.len());
            self.pos_world.extend(
                object
                    .mesh
                    .positions()
                    .iter()
                    .map(|&p| model.transform_point3(p)),
            );
        }
        self.starts.push(self.pos_world.len());
        self.facing.clear();
        self.facing_ranges.clear();
        for (k, &c) in casters.iter().enumerate() {
            let object = &objects[c];
            let range = match object.outward {
                Some(outward)
                    if !self.reference_draws
                        && measure.box_lower_bound(&object.bounds) > 100.0 * near =>
                {
                    let world = &self.pos_world[self.starts[k]..self.starts[k + 1]];
                    let start = self.facing.len();
                    self.facing.extend(
                        object.mesh.triangles().iter().filter(|t| {
                            !faces_away(measure, outward, t.map(|i| world[i as usize]))
                        }),
                    );
                    Some((start, self.facing.len()))
                }
                _ => None,
            };
            self.facing_ranges.push(range);
        }

        let state = DrawState {
            cull: CullMode::None,
            depth_test: DepthTest::Greater,
            depth_write: true,
            interpolation: Interpolation::Perspective,
        };
        for (face, (view_projection, conversion)) in faces.enumerate() {
            // Drawn in one go and resolved tile by tile, unless the face
            // takes more than one draw (the reference's one per caster,
            // or indices past u32): those meet in the full-size target.
            let mut into_target = self.reference_draws;
            if into_target {
                self.target.resize(size, size, 0.0)?;
            }
            // All casters of the face in one draw (vertices after one
            // another, triangles offset to them): the depth test keeps the
            // largest depth per texel whatever the order, so this is the
            // map of drawing them one by one, at one setup and one raster
            // pass over the tiles instead of one per caster (twenty small
            // draws kept a thread idle for much of the pass).
            self.vertices.clear();
            self.batch_triangles.clear();
            for (k, &c) in casters.iter().enumerate() {
                let object = &objects[c];
                if !object.bounds.may_meet_clip_volume(view_projection) {
                    continue;
                }
                let world = &self.pos_world[self.starts[k]..self.starts[k + 1]];
                if u32::try_from(self.vertices.len() + world.len()).is_err() {
                    // Indices past u32: draw what is gathered first.
                    if !into_target {
                        self.target.resize(size, size, 0.0)?;
                        into_target = true;
                    }
                    draw_batch(
                        rasterizer,
                        &mut self.target,
                        &self.vertices,
                        &self.batch_triangles,
                        &state,
                    );
                    self.vertices.clear();
                    self.batch_triangles.clear();
                }
                let base = self.vertices.len() as u32;
                self.outcodes.clear();
                self.texel_pos.clear();
                for &p in world {
                    let clip = view_projection * p.extend(1.0);
                    self.vertices.push(ClipVertex::new(clip, []));
                    self.outcodes.push(side_outcode(clip));
                    self.texel_pos.push(texel_pos(clip, size));
                }
                // Only the triangles that can reach this face: one with all
                // three corners beyond the same side plane covers no texel
                // (the raster core would set it up and bin it for nothing:
                // its guard band lies far outside the map).
                self.face_triangles.clear();
                let codes = &self.outcodes;
                let triangles = match self.facing_ranges[k] {
                    Some((start, end)) => &self.facing[start..end],
                    None => object.mesh.triangles(),
                };
                self.face_triangles.extend(triangles.iter().filter(|t| {
                    let [a, b, c] = t.map(|i| codes.get(i as usize).copied().unwrap_or(0));
                    a & b & c == 0
                }));
                let (texel_pos, triangles) = (&self.texel_pos, &self.face_triangles);
                if owners.active() {
                    claim(
                        owners, face, size, measure, object, world, texel_pos, triangles,
                    );
                }
                self.batch_triangles
                    .extend(self.face_triangles.iter().map(|t| t.map(|i| i + base)));
                if self.reference_draws {
                    draw_batch(
                        rasterizer,
                        &mut self.target,
                        &self.vertices,
                        &self.batch_triangles,
                        &state,
                    );
                    self.vertices.clear();
                    self.batch_triangles.clear();
                }
            }
            let whole = (0, 0, size, size);
            let columns = &mut self.column_terms;
            if into_target {
                let target = &mut self.target;
                draw_batch(
                    rasterizer,
                    target,
                    &self.vertices,
                    &self.batch_triangles,
                    &state,
                );
                // Only the tiles the casters reached are stored.
                let rect = match self.whole_faces {
                    true => whole,
                    false => target.touched_rect().unwrap_or_default(),
                };
                let texels = match rasterizer.install(|| out.push_face(rect)) {
                    Ok(texels) => texels,
                    Err(error) => {
                        // The next map must not depth-test against these
                        // casters.
                        target.clear(0.0);
                        return Err(error);
                    }
                };
                with_conversion(size, conversion, columns, |convert| {
                    let resolve = || {
                        target.resolve_rect_into_blocks(rect, texels, 0.0, f32::INFINITY, convert)
                    };
                    rasterizer.install(resolve)
                })?;
            } else {
                let draw = (&self.vertices, &self.batch_triangles);
                let Ok(binned) = rasterizer.bin_depth((size, size), draw.0, draw.1, &state) else {
                    // Indices come from validated meshes, offset within
                    // u32: this cannot happen, and would only leave these
                    // casters out (as `draw_batch` does).
                    rasterizer.install(|| out.push_face((0, 0, 0, 0)))?;
                    continue;
                };
                let rect = match self.whole_faces {
                    true => whole,
                    false => binned.rect().unwrap_or_default(),
                };
                let texels = binned.install(|| out.push_face(rect))?;
                with_conversion(size, conversion, columns, |convert| {
                    binned.resolve_into_blocks(rect, texels, 0.0, f32::INFINITY, convert)
                })?;
            }
        }
        Ok(())
    }
}

/// Draws `triangles` of `vertices` depth only into `target`. Indices come
/// from validated mesh data, offset within the u32 range: a draw error
/// cannot happen, and would only leave these casters out.
fn draw_batch(
    rasterizer: &mut Rasterizer,
    target: &mut DepthTarget,
    vertices: &[ClipVertex<0>],
    triangles: &[[u32; 3]],
    state: &DrawState,
) {
    if !triangles.is_empty() {
        let _ = rasterizer.draw_depth(target, vertices, triangles, state);
    }
}

/// Claims in `owners` the texels of `face` that `object` (its world
/// positions `world`, projected into `texel_pos`) can reach with the
/// triangles of `face_triangles`: per triangle for a convex caster,
/// whose claims must tell it from what lies behind it; one claim
/// around all its vertices, at its box's distance, for any other
/// (no receiver's own, so a bound for the others is enough, at a
/// fraction of the cost). Triangles with a corner behind the light
/// claim the whole face, once per caster, at their least distance.
#[allow(clippy::too_many_arguments)] // the pass's state for one caster and face
fn claim(
    owners: &mut OwnerGrid,
    face: usize,
    size: u32,
    measure: Measure,
    object: &SceneObject,
    world: &[Vec3],
    texel_pos: &[Option<(f32, f32)>],
    face_triangles: &[[u32; 3]],
) {
    let last = size.saturating_sub(1);
    let whole = [0, 0, last, last];
    let Some(owner) = object.receiver_id() else {
        let rect = match reach(texel_pos.iter().map(|&p| Some(p)), size) {
            Reach::Texels(rect) => rect,
            Reach::WholeFace => whole,
            Reach::Nothing => return,
        };
        owners.claim(
            face,
            rect,
            NOT_CONVEX,
            measure.box_lower_bound(&object.bounds),
        );
        return;
    };
    let mut whole_face = f32::INFINITY;
    for tri in face_triangles {
        let corners = tri.map(|i| texel_pos.get(i as usize).copied());
        let [Some(a), Some(b), Some(c)] = tri.map(|i| world.get(i as usize).copied()) else {
            continue;
        };
        match reach(corners.into_iter(), size) {
            Reach::Texels(rect) => owners.claim(face, rect, owner, measure.lower_bound([a, b, c])),
            Reach::WholeFace => whole_face = whole_face.min(measure.lower_bound([a, b, c])),
            Reach::Nothing => {}
        }
    }
    if whole_face < f32::INFINITY {
        owners.claim(face, whole, owner, whole_face);
    }
}

/// Whether the triangle `[a, b, c]` (world positions) of a solid caster
/// whose outward normals are `outward ×` the counter-clockwise ones
/// clearly faces away from the light: its outward normal points along the
/// light's travel by more than 10⁻⁴ of the product of the lengths. A
/// triangle seen edge-on, within rounding, is kept: drawing a back face
/// changes nothing, leaving out a front face would.
#[inline(always)]
fn faces_away(measure: Measure, outward: f32, [a, b, c]: [Vec3; 3]) -> bool {
    let normal = (b - a).cross(c - a) * outward;
    let travel = match measure {
        Measure::Along(direction) => direction,
        Measure::From(position) => a - position,
    };
    let dot = normal.dot(travel);
    dot > 1e-4 * normal.length() * travel.length()
}

/// Where a clip-space point falls in a face of `size`² texels (the raster
/// core's viewport: NDC y up, rows down), or `None` when it is not in
/// front of the light (or not finite).
#[inline(always)]
fn texel_pos(clip: glam::Vec4, size: u32) -> Option<(f32, f32)> {
    let size = size as f32;
    let fx = (clip.x / clip.w * 0.5 + 0.5) * size;
    let fy = (0.5 - clip.y / clip.w * 0.5) * size;
    (clip.w > 0.0 && fx.is_finite() && fy.is_finite()).then_some((fx, fy))
}

/// The texels `[x0, y0, x1, y1]` (inclusive) a triangle with corners at
/// `corners` ([`texel_pos`]) can cover: the rectangle around them,
/// widened by a texel against rounding and snapping (the image of a
/// triangle in front of the light is the triangle of its projected
/// corners, and near-plane clipping only cuts it); the whole face when a
/// corner is not in front. Also of any set of points: the rectangle
/// around them all holds the image of every triangle between them.
#[inline(always)]
fn reach(corners: impl Iterator<Item = Option<Option<(f32, f32)>>>, size: u32) -> Reach {
    let last = size.saturating_sub(1) as f32;
    let (mut lo, mut hi) = (
        (f32::INFINITY, f32::INFINITY),
        (f32::NEG_INFINITY, f32::NEG_INFINITY),
    );
    for corner in corners {
        let Some(Some((x, y))) = corner else {
            return Reach::WholeFace;
        };
        lo = (lo.0.min(x), lo.1.min(y));
        hi = (hi.0.max(x), hi.1.max(y));
    }
    let (x0, y0) = (lo.0.floor() - 1.0, lo.1.floor() - 1.0);
    let (x1, y1) = (hi.0.floor() + 1.0, hi.1.floor() + 1.0);
    if !(x0 <= last && y0 <= last && x1 >= 0.0 && y1 >= 0.0) {
        return Reach::Nothing;
    }
    let texel = |v: f32| v.clamp(0.0, last) as u32;
    Reach::Texels([texel(x0), texel(y0), texel(x1), texel(y1)])
}

/// What [`reach`] finds a triangle can cover.
enum Reach {
    /// These texels `[x0, y0, x1, y1]` (inclusive) of the face.
    Texels([u32; 4]),
    /// Any texel: a corner lies behind the light.
    WholeFace,
    /// No texel of the face.
    Nothing,
}

/// Which of the four side planes of the clip volume (`−w ≤ x, y ≤ w`) a
/// clip-space point lies beyond, one bit each. The planes are linear in
/// homogeneous coordinates, so a triangle whose corners share a bit lies
/// beyond that plane entirely, whatever the signs of w. A NaN compares
/// false: no bit, so such a triangle is left to the raster core (which
/// rejects it).
#[inline(always)]
fn side_outcode(clip: glam::Vec4) -> u8 {
    u8::from(clip.x > clip.w)
        | u8::from(clip.x < -clip.w) << 1
        | u8::from(clip.y > clip.w) << 2
        | u8::from(clip.y < -clip.w) << 3
}

/// Calls `resolve` with the conversion of a face's depths, one tile's row
/// part at a time, to the distances the lookups compare against
/// (`conversion`, docs/MODEL.md §8): +∞ where nothing was drawn (depth 0,
/// the reversed-Z far plane). `column_terms` is scratch memory. Each row
/// part is a plain map, so that it compiles to vector code.
fn with_conversion<R>(
    size: u32,
    conversion: DistanceFromDepth,
    column_terms: &mut Vec<f32>,
    resolve: impl FnOnce(&(dyn Fn(u32, u32, &[f32], &mut [f32]) + Sync)) -> R,
) -> R {
    let ndc = |i: usize| (i as f32 + 0.5) * 2.0 / size as f32 - 1.0;
    match conversion {
        DistanceFromDepth::Along { a, b } => resolve(&|_, _, depths, out| {
            for (out, &depth) in out.iter_mut().zip(depths) {
                *out = if depth > 0.0 {
                    b + a * depth
                } else {
                    f32::INFINITY
                };
            }
        }),
        DistanceFromDepth::Radial(radial) => {
            column_terms.clear();
            column_terms
                .extend((0..size as usize).map(|i| (ndc(i) * radial.sx) * (ndc(i) * radial.sx)));
            let columns = &*column_terms;
            resolve(&|row, first, depths, out| {
                // NDC y runs up while rows run down; squared, the sign
                // does not matter.
                let y = ndc(row as usize) * radial.sy;
                let row_term = 1.0 + y * y;
                let columns = &columns[first as usize..first as usize + depths.len()];
                dispatch_lanes!(
                    simd => radial_lanes(simd, &radial, row_term, columns, depths, out),
                    else => radial_scalar(&radial, row_term, columns, depths, out)
                );
            })
        }
    }
}

/// One row part of the radial conversion (docs/MODEL.md §8): the distance
/// `k1 / (z + k2) · √(row_term + column_term)` of each depth z, +∞ where
/// nothing was drawn (z ≤ 0).
#[inline(always)]
fn radial_scalar(
    radial: &RadialDepth,
    row_term: f32,
    columns: &[f32],
    depths: &[f32],
    out: &mut [f32],
) {
    for ((out, &depth), column_term) in out.iter_mut().zip(depths).zip(columns) {
        let distance = radial.k1 / (depth + radial.k2) * (row_term + column_term).sqrt();
        *out = if depth > 0.0 { distance } else { f32::INFINITY };
    }
}

/// [`radial_scalar`] on SIMD lanes, 8 texels at a time, the same
/// operations in the same order (division and square root are exact in
/// both), so the same bits.
#[inline(always)]
fn radial_lanes<S: Simd>(
    simd: S,
    radial: &RadialDepth,
    row_term: f32,
    columns: &[f32],
    depths: &[f32],
    out: &mut [f32],
) {
    let mut out_chunks = out.chunks_exact_mut(LANES);
    let mut depth_chunks = depths.chunks_exact(LANES);
    let mut column_chunks = columns.chunks_exact(LANES);
    for ((out, depths), columns) in (&mut out_chunks)
        .zip(&mut depth_chunks)
        .zip(&mut column_chunks)
    {
        let depth = f32x8::from_slice(simd, depths);
        let column_term = f32x8::from_slice(simd, columns);
        let distance =
            splat(simd, radial.k1) / (depth + radial.k2) * (column_term + row_term).sqrt();
        let converted = depth
            .simd_gt(0.0)
            .select(distance, splat(simd, f32::INFINITY));
        converted.store_slice(out);
    }
    radial_scalar(
        radial,
        row_term,
        column_chunks.remainder(),
        depth_chunks.remainder(),
        out_chunks.into_remainder(),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fitting::RadialDepth;
    use umbra_raster::texel_blocks::{blocked_index, blocked_len};

    /// A point's depth, converted, is its distance: along the axis for an
    /// orthographic map, from the light for a perspective one, at texel
    /// centres all over the face.
    #[test]
    fn converted_depths_are_the_distances_of_the_points_they_came_from() {
        let size = 64u32;
        let position = Vec3::new(0.5, 3.0, -1.0);
        let projection = Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, 40.0, 0.004);
        let view = Mat4::look_at_rh(position, position + Vec3::NEG_Y, Vec3::Z);
        let perspective = (
            projection * view,
            DistanceFromDepth::Radial(RadialDepth::of(&projection)),
            Some(position),
        );
        let direction = Vec3::new(0.3, -1.0, 0.2).normalize();
        let ortho_view = Mat4::look_at_rh(Vec3::ZERO, direction, Vec3::X);
        let ortho_projection = Mat4::orthographic_rh(-5.0, 5.0, -5.0, 5.0, 20.0, -20.0);
        let vp = ortho_projection * ortho_view;
        let inverse = vp.as_dmat4().inverse();
        let along = |z: f64| {
            inverse
                .project_point3(glam::DVec3::new(0.0, 0.0, z))
                .dot(direction.as_dvec3())
        };
        let ortho = (
            vp,
            DistanceFromDepth::Along {
                a: (along(1.0) - along(0.0)) as f32,
                b: along(0.0) as f32,
            },
            None,
        );
        let mut columns = Vec::new();
        for (view_projection, conversion, light) in [perspective, ortho] {
            let inverse = view_projection.inverse();
            let mut target = DepthTarget::new(size, size, 0.0).unwrap();
            let mut texels = vec![f32::NAN; blocked_len(size, size)];
            let mut expected = vec![f32::INFINITY; texels.len()];
            // A point on the ray of every third texel, at several depths.
            for j in (0..size as usize).step_by(3) {
                for i in (0..size as usize).step_by(3) {
                    let x = (i as f32 + 0.5) * 2.0 / size as f32 - 1.0;
                    let y = 1.0 - (j as f32 + 0.5) * 2.0 / size as f32;
                    let z = 0.05 + 0.9 * ((i + j) % 7) as f32 / 7.0;
                    let p = inverse.project_point3(Vec3::new(x, y, z));
                    let c = view_projection * p.extend(1.0);
                    assert!(target.set_depth(i as u32, j as u32, c.z / c.w));
                    expected[j * size as usize + i] = match light {
                        Some(light) => (p - light).length(),
                        None => p.dot(direction),
                    };
                }
            }
            let whole = (0, 0, size, size);
            with_conversion(size, conversion, &mut columns, |convert| {
                target.resolve_rect_into_blocks(whole, &mut texels, 0.0, f32::INFINITY, convert)
            })
            .unwrap();
            let mut worst = 0.0f32;
            // The texels are stored in blocks; `expected` is row-major.
            let position = |k: usize| (k as u32 % size, k as u32 / size);
            let got = (0..expected.len()).map(|k| {
                let (x, y) = position(k);
                texels[blocked_index(x, y, size)]
            });
            for (got, want) in got.zip(&expected) {
                if want.is_finite() {
                    worst = worst.max((got - want).abs() / want.abs().max(1.0));
                } else {
                    assert_eq!(got, f32::INFINITY);
                }
            }
            // Measured: 4.1e-7 (radial) and 6.5e-7 (along) relative to
            // max(distance, 1): f32 rounding of the depth and the
            // conversion. 3× margin.
            assert!(worst <= 2e-6, "{conversion:?}: worst {worst:e}");
        }
    }
}
