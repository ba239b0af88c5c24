//! Umbra: a real-time scene engine that renders on the CPU.
//!
//! This facade re-exports the engine's crates under short names, so a user
//! depends on `umbra` alone.

pub use umbra_assets as assets;
pub use umbra_raster as raster;
pub use umbra_reference as reference;
pub use umbra_runtime as runtime;
pub use umbra_scene as scene;
pub use umbra_shade as shade;
pub use umbra_shadow as shadow;

/// The README's code, compiled and run as a doctest so it cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
