//! What a caller can ask of the loader. It sits below every reader, since
//! each one follows these options when it resolves a path.

/// How paths inside files are treated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Allow paths inside scene and glTF files that are absolute or climb
    /// out of the referencing file's folder (`../x` beyond it). Off by
    /// default: a scene then reads only files beside or below it.
    pub allow_outside_paths: bool,
}
