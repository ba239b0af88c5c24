//! The frame rate: how long rendered frames take, measured from the start
//! of one to the start of the next (so presenting counts), for the
//! overlay's figure and the summary at the end of a run.
//!
//! Only consecutive rendered frames are measured: the time across an idle
//! stretch (frames that kept the last image) is not a slow frame. Until two
//! consecutive frames have been rendered (a still scene renders one and
//! then idles) the figure is the last rendered frame's own cost, from its
//! start to the end of its rendering, so an idle overlay still tells what
//! a frame costs.

use std::time::Instant;

/// Frames the overlay's figure averages over.
const RECENT_FRAMES: usize = 32;
/// Frame durations kept for the summary (about 4 hours at 60 Hz).
const MAX_DURATIONS: usize = 1 << 20;
/// Frame durations the summary's record first makes room for.
const DURATIONS_START: usize = 4096;

/// Measures the time between consecutive rendered frames.
#[derive(Debug, Clone)]
pub(crate) struct FrameRate {
    /// When the last frame started, if it was rendered.
    last_rendered_start: Option<Instant>,
    /// The last durations, seconds: a ring written at `measured %
    /// RECENT_FRAMES`.
    recent: [f64; RECENT_FRAMES],
    /// Durations measured so far (all of them, not only those kept).
    measured: u64,
    /// The first [`MAX_DURATIONS`] durations, seconds, for the summary.
    durations: Vec<f32>,
    /// The last rendered frame's own cost, seconds: from its start to the
    /// end of its rendering.
    last_cost: Option<f64>,
}

impl Default for FrameRate {
    fn default() -> Self {
        Self {
            last_rendered_start: None,
            recent: [0.0; RECENT_FRAMES],
            measured: 0,
            durations: Vec::new(),
            last_cost: None,
        }
    }
}

impl FrameRate {
    /// A frame that started at `start` was rendered by `end`: the time
    /// since the previous frame's start is measured if that frame was
    /// rendered too.
    pub(crate) fn rendered(&mut self, start: Instant, end: Instant) {
        self.last_cost = Some(end.saturating_duration_since(start).as_secs_f64());
        if let Some(last) = self.last_rendered_start.replace(start) {
            let seconds = start.duration_since(last).as_secs_f64();
            self.recent[(self.measured % RECENT_FRAMES as u64) as usize] = seconds;
            self.measured += 1;
            if self.durations.len() < MAX_DURATIONS {
                // Grown by doubling from a start of a minute or so of
                // frames: a steady stream of frames allocates rarely
                // (after 4096 frames, 8192, …), not every few frames.
                if self.durations.len() == self.durations.capacity() {
                    self.durations.reserve(DURATIONS_START);
                }
                self.durations.push(seconds as f32);
            }
        }
    }

    /// A frame kept the last image: the next rendered frame starts a new
    /// run of consecutive ones.
    pub(crate) fn kept(&mut self) {
        self.last_rendered_start = None;
    }

    /// Frames per second and milliseconds per frame over the last
    /// [`RECENT_FRAMES`] durations; before the first, those of the last
    /// rendered frame's own cost; zeros before any frame was rendered.
    pub(crate) fn recent(&self) -> (f64, f64) {
        let count = self.measured.min(RECENT_FRAMES as u64) as usize;
        if count == 0 {
            return match self.last_cost {
                Some(cost) if cost > 0.0 => (1.0 / cost, cost * 1e3),
                _ => (0.0, 0.0),
            };
        }
        // Before the ring is full its first `count` slots are the ones written.
        let mean = self.recent[..count].iter().sum::<f64>() / count as f64;
        (if mean > 0.0 { 1.0 / mean } else { 0.0 }, mean * 1e3)
    }

    /// The median and the longest duration kept, seconds, or `None` before
    /// two consecutive rendered frames.
    pub(crate) fn median_and_slowest(&self) -> Option<(f64, f64)> {
        let mut sorted = self.durations.clone();
        sorted.sort_by(f32::total_cmp);
        let slowest = f64::from(*sorted.last()?);
        Some((f64::from(sorted[sorted.len() / 2]), slowest))
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    fn ms(n: u64) -> Duration {
        Duration::from_millis(n)
    }

    #[test]
    fn only_consecutive_rendered_frames_are_measured() {
        let t0 = Instant::now();
        let mut rate = FrameRate::default();
        assert_eq!(rate.recent(), (0.0, 0.0));
        assert_eq!(rate.median_and_slowest(), None);
        rate.rendered(t0, t0);
        rate.rendered(t0 + ms(10), t0 + ms(10));
        // An idle stretch of a second, then two frames 30 ms apart.
        rate.kept();
        rate.rendered(t0 + ms(1010), t0 + ms(1010));
        rate.rendered(t0 + ms(1040), t0 + ms(1040));
        let (fps, frame_ms) = rate.recent();
        assert!((frame_ms - 20.0).abs() < 1e-6, "{frame_ms}");
        assert!((fps - 50.0).abs() < 1e-6, "{fps}");
        let (median, slowest) = rate.median_and_slowest().unwrap();
        assert!((median - 0.030).abs() < 1e-6 && (slowest - 0.030).abs() < 1e-6);
    }

    /// A still scene renders one frame and idles: the overlay shows what
    /// that frame cost, not zeros.
    #[test]
    fn an_idle_scene_shows_its_last_frame() {
        let t0 = Instant::now();
        let mut rate = FrameRate::default();
        rate.rendered(t0, t0 + ms(25));
        rate.kept();
        rate.kept();
        let (fps, frame_ms) = rate.recent();
        assert!((frame_ms - 25.0).abs() < 1e-6, "{frame_ms}");
        assert!((fps - 40.0).abs() < 1e-6, "{fps}");
        assert_eq!(rate.median_and_slowest(), None);
    }

    #[test]
    fn the_recent_figure_follows_the_last_frames_after_the_summary_is_full() {
        let t0 = Instant::now();
        let mut rate = FrameRate {
            // As if the summary's store had filled long ago.
            durations: vec![0.010; MAX_DURATIONS],
            measured: MAX_DURATIONS as u64,
            ..FrameRate::default()
        };
        let mut at = t0;
        for _ in 0..=RECENT_FRAMES {
            rate.rendered(at, at);
            at += ms(40);
        }
        let (_, frame_ms) = rate.recent();
        assert!((frame_ms - 40.0).abs() < 1e-6, "{frame_ms}");
        assert_eq!(rate.durations.len(), MAX_DURATIONS);
    }
}
