//! Why a run could not start or had to stop.

use std::path::PathBuf;

use umbra_assets::AssetError;
use umbra_raster::FramebufferError;

/// An error of the runtime, naming what failed.
#[derive(Debug, thiserror::Error)]
pub enum RuntimeError {
    /// A scene, model or screenshot file.
    #[error(transparent)]
    Asset(#[from] AssetError),
    /// The window's size cannot be rendered (above the framebuffer's limit,
    /// or out of memory).
    #[error("window of {width}x{height} pixels: {source}")]
    Framebuffer {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// What the framebuffer said.
        source: FramebufferError,
    },
    /// The windowing system refused (no display, no window, no surface).
    #[error("window: {0}")]
    Window(String),
    /// The app was run without a scene.
    #[error("no scene: call App::scene or App::world before App::run")]
    NoScene,
    /// Two output flags name the same file.
    #[error("{first} and {second} both name {}; give each its own file", path.display())]
    SameOutput {
        /// The first flag, e.g. `--screenshot`.
        first: &'static str,
        /// The second flag, e.g. `--stats`.
        second: &'static str,
        /// The file they name.
        path: PathBuf,
    },
    /// The scene would need more memory than the limit allows.
    #[error("{0}; lower the cost (--size, --shadows) or raise --memory-limit")]
    OverBudget(#[from] umbra_shade::OverBudget),
    /// A screenshot was asked for before any frame was presented.
    #[error("{}: no frame was presented to save", .0.display())]
    NoFrame(PathBuf),
}
