//! The one error type of triangulation (docs/MODEL.md §2: "a clear error, never a panic").

use std::fmt;

/// Why a polygon could not be triangulated (docs/MODEL.md §2).
///
/// Every variant names what is wrong with the input; none of them is ever
/// replaced by a panic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TriangulateError {
    /// Fewer than three distinct points, after consecutive repeats (including
    /// a last point that repeats the first) are merged.
    TooFewPoints {
        /// How many distinct points the polygon has.
        distinct: usize,
    },
    /// The polygon encloses no area: all points are collinear (once
    /// zero-width spikes are removed), or, in 3D, its Newell normal is zero.
    ZeroArea,
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the first offending point.
        index: usize,
    },
    /// More points than `u32` indices can address.
    TooManyPoints {
        /// How many points were given.
        count: usize,
    },
}

impl fmt::Display for TriangulateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewPoints { distinct } => {
                write!(
                    f,
                    "polygon has {distinct} distinct points, needs at least 3"
                )
            }
            Self::ZeroArea => write!(f, "polygon encloses no area"),
            Self::NonFinite { index } => write!(f, "point {index} is not finite"),
            Self::TooManyPoints { count } => {
                write!(
                    f,
                    "polygon has {count} points, more than u32 indices can address"
                )
            }
        }
    }
}

impl std::error::Error for TriangulateError {}
