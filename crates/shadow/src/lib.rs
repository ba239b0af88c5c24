//! Umbra's shadow system: two-pass shadow maps (SPEC §8) with umbra and
//! penumbra, for directional, spot and point lights.
//!
//! Step 3 fills this crate.
