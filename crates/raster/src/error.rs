//! Errors of draw calls and of the rasterizer's thread pool.

/// Why a draw call was refused. Nothing is drawn when it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawError {
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// Position of the triangle in the triangle list.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// How many vertices the draw call has.
        vertex_count: usize,
    },
    /// A draw submits more triangles than one draw may hold.
    TooManyTriangles {
        /// How many the draw submits.
        count: usize,
        /// How many one draw may submit.
        max: usize,
    },
}

impl std::fmt::Display for DrawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => write!(
                f,
                "triangle {triangle} uses vertex {index}, but there are only {vertex_count} vertices"
            ),
            Self::TooManyTriangles { count, max } => write!(
                f,
                "a draw of {count} triangles: one draw holds at most {max}"
            ),
        }
    }
}

impl std::error::Error for DrawError {}

/// The thread pool could not be started.
#[derive(Debug)]
pub struct ThreadPoolError(pub(crate) rayon::ThreadPoolBuildError);

impl std::fmt::Display for ThreadPoolError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "could not start the raster thread pool: {}", self.0)
    }
}

impl std::error::Error for ThreadPoolError {}
