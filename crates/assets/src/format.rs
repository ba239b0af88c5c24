//! Which reader a file goes to. The kinds of file the loader reads are told
//! apart by extension alone, in this one place, so the entry points and a
//! scene file naming a model agree on what each file is.

use std::path::Path;

use crate::error::AssetError;
use crate::model::Model;
use crate::options::LoadOptions;
use crate::{gltf_file, obj};

/// The kinds of file the loader reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    /// A TOML scene file (`.toml`).
    Scene,
    /// A Wavefront OBJ model (`.obj`).
    Obj,
    /// A glTF 2.0 model (`.gltf` or `.glb`).
    Gltf,
}

impl Format {
    /// The kind of `path`, by its extension in any letter case.
    pub(crate) fn of(path: &Path) -> Result<Self, AssetError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("toml") => Ok(Self::Scene),
            Some("obj") => Ok(Self::Obj),
            Some("gltf" | "glb") => Ok(Self::Gltf),
            _ => Err(AssetError::UnsupportedFormat {
                file: path.to_owned(),
                extension,
            }),
        }
    }
}

/// Loads a model file (OBJ or glTF) with the reader of its kind; a scene
/// file is not a model and is refused.
pub(crate) fn load_model(path: &Path, options: &LoadOptions) -> Result<Model, AssetError> {
    match Format::of(path)? {
        Format::Obj => obj::load(path, options),
        Format::Gltf => gltf_file::load(path, options),
        Format::Scene => Err(AssetError::UnsupportedFormat {
            file: path.to_owned(),
            extension: Some("toml".into()),
        }),
    }
}
