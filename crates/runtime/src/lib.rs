//! Umbra's windowed runtime: the window (winit) and its presentation
//! (softbuffer), the fixed-step frame loop, input, systems and the overlay.
//! The only crate that opens a window.
//!
//! Step 4 is in progress: this crate so far holds the parts that need no
//! window — the fixed-step clock, input state, the system context and the
//! orbit and fly camera controllers.
#![warn(missing_docs)]

mod context;
mod fixed_step;
mod fly;
mod input;
mod orbit;

pub use context::{Context, System, Time, run_systems};
pub use fixed_step::FixedStep;
pub use fly::FlyController;
pub use input::{Input, KeyCode, MouseButton};
pub use orbit::OrbitController;
