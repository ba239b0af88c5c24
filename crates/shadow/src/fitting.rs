//! What a light must see: the casters in its reach of the receivers the
//! camera can see, and the map projection fitted to them.

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};
use hecs::{Entity, World};
use umbra_scene::{
    Aabb, Camera, Material, Mesh, MeshData, ShadowFlags, Transform, least_aligned_axis,
};

use crate::light::{LightShape, ShadowLight};
use crate::pyramid::NOT_CONVEX;

/// Largest spot half-angle a single perspective map covers; wider spots
/// use a cube map like a point light.
pub(crate) const MAX_PERSPECTIVE_CUTOFF_DEG: f32 = 60.0;

/// Near plane of perspective and cube maps, as a fraction of the far
/// plane: casters closer to the light than this are not in the map.
const NEAR_FRACTION: f32 = 1e-4;

/// One drawable entity, as shadowing sees it.
#[derive(Debug, Clone)]
pub struct SceneObject {
    /// The entity.
    pub entity: Entity,
    /// Its placement.
    pub transform: Transform,
    /// Its mesh (compared by pointer to detect a changed mesh).
    pub mesh: Arc<MeshData>,
    /// Its world-space bounding box.
    pub bounds: Aabb,
    /// Whether the mesh is flat (zero extent along a local axis): a flat
    /// mesh cannot shadow itself.
    pub flat: bool,
    /// The world plane a flat mesh lies in (`None` when not flat, or when
    /// its transform gives no plane): it shadows only what lies beyond it.
    pub plane: Option<FlatPlane>,
    /// Whether the mesh is convex ([`MeshData::convex`]) or flat: it
    /// cannot shadow itself where its front faces the light (either side,
    /// when flat).
    pub convex: bool,
    /// Where its mesh is [solid](MeshData::solid): the sign that turns a
    /// world triangle's counter-clockwise normal outward (−1 under a
    /// mirroring transform). A map of a light outside it needs only the
    /// triangles that face the light (docs/MODEL.md §8.2).
    pub outward: Option<f32>,
    /// Its shadow flags.
    pub flags: ShadowFlags,
    /// Whether its bounds meet the camera's view volume.
    pub visible: bool,
}

impl SceneObject {
    /// The id that its map claims and its own lookups share, where a
    /// lookup on it may pass over texels only it drew (docs/MODEL.md
    /// §8.8): `None` unless it is convex.
    pub(crate) fn receiver_id(&self) -> Option<u32> {
        let id = self.entity.id();
        (self.convex && id < NOT_CONVEX).then_some(id)
    }
}

/// The plane `normal · p = offset` (world space) of a flat mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatPlane {
    /// Unit normal.
    pub normal: Vec3,
    /// `normal · p` of every point of the plane.
    pub offset: f32,
}

/// Where a light's rays come from, as the caster selection sees it.
#[derive(Debug, Clone, Copy)]
enum RaysFrom {
    /// A directional light: rays travel along this unit vector.
    Direction(Vec3),
    /// A spot or point light at this position.
    Position(Vec3),
}

impl FlatPlane {
    /// The plane of a mesh with local bounds `local`, flat along a local
    /// axis, placed by `model`; `None` when the mesh is not flat or the
    /// transform gives no finite plane.
    fn of(local: &Aabb, model: &Mat4) -> Option<Self> {
        let extent = local.max - local.min;
        let axis = (0..3).find(|&k| extent[k] <= 0.0)?;
        let normal = model
            .inverse()
            .transpose()
            .transform_vector3(Vec3::AXES[axis])
            .normalize_or_zero();
        let point = model.transform_point3(local.min);
        let offset = normal.dot(point);
        (normal != Vec3::ZERO && normal.is_finite() && offset.is_finite())
            .then_some(Self { normal, offset })
    }

    /// Whether the plane may shadow anything in `receiver` under light
    /// from `rays`: only a point beyond the plane, on the side away from
    /// the light, can be behind it. A receiver that reaches beyond it by
    /// less than 10⁻⁵ of the scene's scale (the largest coordinate of the
    /// box or of the plane's offset, and the box's size; an object
    /// standing on a floor, up to rounding) counts as in front: the depth
    /// bias (a texel or more) hides so thin an overlap in any case. A
    /// light in the plane (within rounding), or a plane or box that is not
    /// finite, may shadow anything.
    fn may_shadow(&self, receiver: &Aabb, rays: RaysFrom) -> bool {
        let (light_side, light_rounding) = match rays {
            RaysFrom::Direction(direction) => (-self.normal.dot(direction), 1e-6),
            RaysFrom::Position(position) => (
                self.normal.dot(position) - self.offset,
                1e-5 * (self.offset.abs() + position.abs().max_element()),
            ),
        };
        if light_side.abs() <= light_rounding || light_side.is_nan() {
            return true;
        }
        let toward_light = light_side.signum();
        let extent = receiver.min.abs().max(receiver.max.abs()).max_element();
        let tolerance =
            1e-5 * (self.offset.abs() + extent + (receiver.max - receiver.min).length());
        let beyond = receiver
            .corners()
            .map(|c| -toward_light * (self.normal.dot(c) - self.offset))
            .into_iter()
            .fold(f32::NEG_INFINITY, f32::max);
        // NaN (a box or plane that is not finite) may shadow.
        beyond > tolerance || beyond.is_nan() || !tolerance.is_finite()
    }
}

/// The drawable entities of a frame and the part of them the camera sees.
#[derive(Debug, Clone, Default)]
pub struct ShadowScene {
    /// Every entity with a transform, a mesh and a material.
    pub objects: Vec<SceneObject>,
    /// The camera's view volume as a box (`None` with an infinite far
    /// plane): receivers are clipped to it before maps are fitted.
    pub view_box: Option<Aabb>,
}

/// The working lists of [`ShadowScene::fit`], kept from light to light
/// and frame to frame so that fitting allocates nothing once warm.
#[derive(Debug, Clone, Default)]
pub(crate) struct FitScratch {
    /// The visible receivers in a positional light's reach, with their
    /// visible boxes.
    receivers: Vec<(usize, Aabb)>,
    /// The visible receivers with their boxes in a directional light's
    /// space.
    light_boxes: Vec<(usize, Aabb, (Vec3, Vec3))>,
}

/// How a map projects the world: what phase 1 renders with and phase 2
/// looks up with.
// The cube variant is 400 bytes; one projection per map, copied rarely.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum MapProjection {
    /// Orthographic, for a directional light. Stored: `dot(p, direction)`.
    Ortho {
        view_projection: Mat4,
        direction: Vec3,
        right: Vec3,
        up: Vec3,
        /// World size of one texel.
        texel_world: f32,
    },
    /// Perspective, for a spot light. Stored: distance from `position`.
    Perspective {
        view_projection: Mat4,
        position: Vec3,
        tan_half_fov: f32,
        radial: RadialDepth,
    },
    /// Six 90° faces (+x, −x, +y, −y, +z, −z). Stored: distance from
    /// `position`.
    Cube {
        faces: [Mat4; 6],
        position: Vec3,
        radial: RadialDepth,
    },
}

/// How a perspective map's depth becomes the distance from the light
/// (docs/MODEL.md §8): at a texel centre with NDC `(x, y)` and stored depth `z`,
/// the point lies `D = k1 / (z + k2)` along the view axis and at
/// `D · √(1 + (x · sx)² + (y · sy)²)` from the light. Exact for the
/// projections `Mat4::perspective_rh` builds (`z = (r · z_v + r · n) / −z_v`
/// with `r`, `r · n` its third and fourth columns' z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RadialDepth {
    pub k1: f32,
    pub k2: f32,
    pub sx: f32,
    pub sy: f32,
}

impl RadialDepth {
    /// The conversion of the depths `projection` (view → clip) writes.
    pub fn of(projection: &Mat4) -> Self {
        Self {
            k1: projection.w_axis.z,
            k2: projection.z_axis.z,
            sx: 1.0 / projection.x_axis.x,
            sy: 1.0 / projection.y_axis.y,
        }
    }
}

/// The distance a map stores of a world point: along a direction, or
/// from a position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Measure {
    Along(Vec3),
    From(Vec3),
}

impl Measure {
    /// A lower bound of the distance of every point in `bounds`: the
    /// least over its corners along a direction (linear), the distance
    /// to the box from a position (0 inside it).
    pub fn box_lower_bound(&self, bounds: &Aabb) -> f32 {
        match *self {
            Measure::Along(direction) => bounds
                .corners()
                .iter()
                .map(|c| c.dot(direction))
                .fold(f32::INFINITY, f32::min),
            Measure::From(position) => {
                let outside = (bounds.min - position)
                    .max(position - bounds.max)
                    .max(Vec3::ZERO);
                outside.length()
            }
        }
    }

    /// A lower bound of the distance of every point of the triangle
    /// `[a, b, c]`: exact along a direction (the distance is linear);
    /// from a position, the larger of the distance to the triangle's
    /// plane and the nearest corner's distance less the longest edge
    /// (every point of a triangle lies within its longest edge of some
    /// corner). Never above the true least distance, up to rounding.
    #[inline(always)]
    pub fn lower_bound(&self, [a, b, c]: [Vec3; 3]) -> f32 {
        match *self {
            Measure::Along(direction) => {
                a.dot(direction).min(b.dot(direction)).min(c.dot(direction))
            }
            Measure::From(position) => {
                let nearest = a
                    .distance(position)
                    .min(b.distance(position))
                    .min(c.distance(position));
                let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
                let normal = (b - a).cross(c - a).normalize_or_zero();
                let plane = normal.dot(position - a).abs();
                (nearest - longest).max(plane).max(0.0)
            }
        }
    }
}

/// How one face's stored depth becomes the distance the map stores.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum DistanceFromDepth {
    /// Orthographic: `distance = b + a · z`, along the light's direction.
    Along { a: f32, b: f32 },
    /// Perspective: from the light, see [`RadialDepth`].
    Radial(RadialDepth),
}

impl MapProjection {
    /// Each face's view-projection and how its depth becomes the stored
    /// distance, in face order.
    pub fn face_views(&self) -> impl Iterator<Item = (Mat4, DistanceFromDepth)> + '_ {
        let (faces, conversion): (&[Mat4], DistanceFromDepth) = match self {
            MapProjection::Ortho {
                view_projection,
                direction,
                ..
            } => {
                // Depth is affine along the view axis: two points on it give
                // the line, in f64 so that a and b are the nearest f32.
                let inverse = view_projection.as_dmat4().inverse();
                let along = |z: f64| {
                    let p = inverse.project_point3(glam::DVec3::new(0.0, 0.0, z));
                    p.dot(direction.as_dvec3())
                };
                let (d0, d1) = (along(0.0), along(1.0));
                (
                    std::slice::from_ref(view_projection),
                    DistanceFromDepth::Along {
                        a: (d1 - d0) as f32,
                        b: d0 as f32,
                    },
                )
            }
            MapProjection::Perspective {
                view_projection,
                radial,
                ..
            } => (
                std::slice::from_ref(view_projection),
                DistanceFromDepth::Radial(*radial),
            ),
            MapProjection::Cube { faces, radial, .. } => {
                (faces.as_slice(), DistanceFromDepth::Radial(*radial))
            }
        };
        faces.iter().map(move |&face| (face, conversion))
    }

    /// What the map stores of a point, for bounds on a triangle's
    /// distances.
    pub fn measure(&self) -> Measure {
        match *self {
            MapProjection::Ortho { direction, .. } => Measure::Along(direction),
            MapProjection::Perspective { position, .. } | MapProjection::Cube { position, .. } => {
                Measure::From(position)
            }
        }
    }

    /// The distance of the near plane from the light (0 for a
    /// directional light, whose map holds every caster): `k1 / (1 + k2)`,
    /// the view depth where the reversed-Z depth is 1.
    pub fn near(&self) -> f32 {
        match *self {
            MapProjection::Ortho { .. } => 0.0,
            MapProjection::Perspective { radial, .. } | MapProjection::Cube { radial, .. } => {
                radial.k1 / (1.0 + radial.k2)
            }
        }
    }

    /// Number of faces (square images) the map has.
    pub fn faces(&self) -> usize {
        match self {
            MapProjection::Cube { .. } => 6,
            _ => 1,
        }
    }
}

/// [`SceneObject::outward`] of `mesh` placed by `model`: `None` unless the
/// mesh is solid and the transform's linear part is invertible.
fn outward_sign(mesh: &MeshData, model: &Mat4) -> Option<f32> {
    let det = glam::Mat3::from_mat4(*model).determinant();
    (mesh.solid() && det.is_finite() && det != 0.0).then_some(det.signum())
}

impl ShadowScene {
    /// Replaces the contents with the drawable entities of `world` as
    /// `camera` sees them on an image of `aspect` (width / height).
    pub fn gather(&mut self, world: &World, camera: &Camera, aspect: f32) {
        self.objects.clear();
        let view_projection = camera.view_projection(aspect);
        self.view_box = if camera.far().is_finite() {
            let inverse = view_projection.inverse();
            Aabb::around((0..8).map(|i| {
                let ndc = Vec4::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { 0.0 } else { 1.0 },
                    1.0,
                );
                let p = inverse * ndc;
                p.truncate() / p.w
            }))
            .filter(|b| b.min.is_finite() && b.max.is_finite())
        } else {
            None
        };
        let mut query =
            world.query::<(Entity, &Transform, &Mesh, &Material, Option<&ShadowFlags>)>();
        for (entity, transform, mesh, _, flags) in query.iter() {
            let Some(local) = mesh.bounds() else { continue };
            let model = transform.matrix();
            let Some(bounds) = Aabb::around(local.corners().map(|c| model.transform_point3(c)))
            else {
                continue;
            };
            if !(bounds.min.is_finite() && bounds.max.is_finite()) {
                continue;
            }
            let extent = local.max - local.min;
            let flat = extent.min_element() <= 0.0;
            self.objects.push(SceneObject {
                entity,
                transform: *transform,
                mesh: Arc::clone(&mesh.0),
                bounds,
                flat,
                convex: flat || mesh.convex(),
                outward: outward_sign(&mesh.0, &model),
                plane: FlatPlane::of(&local, &model),
                flags: flags.copied().unwrap_or_default(),
                visible: bounds.may_meet_clip_volume(view_projection),
            });
        }
    }

    /// The visible receivers' boxes, clipped to the view box, with their
    /// object indices.
    fn visible_receivers(&self) -> impl Iterator<Item = (usize, Aabb)> + '_ {
        self.objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.visible && o.flags.receives)
            .filter_map(|(i, o)| match &self.view_box {
                Some(view) => intersect(&o.bounds, view).map(|b| (i, b)),
                None => Some((i, o.bounds)),
            })
    }

    /// Whether caster `c` could shadow receiver `r` (its visible part
    /// `receiver`) under light from `rays`: itself only when it is not
    /// flat; another object always, unless `c` is flat and `receiver` lies
    /// entirely on the light's side of its plane (a floor under the
    /// objects standing on it shadows none of them, nor itself, so it is
    /// no caster: its map texels hold only what can occlude).
    fn may_shadow(&self, c: usize, r: usize, receiver: &Aabb, rays: RaysFrom) -> bool {
        let caster = &self.objects[c];
        if c == r {
            return !caster.flat;
        }
        caster
            .plane
            .is_none_or(|plane| plane.may_shadow(receiver, rays))
    }

    /// Fits the map of `light` of `size`² texels: the casters in its reach
    /// go into `casters` (object indices) and the projection is returned;
    /// `None` when no caster lies in its reach of a visible receiver.
    pub(crate) fn fit(
        &self,
        light: &ShadowLight,
        size: u32,
        casters: &mut Vec<usize>,
        scratch: &mut FitScratch,
    ) -> Option<MapProjection> {
        casters.clear();
        match light.shape {
            LightShape::Directional { direction } => {
                self.fit_directional(direction, size, casters, &mut scratch.light_boxes)
            }
            LightShape::Spot {
                position,
                direction,
                cutoff_deg,
            } => {
                let cone = Some((direction, cutoff_deg.to_radians()));
                if cutoff_deg <= MAX_PERSPECTIVE_CUTOFF_DEG {
                    let far =
                        self.positional_reach(position, cone, casters, &mut scratch.receivers)?;
                    let tan_half_fov = cutoff_deg.to_radians().tan() * (1.0 + 4.0 / size as f32);
                    let fov = 2.0 * tan_half_fov.atan();
                    let view = Mat4::look_at_rh(
                        position,
                        position + direction,
                        least_aligned_axis(direction),
                    );
                    let projection =
                        Mat4::perspective_rh(fov, 1.0, far, (far * NEAR_FRACTION).max(1e-6));
                    Some(MapProjection::Perspective {
                        view_projection: projection * view,
                        position,
                        tan_half_fov,
                        radial: RadialDepth::of(&projection),
                    })
                } else {
                    self.fit_cube(position, cone, casters, &mut scratch.receivers)
                }
            }
            LightShape::Point { position } => {
                self.fit_cube(position, None, casters, &mut scratch.receivers)
            }
        }
    }

    fn fit_cube(
        &self,
        position: Vec3,
        cone: Option<(Vec3, f32)>,
        casters: &mut Vec<usize>,
        receivers: &mut Vec<(usize, Aabb)>,
    ) -> Option<MapProjection> {
        let far = self.positional_reach(position, cone, casters, receivers)?;
        let projection = Mat4::perspective_rh(
            std::f32::consts::FRAC_PI_2,
            1.0,
            far,
            (far * NEAR_FRACTION).max(1e-6),
        );
        let faces = CUBE_FACES
            .map(|(axis, up)| projection * Mat4::look_at_rh(position, position + axis, up));
        Some(MapProjection::Cube {
            faces,
            position,
            radial: RadialDepth::of(&projection),
        })
    }

    /// For a light at `position` (within `cone`, axis and half-angle in
    /// radians, if a spot): fills `casters` and returns the far distance,
    /// the farthest visible receiver corner, or `None` when nothing is in
    /// reach.
    fn positional_reach(
        &self,
        position: Vec3,
        cone: Option<(Vec3, f32)>,
        casters: &mut Vec<usize>,
        receivers: &mut Vec<(usize, Aabb)>,
    ) -> Option<f32> {
        let in_cone = |b: &Aabb| match cone {
            Some((axis, half_angle)) => {
                sphere_in_cone(b.center(), b.radius(), position, axis, half_angle)
            }
            None => true,
        };
        receivers.clear();
        receivers.extend(self.visible_receivers().filter(|(_, b)| in_cone(b)));
        let far = receivers
            .iter()
            .flat_map(|(_, b)| b.corners())
            .map(|c| c.distance(position))
            .fold(0.0f32, f32::max);
        if !(far > 0.0 && far.is_finite()) {
            return None;
        }
        let far = stable_far(far * 1.01);
        for (c, object) in self.objects.iter().enumerate() {
            if !object.flags.casts || !in_cone(&object.bounds) {
                continue;
            }
            let nearest = object.bounds.min.max(position.min(object.bounds.max));
            if nearest.distance(position) >= far {
                continue;
            }
            if receivers
                .iter()
                .any(|(r, b)| self.may_shadow(c, *r, b, RaysFrom::Position(position)))
            {
                casters.push(c);
            }
        }
        (!casters.is_empty()).then_some(far)
    }

    fn fit_directional(
        &self,
        direction: Vec3,
        size: u32,
        casters: &mut Vec<usize>,
        receivers: &mut Vec<(usize, Aabb, (Vec3, Vec3))>,
    ) -> Option<MapProjection> {
        let view = Mat4::look_at_rh(Vec3::ZERO, direction, least_aligned_axis(direction));
        // Light space: x, y across the beam, depth = −z along it.
        let light_box = |b: &Aabb| {
            let mut min = Vec3::splat(f32::INFINITY);
            let mut max = Vec3::splat(f32::NEG_INFINITY);
            for c in b.corners() {
                let p = view.transform_point3(c);
                let p = Vec3::new(p.x, p.y, -p.z);
                min = min.min(p);
                max = max.max(p);
            }
            (min, max)
        };
        receivers.clear();
        receivers.extend(self.visible_receivers().map(|(i, b)| (i, b, light_box(&b))));
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let (mut near, mut far) = (f32::INFINITY, f32::NEG_INFINITY);
        for (c, object) in self.objects.iter().enumerate() {
            if !object.flags.casts {
                continue;
            }
            let (cmin, cmax) = light_box(&object.bounds);
            let mut reach: Option<(Vec2, Vec2)> = None;
            for &(r, receiver, (rmin, rmax)) in receivers.iter() {
                let overlap_lo = cmin.truncate().max(rmin.truncate());
                let overlap_hi = cmax.truncate().min(rmax.truncate());
                // A caster entirely beyond a receiver (farther from the
                // light) cannot shadow it.
                if overlap_lo.cmple(overlap_hi).all()
                    && cmin.z <= rmax.z
                    && self.may_shadow(c, r, &receiver, RaysFrom::Direction(direction))
                {
                    reach = Some(match reach {
                        None => (overlap_lo, overlap_hi),
                        Some((a, b)) => (a.min(overlap_lo), b.max(overlap_hi)),
                    });
                }
            }
            if let Some((a, b)) = reach {
                casters.push(c);
                lo = lo.min(a);
                hi = hi.max(b);
                near = near.min(cmin.z);
                far = far.max(cmax.z);
            }
        }
        if casters.is_empty()
            || !(lo.is_finite() && hi.is_finite() && near.is_finite() && far.is_finite())
        {
            return None;
        }
        let center = 0.5 * (lo + hi);
        let extent = (hi - lo).max_element().max(1e-6);
        // Two texels of margin on each side, so the fitted edge is no
        // filter's edge.
        let half = 0.5 * extent * (1.0 + 4.0 / size as f32);
        let depth_pad = 1e-3 * (far - near) + 1e-4 * (1.0 + near.abs().max(far.abs()));
        let projection = Mat4::orthographic_rh(
            center.x - half,
            center.x + half,
            center.y - half,
            center.y + half,
            far + depth_pad,
            near - depth_pad,
        );
        let inverse_view = view.inverse();
        Some(MapProjection::Ortho {
            view_projection: projection * view,
            direction,
            right: inverse_view.transform_vector3(Vec3::X),
            up: inverse_view.transform_vector3(Vec3::Y),
            texel_world: 2.0 * half / size as f32,
        })
    }
}

/// The cube faces: view axis and up vector.
const CUBE_FACES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Y),
    (Vec3::NEG_X, Vec3::Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::Z),
    (Vec3::Z, Vec3::Y),
    (Vec3::NEG_Z, Vec3::Y),
];

/// The cube face that sees direction `v` (its largest component; ties go
/// to x, then y).
#[inline(always)]
pub(crate) fn cube_face(v: Vec3) -> usize {
    let a = v.abs();
    if a.x >= a.y && a.x >= a.z {
        usize::from(v.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(v.y < 0.0)
    } else {
        4 + usize::from(v.z < 0.0)
    }
}

/// `far` rounded up to the next of 8 steps per octave (2^(k/8)): the far
/// plane of a positional light's map only bounds what it holds, so a
/// slightly farther plane changes no lookup, while a plane that follows
/// every small camera motion would make the map's key change every frame
/// and the map be re-rendered although no texel changes. With the steps,
/// an orbiting camera keeps the map cached until the farthest visible
/// receiver moves by about 9 %.
fn stable_far(far: f32) -> f32 {
    const STEPS_PER_OCTAVE: f32 = 8.0;
    let stepped = (far.log2() * STEPS_PER_OCTAVE).ceil() / STEPS_PER_OCTAVE;
    let rounded = stepped.exp2();
    // Never nearer than asked (rounding in log2/exp2), never non-finite.
    if rounded.is_finite() && rounded >= far {
        rounded
    } else if (rounded * 1.0001).is_finite() && rounded * 1.0001 >= far {
        rounded * 1.0001
    } else {
        far
    }
}

/// Whether a sphere meets the cone from `apex` around unit `axis` with
/// half-angle `half_angle` (radians).
fn sphere_in_cone(center: Vec3, radius: f32, apex: Vec3, axis: Vec3, half_angle: f32) -> bool {
    let v = center - apex;
    let dist = v.length();
    if dist <= radius {
        return true;
    }
    let angle = (v.dot(axis) / dist).clamp(-1.0, 1.0).acos();
    angle <= half_angle + (radius / dist).clamp(0.0, 1.0).asin()
}

fn intersect(a: &Aabb, b: &Aabb) -> Option<Aabb> {
    let min = a.min.max(b.min);
    let max = a.max.min(b.max);
    min.cmple(max).all().then_some(Aabb { min, max })
}

#[cfg(test)]
mod tests {
    #[test]
    fn stable_far_planes_round_up_in_eighth_octaves() {
        use super::stable_far;
        for far in [1e-3f32, 0.37, 1.0, 5.0, 9.99, 1234.5, 3e30] {
            let stepped = stable_far(far);
            assert!(
                stepped >= far && stepped <= far * 1.0906,
                "{far} → {stepped}"
            );
        }
        // Nearby distances share a plane: the map key does not change.
        assert_eq!(stable_far(10.0), stable_far(10.3));
        assert!(stable_far(1e38).is_finite());
    }

    use super::*;

    #[test]
    fn every_direction_has_exactly_one_cube_face_that_sees_it() {
        let dirs = [
            Vec3::X,
            Vec3::NEG_Y,
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(-0.3, 0.2, -0.9),
            Vec3::new(0.5, -0.5, 0.0),
        ];
        for d in dirs {
            let face = cube_face(d);
            let (axis, _) = CUBE_FACES[face];
            assert!(
                axis.dot(d) >= d.abs().max_element() - 1e-6,
                "{d}: face {face}"
            );
        }
    }

    #[test]
    fn up_vectors_are_never_parallel_to_the_view() {
        for d in [
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::X,
            Vec3::Z,
            Vec3::new(0.0, -1.0, 1e-7),
        ] {
            assert!(
                d.normalize().cross(least_aligned_axis(d)).length() > 0.5,
                "{d}"
            );
        }
    }

    /// A triangle's lower bound, and its box's, are at most the distance
    /// of every point of it, for triangles large and small, near and far
    /// from the light; the triangle's is exact along a direction.
    #[test]
    fn lower_bounds_hold_over_whole_triangles() {
        let light = Vec3::new(0.3, 2.0, -0.4);
        let triangles = [
            [
                Vec3::new(-5.0, 0.0, -5.0),
                Vec3::new(5.0, 0.0, -5.0),
                Vec3::new(0.0, 0.0, 6.0),
            ],
            [
                Vec3::new(0.2, 1.9, -0.3),
                Vec3::new(0.5, 1.7, -0.4),
                Vec3::new(0.4, 2.2, -0.1),
            ],
            [
                Vec3::new(9.0, -3.0, 2.0),
                Vec3::new(9.5, -3.0, 2.0),
                Vec3::new(9.0, -2.5, 2.5),
            ],
            [Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
        ];
        let direction = Vec3::new(0.6, -0.55, -0.4).normalize();
        for tri in triangles {
            let boxed = Aabb::around(tri).unwrap();
            let radial = Measure::From(light)
                .lower_bound(tri)
                .min(Measure::From(light).box_lower_bound(&boxed));
            let along = Measure::Along(direction).lower_bound(tri);
            assert!(Measure::Along(direction).box_lower_bound(&boxed) <= along + 1e-5);
            assert_eq!(
                along,
                tri.map(|p| p.dot(direction))
                    .into_iter()
                    .fold(f32::INFINITY, f32::min)
            );
            for i in 0..=20 {
                for j in 0..=20 - i {
                    let (u, v) = (i as f32 / 20.0, j as f32 / 20.0);
                    let p = tri[0] + u * (tri[1] - tri[0]) + v * (tri[2] - tri[0]);
                    assert!(
                        radial <= p.distance(light) + 1e-5,
                        "{tri:?}: {radial} at {p}"
                    );
                    assert!(along <= p.dot(direction) + 1e-5, "{tri:?}: {along} at {p}");
                }
            }
        }
    }
}
