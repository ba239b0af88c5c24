//! Built-in shapes: procedurally generated meshes with exact normals.
//!
//! All are centred on the origin, front faces outward (counter-clockwise
//! seen from outside), with texture coordinates.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::error::FieldError;
use crate::mesh::{MeshData, MeshSize};

/// The size of [`sphere`] with `segments`: `segments / 2` rings (at
/// least 2) of `segments + 1` vertices each, plus one row, and two
/// triangles a quad but one at each pole.
pub fn sphere_size(segments: u32) -> MeshSize {
    let (segments, rings) = (u64::from(segments), u64::from((segments / 2).max(2)));
    MeshSize {
        vertices: (rings + 1) * (segments + 1),
        triangles: segments * (2 * rings - 2),
    }
}

/// The size of [`plane`] with `subdivisions`: a grid of
/// `(subdivisions + 1)²` vertices, two triangles a cell.
pub fn plane_size(subdivisions: u32) -> MeshSize {
    let n = u64::from(subdivisions);
    MeshSize {
        vertices: (n + 1) * (n + 1),
        triangles: 2 * n * n,
    }
}

/// The size of [`cube`]: four vertices and two triangles a face.
pub fn cube_size() -> MeshSize {
    MeshSize {
        vertices: 24,
        triangles: 12,
    }
}

/// The size of [`torus`] with `segments` and `sides`: a grid of
/// `(segments + 1) · (sides + 1)` vertices, two triangles a cell.
pub fn torus_size(segments: u32, sides: u32) -> MeshSize {
    let (segments, sides) = (u64::from(segments), u64::from(sides));
    MeshSize {
        vertices: (segments + 1) * (sides + 1),
        triangles: 2 * segments * sides,
    }
}

/// Three vectors with room for a mesh's vertices and one for its
/// triangles, allocated once at their final size.
#[allow(clippy::type_complexity)]
fn buffers(size: MeshSize) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<[u32; 3]>) {
    // The sizes fit usize: the shapes' parameters are at most 4096.
    let (v, t) = (size.vertices as usize, size.triangles as usize);
    (
        Vec::with_capacity(v),
        Vec::with_capacity(v),
        Vec::with_capacity(v),
        Vec::with_capacity(t),
    )
}

/// A UV sphere of `radius` with `segments` around the equator and
/// `segments / 2` rings from pole to pole (`segments ≥ 3`).
pub fn sphere(radius: f32, segments: u32) -> Result<MeshData, FieldError> {
    positive("radius", radius)?;
    at_least("segments", segments, 3)?;
    let rings = (segments / 2).max(2);
    let (mut positions, mut normals, mut uvs, mut triangles) = buffers(sphere_size(segments));
    for ring in 0..=rings {
        let v = ring as f32 / rings as f32;
        // From the north pole; the poles exactly on the axis.
        let (sin_theta, cos_theta) = match ring {
            0 => (0.0, 1.0),
            r if r == rings => (0.0, -1.0),
            _ => (v * PI).sin_cos(),
        };
        for seg in 0..=segments {
            let u = seg as f32 / segments as f32;
            let (sin_phi, cos_phi) = turn(seg, segments);
            let n = Vec3::new(sin_theta * cos_phi, cos_theta, -sin_theta * sin_phi);
            positions.push(n * radius);
            normals.push(n);
            uvs.push(Vec2::new(u, v));
        }
    }
    let row = segments + 1;
    for ring in 0..rings {
        for seg in 0..segments {
            let a = ring * row + seg;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            // Skip the zero-area triangles at the poles.
            if ring != 0 {
                triangles.push([a, b, d]);
            }
            if ring != rings - 1 {
                triangles.push([d, b, c]);
            }
        }
    }
    // Its quads are planar trapezoids between two rings: the convex hull
    // of its vertices (a test checks the small ones).
    Ok(mesh(positions, normals, uvs, triangles, true).known_convex())
}

/// A square of side `size` in the XZ plane facing +Y, split into
/// `subdivisions`×`subdivisions` cells (`≥ 1`).
pub fn plane(size: f32, subdivisions: u32) -> Result<MeshData, FieldError> {
    positive("size", size)?;
    at_least("subdivisions", subdivisions, 1)?;
    let n = subdivisions;
    let (mut positions, _, mut uvs, mut triangles) = buffers(plane_size(n));
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            positions.push(Vec3::new((u - 0.5) * size, 0.0, (v - 0.5) * size));
            uvs.push(Vec2::new(u, v));
        }
    }
    let normals = vec![Vec3::Y; positions.len()];
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
            // Counter-clockwise seen from +Y.
            triangles.push([a, d, c]);
            triangles.push([a, c, b]);
        }
    }
    Ok(mesh(positions, normals, uvs, triangles, false).known_convex())
}

/// A cube of edge `size`, with flat faces (24 vertices).
pub fn cube(size: f32) -> Result<MeshData, FieldError> {
    positive("size", size)?;
    let h = 0.5 * size;
    let (mut positions, mut normals, mut uvs, mut triangles) = buffers(cube_size());
    for normal in [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ] {
        // Two axes spanning the face, right-handed with the normal.
        let up = if normal.y.abs() > 0.5 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let right = up.cross(normal);
        let base = positions.len() as u32;
        for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            positions.push((normal + right * s + up * t) * h);
            normals.push(normal);
            uvs.push(Vec2::new(0.5 * (s + 1.0), 0.5 * (1.0 - t)));
        }
        triangles.push([base, base + 1, base + 2]);
        triangles.push([base, base + 2, base + 3]);
    }
    Ok(mesh(positions, normals, uvs, triangles, true).known_convex())
}

/// A torus around the Y axis: ring radius `major`, tube radius `minor`
/// (`0 < minor < major`), `segments` around the ring and `sides` around the
/// tube (both `≥ 3`).
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Result<MeshData, FieldError> {
    positive("major_radius", major)?;
    positive("minor_radius", minor)?;
    if minor >= major {
        return Err(FieldError::new(
            "minor_radius",
            minor,
            "must be smaller than major_radius",
        ));
    }
    at_least("segments", segments, 3)?;
    at_least("sides", sides, 3)?;
    let (mut positions, mut normals, mut uvs, mut triangles) = buffers(torus_size(segments, sides));
    for seg in 0..=segments {
        let u = seg as f32 / segments as f32;
        let (sin_phi, cos_phi) = turn(seg, segments);
        let ring_dir = Vec3::new(cos_phi, 0.0, -sin_phi);
        for side in 0..=sides {
            let v = side as f32 / sides as f32;
            let (sin_theta, cos_theta) = turn(side, sides);
            let n = ring_dir * cos_theta + Vec3::Y * sin_theta;
            positions.push(ring_dir * major + n * minor);
            normals.push(n);
            uvs.push(Vec2::new(u, v));
        }
    }
    let row = sides + 1;
    for seg in 0..segments {
        for side in 0..sides {
            let a = seg * row + side;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Ok(mesh(positions, normals, uvs, triangles, true))
}

/// `(sin, cos)` of the angle `step / steps` of a full turn, the last step
/// exactly the first (`sin(2π)` is not 0 in `f32`): a seam's two copies
/// of a vertex lie at one position, so the surface is closed
/// ([`MeshData::solid`]).
fn turn(step: u32, steps: u32) -> (f32, f32) {
    let step = if step == steps { 0 } else { step };
    (step as f32 / steps as f32 * TAU).sin_cos()
}

/// The shape's mesh, `solid` as its maker knows it (a test checks each
/// shape against the solid test, which would take most of a large
/// shape's build time).
fn mesh(
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    solid: bool,
) -> MeshData {
    MeshData::made(positions, Some(normals), Some(uvs), triangles, Some(solid))
        .expect("generated shapes have valid indices, finite positions and one normal per vertex")
}

/// Largest size a shape parameter may have: far beyond any scene, and small
/// enough that no generated coordinate (at most a few times the parameter)
/// overflows `f32`.
const MAX_EXTENT: f32 = 1e30;

fn positive(field: &'static str, value: f32) -> Result<(), FieldError> {
    if value > 0.0 && value <= MAX_EXTENT {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            value,
            "must be positive, finite and at most 1e30",
        ))
    }
}

fn at_least(field: &'static str, value: u32, min: u32) -> Result<(), FieldError> {
    // Also an upper bound, so a typo cannot ask for billions of triangles.
    const MAX: u32 = 4096;
    if (min..=MAX).contains(&value) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            value,
            "out of range (minimum for the shape, at most 4096)",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every shape is closed or flat with outward normals: each face's
    /// winding agrees with its vertex normals, and areas are as expected.
    #[test]
    fn the_sizes_known_in_advance_are_the_sizes_built() {
        for n in [3, 4, 5, 8, 33] {
            let cases = [
                (sphere(1.0, n).unwrap(), sphere_size(n)),
                (plane(1.0, n).unwrap(), plane_size(n)),
                (cube(1.0).unwrap(), cube_size()),
                (torus(1.0, 0.25, n, n + 2).unwrap(), torus_size(n, n + 2)),
            ];
            for (mesh, size) in cases {
                assert_eq!(mesh.size(), size, "{n}");
                assert_eq!(mesh.heap_bytes(), size.mesh_bytes());
                // Allocated once, at the final size.
                assert_eq!(mesh.positions().len(), size.vertices as usize);
            }
        }
    }

    #[test]
    fn shapes_wind_outward_and_have_the_right_area() {
        let area = |m: &MeshData| -> f32 {
            m.triangles()
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| m.positions()[i as usize]);
                    0.5 * (b - a).cross(c - a).length()
                })
                .sum()
        };
        let cases: [(&str, MeshData, f32, f32); 4] = [
            ("sphere", sphere(1.0, 64).unwrap(), 4.0 * PI, 0.01),
            ("plane", plane(2.0, 3).unwrap(), 4.0, 1e-5),
            ("cube", cube(2.0).unwrap(), 24.0, 1e-5),
            (
                "torus",
                torus(2.0, 0.5, 64, 32).unwrap(),
                4.0 * PI * PI * 2.0 * 0.5,
                0.01,
            ),
        ];
        for (name, mesh, expected_area, tolerance) in cases {
            let a = area(&mesh);
            assert!(
                (a / expected_area - 1.0).abs() < tolerance,
                "{name}: area {a} vs {expected_area}"
            );
            for (i, t) in mesh.triangles().iter().enumerate() {
                let face = mesh.face_normal(i);
                assert!(face != Vec3::ZERO, "{name}: triangle {i} is degenerate");
                let vertex_normal: Vec3 = t.iter().map(|&v| mesh.normals()[v as usize]).sum();
                assert!(
                    face.dot(vertex_normal) > 0.0,
                    "{name}: triangle {i} winds inward"
                );
            }
        }
    }

    /// The shapes marked solid pass the solid test, and the plane marked
    /// open fails it: the sphere at every tessellation (its poles'
    /// triangles included), the cube (its faces' split vertices welded)
    /// and the torus.
    #[test]
    fn the_shapes_marked_solid_are_solid() {
        let tested = |m: &MeshData| crate::solid::is_solid(m.positions(), m.triangles());
        let mut shapes: Vec<MeshData> = (3..=64)
            .chain([97, 128])
            .map(|segments| sphere(1.3, segments).unwrap())
            .collect();
        shapes.push(cube(2.0).unwrap());
        for (segments, sides) in [(3, 3), (3, 17), (16, 8), (31, 4), (64, 24)] {
            shapes.push(torus(2.0, 0.5, segments, sides).unwrap());
        }
        for mesh in &shapes {
            assert!(mesh.solid() && tested(mesh), "{:?}", mesh.size());
        }
        let plane = plane(3.0, 5).unwrap();
        assert!(!plane.solid() && !tested(&plane));
    }

    /// The shapes marked convex pass the exact test (at sizes it runs
    /// at), the torus does not, and neither does a cube with one corner
    /// pushed in or a cube turned inside out.
    #[test]
    fn the_convex_shapes_are_convex() {
        let tested = |m: &MeshData| {
            MeshData::new(m.positions().to_vec(), None, None, m.triangles().to_vec())
                .unwrap()
                .convex()
        };
        for segments in [3, 4, 7, 14, 32, 48] {
            let s = sphere(1.3, segments).unwrap();
            assert!(s.convex() && tested(&s), "sphere of {segments} segments");
        }
        for mesh in [cube(2.0).unwrap(), plane(3.0, 5).unwrap()] {
            assert!(mesh.convex() && tested(&mesh));
        }
        let t = torus(2.0, 0.5, 16, 8).unwrap();
        assert!(!t.convex() && !tested(&t));
        let c = cube(2.0).unwrap();
        let mut dented = c.positions().to_vec();
        for p in &mut dented {
            if *p == Vec3::ONE {
                *p = Vec3::splat(0.5);
            }
        }
        let dented = MeshData::new(dented, None, None, c.triangles().to_vec()).unwrap();
        assert!(!dented.convex(), "a corner pushed in");
        let inverted: Vec<[u32; 3]> = c.triangles().iter().map(|&[a, b, c]| [a, c, b]).collect();
        let inverted = MeshData::new(c.positions().to_vec(), None, None, inverted).unwrap();
        assert!(!inverted.convex(), "front faces inward");
    }

    #[test]
    fn bad_shape_parameters_name_the_field() {
        assert_eq!(sphere(1.0, 2).unwrap_err().field, "segments");
        assert_eq!(sphere(-1.0, 8).unwrap_err().field, "radius");
        assert_eq!(plane(1.0, 0).unwrap_err().field, "subdivisions");
        assert_eq!(cube(f32::NAN).unwrap_err().field, "size");
        assert_eq!(torus(1.0, 1.0, 8, 8).unwrap_err().field, "minor_radius");
        assert_eq!(sphere(1.0, 100_000).unwrap_err().field, "segments");
        // Sizes whose coordinates would overflow f32 are refused, not a panic.
        assert_eq!(cube(f32::MAX).unwrap_err().field, "size");
        assert_eq!(
            torus(f32::MAX, f32::MAX / 2.0, 8, 8).unwrap_err().field,
            "major_radius"
        );
        assert!(cube(1e30).is_ok() && torus(1e30, 5e29, 8, 8).is_ok() && sphere(1e30, 8).is_ok());
    }
}
