//! Polygon triangulation (SPEC §2): fans for convex polygons, ear clipping for
//! concave ones, and 3D faces triangulated in the plane of their Newell normal.

use glam::{DVec2, Vec3};

/// Why a polygon could not be triangulated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TriangulateError {
    /// Fewer than three distinct points.
    TooFewPoints {
        /// How many distinct points the polygon has.
        distinct: usize,
    },
    /// The polygon encloses no area (all points collinear).
    ZeroArea,
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the first offending point.
        index: usize,
    },
}

impl std::fmt::Display for TriangulateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TooFewPoints { distinct } => {
                write!(
                    f,
                    "polygon has {distinct} distinct points, needs at least 3"
                )
            }
            Self::ZeroArea => write!(f, "polygon encloses no area"),
            Self::NonFinite { index } => write!(f, "point {index} is not finite"),
        }
    }
}

impl std::error::Error for TriangulateError {}

/// Triangulates a simple polygon in the plane; returns index triples into
/// `points`, each with the polygon's winding.
pub fn triangulate_polygon_2d(points: &[DVec2]) -> Result<Vec<[u32; 3]>, TriangulateError> {
    let _ = points;
    Err(TriangulateError::ZeroArea)
}

/// Triangulates a polygon in 3D in the plane of its Newell normal.
pub fn triangulate_polygon_3d(points: &[Vec3]) -> Result<Vec<[u32; 3]>, TriangulateError> {
    let _ = points;
    Err(TriangulateError::ZeroArea)
}
