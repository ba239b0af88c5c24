//! Helpers shared by the root integration tests.

// Each test binary uses only some of the helpers.
#![allow(dead_code)]

pub mod golden;
pub mod kernels;
pub mod scenes;
