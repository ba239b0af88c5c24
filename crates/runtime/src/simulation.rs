//! The world and its systems on the fixed-step clock: what moves the
//! scene, apart from how it is shown.

use std::time::Duration;

use hecs::World;

use crate::context::{Context, System, Time, run_systems};
use crate::fixed_step::FixedStep;
use crate::input::Input;

/// Fixed steps per second of simulated time.
pub const STEP_RATE_HZ: f64 = 64.0;
/// Most fixed steps one displayed frame may run (see [`FixedStep`]).
pub const MAX_STEPS_PER_FRAME: u32 = 8;

/// The world, the systems that change it, the clock and the input they
/// read.
pub(crate) struct Simulation {
    pub(crate) world: World,
    systems: Vec<System>,
    clock: FixedStep,
    pub(crate) input: Input,
    /// Fixed steps run so far.
    step: u64,
}

impl Simulation {
    /// `systems` over `world`, on a clock of [`STEP_RATE_HZ`].
    pub(crate) fn new(world: World, systems: Vec<System>) -> Self {
        Self {
            world,
            systems,
            clock: FixedStep::new(STEP_RATE_HZ, MAX_STEPS_PER_FRAME),
            input: Input::default(),
            step: 0,
        }
    }

    /// The length of one fixed step.
    pub(crate) fn step_length(&self) -> Duration {
        self.clock.step()
    }

    /// Fixed steps run so far.
    pub(crate) fn steps(&self) -> u64 {
        self.step
    }

    /// Advances simulated time by `dt` during displayed frame `frame`: runs
    /// every fixed step now due, each system in order, then forgets the
    /// input's presses, motion and wheel once a step has seen them (a press
    /// between two steps waits for the next one, and is seen exactly once).
    pub(crate) fn update(&mut self, dt: Duration, frame: u64) {
        let steps = self.clock.advance(dt);
        let step_seconds = self.clock.step().as_secs_f64();
        for _ in 0..steps {
            let time = Time {
                dt: step_seconds as f32,
                // From the step count, so that time does not drift by
                // rounding however long a run is.
                elapsed: self.step as f64 * step_seconds,
                step: self.step,
                frame,
            };
            let ctx = Context::new(&self.input, time);
            run_systems(&self.systems, &mut self.world, &ctx);
            drop(ctx);
            self.input.end_frame();
            self.step += 1;
        }
    }
}
