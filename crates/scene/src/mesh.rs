//! Triangle meshes: shared, immutable vertex and index data.

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::solid::is_solid;

/// Why mesh data was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MeshError {
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} uses vertex {index}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange {
        /// Position of the triangle.
        triangle: usize,
        /// The offending index.
        index: u32,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// A position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite position")]
    NonFinitePosition {
        /// Index of the vertex.
        vertex: usize,
    },
    /// A per-vertex array has the wrong length.
    #[error("{what} has {found} entries, expected one per vertex ({expected})")]
    LengthMismatch {
        /// Which array (`normals`, `uvs`).
        what: &'static str,
        /// Number of vertices.
        expected: usize,
        /// Entries found.
        found: usize,
    },
    /// More vertices than 32-bit indices can address.
    #[error("{vertex_count} vertices exceed the limit of 2^32")]
    TooManyVertices {
        /// Number of vertices.
        vertex_count: usize,
    },
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box around `points`; `None` when there are none.
    pub fn around(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        points.into_iter().fold(None, |b: Option<Aabb>, p| {
            Some(match b {
                None => Aabb { min: p, max: p },
                Some(b) => Aabb {
                    min: b.min.min(p),
                    max: b.max.max(p),
                },
            })
        })
    }

    /// The centre.
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Half the diagonal: the radius of a sphere around the box.
    pub fn radius(&self) -> f32 {
        0.5 * (self.max - self.min).length()
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    /// Whether the box may meet the view volume of `view_projection`:
    /// false only when all eight corners lie outside one of the clip
    /// planes the raster core clips against (`−w ≤ x, y ≤ w`,
    /// `0 ≤ z ≤ w`). The planes are linear in homogeneous coordinates, so
    /// a box whose corners are all outside one lies outside it entirely,
    /// whatever the sign of w. The frame planner culls objects with it,
    /// the shadow maps their receivers.
    pub fn may_meet_clip_volume(&self, view_projection: Mat4) -> bool {
        let corners = self.corners().map(|c| view_projection * c.extend(1.0));
        let outside = |f: fn(Vec4) -> bool| corners.iter().all(|&c| f(c));
        !(outside(|c| c.x < -c.w)
            || outside(|c| c.x > c.w)
            || outside(|c| c.y < -c.w)
            || outside(|c| c.y > c.w)
            || outside(|c| c.z < 0.0)
            || outside(|c| c.z > c.w))
    }
}

/// How many vertices and triangles a mesh has, known before it is built:
/// what a memory budget is checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MeshSize {
    /// Vertices.
    pub vertices: u64,
    /// Triangles.
    pub triangles: u64,
}

impl MeshSize {
    /// Heap bytes of a [`MeshData`] of this size with texture coordinates
    /// (the larger case): a position, a normal and a uv per vertex, three
    /// `u32` indices per triangle.
    pub const fn mesh_bytes(self) -> u64 {
        let per_vertex = (size_of::<Vec3>() * 2 + size_of::<Vec2>()) as u64;
        let per_triangle = size_of::<[u32; 3]>() as u64;
        self.vertices
            .saturating_mul(per_vertex)
            .saturating_add(self.triangles.saturating_mul(per_triangle))
    }
}

/// Vertex and index data of a triangle mesh, validated: every index is in
/// range, every position finite, and every normal unit length or zero.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Option<Vec<Vec2>>,
    triangles: Vec<[u32; 3]>,
    bounds: Option<Aabb>,
    repaired_normals: usize,
    convex: bool,
    solid: bool,
}

/// Most vertex–triangle pairs [`MeshData::new`] tests for convexity: a
/// few milliseconds. Larger meshes count as not convex, unless their
/// maker knows (the built-in shapes).
const CONVEXITY_PAIRS: usize = 1 << 22;

impl MeshData {
    /// Validated mesh data. Without `normals`, smooth normals are computed
    /// (area-weighted face normals); given normals that are zero-length or
    /// not finite are replaced the same way and counted in
    /// [`MeshData::repaired_normals`]. A vertex whose faces all have zero
    /// area keeps a zero normal, and the shaders fall back to the face
    /// normal there.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Self, MeshError> {
        Self::made(positions, normals, uvs, triangles, None)
    }

    /// [`Self::new`], with [`Self::solid`] given by a maker that knows it
    /// (the built-in shapes) instead of tested, where `solid` is `Some`.
    pub(crate) fn made(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        triangles: Vec<[u32; 3]>,
        solid: Option<bool>,
    ) -> Result<Self, MeshError> {
        let vertex_count = positions.len();
        if u32::try_from(vertex_count).is_err() {
            return Err(MeshError::TooManyVertices { vertex_count });
        }
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition { vertex });
        }
        for (triangle, tri) in triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= vertex_count) {
                return Err(MeshError::IndexOutOfRange {
                    triangle,
                    index,
                    vertex_count,
                });
            }
        }
        for (what, len) in [
            ("normals", normals.as_ref().map(Vec::len)),
            ("uvs", uvs.as_ref().map(Vec::len)),
        ] {
            if let Some(found) = len.filter(|&n| n != vertex_count) {
                return Err(MeshError::LengthMismatch {
                    what,
                    expected: vertex_count,
                    found,
                });
            }
        }
        let uvs = uvs.map(|uvs| {
            uvs.into_iter()
                .map(|uv| if uv.is_finite() { uv } else { Vec2::ZERO })
                .collect()
        });
        let (normals, repaired_normals) = match normals {
            Some(given) => repair_normals(given, &positions, &triangles),
            None => (smooth_normals(&positions, &triangles), 0),
        };
        let bounds = Aabb::around(positions.iter().copied());
        let convex = triangles.len().saturating_mul(positions.len()) <= CONVEXITY_PAIRS
            && is_convex(&positions, &triangles, bounds);
        let solid = solid.unwrap_or_else(|| is_solid(&positions, &triangles));
        Ok(Self {
            positions,
            normals,
            uvs,
            triangles,
            bounds,
            repaired_normals,
            convex,
            solid,
        })
    }

    /// This mesh, known by its maker to be convex ([`Self::convex`]) even
    /// where it is too large to be tested.
    pub(crate) fn known_convex(self) -> Self {
        Self {
            convex: true,
            ..self
        }
    }

    /// Whether the mesh is the surface of a convex solid with its front
    /// faces outward, or flat: every vertex lies on or behind the plane of
    /// every triangle, within 10⁻⁵ of the mesh's size. Where its front
    /// faces a light, such a surface cannot shadow itself (docs/MODEL.md
    /// §8.8). Tested for meshes of up to 2²² vertex–triangle pairs;
    /// larger ones are not convex unless made so (the built-in sphere,
    /// cube and plane are).
    pub fn convex(&self) -> bool {
        self.convex
    }

    /// Whether the mesh is the closed surface of solids with its front
    /// faces outward (every edge, once equal positions are welded, used
    /// as often in each direction, and every connected part enclosing a
    /// positive volume). Seen from a point outside its box, the nearest
    /// point of such a surface along any ray lies on a front face, so a
    /// shadow map can leave its back faces out (docs/MODEL.md §8.2).
    /// Tested for meshes of up to 2²¹ triangles (larger ones are not
    /// solid); the built-in sphere, cube and torus are solid by
    /// construction.
    pub fn solid(&self) -> bool {
        self.solid
    }

    /// Its vertex and triangle counts.
    pub fn size(&self) -> MeshSize {
        MeshSize {
            vertices: self.positions.len() as u64,
            triangles: self.triangles.len() as u64,
        }
    }

    /// The heap bytes it holds (as [`MeshSize::mesh_bytes`] counts them:
    /// capacities beyond the lengths are not counted).
    pub fn heap_bytes(&self) -> u64 {
        let mut bytes = self.size().mesh_bytes();
        if self.uvs.is_none() {
            bytes -= (self.positions.len() * size_of::<Vec2>()) as u64;
        }
        bytes
    }

    /// Vertex positions, in the mesh's local space.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Unit vertex normals (zero where none could be found).
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Texture coordinates, if the mesh has them.
    pub fn uvs(&self) -> Option<&[Vec2]> {
        self.uvs.as_deref()
    }

    /// Triangles as vertex index triples, counter-clockwise from the front.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The bounding box of the positions; `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    /// How many given normals were zero-length or non-finite and replaced.
    pub fn repaired_normals(&self) -> usize {
        self.repaired_normals
    }

    /// The unit normal of triangle `index` (counter-clockwise front), or
    /// zero for a degenerate triangle.
    pub fn face_normal(&self, index: usize) -> Vec3 {
        let [a, b, c] = self.triangles[index].map(|i| self.positions[i as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    }
}

/// Whether every vertex lies on or behind every triangle's plane (its
/// back side: the side away from its counter-clockwise normal), within
/// 10⁻⁵ of the size of `bounds`. Degenerate triangles have no plane and
/// are passed over; a mesh without triangles is not convex.
fn is_convex(positions: &[Vec3], triangles: &[[u32; 3]], bounds: Option<Aabb>) -> bool {
    let Some(bounds) = bounds else { return false };
    let tolerance = 1e-5 * (bounds.max - bounds.min).length();
    !triangles.is_empty()
        && triangles.iter().all(|tri| {
            let [a, b, c] = tri.map(|i| positions[i as usize]);
            let normal = (b - a).cross(c - a).normalize_or_zero();
            normal == Vec3::ZERO || positions.iter().all(|&p| normal.dot(p - a) <= tolerance)
        })
}

/// Area-weighted sums of the face normals around each vertex, normalized.
fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for tri in triangles {
        let [a, b, c] = tri.map(|i| positions[i as usize]);
        // The cross product's length is twice the area: area weighting.
        let n = (b - a).cross(c - a);
        if n.is_finite() {
            for &i in tri {
                sums[i as usize] += n;
            }
        }
    }
    sums.into_iter().map(Vec3::normalize_or_zero).collect()
}

fn repair_normals(
    mut given: Vec<Vec3>,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> (Vec<Vec3>, usize) {
    let bad = |n: &Vec3| !n.is_finite() || n.length_squared() < 1e-12;
    let repaired = given.iter().filter(|n| bad(n)).count();
    let smooth = if repaired > 0 {
        smooth_normals(positions, triangles)
    } else {
        Vec::new()
    };
    for (i, n) in given.iter_mut().enumerate() {
        *n = if bad(n) { smooth[i] } else { n.normalize() };
    }
    (given, repaired)
}

/// The mesh component: shared mesh data, cheap to clone.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh(pub Arc<MeshData>);

impl Mesh {
    /// Wraps mesh data for sharing.
    pub fn new(data: MeshData) -> Self {
        Self(Arc::new(data))
    }
}

impl std::ops::Deref for Mesh {
    type Target = MeshData;
    fn deref(&self) -> &MeshData {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        (
            vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            vec![[0, 1, 2], [0, 2, 3]],
        )
    }

    #[test]
    fn bad_mesh_data_is_refused_with_the_index_at_fault() {
        let (p, t) = quad();
        let mut nan = p.clone();
        nan[2].y = f32::NAN;
        let cases = [
            (
                MeshData::new(p.clone(), None, None, vec![[0, 1, 4]]),
                MeshError::IndexOutOfRange {
                    triangle: 0,
                    index: 4,
                    vertex_count: 4,
                },
            ),
            (
                MeshData::new(nan, None, None, t.clone()),
                MeshError::NonFinitePosition { vertex: 2 },
            ),
            (
                MeshData::new(p.clone(), Some(vec![Vec3::Z; 3]), None, t.clone()),
                MeshError::LengthMismatch {
                    what: "normals",
                    expected: 4,
                    found: 3,
                },
            ),
            (
                MeshData::new(p, None, Some(vec![Vec2::ZERO; 5]), t),
                MeshError::LengthMismatch {
                    what: "uvs",
                    expected: 4,
                    found: 5,
                },
            ),
        ];
        for (result, expected) in cases {
            assert_eq!(result.unwrap_err(), expected);
        }
    }

    #[test]
    fn zero_and_nan_normals_fall_back_to_the_face_normal() {
        let (p, t) = quad();
        let given = vec![
            Vec3::ZERO,
            Vec3::splat(f32::NAN),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::Z,
        ];
        let mesh = MeshData::new(p, Some(given), None, t).unwrap();
        assert_eq!(mesh.repaired_normals(), 2);
        for n in mesh.normals() {
            assert!((*n - Vec3::Z).length() < 1e-6, "{n}");
        }
    }

    #[test]
    fn computed_normals_face_the_counter_clockwise_side() {
        let (p, t) = quad();
        let mesh = MeshData::new(p, None, None, t).unwrap();
        assert!(
            mesh.normals()
                .iter()
                .all(|n| (*n - Vec3::Z).length() < 1e-6)
        );
        assert_eq!(mesh.face_normal(0), Vec3::Z);
    }
}
