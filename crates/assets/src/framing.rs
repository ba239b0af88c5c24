//! A camera that frames a scene's bounds, and the default light rig: what a
//! bare model (an `.obj`, or a glTF file without its own camera or lights)
//! and a scene file without `[camera]` or lights are given.
//!
//! Both are placed from the bounding sphere of the scene (centre `c`, radius
//! `r`, the half diagonal of the world-space bounding box):
//!
//! - **Camera**: perspective, vertical field of view
//!   [`FRAMING_FOV_Y_DEG`], looking at `c` from azimuth 35° (from +z towards
//!   +x) and elevation 25° — a three-quarter view from above and in front.
//!   The distance `d = 1.05 · r / sin(φ)`, where φ is half the smaller of the
//!   vertical and horizontal fields of view, fits the whole sphere into the
//!   image with a 5 % margin. `near = max((d − r) / 2, d / 10⁴)`, `far = d +
//!   2r`.
//! - **Light rig** ([`spawn_default_rig`]): an ambient light of 0.12 (grey);
//!   a warm *key* directional light of intensity (0.85, 0.82, 0.78) shining
//!   from azimuth −25°, elevation 55° (upper left of the camera) with shadows
//!   on; and a cool *fill* point light of intensity (0.27, 0.29, 0.32) at
//!   distance `3r` from `c` on the camera's right (azimuth 115°, elevation
//!   10°), with no fall-off and no shadows. They are named
//!   `default rig/ambient`, `default rig/key` and `default rig/fill`.

use glam::Vec3;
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

/// A perspective camera that shows all of `bounds` in an image of the given
/// aspect ratio (width / height), looking at the box's centre from a
/// three-quarter view above (see the module docs for the exact placement).
/// Empty, flat or non-finite boxes are framed as a unit sphere.
pub fn framing_camera(bounds: &Aabb, aspect: f32) -> Camera {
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

    #[test]
    fn the_framing_camera_centres_the_bounds_and_keeps_every_corner_in_view() {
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
            let centre = ndc(&camera, aspect, bounds.center());
            assert!(centre.x.abs() < 1e-4 && centre.y.abs() < 1e-4, "{centre}");
            for corner in bounds.corners() {
                let p = ndc(&camera, aspect, corner);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{corner} → {p}");
                assert!((0.0..=1.0).contains(&p.z), "{corner} depth {}", p.z);
            }
            // From above and in front.
            let view = camera.eye() - camera.target();
            assert!(view.y > 0.0 && view.z > 0.0 && view.x > 0.0, "{view}");
        }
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
