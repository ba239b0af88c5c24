//! A camera that frames a scene's bounds, and the default light rig: what a
//! bare model (an `.obj`, or a glTF file without its own camera or lights)
//! and a scene file without `[camera]` or lights are given.
//!
//! - **Camera** ([`framing_camera_for_world`]): perspective, vertical field
//!   of view [`FRAMING_FOV_Y_DEG`], seen from azimuth 35° (from +z towards
//!   +x) and elevation 25° — a three-quarter view from above and in front —
//!   fitted to the scene's **projected extent**: with the view's right,
//!   up and forward axes `r`, `u`, `f` and each mesh vertex `q` taken from
//!   the bounds' centre `c`, the target is `c` shifted by the middle of the
//!   vertices' extent along `r` and `u` (`s_x`, `s_y`), and the distance is
//!   the least `d` at which every vertex lies within the image with a 5 %
//!   margin, `d = max(|q·r − s_x| · k_x, |q·u − s_y| · k_y) − q·f` over the
//!   vertices, `k = 1.05 / tan(half field of view)` (and at least far
//!   enough that every vertex is in front). A tall figure fills the
//!   image's height rather than a sphere around it. `near` is half the
//!   nearest vertex's depth, `far` 1.1 times the farthest's.
//!   [`framing_camera`] fits a box's eight corners the same way.
//! - The light rig is placed from the bounding sphere of the scene (centre
//!   `c`, radius `r`, the half diagonal of the world-space bounding box):
//! - **Light rig** ([`spawn_default_rig`]): an ambient light of 0.12 (grey);
//!   a warm *key* directional light of intensity (0.85, 0.82, 0.78) shining
//!   from azimuth −25°, elevation 55° (upper left of the camera) with shadows
//!   on; and a cool *fill* point light of intensity (0.27, 0.29, 0.32) at
//!   distance `3r` from `c` on the camera's right (azimuth 115°, elevation
//!   10°), with no fall-off and no shadows. They are named
//!   `default rig/ambient`, `default rig/key` and `default rig/fill`.

use glam::{Vec2, Vec3};
use hecs::World;
use umbra_scene::{
    Aabb, AmbientLight, Attenuation, Camera, DirectionalLight, LightShadows, Mesh, Name,
    PointLight, Projection, Transform,
};

/// The vertical field of view of a framing camera, in degrees.
pub const FRAMING_FOV_Y_DEG: f32 = 50.0;

/// Direction from the centre at azimuth `az_deg` (from +z towards +x) and
/// elevation `el_deg`.
fn direction(az_deg: f32, el_deg: f32) -> Vec3 {
    let (az, el) = (az_deg.to_radians(), el_deg.to_radians());
    Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos())
}

/// The bounding sphere used for framing: finite, with a positive radius.
fn sphere(bounds: &Aabb) -> (Vec3, f32) {
    let centre = bounds.center();
    let radius = bounds.radius();
    if centre.is_finite() && radius.is_finite() && radius > 1e-6 {
        (centre, radius)
    } else if centre.is_finite() {
        (centre, 1.0)
    } else {
        (Vec3::ZERO, 1.0)
    }
}

/// A perspective camera that shows every mesh vertex of `world` in an image
/// of the given aspect ratio (width / height), fitted to their projected
/// extent from a three-quarter view above (module docs); the fallback box's
/// framing when the world has no finite vertex.
pub fn framing_camera_for_world(world: &World, aspect: f32) -> Camera {
    let mut query = world.query::<(&Transform, &Mesh)>();
    let vertices: usize = query.iter().map(|(_, mesh)| mesh.positions().len()).sum();
    // The fit passes over its points a dozen times: past a million
    // vertices (a scene of many large meshes), each mesh's box corners
    // stand in for its vertices.
    let mut world_points = Vec::new();
    for (transform, mesh) in query.iter() {
        let matrix = transform.matrix();
        if vertices <= MAX_FRAMED_VERTICES {
            world_points.extend(mesh.positions().iter().map(|p| matrix.transform_point3(*p)));
        } else if let Some(bounds) = mesh.bounds() {
            world_points.extend(bounds.corners().map(|c| matrix.transform_point3(c)));
        }
    }
    drop(query);
    fit_extent(&world_points, aspect).unwrap_or_else(|| framing_camera(&FALLBACK_BOUNDS, aspect))
}

/// Most mesh vertices [`framing_camera_for_world`] fits one by one.
const MAX_FRAMED_VERTICES: usize = 1 << 20;

/// A perspective camera that shows all of `bounds` in an image of the given
/// aspect ratio (width / height), fitted to its corners' projected extent
/// from a three-quarter view above (module docs). Empty, flat or
/// non-finite boxes are framed as a unit sphere.
pub fn framing_camera(bounds: &Aabb, aspect: f32) -> Camera {
    if let Some(camera) = fit_extent(&bounds.corners(), aspect) {
        return camera;
    }
    sphere_framing(bounds, aspect)
}

/// The camera of the module docs for `points` (non-finite ones left out),
/// or `None` when they have no finite point, or no extent to fit.
fn fit_extent(points: &[Vec3], aspect: f32) -> Option<Camera> {
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for &p in points {
        if p.is_finite() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let extent = (hi - lo).max_element();
    if !(extent.is_finite() && extent > 1e-6) {
        return None;
    }
    let centre = 0.5 * (lo + hi);
    let back = direction(35.0, 25.0);
    let forward = -back;
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    // The extent across the view, and the nearest point's depth ahead of
    // the centre.
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
    );
    let mut z_lo = f32::INFINITY;
    for &p in points {
        if p.is_finite() {
            let q = p - centre;
            let (x, y) = (q.dot(right), q.dot(up));
            (x_lo, x_hi, y_lo, y_hi) = (x_lo.min(x), x_hi.max(x), y_lo.min(y), y_hi.max(y));
            z_lo = z_lo.min(q.dot(forward));
        }
    }
    let half_fov_y = 0.5 * FRAMING_FOV_Y_DEG.to_radians();
    let (tan_y, tan_x) = (half_fov_y.tan(), half_fov_y.tan() * aspect);
    let (k_x, k_y) = (1.05 / tan_x, 1.05 / tan_y);
    // The least distance at which every point lies within the margin (and
    // in front by at least 5 % of the extent) for a target shifted by
    // `shift` across the view; and there, per axis, the points whose
    // projections lie farthest either way, as (offset across the view,
    // depth).
    type Extreme = (f32, f32, f32); // (projection, offset, depth)
    let fit = |shift: Vec2| {
        let mut distance = 0.05 * extent - z_lo;
        for &p in points {
            if p.is_finite() {
                let q = p - centre;
                let across =
                    ((q.dot(right) - shift.x).abs() * k_x).max((q.dot(up) - shift.y).abs() * k_y);
                distance = distance.max(across - q.dot(forward));
            }
        }
        let (mut lo, mut hi): ([Extreme; 2], [Extreme; 2]) = (
            [(f32::INFINITY, 0.0, 1.0); 2],
            [(f32::NEG_INFINITY, 0.0, 1.0); 2],
        );
        let mut z_hi = f32::NEG_INFINITY;
        for &p in points {
            if p.is_finite() {
                let q = p - centre;
                let depth = q.dot(forward) + distance;
                let offsets = [q.dot(right), q.dot(up)];
                for axis in 0..2 {
                    let at = (offsets[axis] - shift[axis]) / depth;
                    if at < lo[axis].0 {
                        lo[axis] = (at, offsets[axis], depth);
                    }
                    if at > hi[axis].0 {
                        hi[axis] = (at, offsets[axis], depth);
                    }
                }
                z_hi = z_hi.max(q.dot(forward));
            }
        }
        (distance, lo, hi, z_hi)
    };
    // The middle of the extent across the view, then a few times: the
    // shift that puts the two outermost points of each axis at equal
    // angles either side, (o_hi / D_hi + o_lo / D_lo) / (1 / D_hi + 1 / D_lo)
    // for offsets o and depths D, which perspective needs (the near side
    // of a figure looks larger than the far side).
    let mut shift = Vec2::new(0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi));
    let mut fitted = fit(shift);
    for _ in 0..4 {
        let (_, lo, hi, _) = fitted;
        for axis in 0..2 {
            let ((_, o_lo, d_lo), (_, o_hi, d_hi)) = (lo[axis], hi[axis]);
            let balanced = (o_hi / d_hi + o_lo / d_lo) / (1.0 / d_hi + 1.0 / d_lo);
            if balanced.is_finite() {
                shift[axis] = balanced;
            }
        }
        fitted = fit(shift);
    }
    let (distance, _, _, z_hi) = fitted;
    let (shift_x, shift_y) = (shift.x, shift.y);
    if !distance.is_finite() {
        return None;
    }
    let target = centre + right * shift_x + up * shift_y;
    let eye = target + back * distance;
    let near = (0.5 * (distance + z_lo)).max(distance * 1e-4);
    let far = 1.1 * (distance + z_hi);
    let projection = Projection::Perspective {
        fov_y_deg: FRAMING_FOV_Y_DEG,
    };
    Camera::new(eye, target, Vec3::Y, projection, near, far).ok()
}

/// The framing of the bounding sphere of `bounds`: for boxes with no
/// extent to fit (a point, or nothing finite).
fn sphere_framing(bounds: &Aabb, aspect: f32) -> Camera {
    let (centre, radius) = sphere(bounds);
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let half_fov_y = 0.5 * FRAMING_FOV_Y_DEG.to_radians();
    let half_fov_x = (half_fov_y.tan() * aspect).atan();
    let half_fov = half_fov_y.min(half_fov_x);
    let distance = 1.05 * radius / half_fov.sin();
    let eye = centre + direction(35.0, 25.0) * distance;
    let near = (0.5 * (distance - radius)).max(distance * 1e-4);
    let far = distance + 2.0 * radius;
    let projection = Projection::Perspective {
        fov_y_deg: FRAMING_FOV_Y_DEG,
    };
    Camera::new(eye, centre, Vec3::Y, projection, near, far).unwrap_or_else(|_| {
        // Only reachable for boxes so large that the distance overflows.
        Camera::new(
            Vec3::new(0.0, 1.0, 4.0),
            Vec3::ZERO,
            Vec3::Y,
            projection,
            0.1,
            100.0,
        )
        .expect("a fixed, valid camera")
    })
}

/// Spawns the default light rig around `bounds` (see the module docs):
/// an ambient light, a key directional light with shadows and a fill point
/// light.
pub fn spawn_default_rig(world: &mut World, bounds: &Aabb) {
    let (centre, radius) = sphere(bounds);
    let ambient = AmbientLight::new(Vec3::splat(0.12)).expect("a valid constant");
    let mut key = DirectionalLight::new(-direction(-25.0, 55.0), Vec3::new(0.85, 0.82, 0.78))
        .expect("a valid constant");
    key.shadows = LightShadows::new(true, 0.0).expect("a valid constant");
    let fill_position = centre + direction(115.0, 10.0) * (3.0 * radius);
    let fill = PointLight::new(
        if fill_position.is_finite() {
            fill_position
        } else {
            Vec3::new(3.0, 1.0, 3.0)
        },
        Vec3::new(0.27, 0.29, 0.32),
        Attenuation::NONE,
    )
    .expect("a finite position and a valid constant");
    world.spawn((Name::new("default rig/ambient"), ambient));
    world.spawn((Name::new("default rig/key"), key));
    world.spawn((Name::new("default rig/fill"), fill));
}

/// The box a scene is framed around when no entity has mesh vertices to
/// bound (a bare model whose every part was skipped, say): the cube from −1
/// to 1, so the camera still looks at the origin from a sensible distance.
/// One definition, so a bare model and a scene file frame nothing alike.
pub(crate) const FALLBACK_BOUNDS: Aabb = Aabb {
    min: Vec3::splat(-1.0),
    max: Vec3::splat(1.0),
};

/// The world-space bounding box of every entity with a [`Transform`] and a
/// [`Mesh`]; `None` when there is none with vertices.
pub fn world_bounds(world: &World) -> Option<Aabb> {
    let mut query = world.query::<(&Transform, &Mesh)>();
    let corners = query.iter().flat_map(|(transform, mesh)| {
        let matrix = transform.matrix();
        mesh.bounds()
            .map(|b| b.corners().map(|c| matrix.transform_point3(c)))
            .into_iter()
            .flatten()
    });
    Aabb::around(corners.collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(min: Vec3, max: Vec3) -> Aabb {
        Aabb { min, max }
    }

    /// Where a world point lands in normalized device coordinates.
    fn ndc(camera: &Camera, aspect: f32, p: Vec3) -> Vec3 {
        camera.view_projection(aspect).project_point3(p)
    }

    /// The box's corners fill the image: every one within it, and the
    /// outermost at the 5 % margin along the tighter of width and height.
    #[test]
    fn the_framing_camera_fits_the_corners_projected_extent() {
        let cases = [
            (boxed(Vec3::ZERO, Vec3::ONE), 4.0 / 3.0),
            (
                boxed(Vec3::new(-10.0, 0.0, 5.0), Vec3::new(30.0, 2.0, 6.0)),
                1.0,
            ),
            (boxed(Vec3::splat(-0.01), Vec3::splat(0.01)), 0.5),
            (
                boxed(Vec3::new(-5.0, 0.0, -5.0), Vec3::new(5.0, 0.0, 5.0)),
                16.0 / 9.0,
            ),
            (boxed(Vec3::splat(2.0), Vec3::splat(2.0)), 1.0),
        ];
        for (bounds, aspect) in cases {
            let camera = framing_camera(&bounds, aspect);
            let mut outermost = 0.0f32;
            for corner in bounds.corners() {
                let p = ndc(&camera, aspect, corner);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{corner} → {p}");
                assert!((0.0..=1.0).contains(&p.z), "{corner} depth {}", p.z);
                outermost = outermost.max(p.x.abs()).max(p.y.abs());
            }
            // A point has no extent: it is framed as a unit sphere.
            if bounds.min != bounds.max {
                assert!(
                    (outermost - 1.0 / 1.05).abs() < 1e-3,
                    "{bounds:?}: {outermost}"
                );
            }
            // From above and in front.
            let view = camera.eye() - camera.target();
            assert!(view.y > 0.0 && view.z > 0.0 && view.x > 0.0, "{view}");
        }
    }

    /// A tall, thin figure fills the image's height (its bounding sphere
    /// would leave it a sliver in the middle), and a world's vertices are
    /// framed, not its boxes' corners.
    #[test]
    fn a_tall_figure_fills_the_height_of_the_image() {
        let figure = umbra_scene::shapes::cube(1.0).unwrap();
        let mut world = World::new();
        let transform = Transform {
            scale: Vec3::new(0.4, 1.8, 0.25),
            ..Transform::default()
        };
        world.spawn((transform, Mesh::new(figure)));
        let aspect = 16.0 / 9.0;
        let camera = framing_camera_for_world(&world, aspect);
        let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
        for (transform, mesh) in world.query::<(&Transform, &Mesh)>().iter() {
            for p in mesh.positions() {
                let q = ndc(&camera, aspect, transform.matrix().transform_point3(*p));
                lo = lo.min(q);
                hi = hi.max(q);
            }
        }
        assert!(lo.y >= -1.0 && hi.y <= 1.0 && lo.x >= -1.0 && hi.x <= 1.0);
        // The height, less the margin, is filled; centred both ways.
        assert!(hi.y - lo.y > 1.85, "{lo} {hi}");
        assert!(
            (hi.y + lo.y).abs() < 0.02 && (hi.x + lo.x).abs() < 0.02,
            "{lo} {hi}"
        );
    }

    #[test]
    fn the_rig_is_an_ambient_a_key_and_a_fill_light() {
        let mut world = World::new();
        spawn_default_rig(&mut world, &boxed(Vec3::ZERO, Vec3::ONE));
        assert_eq!(world.query::<&AmbientLight>().iter().count(), 1);
        let mut keys = world.query::<&DirectionalLight>();
        let key = keys.iter().next().unwrap();
        assert!(key.direction.y < 0.0, "the key light shines downwards");
        assert!(key.shadows.enabled);
        drop(keys);
        assert_eq!(world.query::<&PointLight>().iter().count(), 1);
        assert_eq!(world.query::<&Name>().iter().count(), 3);
    }
}
