//! The vertex stage: a mesh placed in the world, with world-space
//! positions and normals for lighting and clip-space positions for the
//! rasterizer.

use glam::{Mat4, Vec3, Vec4};
use umbra_scene::{MeshData, Transform};

/// One mesh in world space, rebuilt for every draw in reused buffers.
///
/// Normals go to world space with [`Transform::normal_matrix`] (the inverse
/// transpose) and are renormalized. Two transforms need more:
/// - a mirroring transform (negative determinant) reverses the winding, so
///   the triangles are re-wound to keep front faces counter-clockwise;
/// - a flattening transform (a zero scale: no normal matrix) leaves no
///   vertex normals to transform; every triangle then gets its own three
///   vertices carrying the face normal of the transformed triangle.
#[derive(Debug, Default)]
pub(crate) struct WorldMesh {
    /// Vertex positions in world space.
    pub pos_world: Vec<Vec3>,
    /// Unit vertex normals in world space (zero where there is none).
    pub normal_world: Vec<Vec3>,
    /// Vertex positions in clip space.
    pub pos_clip: Vec<Vec4>,
    /// Unit face normal per triangle in world space (zero when degenerate);
    /// filled only when asked for.
    pub face_normal_world: Vec<Vec3>,
    /// The triangles when they are not the mesh's own.
    triangles: Vec<[u32; 3]>,
    layout: Layout,
}

/// Which triangle list the vertices go with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum Layout {
    /// The mesh's own triangles.
    #[default]
    Shared,
    /// The mesh's triangles with two corners swapped, in `triangles`.
    Rewound,
    /// Three vertices per triangle, listed in `triangles`.
    Unshared,
}

impl WorldMesh {
    /// Places `mesh` with `transform` and projects it with
    /// `view_projection`; with `face_normals`, also fills
    /// [`Self::face_normal_world`].
    pub fn load(
        &mut self,
        mesh: &MeshData,
        transform: &Transform,
        view_projection: Mat4,
        face_normals: bool,
    ) {
        let model = transform.matrix();
        self.pos_world.clear();
        self.normal_world.clear();
        self.triangles.clear();
        match transform.normal_matrix() {
            Some(normal_matrix) => {
                self.pos_world
                    .extend(mesh.positions().iter().map(|&p| model.transform_point3(p)));
                self.normal_world.extend(
                    mesh.normals()
                        .iter()
                        .map(|&n| (normal_matrix * n).normalize_or_zero()),
                );
                if normal_matrix.determinant() < 0.0 {
                    self.layout = Layout::Rewound;
                    self.triangles
                        .extend(mesh.triangles().iter().map(|&[a, b, c]| [a, c, b]));
                } else {
                    self.layout = Layout::Shared;
                }
            }
            None => {
                self.layout = Layout::Unshared;
                for (index, tri) in mesh.triangles().iter().enumerate() {
                    let corners = tri.map(|i| model.transform_point3(mesh.positions()[i as usize]));
                    let normal = face_normal(corners);
                    let first = (3 * index) as u32;
                    self.pos_world.extend(corners);
                    self.normal_world.extend([normal; 3]);
                    self.triangles.push([first, first + 1, first + 2]);
                }
            }
        }
        self.pos_clip.clear();
        self.pos_clip.extend(
            self.pos_world
                .iter()
                .map(|p| view_projection * p.extend(1.0)),
        );
        self.face_normal_world.clear();
        if face_normals {
            let pos_world = &self.pos_world;
            let triangles = match self.layout {
                Layout::Shared => mesh.triangles(),
                Layout::Rewound | Layout::Unshared => &self.triangles,
            };
            self.face_normal_world.extend(
                triangles
                    .iter()
                    .map(|tri| face_normal(tri.map(|i| pos_world[i as usize]))),
            );
        }
    }

    /// The triangles that go with the loaded vertices: `mesh`'s own, or
    /// re-wound or unshared ones.
    pub fn triangles<'a>(&'a self, mesh: &'a MeshData) -> &'a [[u32; 3]] {
        match self.layout {
            Layout::Shared => mesh.triangles(),
            Layout::Rewound | Layout::Unshared => &self.triangles,
        }
    }
}

/// The unit normal of a counter-clockwise triangle, zero when degenerate.
fn face_normal([a, b, c]: [Vec3; 3]) -> Vec3 {
    (b - a).cross(c - a).normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    fn triangle() -> MeshData {
        MeshData::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            None,
            None,
            vec![[0, 1, 2]],
        )
        .unwrap()
    }

    /// The vertex and face normals agree after every kind of transform, so
    /// the winding still marks the front.
    #[test]
    fn normals_and_winding_follow_the_transform() {
        let mesh = triangle();
        let cases: [(&str, Transform, Vec3); 5] = [
            ("identity", Transform::default(), Vec3::Z),
            (
                "rotation",
                Transform {
                    rotation: Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                    ..Transform::default()
                },
                Vec3::NEG_Y,
            ),
            (
                "stretch",
                Transform::default().with_scale(Vec3::new(5.0, 0.2, 3.0)),
                Vec3::Z,
            ),
            (
                "mirror",
                Transform::default().with_scale(Vec3::new(-1.0, 1.0, 1.0)),
                Vec3::Z,
            ),
            (
                "mirror in z",
                Transform::default().with_scale(Vec3::new(1.0, 1.0, -2.0)),
                Vec3::NEG_Z,
            ),
        ];
        let mut world = WorldMesh::default();
        for (what, transform, expected) in cases {
            world.load(&mesh, &transform, Mat4::IDENTITY, true);
            for n in &world.normal_world {
                assert!((*n - expected).length() < 1e-6, "{what}: vertex normal {n}");
            }
            let face = world.face_normal_world[0];
            assert!(
                (face - expected).length() < 1e-6,
                "{what}: face normal {face}"
            );
            assert_eq!(world.triangles(&mesh).len(), 1);
        }
    }

    #[test]
    fn a_flattening_transform_gives_face_normals_or_zero() {
        let mesh = MeshData::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 1.0, 1.0)],
            None,
            None,
            vec![[0, 1, 2]],
        )
        .unwrap();
        let cases: [(Vec3, Vec3); 3] = [
            // Flattened onto z = 0: the triangle survives, facing +z.
            (Vec3::new(1.0, 1.0, 0.0), Vec3::Z),
            // Flattened onto x = 0: a segment, no normal.
            (Vec3::new(0.0, 1.0, 1.0), Vec3::ZERO),
            (Vec3::ZERO, Vec3::ZERO),
        ];
        let mut world = WorldMesh::default();
        for (scale, expected) in cases {
            world.load(
                &mesh,
                &Transform::default().with_scale(scale),
                Mat4::IDENTITY,
                false,
            );
            assert_eq!(world.pos_world.len(), 3);
            assert_eq!(world.triangles(&mesh), &[[0, 1, 2]]);
            for n in &world.normal_world {
                assert!((*n - expected).length() < 1e-6, "scale {scale}: {n}");
            }
        }
    }
}
