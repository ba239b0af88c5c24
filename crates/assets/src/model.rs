//! What a model file (OBJ or glTF) holds, independent of its format, and how
//! its parts are placed in a world.

use std::path::Path;

use glam::{DVec3, Mat3, Mat4, Vec3};
use umbra_scene::{
    Camera, DirectionalLight, Material, Mesh, MeshData, MeshError, PointLight, SpotLight, Transform,
};

use crate::error::AssetError;
use crate::options::UpAxis;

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
    /// Whether its surface has two sides (glTF `doubleSided`): drawn with
    /// [`DoubleSided`](umbra_scene::DoubleSided).
    pub double_sided: bool,
    /// Part space to model space (glTF node transforms; identity for OBJ).
    pub local: Mat4,
}

impl Part {
    /// The part turned so that `up` points along +Y (its local transform
    /// preceded by [`UpAxis::matrix`]).
    pub fn upright(&self, up: UpAxis) -> Part {
        Part {
            local: up.matrix() * self.local,
            ..self.clone()
        }
    }
}

/// `camera` turned so that `up` points along +Y (a quarter turn keeps
/// every check the camera passed).
pub(crate) fn upright_camera(camera: Camera, up: UpAxis) -> Camera {
    if up == UpAxis::Y {
        return camera;
    }
    let m = up.matrix();
    Camera::new(
        m.transform_point3(camera.eye()),
        m.transform_point3(camera.target()),
        m.transform_vector3(camera.up()),
        camera.projection(),
        camera.near(),
        camera.far(),
    )
    .unwrap_or(camera)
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
    /// The same light turned so that `up` points along +Y.
    pub fn upright(self, up: UpAxis) -> Self {
        let m = up.matrix();
        match self {
            Self::Directional(mut l) => {
                l.direction = m.transform_vector3(l.direction);
                Self::Directional(l)
            }
            Self::Point(mut l) => {
                l.position = m.transform_point3(l.position);
                Self::Point(l)
            }
            Self::Spot(mut l) => {
                l.position = m.transform_point3(l.position);
                l.direction = m.transform_vector3(l.direction);
                Self::Spot(l)
            }
        }
    }

    /// The same light with its intensity times `k` (finite, ≥ 0).
    pub fn scaled(self, k: f32) -> Self {
        match self {
            Self::Directional(mut l) => {
                l.intensity *= k;
                Self::Directional(l)
            }
            Self::Point(mut l) => {
                l.intensity *= k;
                Self::Point(l)
            }
            Self::Spot(mut l) => {
                l.intensity *= k;
                Self::Spot(l)
            }
        }
    }

    /// Spawns the light as an entity named `name`.
    pub fn spawn(self, world: &mut hecs::World, name: umbra_scene::Name) -> hecs::Entity {
        match self {
            Self::Directional(l) => world.spawn((name, l)),
            Self::Point(l) => world.spawn((name, l)),
            Self::Spot(l) => world.spawn((name, l)),
        }
    }
}

/// A part of a model file left out because it has nothing to draw.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Dropped {
    /// The part, as messages name it (`object "hull"`, `mesh 0 primitive 1`).
    pub part: String,
    /// Why it has nothing to draw.
    pub why: String,
}

/// Whether `triangle` of `positions` spans a nonzero area: distinct
/// corners whose edge vectors' cross product is not zero. Computed in f64,
/// where the product of two f32 differences neither overflows nor
/// underflows, so a triangle too small or too large for f32 arithmetic
/// still counts. A corner index past `positions` has no area.
pub(crate) fn has_area(positions: &[Vec3], triangle: [u32; 3]) -> bool {
    let corner = |i: u32| positions.get(i as usize).map(|p| p.as_dvec3());
    let (Some(a), Some(b), Some(c)) = (
        corner(triangle[0]),
        corner(triangle[1]),
        corner(triangle[2]),
    ) else {
        return false;
    };
    let cross: DVec3 = (b - a).cross(c - a);
    cross.is_finite() && cross != DVec3::ZERO
}

/// Why a part of `count` faces or triangles (`what`) was dropped when none
/// has area.
pub(crate) fn zero_area(count: usize, what: &str) -> String {
    match count {
        1 => format!("its one {what} has zero area"),
        n => format!("all {n} of its {what}s have zero area"),
    }
}

/// The heap bytes of `parts`' meshes, each shared mesh once.
pub(crate) fn unique_mesh_bytes(parts: &[Part]) -> u64 {
    let mut seen = std::collections::HashSet::new();
    parts
        .iter()
        .filter(|p| seen.insert(std::sync::Arc::as_ptr(&p.mesh.0)))
        .fold(0u64, |sum, p| sum.saturating_add(p.mesh.heap_bytes()))
}

/// Most dropped parts a message lists by name before it counts the rest.
const LISTED_DROPS: usize = 3;

/// The rule for what a model file must hold (SCENE_FORMAT.md, "Nothing to
/// draw"): every part with nothing to draw is dropped, with one warning
/// that names each and why; a file left with no part at all is refused,
/// with the same reasons (or `empty_why` when no part was even tried),
/// rather than drawn as an empty image.
pub(crate) fn require_something_to_draw(
    file: &Path,
    parts_left: usize,
    dropped: &[Dropped],
    empty_why: &str,
    warnings: &mut Vec<String>,
) -> Result<(), AssetError> {
    let list = || {
        let mut named: Vec<String> = dropped
            .iter()
            .take(LISTED_DROPS)
            .map(|d| format!("{} ({})", d.part, d.why))
            .collect();
        if dropped.len() > LISTED_DROPS {
            named.push(format!("and {} more", dropped.len() - LISTED_DROPS));
        }
        named.join("; ")
    };
    if parts_left == 0 {
        let message = if dropped.is_empty() {
            format!("nothing to draw: {empty_why}")
        } else {
            format!("nothing to draw: {}", list())
        };
        return Err(AssetError::Syntax {
            file: file.to_owned(),
            at: None,
            message,
        });
    }
    if !dropped.is_empty() {
        warnings.push(format!(
            "{}: dropped {} part(s) with nothing to draw: {}",
            file.display(),
            dropped.len(),
            list()
        ));
    }
    Ok(())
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
    use glam::Quat;

    #[test]
    fn area_is_decided_in_f64_and_repeated_or_missing_corners_have_none() {
        let tiny = 1e-30_f32;
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(tiny, 0.0, 0.0),
            Vec3::new(0.0, tiny, 0.0),
            Vec3::new(3e38, 0.0, 0.0),
            Vec3::new(0.0, 3e38, 0.0),
        ];
        assert!(has_area(&positions, [0, 1, 2]));
        // Collinear, repeated, out of range.
        assert!(!has_area(&positions, [0, 1, 3]));
        assert!(!has_area(&positions, [0, 1, 1]));
        assert!(!has_area(&positions, [0, 1, 8]));
        // In f32 these cross products underflow to 0 and overflow to ∞.
        assert_eq!(
            (positions[4] - positions[0]).cross(positions[5]),
            Vec3::ZERO
        );
        assert!(has_area(&positions, [0, 4, 5]));
        assert!(!(positions[6].cross(positions[7])).is_finite());
        assert!(has_area(&positions, [0, 6, 7]));
    }

    #[test]
    fn a_file_with_nothing_left_is_refused_with_the_reasons() {
        let file = Path::new("m.obj");
        let dropped: Vec<Dropped> = (0..5)
            .map(|i| Dropped {
                part: format!("object \"o{i}\""),
                why: "every face has zero area".into(),
            })
            .collect();
        let mut warnings = Vec::new();
        let error = require_something_to_draw(file, 0, &dropped, "none", &mut warnings)
            .unwrap_err()
            .to_string();
        assert_eq!(
            error,
            "m.obj: nothing to draw: object \"o0\" (every face has zero area); object \"o1\" \
             (every face has zero area); object \"o2\" (every face has zero area); and 2 more"
        );
        assert!(warnings.is_empty());
        require_something_to_draw(file, 1, &dropped[..1], "none", &mut warnings).unwrap();
        assert_eq!(
            warnings,
            [
                "m.obj: dropped 1 part(s) with nothing to draw: object \"o0\" (every face has zero area)"
            ]
        );
        let mut none = Vec::new();
        require_something_to_draw(file, 1, &[], "none", &mut none).unwrap();
        assert!(none.is_empty());
    }

    fn part(local: Mat4) -> Part {
        Part {
            name: "p".into(),
            mesh: Mesh::new(umbra_scene::shapes::cube(1.0).unwrap()),
            material: Material::default(),
            double_sided: false,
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
