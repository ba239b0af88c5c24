//! The fixed-timestep accumulator: systems advance the world in equal steps
//! whatever the display's frame rate, so a game behaves the same at 30 and
//! at 144 frames per second.

use std::time::Duration;

/// Accumulates frame time and says how many fixed steps to run.
///
/// Each frame adds its duration; every whole step in the accumulator is
/// run. A frame longer than `max_steps` steps (a debugger pause, a slow
/// frame) runs only `max_steps` and drops the rest, so a slow machine does
/// not fall ever further behind (the "spiral of death").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStep {
    step: Duration,
    max_steps: u32,
    accumulated: Duration,
}

impl FixedStep {
    /// Steps of `1 / rate_hz` seconds, at most `max_steps` per frame (both
    /// clamped to at least 1 and a step of at least 1 µs).
    pub fn new(rate_hz: f64, max_steps: u32) -> Self {
        let seconds = if rate_hz.is_finite() && rate_hz > 0.0 {
            1.0 / rate_hz
        } else {
            1.0 / 64.0
        };
        Self {
            step: Duration::from_secs_f64(seconds).max(Duration::from_micros(1)),
            max_steps: max_steps.max(1),
            accumulated: Duration::ZERO,
        }
    }

    /// The length of one step.
    pub fn step(&self) -> Duration {
        self.step
    }

    /// Adds a frame of `frame_time` and returns how many steps to run now.
    pub fn advance(&mut self, frame_time: Duration) -> u32 {
        self.accumulated += frame_time;
        let due = self.accumulated.as_nanos() / self.step.as_nanos();
        let steps = due.min(u128::from(self.max_steps)) as u32;
        if due > u128::from(self.max_steps) {
            // Drop the backlog beyond what this frame may run.
            self.accumulated = Duration::ZERO;
        } else {
            self.accumulated -= self.step * steps;
        }
        steps
    }

    /// How far the accumulator is into the next step, in [0, 1): for
    /// interpolating what is drawn between two steps.
    pub fn alpha(&self) -> f64 {
        self.accumulated.as_secs_f64() / self.step.as_secs_f64()
    }
}

impl Default for FixedStep {
    /// 64 Hz, at most 8 steps per frame.
    fn default() -> Self {
        Self::new(64.0, 8)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_accumulate_into_whole_steps() {
        let ms = Duration::from_millis;
        // 64 Hz: a step is 15.625 ms.
        let cases: [(&[u64], &[u32]); 4] = [
            (&[16, 16, 16, 16], &[1, 1, 1, 1]),
            (&[7, 7, 7, 7, 7], &[0, 0, 1, 0, 1]),
            (&[33, 33], &[2, 2]),
            (&[1000, 16], &[8, 1]),
        ];
        for (frames, expected) in cases {
            let mut clock = FixedStep::default();
            let steps: Vec<u32> = frames.iter().map(|&f| clock.advance(ms(f))).collect();
            assert_eq!(steps, expected, "frames {frames:?}");
        }
    }

    #[test]
    fn over_many_frames_no_time_is_lost_or_invented() {
        let mut clock = FixedStep::new(60.0, 8);
        let mut steps = 0u64;
        for _ in 0..10_000 {
            steps += u64::from(clock.advance(Duration::from_micros(6_944))); // 144 Hz
        }
        // 10 000 frames of 6.944 ms are 69.44 s: 4166 steps of 1/60 s.
        assert_eq!(steps, 4166);
        assert!((0.0..1.0).contains(&clock.alpha()));
    }

    #[test]
    fn nonsense_rates_fall_back_to_64_hz() {
        for rate in [0.0, -5.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                FixedStep::new(rate, 0).step(),
                Duration::from_secs_f64(1.0 / 64.0)
            );
        }
    }
}
