//! The orbit camera controller: drag to turn around a target, wheel to zoom.

use glam::{Vec2, Vec3};
use umbra_scene::Camera;

use crate::input::{Input, MouseButton};

/// Keeps the camera on a sphere around `target`.
///
/// Yaw turns about the world y axis; pitch is clamped short of the poles,
/// so the view never flips over its up vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitController {
    /// The point looked at.
    pub target: Vec3,
    /// Angle about +y, radians; 0 looks from +z towards −z.
    pub yaw_rad: f32,
    /// Angle above the horizon, radians.
    pub pitch_rad: f32,
    /// Distance from the target.
    pub distance: f32,
    /// Radians per pixel of mouse drag.
    pub radians_per_pixel: f32,
    /// Distance factor per wheel line (< 1 zooms in on positive lines).
    pub zoom_per_line: f32,
}

/// Pitch limit: just short of straight up or down.
const MAX_PITCH_RAD: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl OrbitController {
    /// A controller that starts where `camera` is.
    pub fn from_camera(camera: &Camera) -> Self {
        let offset = camera.eye() - camera.target();
        let distance = offset.length().max(1e-3);
        Self {
            target: camera.target(),
            yaw_rad: offset.x.atan2(offset.z),
            pitch_rad: (offset.y / distance)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD),
            distance,
            radians_per_pixel: 0.008,
            zoom_per_line: 0.9,
        }
    }

    /// Applies this frame's input: a left-button drag turns, the wheel zooms.
    pub fn update(&mut self, input: &Input) {
        let delta = input.drag_delta(MouseButton::Left);
        if delta != Vec2::ZERO {
            self.yaw_rad -= delta.x * self.radians_per_pixel;
            self.pitch_rad = (self.pitch_rad + delta.y * self.radians_per_pixel)
                .clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
        }
        if input.wheel() != 0.0 {
            let factor = self.zoom_per_line.powf(input.wheel());
            self.distance = (self.distance * factor).clamp(1e-3, 1e6);
        }
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (sin_yaw, cos_yaw) = self.yaw_rad.sin_cos();
        let (sin_pitch, cos_pitch) = self.pitch_rad.sin_cos();
        self.target + self.distance * Vec3::new(cos_pitch * sin_yaw, sin_pitch, cos_pitch * cos_yaw)
    }

    /// `camera` moved to this controller's eye and target (projection and
    /// planes kept). Falls back to `camera` itself if the result would be
    /// invalid.
    pub fn apply(&self, camera: &Camera) -> Camera {
        camera.looking(self.eye(), self.target).unwrap_or(*camera)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_camera::camera_at;

    #[test]
    fn starting_from_a_camera_reproduces_its_eye() {
        for eye in [
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::new(3.0, 2.0, -4.0),
            Vec3::new(-1.0, 6.0, 0.5),
        ] {
            let orbit = OrbitController::from_camera(&camera_at(eye));
            assert!(
                (orbit.eye() - eye).length() < 1e-4,
                "{eye} became {}",
                orbit.eye()
            );
        }
    }

    #[test]
    fn dragging_turns_at_constant_distance_and_the_wheel_zooms() {
        let mut orbit = OrbitController::from_camera(&camera_at(Vec3::new(0.0, 0.0, 5.0)));
        let mut input = Input::default();
        input.button_down(MouseButton::Left);
        input.mouse_moved(glam::Vec2::new(-100.0, 0.0));
        orbit.update(&input);
        assert!((orbit.eye().length() - 5.0).abs() < 1e-4);
        assert!(
            orbit.eye().x > 1.0,
            "dragging left swings the eye to +x: {}",
            orbit.eye()
        );
        input.end_frame();
        input.wheel_turned(2.0);
        orbit.update(&input);
        assert!((orbit.distance - 5.0 * 0.81).abs() < 1e-4);
    }

    #[test]
    fn pitch_stops_short_of_the_poles() {
        let mut orbit = OrbitController::from_camera(&camera_at(Vec3::new(0.0, 0.0, 5.0)));
        let mut input = Input::default();
        input.button_down(MouseButton::Left);
        input.mouse_moved(glam::Vec2::new(0.0, 1e6));
        orbit.update(&input);
        assert!(orbit.pitch_rad <= MAX_PITCH_RAD);
        let moved = orbit.apply(&camera_at(Vec3::new(0.0, 0.0, 5.0)));
        assert!(moved.view().is_finite());
        assert!(moved.eye().y > 4.9);
    }

    #[test]
    fn a_motionless_frame_changes_nothing() {
        let before = OrbitController::from_camera(&camera_at(Vec3::new(1.0, 2.0, 3.0)));
        let mut after = before;
        after.update(&Input::default());
        assert_eq!(before, after);
    }
}
