//! What a caller can ask of the loader. It sits below every reader, since
//! each one follows these options when it resolves a path or sizes a mesh.

use crate::memory::default_memory_limit;

/// How paths inside files are treated, and how much memory meshes may take.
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
}

impl Default for LoadOptions {
    /// Paths kept inside the scene's folder, the machine's default memory
    /// limit.
    fn default() -> Self {
        Self {
            allow_outside_paths: false,
            memory_limit: default_memory_limit(),
        }
    }
}
