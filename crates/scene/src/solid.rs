//! Whether a triangle mesh is the closed, outward surface of solids: what
//! lets a shadow map leave its back faces out (docs/MODEL.md §8.2).

use glam::{DVec3, Vec3};

/// Most triangles [`is_solid`] is asked about: the test sorts three edges
/// per triangle (24 bytes), about a quarter of a second at this size.
/// Larger meshes count as not solid.
pub(crate) const SOLID_TRIANGLES: usize = 1 << 21;

/// Whether `triangles` over `positions` (indices in range) bound solids
/// with their counter-clockwise fronts outward:
///
/// - **closed**: with vertices at equal positions welded into one, every
///   edge is used as often from `a` to `b` as from `b` to `a` (a triangle
///   with two corners at one position covers nothing and is passed over);
/// - **outward**: every connected part of it encloses a positive volume
///   (the divergence theorem's sum of signed tetrahedra), more than a
///   millionth of its box's volume, so that a flat double-sided sheet or
///   a part turned inside out does not count.
///
/// A ray from a point outside such a surface meets a front face first,
/// wherever it meets the surface at all, as long as the surface does not
/// pass through itself turned inside out (a winding number below zero
/// somewhere), which this test cannot see; docs/MODEL.md §8.2 states that
/// limit. Meshes of more than [`SOLID_TRIANGLES`] triangles, and meshes
/// without triangles, are not tested and not solid.
pub(crate) fn is_solid(positions: &[Vec3], triangles: &[[u32; 3]]) -> bool {
    if triangles.is_empty() || triangles.len() > SOLID_TRIANGLES {
        return false;
    }
    let welded = weld(positions);
    let corners = |tri: &[u32; 3]| tri.map(|i| welded[i as usize]);
    // Each use of an edge, as `(lo, hi)` in one word, in the list of the
    // direction it runs: closed where the two lists hold the same edges
    // as often, that is, are equal once sorted (8 bytes per use).
    let (mut up, mut down) = (Vec::new(), Vec::new());
    for tri in triangles {
        let [a, b, c] = corners(tri);
        if a == b || b == c || c == a {
            continue;
        }
        for (from, to) in [(a, b), (b, c), (c, a)] {
            let (lo, hi) = (from.min(to), from.max(to));
            let key = (u64::from(lo) << 32) | u64::from(hi);
            if from < to {
                up.push(key)
            } else {
                down.push(key)
            }
        }
    }
    if up.is_empty() || up.len() != down.len() {
        return false;
    }
    up.sort_unstable();
    down.sort_unstable();
    let balanced = up == down;
    balanced && parts_enclose_volume(positions, triangles, &welded)
}

/// One id per distinct position (bit for bit, −0 as +0), for each vertex.
fn weld(positions: &[Vec3]) -> Vec<u32> {
    let key = |p: Vec3| {
        // Adding +0 turns −0 into +0; positions are finite (validated).
        let p = p + Vec3::ZERO;
        [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
    };
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    order.sort_unstable_by_key(|&i| key(positions[i as usize]));
    let mut welded = vec![0u32; positions.len()];
    let mut id = 0u32;
    for (k, &i) in order.iter().enumerate() {
        if k > 0 && key(positions[order[k - 1] as usize]) != key(positions[i as usize]) {
            id += 1;
        }
        welded[i as usize] = id;
    }
    welded
}

/// Whether every connected part (triangles joined through shared welded
/// vertices) encloses a volume above a millionth of the mesh's box
/// volume: the sum of the signed tetrahedra from the box's centre to each
/// triangle, in f64.
fn parts_enclose_volume(positions: &[Vec3], triangles: &[[u32; 3]], welded: &[u32]) -> bool {
    let count = welded.iter().max().map_or(0, |&m| m as usize + 1);
    let mut parent: Vec<u32> = (0..count as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            // Path halving keeps the trees shallow.
            let grand = parent[parent[i as usize] as usize];
            parent[i as usize] = grand;
            i = grand;
        }
        i
    }
    for tri in triangles {
        let [a, b, c] = tri.map(|i| welded[i as usize]);
        for other in [b, c] {
            let (ra, ro) = (root(&mut parent, a), root(&mut parent, other));
            if ra != ro {
                parent[ra.max(ro) as usize] = ra.min(ro);
            }
        }
    }
    let (min, max) = positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p.as_dvec3()), hi.max(p.as_dvec3())),
    );
    let centre = (min + max) * 0.5;
    let extent = max - min;
    let least = 1e-6 * extent.x * extent.y * extent.z;
    let mut volume = vec![0.0f64; count];
    for tri in triangles {
        let [a, b, c] = tri.map(|i| positions[i as usize].as_dvec3() - centre);
        let part = root(&mut parent, welded[tri[0] as usize]);
        volume[part as usize] += a.dot(b.cross(c)) / 6.0;
    }
    (0..count as u32)
        .filter(|&i| root(&mut parent, i) == i)
        .all(|part| volume[part as usize] > least)
        && least > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube with its own vertices per face (as a mesh with face
    /// normals has them), counter-clockwise from outside.
    fn split_cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for axis in 0..3 {
            for side in [-1.0f32, 1.0] {
                let n =
                    Vec3::from_array(std::array::from_fn(|k| if k == axis { side } else { 0.0 }));
                let u = Vec3::from_array(std::array::from_fn(|k| {
                    if k == (axis + 1) % 3 { 1.0 } else { 0.0 }
                }));
                let v = n.cross(u);
                let base = positions.len() as u32;
                for (du, dv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    positions.push(n + u * du + v * dv);
                }
                triangles.push([base, base + 1, base + 2]);
                triangles.push([base, base + 2, base + 3]);
            }
        }
        (positions, triangles)
    }

    #[test]
    fn a_closed_outward_cube_is_solid_even_with_split_vertices() {
        let (positions, triangles) = split_cube();
        assert!(is_solid(&positions, &triangles));
    }

    #[test]
    fn a_cube_turned_inside_out_is_not_solid() {
        let (positions, triangles) = split_cube();
        let flipped: Vec<_> = triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
        assert!(!is_solid(&positions, &flipped));
    }

    #[test]
    fn a_cube_with_a_missing_face_is_not_solid() {
        let (positions, triangles) = split_cube();
        assert!(!is_solid(&positions, &triangles[..10]));
    }

    #[test]
    fn a_cube_with_one_face_turned_around_is_not_solid() {
        let (positions, mut triangles) = split_cube();
        for tri in &mut triangles[..2] {
            tri.swap(1, 2);
        }
        assert!(!is_solid(&positions, &triangles));
    }

    #[test]
    fn two_cubes_apart_are_solid_but_not_if_one_is_inside_out() {
        let (mut positions, mut triangles) = split_cube();
        let n = positions.len() as u32;
        positions.extend(
            positions
                .clone()
                .iter()
                .map(|p| *p + Vec3::new(5.0, 0.0, 0.0)),
        );
        let second: Vec<_> = triangles.iter().map(|t| t.map(|i| i + n)).collect();
        triangles.extend(&second);
        assert!(is_solid(&positions, &triangles));
        // The second cube inside out: still closed, but that part
        // encloses a negative volume (a hollow, were it inside the first).
        let half = triangles.len() / 2;
        for tri in &mut triangles[half..] {
            tri.swap(1, 2);
        }
        assert!(!is_solid(&positions, &triangles));
    }

    #[test]
    fn a_double_sided_sheet_is_closed_but_encloses_nothing() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [0, 2, 1], [0, 3, 2]];
        assert!(!is_solid(&positions, &triangles));
    }

    #[test]
    fn degenerate_triangles_at_a_pole_are_passed_over() {
        // A tetrahedron with an extra vertex at the apex's position and a
        // zero-area triangle using both.
        let mut positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let mut triangles = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        positions.push(Vec3::Z);
        triangles.push([3, 4, 1]);
        assert!(is_solid(&positions, &triangles));
        assert!(!is_solid(&positions, &[]));
    }
}
