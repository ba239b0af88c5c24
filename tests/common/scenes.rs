//! The project's own scene files, loaded.

use std::path::Path;

use umbra::assets::{self, LoadOptions, LoadedScene};

/// `assets/scenes/showcase.toml`: every light kind and shading mode.
pub fn showcase() -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/showcase.toml");
    assets::load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("showcase: {e}"))
}

/// `assets/scenes/many_lights.toml`: seven lights, two of them shadowed.
pub fn many_lights() -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/many_lights.toml");
    assets::load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("many_lights: {e}"))
}
