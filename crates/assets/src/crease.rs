//! Normals for a mesh that has none, as modelling tools compute them:
//! smooth across an edge whose faces meet at less than a crease angle,
//! split where they meet at more, so a CAD model keeps its edges and a
//! curved surface its shading.
//!
//! At each vertex, the faces around it are grouped in file order: a face
//! joins the first group whose first face's normal lies within the crease
//! angle of its own, or starts a new one (at most [`MAX_GROUPS`] per
//! vertex; past that it joins the group nearest its normal, so the work
//! stays linear in the corners whatever the file). Each group becomes one
//! vertex whose normal is the area-weighted sum of its faces' normals.
//! A cube's corner thus splits into three vertices; a cylinder of 32
//! sides keeps one per side corner and splits where the sides meet the
//! caps.

use glam::{Vec2, Vec3};

/// The default crease angle, in degrees: what Blender's "auto smooth" and
/// most modelling tools use.
pub(crate) const DEFAULT_CREASE_DEG: f32 = 60.0;

/// Most groups of faces around one vertex (see the module docs).
pub(crate) const MAX_GROUPS: usize = 16;

/// A mesh with a normal per vertex: the vertices of [`crease_normals`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Creased {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Option<Vec<Vec2>>,
    pub triangles: Vec<[u32; 3]>,
}

/// The mesh `positions` / `uvs` / `triangles` (indices in range) with
/// normals split at `crease_deg` (module docs): a vertex per group of
/// faces around each vertex, in order of first use. A face of zero area
/// joins the first group of each of its corners (it draws nothing, and
/// takes no part in any normal). A group whose normals cancel, and every
/// corner of a vertex whose faces all have zero area, takes +Y.
pub(crate) fn crease_normals(
    positions: &[Vec3],
    uvs: Option<&[Vec2]>,
    triangles: &[[u32; 3]],
    crease_deg: f32,
) -> Creased {
    let cos_crease = crease_deg.to_radians().cos();
    // Each face's area-weighted normal and its unit normal (0 when it has
    // no area).
    let face_normals: Vec<(Vec3, Vec3)> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let n = (b - a).cross(c - a);
            (n, n.normalize_or_zero())
        })
        .collect();
    // The corners around each vertex, in file order (counting sort).
    let mut start = vec![0u32; positions.len() + 1];
    for t in triangles {
        for &v in t {
            start[v as usize + 1] += 1;
        }
    }
    for i in 0..positions.len() {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut corners = vec![0u32; triangles.len() * 3];
    for (f, t) in triangles.iter().enumerate() {
        for (k, &v) in t.iter().enumerate() {
            corners[fill[v as usize] as usize] = (3 * f + k) as u32;
            fill[v as usize] += 1;
        }
    }

    let mut out = Creased {
        positions: Vec::with_capacity(positions.len()),
        normals: Vec::with_capacity(positions.len()),
        uvs: uvs.map(|_| Vec::with_capacity(positions.len())),
        triangles: triangles.to_vec(),
    };
    // Per vertex: its groups (first unit normal, summed normal, new index).
    let mut groups: Vec<(Vec3, Vec3, u32)> = Vec::with_capacity(MAX_GROUPS);
    let mut choice = Vec::new();
    for v in 0..positions.len() {
        let around = &corners[start[v] as usize..start[v + 1] as usize];
        if around.is_empty() {
            continue;
        }
        groups.clear();
        choice.clear();
        for &corner in around {
            let (n, unit) = face_normals[corner as usize / 3];
            let group = if unit == Vec3::ZERO {
                None
            } else if let Some(g) = groups.iter().position(|g| g.0.dot(unit) >= cos_crease) {
                Some(g)
            } else if groups.len() < MAX_GROUPS {
                groups.push((unit, Vec3::ZERO, 0));
                Some(groups.len() - 1)
            } else {
                // The nearest group (the first of equals).
                let mut best = 0;
                for (g, group) in groups.iter().enumerate() {
                    if group.0.dot(unit) > groups[best].0.dot(unit) {
                        best = g;
                    }
                }
                Some(best)
            };
            if let Some(g) = group {
                groups[g].1 += n;
            }
            choice.push(group);
        }
        if groups.is_empty() {
            // Every face around the vertex has zero area.
            groups.push((Vec3::ZERO, Vec3::ZERO, 0));
        }
        for group in groups.iter_mut() {
            group.2 = out.positions.len() as u32;
            out.positions.push(positions[v]);
            let normal = group.1.normalize_or_zero();
            out.normals.push(if normal == Vec3::ZERO {
                Vec3::Y
            } else {
                normal
            });
            if let (Some(out_uvs), Some(uvs)) = (out.uvs.as_mut(), uvs) {
                out_uvs.push(uvs[v]);
            }
        }
        for (&corner, group) in around.iter().zip(&choice) {
            let index = groups[group.unwrap_or(0)].2;
            out.triangles[corner as usize / 3][corner as usize % 3] = index;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube of 12 triangles over 8 shared corners, counter-clockwise
    /// seen from outside.
    fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let p: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
            .collect();
        let quads = [
            [0, 2, 3, 1], // −z
            [4, 5, 7, 6], // +z
            [0, 1, 5, 4], // −y
            [2, 6, 7, 3], // +y
            [0, 4, 6, 2], // −x
            [1, 3, 7, 5], // +x
        ];
        let triangles = quads
            .iter()
            .flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]])
            .collect();
        (p, triangles)
    }

    #[test]
    fn a_cube_keeps_its_edges() {
        let (positions, triangles) = cube();
        let creased = crease_normals(&positions, None, &triangles, DEFAULT_CREASE_DEG);
        // Each corner splits into its three faces' vertices.
        assert_eq!(creased.positions.len(), 24);
        for t in &creased.triangles {
            let [a, b, c] = t.map(|i| creased.positions[i as usize]);
            let face = (b - a).cross(c - a).normalize();
            for &i in t {
                assert!((creased.normals[i as usize] - face).length() < 1e-6);
            }
        }
        // Past 90°, the cube is smooth: one vertex per corner, its normal
        // along the corner's diagonal.
        let smooth = crease_normals(&positions, None, &triangles, 91.0);
        assert_eq!(smooth.positions.len(), 8);
        for (p, n) in smooth.positions.iter().zip(&smooth.normals) {
            let diagonal = (*p - Vec3::splat(0.5)).normalize();
            assert!(n.dot(diagonal) > 0.9, "{p} {n}");
        }
    }

    #[test]
    fn a_cylinder_is_smooth_round_and_split_at_its_caps() {
        let sides = 32;
        let mut positions = Vec::new();
        for i in 0..sides {
            let a = std::f32::consts::TAU * i as f32 / sides as f32;
            positions.push(Vec3::new(a.cos(), 0.0, -a.sin()));
            positions.push(Vec3::new(a.cos(), 1.0, -a.sin()));
        }
        let mut triangles = Vec::new();
        for i in 0..sides {
            let (b0, t0) = (2 * i, 2 * i + 1);
            let (b1, t1) = ((2 * i + 2) % (2 * sides), (2 * i + 3) % (2 * sides));
            triangles.push([b0, b1, t1]);
            triangles.push([b0, t1, t0]);
        }
        // The top cap, a fan.
        for i in 1..sides - 1 {
            triangles.push([1, 2 * i + 1, 2 * i + 3]);
        }
        let creased = crease_normals(&positions, None, &triangles, DEFAULT_CREASE_DEG);
        // Bottom ring: one vertex each (sides only); top ring: two (the
        // side's and the cap's).
        assert_eq!(creased.positions.len(), sides as usize * 3);
        for (p, n) in creased.positions.iter().zip(&creased.normals) {
            if p.y == 0.0 || n.y.abs() < 0.5 {
                // A side vertex: horizontal, pointing out.
                // (Within 2°: a corner takes both triangles of the quad
                // on one side and one of the other's.)
                let out = Vec3::new(p.x, 0.0, p.z).normalize();
                assert!(n.y.abs() < 1e-6 && n.dot(out) > 0.9994, "{p} {n}");
            } else {
                assert!((*n - Vec3::Y).length() < 1e-6, "{p} {n}");
            }
        }
    }

    #[test]
    fn degenerate_faces_and_many_directions_stay_bounded() {
        // A fan of 1000 faces around one vertex, each turned a little more,
        // and a face of zero area.
        let mut positions = vec![Vec3::ZERO];
        let mut triangles = Vec::new();
        for i in 0..1000 {
            let a = std::f32::consts::TAU * i as f32 / 1000.0;
            let b = std::f32::consts::TAU * (i + 1) as f32 / 1000.0;
            let tilt = (i as f32 * 0.37).sin();
            positions.push(Vec3::new(a.cos(), tilt, a.sin()));
            positions.push(Vec3::new(b.cos(), -tilt, b.sin()));
            triangles.push([0, (2 * i + 1) as u32, (2 * i + 2) as u32]);
        }
        triangles.push([1, 1, 2]);
        let creased = crease_normals(&positions, None, &triangles, DEFAULT_CREASE_DEG);
        let centre_copies = creased
            .positions
            .iter()
            .filter(|p| **p == Vec3::ZERO)
            .count();
        assert!((1..=MAX_GROUPS).contains(&centre_copies));
        assert!(
            creased
                .normals
                .iter()
                .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5)
        );
        assert_eq!(creased.triangles.len(), triangles.len());
    }

    #[test]
    fn uvs_follow_their_vertices() {
        let (positions, triangles) = cube();
        let uvs: Vec<Vec2> = positions
            .iter()
            .map(|p| Vec2::new(p.x, p.y + 2.0 * p.z))
            .collect();
        let creased = crease_normals(&positions, Some(&uvs), &triangles, DEFAULT_CREASE_DEG);
        let out = creased.uvs.unwrap();
        for (p, uv) in creased.positions.iter().zip(&out) {
            assert_eq!(*uv, Vec2::new(p.x, p.y + 2.0 * p.z));
        }
    }
}
