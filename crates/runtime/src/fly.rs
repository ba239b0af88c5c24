//! The fly camera controller: WASD to move, mouse to look.

use glam::{Vec2, Vec3};
use umbra_scene::Camera;

use crate::input::{Input, KeyCode, MouseButton};

/// A free-flying camera: W/S forward and back, A/D sideways, E/Q (or
/// Space/Shift) up and down, right-button drag to look around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlyController {
    /// The eye position.
    pub position: Vec3,
    /// Heading about +y, radians; 0 looks towards −z.
    pub yaw_rad: f32,
    /// Angle above the horizon, radians.
    pub pitch_rad: f32,
    /// World units per second.
    pub speed: f32,
    /// Radians per pixel of mouse motion.
    pub radians_per_pixel: f32,
}

const MAX_PITCH_RAD: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl FlyController {
    /// A controller at `camera`'s eye, looking where it looks.
    pub fn from_camera(camera: &Camera) -> Self {
        let forward = camera.forward();
        Self {
            position: camera.eye(),
            yaw_rad: (-forward.x).atan2(-forward.z),
            pitch_rad: forward
                .y
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD),
            speed: 3.0,
            radians_per_pixel: 0.004,
        }
    }

    /// The unit view direction.
    pub fn forward(&self) -> Vec3 {
        let (sin_yaw, cos_yaw) = self.yaw_rad.sin_cos();
        let (sin_pitch, cos_pitch) = self.pitch_rad.sin_cos();
        Vec3::new(-cos_pitch * sin_yaw, sin_pitch, -cos_pitch * cos_yaw)
    }

    /// Applies this frame's input over `dt_seconds`.
    pub fn update(&mut self, input: &Input, dt_seconds: f32) {
        let delta = input.drag_delta(MouseButton::Right);
        if delta != Vec2::ZERO {
            self.yaw_rad -= delta.x * self.radians_per_pixel;
            self.pitch_rad = (self.pitch_rad - delta.y * self.radians_per_pixel)
                .clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
        }
        let forward = self.forward();
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let up_down = input.axis(KeyCode::KeyQ, KeyCode::KeyE)
            + input.axis(KeyCode::ShiftLeft, KeyCode::Space);
        let motion = forward * input.axis(KeyCode::KeyS, KeyCode::KeyW)
            + right * input.axis(KeyCode::KeyA, KeyCode::KeyD)
            + Vec3::Y * up_down.clamp(-1.0, 1.0);
        if dt_seconds.is_finite() && dt_seconds > 0.0 {
            self.position += motion.normalize_or_zero() * self.speed * dt_seconds;
        }
    }

    /// `camera` moved to this controller's eye and direction.
    pub fn apply(&self, camera: &Camera) -> Camera {
        let distance = (camera.target() - camera.eye()).length().max(1.0);
        camera
            .looking(self.position, self.position + self.forward() * distance)
            .unwrap_or(*camera)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::Projection;

    fn camera() -> Camera {
        Camera::new(
            Vec3::new(0.0, 1.0, 5.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::Y,
            Projection::Perspective { fov_y_deg: 60.0 },
            0.1,
            100.0,
        )
        .unwrap()
    }

    #[test]
    fn starts_looking_where_the_camera_looks() {
        let fly = FlyController::from_camera(&camera());
        assert!((fly.forward() - Vec3::NEG_Z).length() < 1e-5);
        assert!((fly.apply(&camera()).forward() - Vec3::NEG_Z).length() < 1e-5);
    }

    #[test]
    fn keys_move_at_the_set_speed_in_view_space() {
        let cases = [
            (KeyCode::KeyW, Vec3::NEG_Z),
            (KeyCode::KeyS, Vec3::Z),
            (KeyCode::KeyD, Vec3::X),
            (KeyCode::KeyA, Vec3::NEG_X),
            (KeyCode::KeyE, Vec3::Y),
            (KeyCode::ShiftLeft, Vec3::NEG_Y),
        ];
        for (key, direction) in cases {
            let mut fly = FlyController::from_camera(&camera());
            let start = fly.position;
            let mut input = Input::default();
            input.key_down(key);
            fly.update(&input, 0.5);
            let moved = fly.position - start;
            assert!(
                (moved - direction * fly.speed * 0.5).length() < 1e-5,
                "{key:?}: {moved}"
            );
        }
    }

    #[test]
    fn diagonal_motion_is_not_faster() {
        let mut fly = FlyController::from_camera(&camera());
        let start = fly.position;
        let mut input = Input::default();
        input.key_down(KeyCode::KeyW);
        input.key_down(KeyCode::KeyD);
        fly.update(&input, 1.0);
        assert!(((fly.position - start).length() - fly.speed).abs() < 1e-5);
    }
}
