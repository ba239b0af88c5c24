//! What a system sees besides the world: input, time, and a command buffer
//! for structural changes.

use std::cell::{RefCell, RefMut};

use hecs::{CommandBuffer, World};

use crate::input::Input;

/// The clock as systems see it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Time {
    /// Seconds one fixed step advances the world.
    pub dt: f32,
    /// Seconds of simulated time before this step.
    pub elapsed: f64,
    /// Index of the fixed step being run (0 for the first).
    pub step: u64,
    /// Index of the displayed frame this step belongs to.
    pub frame: u64,
}

/// Passed to every system: `fn(&mut World, &Context)`.
///
/// Spawning and despawning while a system iterates a query would
/// invalidate it; systems record such changes with [`Context::commands`],
/// and the runtime applies them after each system returns.
pub struct Context<'a> {
    /// Keys, buttons, mouse motion and wheel of this frame.
    pub input: &'a Input,
    /// The fixed-step clock.
    pub time: Time,
    commands: RefCell<CommandBuffer>,
}

impl std::fmt::Debug for Context<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl<'a> Context<'a> {
    /// A context for one step.
    pub fn new(input: &'a Input, time: Time) -> Self {
        Self {
            input,
            time,
            commands: RefCell::new(CommandBuffer::new()),
        }
    }

    /// The deferred spawns, despawns and component changes of this step.
    ///
    /// # Panics
    /// If called again while an earlier borrow from the same system is
    /// still alive (drop the first before taking another).
    pub fn commands(&self) -> RefMut<'_, CommandBuffer> {
        self.commands.borrow_mut()
    }

    /// Applies what systems recorded; the runtime calls this after each system.
    pub fn apply_commands(&self, world: &mut World) {
        self.commands.borrow_mut().run_on(world);
    }
}

/// A system: a plain function over the world, in the spirit of hecs's own
/// examples.
pub type System = fn(&mut World, &Context);

/// Runs `systems` in order for one step, applying each one's commands
/// before the next runs.
pub fn run_systems(systems: &[System], world: &mut World, context: &Context) {
    for system in systems {
        system(world, context);
        context.apply_commands(world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Collectible;
    struct Score(u32);

    fn collect_all(world: &mut World, ctx: &Context) {
        for (entity, _) in world.query::<(hecs::Entity, &Collectible)>().iter() {
            ctx.commands().despawn(entity);
        }
        for score in world.query_mut::<&mut Score>() {
            score.0 += 1;
        }
    }

    fn spawn_one(_: &mut World, ctx: &Context) {
        if ctx.time.step % 2 == 0 {
            ctx.commands().spawn((Collectible,));
        }
    }

    #[test]
    fn systems_spawn_and_despawn_through_the_command_buffer() {
        let mut world = World::new();
        world.spawn((Score(0),));
        for _ in 0..3 {
            world.spawn((Collectible,));
        }
        let input = Input::default();
        let systems: [System; 2] = [collect_all, spawn_one];
        for step in 0..4 {
            let ctx = Context::new(
                &input,
                Time {
                    dt: 1.0 / 64.0,
                    elapsed: step as f64 / 64.0,
                    step,
                    frame: step,
                },
            );
            run_systems(&systems, &mut world, &ctx);
        }
        // Each step despawns what the previous one spawned; step 2's spawn
        // was collected in step 3, and step 3 spawned nothing.
        assert_eq!(world.query::<&Collectible>().iter().count(), 0);
        let score = world.query::<&Score>().iter().next().map(|s| s.0);
        assert_eq!(score, Some(4));
    }
}
