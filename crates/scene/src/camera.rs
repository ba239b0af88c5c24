//! The camera: where the eye is, where it looks, and how it projects.

use glam::{Mat4, Vec3};

use crate::error::{FieldError, finite, finite3};

/// How the camera maps view space onto the image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// A pinhole camera with a vertical field of view.
    Perspective {
        /// Vertical field of view in degrees, in (0°, 180°).
        fov_y_deg: f32,
    },
    /// Parallel projection.
    Orthographic {
        /// World units visible vertically.
        height: f32,
    },
}

/// A look-at camera (docs/MODEL.md §1): from `eye` towards `target`, `up` roughly up.
///
/// Projections are reversed-Z (the near plane maps to depth 1, the far plane
/// to 0), which keeps `f32` depth precise far from the eye; `far` may be
/// infinite for perspective cameras.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye: Vec3,
    target: Vec3,
    up: Vec3,
    projection: Projection,
    near: f32,
    far: f32,
}

impl Camera {
    /// A validated camera. `up` may be parallel to the view direction (a
    /// camera looking straight down): [`Camera::view`] then picks another.
    pub fn new(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        projection: Projection,
        near: f32,
        far: f32,
    ) -> Result<Self, FieldError> {
        let eye = finite3("eye", eye)?;
        let target = finite3("target", target)?;
        if (target - eye).length_squared() <= f32::MIN_POSITIVE {
            return Err(FieldError::new("target", target, "must differ from eye"));
        }
        if finite3("up", up)?.length_squared() <= f32::MIN_POSITIVE {
            return Err(FieldError::new("up", up, "must not be zero"));
        }
        match projection {
            Projection::Perspective { fov_y_deg } => {
                let fov = finite("fov_y_deg", fov_y_deg)?;
                if !(fov > 0.0 && fov < 180.0) {
                    return Err(FieldError::new("fov_y_deg", fov, "must lie in (0°, 180°)"));
                }
            }
            Projection::Orthographic { height } => {
                if finite("height", height)? <= 0.0 {
                    return Err(FieldError::new("height", height, "must be positive"));
                }
            }
        }
        if finite("near", near)? <= 0.0 {
            return Err(FieldError::new("near", near, "must be positive"));
        }
        let far_ok =
            far > near && (far.is_finite() || matches!(projection, Projection::Perspective { .. }));
        if !far_ok {
            return Err(FieldError::new(
                "far",
                far,
                "must be greater than near (and finite for orthographic)",
            ));
        }
        Ok(Self {
            eye,
            target,
            up,
            projection,
            near,
            far,
        })
    }

    /// A perspective camera from `eye` towards `target` with +y up, a
    /// vertical field of view of `fov_y_deg` and its planes at `near` and
    /// `far` (which may be infinite): [`Camera::new`] for the usual case.
    /// Fails like [`Camera::new`].
    pub fn perspective(
        eye: Vec3,
        target: Vec3,
        fov_y_deg: f32,
        near: f32,
        far: f32,
    ) -> Result<Self, FieldError> {
        let projection = Projection::Perspective { fov_y_deg };
        Self::new(eye, target, Vec3::Y, projection, near, far)
    }

    /// An orthographic camera from `eye` towards `target` with +y up,
    /// `height` world units visible vertically, its planes at `near` and
    /// `far` (finite). Fails like [`Camera::new`].
    pub fn orthographic(
        eye: Vec3,
        target: Vec3,
        height: f32,
        near: f32,
        far: f32,
    ) -> Result<Self, FieldError> {
        let projection = Projection::Orthographic { height };
        Self::new(eye, target, Vec3::Y, projection, near, far)
    }

    /// This camera moved to `eye`, looking at `target` with +y up, its
    /// projection and planes kept (what camera controllers do each step).
    /// Fails like [`Camera::new`] (e.g. `eye == target`).
    pub fn looking(&self, eye: Vec3, target: Vec3) -> Result<Self, FieldError> {
        Self::new(eye, target, Vec3::Y, self.projection, self.near, self.far)
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The point looked at.
    pub fn target(&self) -> Vec3 {
        self.target
    }

    /// The requested up direction.
    pub fn up(&self) -> Vec3 {
        self.up
    }

    /// The projection.
    pub fn projection(&self) -> Projection {
        self.projection
    }

    /// Distance to the near plane.
    pub fn near(&self) -> f32 {
        self.near
    }

    /// Distance to the far plane (may be infinite).
    pub fn far(&self) -> f32 {
        self.far
    }

    /// The unit direction of view.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize()
    }

    /// The up direction actually used: `up`, unless it is (nearly) parallel
    /// to the view direction, in which case [`least_aligned_axis`] of the
    /// view direction.
    pub fn effective_up(&self) -> Vec3 {
        let forward = self.forward();
        let up = self.up.normalize();
        if forward.cross(up).length() > 1e-4 {
            return up;
        }
        least_aligned_axis(forward)
    }

    /// World → view matrix (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.effective_up())
    }

    /// View → clip matrix for an image of the given aspect ratio
    /// (width / height), reversed-Z.
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective { fov_y_deg } => {
                let fov = fov_y_deg.to_radians();
                if self.far.is_finite() {
                    // Near and far swapped: depth 1 at near, 0 at far.
                    Mat4::perspective_rh(fov, aspect, self.far, self.near)
                } else {
                    Mat4::perspective_infinite_reverse_rh(fov, aspect, self.near)
                }
            }
            Projection::Orthographic { height } => {
                let (half_h, half_w) = (0.5 * height, 0.5 * height * aspect);
                Mat4::orthographic_rh(-half_w, half_w, -half_h, half_h, self.far, self.near)
            }
        }
    }

    /// World → clip matrix.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection_matrix(aspect) * self.view()
    }
}

/// The world axis (+x, +y or +z) least aligned with `direction`: an up
/// vector for a view along `direction` that is never parallel to it, so a
/// view straight down (or along any axis) is no special case. Ties go to
/// x, then y.
pub fn least_aligned_axis(direction: Vec3) -> Vec3 {
    let a = direction.abs();
    if a.x <= a.y && a.x <= a.z {
        Vec3::X
    } else if a.y <= a.z {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERSPECTIVE: Projection = Projection::Perspective { fov_y_deg: 60.0 };

    #[test]
    fn perspective_and_orthographic_are_new_with_y_up() {
        let (eye, target) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, -1.0));
        assert_eq!(
            Camera::perspective(eye, target, 60.0, 0.1, f32::INFINITY),
            Camera::new(eye, target, Vec3::Y, PERSPECTIVE, 0.1, f32::INFINITY)
        );
        let orthographic = Projection::Orthographic { height: 4.0 };
        assert_eq!(
            Camera::orthographic(eye, target, 4.0, 0.5, 20.0),
            Camera::new(eye, target, Vec3::Y, orthographic, 0.5, 20.0)
        );
    }

    #[test]
    fn depth_is_reversed_one_at_near_zero_at_far() {
        let cameras = [
            Camera::perspective(Vec3::ZERO, Vec3::NEG_Z, 60.0, 0.1, 100.0).unwrap(),
            Camera::orthographic(Vec3::ZERO, Vec3::NEG_Z, 2.0, 0.1, 100.0).unwrap(),
        ];
        for camera in cameras {
            let m = camera.view_projection(1.5);
            let depth = |z: f32| {
                let c = m * Vec3::new(0.0, 0.0, z).extend(1.0);
                c.z / c.w
            };
            assert!((depth(-0.1) - 1.0).abs() < 1e-5);
            assert!(depth(-100.0).abs() < 1e-5);
            assert!(depth(-1.0) > depth(-2.0));
        }
    }

    #[test]
    fn looking_straight_down_the_up_vector_still_gives_a_valid_view() {
        for up in [Vec3::Y, Vec3::NEG_Y] {
            let eye = Vec3::new(0.0, 10.0, 0.0);
            let camera = Camera::new(eye, Vec3::ZERO, up, PERSPECTIVE, 0.1, 100.0).unwrap();
            assert_eq!(camera.effective_up(), Vec3::X);
            let view = camera.view();
            assert!(view.is_finite(), "{view}");
            let target_view = view.transform_point3(Vec3::ZERO);
            assert!(
                (target_view - Vec3::new(0.0, 0.0, -10.0)).length() < 1e-4,
                "{target_view}"
            );
        }
    }

    #[test]
    fn the_least_aligned_axis_is_never_parallel_to_the_direction() {
        let cases = [
            (Vec3::NEG_Y, Vec3::X),
            (Vec3::X, Vec3::Y),
            (Vec3::Z, Vec3::X),
            (Vec3::new(0.0, 1.0, 1.0), Vec3::X),
            (Vec3::new(3.0, -0.1, 2.0), Vec3::Y),
            (Vec3::new(1.0, 1.0, 0.2), Vec3::Z),
            (Vec3::ONE, Vec3::X),
        ];
        for (direction, axis) in cases {
            assert_eq!(least_aligned_axis(direction), axis, "{direction}");
            let sin = direction.normalize().cross(axis).length();
            // The least aligned axis is at least acos(1/√3) ≈ 54.7° away.
            assert!(sin >= (2.0f32 / 3.0).sqrt() - 1e-6, "{direction}: {sin}");
        }
    }

    #[test]
    fn invalid_cameras_name_the_field() {
        let p = PERSPECTIVE;
        let cases = [
            (
                Camera::new(Vec3::ONE, Vec3::ONE, Vec3::Y, p, 0.1, 10.0),
                "target",
            ),
            (
                Camera::new(Vec3::ZERO, Vec3::X, Vec3::ZERO, p, 0.1, 10.0),
                "up",
            ),
            (
                Camera::perspective(Vec3::ZERO, Vec3::X, 180.0, 0.1, 10.0),
                "fov_y_deg",
            ),
            (
                Camera::orthographic(Vec3::ZERO, Vec3::X, 0.0, 0.1, 10.0),
                "height",
            ),
            (
                Camera::orthographic(Vec3::ZERO, Vec3::X, 2.0, 0.1, f32::INFINITY),
                "far",
            ),
            (
                Camera::new(Vec3::ZERO, Vec3::X, Vec3::Y, p, 0.0, 10.0),
                "near",
            ),
            (
                Camera::new(Vec3::ZERO, Vec3::X, Vec3::Y, p, 1.0, 0.5),
                "far",
            ),
            (
                Camera::new(Vec3::NAN, Vec3::X, Vec3::Y, p, 0.1, 10.0),
                "eye",
            ),
        ];
        for (result, field) in cases {
            assert_eq!(result.unwrap_err().field, field);
        }
        assert!(Camera::perspective(Vec3::ZERO, Vec3::X, 60.0, 0.1, f32::INFINITY).is_ok());
    }
}
