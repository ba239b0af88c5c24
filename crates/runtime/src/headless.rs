//! Running without a window: the same session, clock and renderer, nothing
//! presented. For tests (compare with what a window showed) and benchmarks.

use std::time::{Duration, Instant};

use crate::args::RunArgs;
use crate::error::RuntimeError;
use crate::session::Session;

/// Renders `args.frames` frames at `args.size`, advancing the clock by
/// `args.fixed_dt` per frame (or the measured frame time), then writes
/// the screenshot if asked. With the accuracy panel or the error view, the
/// last frame waits for the whole reference, so its figures and image are
/// the same on every run.
pub fn run(mut session: Session, args: &RunArgs) -> Result<(), RuntimeError> {
    let (width, height) = args.size;
    let frames = args.frames.unwrap_or(1);
    let mut last = Instant::now();
    for frame in 0..frames {
        let now = Instant::now();
        let dt = match (args.fixed_dt, frame) {
            (Some(dt), _) => dt,
            // The first frame has no frame before it.
            (None, 0) => Duration::ZERO,
            (None, _) => now - last,
        };
        last = now;
        session.update(dt);
        if frame + 1 == frames {
            // The last frame's accuracy figures are the whole reference's.
            session.complete_reference(width, height);
        }
        session.render(width, height)?;
    }
    if let Some(summary) = session.summary() {
        eprintln!("{summary}");
    }
    session.write_run_files(args.screenshot.as_deref(), args.stats.as_deref())?;
    Ok(())
}
