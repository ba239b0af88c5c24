//! The examples' own unit tests (game logic, light animation, the shading
//! cost measurement), compiled here as modules so that `cargo test` runs
//! them while still building each example as the plain program that
//! `tests/window.rs` starts in a window. Their `main` functions are not
//! called from here.

#[allow(dead_code)]
#[path = "../examples/game.rs"]
mod game;

#[allow(dead_code)]
#[path = "../examples/lights.rs"]
mod lights;

#[allow(dead_code)]
#[path = "../examples/orbit.rs"]
mod orbit;

#[allow(dead_code)]
#[path = "../examples/shading.rs"]
mod shading;
