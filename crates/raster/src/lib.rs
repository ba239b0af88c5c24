//! Umbra's raster core: the tail of the viewing pipeline.
//!
//! Clip-space vertices with attributes go in; fragments come out through a
//! [`FragmentShader`] callback. This crate knows nothing of lights, materials
//! or the ECS.
#![warn(missing_docs)]

mod triangulate;

pub use triangulate::{TriangulateError, triangulate_polygon_2d, triangulate_polygon_3d};
