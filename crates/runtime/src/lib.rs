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
//!
//! Modules, lowest layer first (each uses only modules listed before it):
//! - `terminal` — [`one_line`]: text made safe to print as one line.
//! - `error` — [`RuntimeError`], what went wrong.
//! - `input` — [`Input`]: keys, buttons, mouse motion and wheel.
//! - `context` — what a [`System`] sees: [`Context`] and [`Time`].
//! - `fixed_step` — the [`FixedStep`] accumulator.
//! - `orbit` — the [`OrbitController`].
//! - `fly` — the [`FlyController`].
//! - `camera` — the [`ActiveCamera`] and the systems that move it.
//! - `args` — the shared flags, [`RunArgs`].
//! - `quality` — the live [`Quality`] settings and their keys.
//! - `accuracy` — the frame's error against the exact reference, traced
//!   in the background, for the accuracy panel and the error view.
//! - `budget` — quality for a frame budget (`--target-fps`).
//! - `outcome` — how a frame was made, [`FrameOutcome`].
//! - `stats_json` — the JSON schema of frame statistics, for
//!   `umbra render --stats` and `--stats` alike.
//! - `frame_log` — every frame's record, [`FrameLog`].
//! - `frame_rate` — the time between rendered frames.
//! - `overlay` — 8×8 bitmap text and [`OverlayText`].
//! - `overlay_lines` — what text goes over a frame.
//! - `presented` — the presented image: scene image and overlay.
//! - `simulation` — the world and its systems on the clock.
//! - `render_cache` — whether a frame is current (already rendered).
//! - `scene_image` — the renderer and the last rendered image.
//! - `session` — [`Session`], which puts the parts above together.
//! - `headless` — the driver without a window.
//! - `window` — the window driver.
//! - `app` — the [`App`] builder.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod accuracy;
mod app;
mod args;
mod budget;
mod camera;
mod context;
mod error;
mod fixed_step;
mod fly;
mod frame_log;
mod frame_rate;
mod headless;
mod input;
mod orbit;
mod outcome;
mod overlay;
mod overlay_lines;
mod presented;
mod quality;
mod render_cache;
mod scene_image;
mod session;
mod simulation;
mod stats_json;
mod terminal;
#[cfg(test)]
mod test_camera;
mod window;

pub use accuracy::reference_shadow_mode;
pub use app::App;
pub use args::{
    MIN_MEMORY_LIMIT, RunArgs, ShadowsArg, ViewArg, flag_error_line, option_values_as_given,
    parse_frames, parse_memory_limit, parse_size, parse_turntable,
};
pub use camera::{
    ActiveCamera, CameraControl, Turntable, active_camera, fly_camera, orbit_camera, turn_table,
};
pub use context::{Context, System, Time, run_systems};
pub use error::RuntimeError;
pub use fixed_step::FixedStep;
pub use fly::FlyController;
pub use frame_log::FrameLog;
pub use hecs;
pub use input::{Input, KeyCode, MouseButton};
pub use orbit::OrbitController;
pub use outcome::FrameOutcome;
pub use overlay::{GLYPH, OverlayText, draw_lines, wrap_items};
pub use quality::{KeyAction, Quality, available_threads, view_encoding};
pub use session::Session;
pub use simulation::{MAX_STEPS_PER_FRAME, STEP_RATE_HZ};
pub use stats_json::{frame_record, frame_stats_json};
pub use terminal::one_line;
