//! What a caller can ask of the loader. It sits below every reader, since
//! each one follows these options when it resolves a path or sizes a mesh.

use crate::memory::default_memory_limit;

/// Which axis of a model file points up. Umbra's world is Y-up, as glTF
/// and most OBJ exporters are; scans and CAD files are often Z-up, and lie
/// on their side unless turned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// +Y is up: the model is used as it is.
    #[default]
    Y,
    /// +Z is up: the model is turned −90° about X, so that its +Z points
    /// along Umbra's +Y (and its +Y along −Z).
    Z,
}

impl UpAxis {
    /// Model space to Y-up space: the identity, or the exact quarter turn
    /// `(x, y, z) → (x, z, −y)`.
    pub fn matrix(self) -> glam::Mat4 {
        match self {
            UpAxis::Y => glam::Mat4::IDENTITY,
            UpAxis::Z => glam::Mat4::from_cols(
                glam::Vec4::X,
                glam::Vec4::NEG_Z,
                glam::Vec4::Y,
                glam::Vec4::W,
            ),
        }
    }
}

/// How paths inside files are treated, how much memory meshes may take,
/// and which way a bare model points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadOptions {
    /// Allow paths inside scene and glTF files that are absolute or climb
    /// out of the referencing file's folder (`../x` beyond it). Off by
    /// default: a scene then reads only files beside or below it.
    pub allow_outside_paths: bool,
    /// Bytes the scene's meshes may take: built-in shapes are sized
    /// before they are built and model files counted as they load, and a
    /// scene over it is refused with [`AssetError::OverBudget`]. By default
    /// [`default_memory_limit`]: half of the machine's memory.
    ///
    /// [`AssetError::OverBudget`]: crate::AssetError::OverBudget
    pub memory_limit: u64,
    /// The up axis of a model loaded on its own (`umbra render scan.obj
    /// --up z`). A scene file says it per object (`up = "z"`) instead.
    pub up: UpAxis,
}

impl Default for LoadOptions {
    /// Paths kept inside the scene's folder, the machine's default memory
    /// limit.
    fn default() -> Self {
        Self {
            allow_outside_paths: false,
            memory_limit: default_memory_limit(),
            up: UpAxis::Y,
        }
    }
}
