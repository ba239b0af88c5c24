//! What a model file (OBJ or glTF) holds, independent of its format, and how
//! its parts are placed in a world.

use glam::{Mat3, Mat4};
use umbra_scene::{
    Camera, DirectionalLight, Material, Mesh, MeshData, MeshError, PointLight, SpotLight, Transform,
};

/// The contents of one model file.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    /// Its meshes, each with its material and placement.
    pub parts: Vec<Part>,
    /// Lights the file brings (glTF `KHR_lights_punctual`), in model space.
    pub lights: Vec<ModelLight>,
    /// The camera the file brings (glTF), in model space, with its name.
    pub camera: Option<(String, Camera)>,
    /// Everything that was mapped or skipped on the way, one line each,
    /// naming the file.
    pub warnings: Vec<String>,
}

/// One mesh of a model with its material.
#[derive(Debug, Clone)]
pub(crate) struct Part {
    /// The part's name inside the model (OBJ object or group, glTF node).
    pub name: String,
    /// Its triangles, in the part's own space.
    pub mesh: Mesh,
    /// Its material.
    pub material: Material,
    /// Part space to model space (glTF node transforms; identity for OBJ).
    pub local: Mat4,
}

/// A light a model file brings, named.
#[derive(Debug, Clone)]
pub(crate) struct ModelLight {
    /// The light's name (glTF node or light name).
    pub name: String,
    /// The light.
    pub light: LightComponent,
}

/// Any of the scene crate's light components.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LightComponent {
    /// A directional light.
    Directional(DirectionalLight),
    /// A point light.
    Point(PointLight),
    /// A spot light.
    Spot(SpotLight),
}

impl LightComponent {
    /// Spawns the light as an entity named `name`.
    pub fn spawn(self, world: &mut hecs::World, name: umbra_scene::Name) -> hecs::Entity {
        match self {
            Self::Directional(l) => world.spawn((name, l)),
            Self::Point(l) => world.spawn((name, l)),
            Self::Spot(l) => world.spawn((name, l)),
        }
    }
}

/// How far a recomposed TRS may differ from the matrix it came from,
/// relative to the matrix's largest entry, before the matrix is baked into
/// the mesh instead.
const TRS_TOLERANCE: f32 = 1e-5;

/// Places `part` under an entity transform `object`: the entity's transform
/// and the mesh to give it.
///
/// `object · part.local` is used as the entity's [`Transform`] when it is a
/// TRS (no shear), so the mesh stays shared. A product with shear — a
/// rotated part under a non-uniformly scaled object — cannot be a TRS; then
/// the part's own matrix is baked into a copy of its vertices, and the
/// entity keeps `object` exactly.
pub(crate) fn place(object: &Transform, part: &Part) -> Result<(Transform, Mesh), MeshError> {
    if part.local == Mat4::IDENTITY {
        return Ok((*object, part.mesh.clone()));
    }
    let matrix = object.matrix() * part.local;
    if let Some(transform) = as_trs(matrix) {
        return Ok((transform, part.mesh.clone()));
    }
    Ok((*object, Mesh::new(bake(&part.mesh, part.local)?)))
}

/// `matrix` as a [`Transform`], if it is one (finite, no shear, not
/// singular).
pub(crate) fn as_trs(matrix: Mat4) -> Option<Transform> {
    if !matrix.is_finite() || matrix.row(3) != glam::Vec4::W {
        return None;
    }
    let (scale, rotation, translation) = matrix.to_scale_rotation_translation();
    let transform = Transform {
        translation,
        rotation,
        scale,
    };
    let scale_of_entries = matrix
        .to_cols_array()
        .iter()
        .fold(1.0f32, |m, v| m.max(v.abs()));
    let error = (transform.matrix() - matrix)
        .to_cols_array()
        .iter()
        .fold(0.0f32, |m, v| m.max(v.abs()));
    (transform.is_finite()
        && scale.min_element().abs() > 0.0
        && error <= TRS_TOLERANCE * scale_of_entries)
        .then_some(transform)
}

/// A copy of `mesh` with `matrix` applied to its vertices: positions by the
/// matrix, normals by its inverse transpose. A mirroring matrix (negative
/// determinant) also reverses the triangles, so front faces stay
/// counter-clockwise.
pub(crate) fn bake(mesh: &MeshData, matrix: Mat4) -> Result<MeshData, MeshError> {
    let linear = Mat3::from_mat4(matrix);
    let det = linear.determinant();
    let normal_matrix = if det.is_finite() && det.abs() > f32::MIN_POSITIVE {
        linear.inverse().transpose()
    } else {
        // A flattening matrix: no normal survives; MeshData recomputes them.
        Mat3::ZERO
    };
    let positions = mesh
        .positions()
        .iter()
        .map(|&p| matrix.transform_point3(p))
        .collect();
    let normals = mesh
        .normals()
        .iter()
        .map(|&n| (normal_matrix * n).normalize_or_zero())
        .collect();
    let triangles = if det < 0.0 {
        mesh.triangles()
            .iter()
            .map(|&[a, b, c]| [a, c, b])
            .collect()
    } else {
        mesh.triangles().to_vec()
    };
    MeshData::new(
        positions,
        Some(normals),
        mesh.uvs().map(<[_]>::to_vec),
        triangles,
    )
}

/// Extends `Transform` with a finiteness check.
trait FiniteTransform {
    fn is_finite(&self) -> bool;
}

impl FiniteTransform for Transform {
    fn is_finite(&self) -> bool {
        self.translation.is_finite() && self.rotation.is_finite() && self.scale.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};

    fn part(local: Mat4) -> Part {
        Part {
            name: "p".into(),
            mesh: Mesh::new(umbra_scene::shapes::cube(1.0).unwrap()),
            material: Material::default(),
            local,
        }
    }

    #[test]
    fn trs_products_share_the_mesh_and_sheared_ones_bake_the_part() {
        let rotated = Mat4::from_rotation_z(0.5) * Mat4::from_translation(Vec3::X);
        let uniform = Transform::from_translation(Vec3::Y).with_scale(Vec3::splat(2.0));
        let squash = Transform::default().with_scale(Vec3::new(3.0, 1.0, 1.0));
        for (object, shares) in [(uniform, true), (squash, false)] {
            let p = part(rotated);
            let (transform, mesh) = place(&object, &p).unwrap();
            assert_eq!(std::sync::Arc::ptr_eq(&mesh.0, &p.mesh.0), shares);
            // Either way the world positions are object · local · p.
            let expected = (object.matrix() * rotated).transform_point3(p.mesh.positions()[0]);
            let got = transform.matrix().transform_point3(mesh.positions()[0]);
            assert!((expected - got).length() < 1e-5, "{expected} vs {got}");
        }
    }

    #[test]
    fn mirroring_bakes_reverse_the_winding() {
        let mesh = umbra_scene::shapes::plane(1.0, 1).unwrap();
        let mirrored = bake(&mesh, Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0))).unwrap();
        // The plane faced +Y; mirrored in y it faces −Y, counter-clockwise.
        for i in 0..mirrored.triangles().len() {
            assert!((mirrored.face_normal(i) - Vec3::NEG_Y).length() < 1e-6);
        }
        assert!(
            mirrored
                .normals()
                .iter()
                .all(|n| (*n - Vec3::NEG_Y).length() < 1e-6)
        );
    }

    #[test]
    fn only_affine_shear_free_matrices_are_trs() {
        let trs = Mat4::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 3.0),
            Quat::from_rotation_y(1.0),
            Vec3::ONE,
        );
        assert!(as_trs(trs).is_some());
        let shear = Mat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        assert!(as_trs(shear).is_none());
        assert!(as_trs(Mat4::from_scale(Vec3::ZERO)).is_none());
        assert!(as_trs(Mat4::NAN).is_none());
    }
}
