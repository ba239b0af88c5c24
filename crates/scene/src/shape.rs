//! The built-in shape an object's mesh was built from: what lets a
//! renderer re-tessellate it (an accuracy knob) and a reference trace the
//! true surface that the triangles approximate.

use crate::error::FieldError;
use crate::mesh::{MeshData, MeshSize};
use crate::shapes;

/// The built-in shape (in the entity's object space, centred on the
/// origin, as [`shapes`] builds it) that an entity's [`Mesh`] was built
/// from. The loader attaches it to every object made from a shape;
/// models from files have none.
///
/// [`Mesh`]: crate::Mesh
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// [`shapes::sphere`]: `|p| = radius`.
    Sphere {
        /// Radius.
        radius: f32,
        /// Segments around the axis.
        segments: u32,
    },
    /// [`shapes::plane`]: the square `|x|, |z| ≤ size / 2` at `y = 0`,
    /// facing +y.
    Plane {
        /// Side.
        size: f32,
        /// Grid cells per side.
        subdivisions: u32,
    },
    /// [`shapes::cube`]: `|x|, |y|, |z| ≤ size / 2`.
    Cube {
        /// Side.
        size: f32,
    },
    /// [`shapes::torus`] about the y axis:
    /// `(√(x² + z²) − major_radius)² + y² = minor_radius²`.
    Torus {
        /// Radius of the tube's centre circle.
        major_radius: f32,
        /// Radius of the tube.
        minor_radius: f32,
        /// Segments around the y axis.
        segments: u32,
        /// Sides around the tube.
        sides: u32,
    },
}

impl Shape {
    /// The most segments, subdivisions or sides [`Shape::tessellated`]
    /// gives (that of the scene format).
    pub const MAX_DETAIL: u32 = 1024;

    /// Its mesh.
    pub fn mesh(&self) -> Result<MeshData, FieldError> {
        match *self {
            Shape::Sphere { radius, segments } => shapes::sphere(radius, segments),
            Shape::Plane { size, subdivisions } => shapes::plane(size, subdivisions),
            Shape::Cube { size } => shapes::cube(size),
            Shape::Torus {
                major_radius,
                minor_radius,
                segments,
                sides,
            } => shapes::torus(major_radius, minor_radius, segments, sides),
        }
    }

    /// The size of its mesh.
    pub fn mesh_size(&self) -> MeshSize {
        match *self {
            Shape::Sphere { segments, .. } => shapes::sphere_size(segments),
            Shape::Plane { subdivisions, .. } => shapes::plane_size(subdivisions),
            Shape::Cube { .. } => shapes::cube_size(),
            Shape::Torus {
                segments, sides, ..
            } => shapes::torus_size(segments, sides),
        }
    }

    /// The same surface with `scale` times the segments, subdivisions and
    /// sides (rounded, at least each shape's least — 3 segments or sides,
    /// 1 subdivision — and at most [`Shape::MAX_DETAIL`]); a cube has no
    /// detail to change. A scale that is not positive and finite changes
    /// nothing.
    pub fn tessellated(&self, scale: f32) -> Shape {
        let detail = |n: u32, least: u32| {
            if !(scale > 0.0 && scale.is_finite()) {
                return n;
            }
            // In range before the cast: it cannot truncate.
            (n as f32 * scale)
                .round()
                .clamp(least as f32, Self::MAX_DETAIL as f32) as u32
        };
        match *self {
            Shape::Sphere { radius, segments } => Shape::Sphere {
                radius,
                segments: detail(segments, 3),
            },
            Shape::Plane { size, subdivisions } => Shape::Plane {
                size,
                subdivisions: detail(subdivisions, 1),
            },
            Shape::Cube { size } => Shape::Cube { size },
            Shape::Torus {
                major_radius,
                minor_radius,
                segments,
                sides,
            } => Shape::Torus {
                major_radius,
                minor_radius,
                segments: detail(segments, 3),
                sides: detail(sides, 3),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tessellation_scales_detail_within_its_range() {
        let torus = Shape::Torus {
            major_radius: 1.0,
            minor_radius: 0.25,
            segments: 48,
            sides: 24,
        };
        let Shape::Torus {
            segments, sides, ..
        } = torus.tessellated(0.25)
        else {
            unreachable!()
        };
        assert_eq!((segments, sides), (12, 6));
        let Shape::Torus {
            segments, sides, ..
        } = torus.tessellated(0.01)
        else {
            unreachable!()
        };
        assert_eq!((segments, sides), (3, 3));
        let Shape::Torus {
            segments, sides, ..
        } = torus.tessellated(100.0)
        else {
            unreachable!()
        };
        assert_eq!((segments, sides), (1024, 1024));
        assert_eq!(torus.tessellated(f32::NAN), torus);
        assert_eq!(torus.tessellated(-1.0), torus);
        let sphere = Shape::Sphere {
            radius: 2.0,
            segments: 32,
        };
        assert_eq!(
            sphere.tessellated(2.0),
            Shape::Sphere {
                radius: 2.0,
                segments: 64
            }
        );
        let plane = Shape::Plane {
            size: 4.0,
            subdivisions: 1,
        };
        assert_eq!(plane.tessellated(0.25), plane);
        let cube = Shape::Cube { size: 1.0 };
        assert_eq!(cube.tessellated(4.0), cube);
        // The mesh is the one its size says.
        for shape in [torus, sphere, plane, cube] {
            let shape = shape.tessellated(2.0);
            let mesh = shape.mesh().unwrap();
            let size = shape.mesh_size();
            assert_eq!(mesh.triangles().len() as u64, size.triangles, "{shape:?}");
        }
    }
}
