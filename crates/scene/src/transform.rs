//! Placement of an entity in the world.

use glam::{EulerRot, Mat3, Mat4, Quat, Vec3};

/// Translation, rotation and scale of an entity: `world = T · R · S · local`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Where the local origin lies in the world.
    pub translation: Vec3,
    /// Orientation of the local axes.
    pub rotation: Quat,
    /// Scale along the local axes (applied first).
    pub scale: Vec3,
}

impl Default for Transform {
    /// The identity.
    fn default() -> Self {
        Self {
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
        }
    }
}

impl Transform {
    /// A pure translation.
    pub fn from_translation(translation: Vec3) -> Self {
        Self {
            translation,
            ..Self::default()
        }
    }

    /// This transform with its rotation set from XYZ Euler angles in degrees
    /// (rotate about x first, then y, then z — the scene format's
    /// `rotation_deg`).
    pub fn with_rotation_deg(self, xyz_deg: Vec3) -> Self {
        let r = xyz_deg * (std::f32::consts::PI / 180.0);
        Self {
            rotation: Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x),
            ..self
        }
    }

    /// This transform with its scale set.
    pub fn with_scale(self, scale: Vec3) -> Self {
        Self { scale, ..self }
    }

    /// The local-to-world matrix.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// The matrix that takes local normals to world normals: the inverse
    /// transpose of the linear part. `None` when the scale has a zero (or
    /// non-finite) component, i.e. the transform flattens the mesh.
    pub fn normal_matrix(&self) -> Option<Mat3> {
        let linear = Mat3::from_mat4(self.matrix());
        let det = linear.determinant();
        (det.is_finite() && det.abs() > f32::MIN_POSITIVE).then(|| linear.inverse().transpose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_degrees_rotate_x_then_y_then_z() {
        let t = Transform::default().with_rotation_deg(Vec3::new(90.0, 90.0, 0.0));
        // x first takes +y to +z, then y takes +z to +x.
        let p = t.matrix().transform_point3(Vec3::Y);
        assert!((p - Vec3::X).length() < 1e-6, "{p}");
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::default().with_scale(Vec3::new(4.0, 1.0, 1.0));
        // A surface along the diagonal x = y in local space.
        let tangent = t.matrix().transform_vector3(Vec3::new(1.0, -1.0, 0.0));
        let normal = t.normal_matrix().unwrap() * Vec3::new(1.0, 1.0, 0.0);
        assert!(tangent.dot(normal).abs() < 1e-5);
        assert!(
            Transform::default()
                .with_scale(Vec3::new(1.0, 0.0, 1.0))
                .normal_matrix()
                .is_none()
        );
    }
}
