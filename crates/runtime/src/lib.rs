//! Umbra's windowed runtime: the window (winit) and its presentation
//! (softbuffer), the fixed-step frame loop, input, systems, camera
//! controllers and the overlay. The only crate that opens a window.
//!
//! A program builds an [`App`]: a scene (a file, or a world built in code),
//! systems — plain `fn(&mut World, &Context)` run on a 64 Hz fixed step —
//! and a camera controller, then runs it. The window's work is split from
//! the engine's: a [`Session`] holds the world, clock, renderer and the
//! presented image, and both the window driver and the headless driver
//! (`--headless`) feed it, so a test can render exactly the frames a
//! window would show.
#![warn(missing_docs)]

mod app;
mod args;
mod camera;
mod context;
mod error;
mod fixed_step;
mod fly;
mod headless;
mod input;
mod orbit;
mod overlay;
mod quality;
mod report;
mod session;
mod window;

pub use app::App;
pub use args::{RunArgs, ShadowsArg};
pub use camera::{
    ActiveCamera, CameraControl, Turntable, active_camera, fly_camera, orbit_camera, turn_table,
};
pub use context::{Context, System, Time, run_systems};
pub use error::RuntimeError;
pub use fixed_step::FixedStep;
pub use fly::FlyController;
pub use hecs;
pub use input::{Input, KeyCode, MouseButton};
pub use orbit::OrbitController;
pub use overlay::{GLYPH, OverlayText, draw_lines, wrap_items};
pub use quality::{KeyAction, Quality};
pub use report::{FrameLog, frame_stats_json};
pub use session::{FrameOutcome, MAX_STEPS_PER_FRAME, STEP_RATE_HZ, Session};
