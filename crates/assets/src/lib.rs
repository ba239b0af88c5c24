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
//!
//! Modules, lowest layer first; each uses only modules listed before it
//! (a crate-root re-export counts as the module it comes from), so the
//! imports run one way:
//!
//! - `memory`: [`default_memory_limit`], what this machine can give.
//! - `options`: [`LoadOptions`], what a caller can ask of the loader.
//! - `error`: [`AssetError`], [`Location`] and [`PathRefusal`].
//! - `paths`: the path rules, and reading a file by its path.
//! - `model`: what a model file holds, whatever its format, and placing
//!   its parts in a world.
//! - `names`: part names made unique within a model.
//! - `crease`: normals for a mesh without them, split at a crease angle.
//! - [`framing`]: the framing camera, the default light rig and the bounds
//!   they are placed around.
//! - `mtl`: checking MTL libraries and mapping their materials.
//! - `obj`: the Wavefront OBJ reader.
//! - `gltf_file`: the glTF 2.0 reader (GLB container, URIs, accessors,
//!   materials, lights and cameras in modules of its own).
//! - `format`: which reader a file goes to, by extension.
//! - `loaded_scene`: [`LoadedScene`], what loading produces.
//! - `scene_file`: the TOML scene file reader (its serde schema and error
//!   messages in modules of their own).
//! - `load`: the entry points [`load()`] and [`load_scene_str`].
//! - `output`: writing output files, each whole or not at all
//!   ([`Outputs`], [`write_png`], [`write_text`]).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod crease;
mod error;
mod format;
pub mod framing;
mod gltf_file;
mod load;
mod loaded_scene;
mod memory;
mod model;
mod mtl;
mod names;
mod obj;
mod options;
mod output;
mod paths;
mod scene_file;

pub use error::{AssetError, Location, PathRefusal};
pub use load::{load, load_scene_str};
pub use loaded_scene::LoadedScene;
pub use memory::{FALLBACK_MEMORY_LIMIT, default_memory_limit};
pub use options::{LoadOptions, UpAxis};
pub use output::{Outputs, same_destination, write_png, write_text};

#[cfg(test)]
mod tests;
