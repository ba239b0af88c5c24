//! The camera the unit tests look through.

use glam::Vec3;
use umbra_scene::{Camera, Projection};

/// A 50° perspective camera at `eye` looking at the origin, +y up.
pub(crate) fn camera_at(eye: Vec3) -> Camera {
    Camera::new(
        eye,
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 50.0 },
        0.1,
        100.0,
    )
    .expect("a finite eye away from the origin makes a valid camera")
}
