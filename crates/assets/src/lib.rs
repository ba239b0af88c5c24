//! Every file format Umbra reads or writes: TOML scene files, Wavefront
//! OBJ/MTL models, glTF 2.0 models (`.gltf` and `.glb`) and PNG images. The
//! only library crate that touches the file system.
//!
//! [`load()`] turns a file into a [`LoadedScene`]: a hecs world of objects and
//! lights, a camera and render settings. A scene file names its models by
//! paths relative to itself; a bare model is framed by a camera and lit by a
//! default rig ([`framing`]). Nothing a file contains can make the loader
//! panic: every problem is an [`AssetError`] whose message names the file,
//! and where it can the line and column, the entity and the field.
//!
//! ```no_run
//! use std::path::Path;
//! use umbra_assets::{LoadOptions, load};
//!
//! let scene = load(Path::new("scenes/showcase.toml"), &LoadOptions::default())?;
//! for warning in &scene.warnings {
//!     eprintln!("warning: {warning}");
//! }
//! println!("{} entities, camera at {}", scene.world.len(), scene.camera.eye());
//! # Ok::<(), umbra_assets::AssetError>(())
//! ```
//!
//! The scene format, the MTL and glTF mappings and the path rules are
//! described in `SCENE_FORMAT.md` beside this crate's manifest.
#![warn(missing_docs)]

mod error;
pub mod framing;
mod gltf_file;
mod load;
mod model;
mod mtl;
mod obj;
mod paths;
mod png;
mod scene_file;
mod text;

pub use error::{AssetError, Location, PathRefusal};
pub use load::{LoadOptions, LoadedScene, load, load_scene_str};
pub use png::write_png;
pub use text::write_text;

#[cfg(test)]
mod tests;
