//! The camera the runtime renders, and the ready-made controllers that move
//! it: both are plain components and systems over the world.

use hecs::World;
use umbra_scene::Camera;

use crate::context::Context;
use crate::fly::FlyController;
use crate::orbit::OrbitController;

/// Marks the entity whose [`Camera`] the runtime renders. A world holds
/// one; the [`App`](crate::App) spawns it with the scene's camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ActiveCamera;

/// Which ready-made controller drives the active camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraControl {
    /// Left-drag turns around the target, the wheel zooms
    /// ([`OrbitController`]).
    #[default]
    Orbit,
    /// WASD moves, Q/E or Shift/Space go down/up, right-drag looks
    /// ([`FlyController`]).
    Fly,
    /// No controller: the camera stays where the scene or a system puts it.
    Scripted,
}

/// The active camera of `world`, if it has one.
pub fn active_camera(world: &World) -> Option<Camera> {
    world
        .query::<(&Camera, &ActiveCamera)>()
        .iter()
        .next()
        .map(|(camera, _)| *camera)
}

/// A system: every camera with an [`OrbitController`] follows it.
pub fn orbit_camera(world: &mut World, ctx: &Context) {
    for (camera, orbit) in world.query_mut::<(&mut Camera, &mut OrbitController)>() {
        orbit.update(ctx.input);
        *camera = orbit.apply(camera);
    }
}

/// Turns every [`OrbitController`] about its target at `deg_per_s`
/// (the `--turntable` flag); run before [`orbit_camera`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turntable {
    /// Degrees per second, positive counter-clockwise seen from above.
    pub deg_per_s: f32,
}

/// A system: each [`Turntable`] turns the orbit controllers.
pub fn turn_table(world: &mut World, ctx: &Context) {
    let rate: f32 = world
        .query::<&Turntable>()
        .iter()
        .map(|t| t.deg_per_s)
        .sum();
    if rate == 0.0 {
        return;
    }
    for orbit in world.query_mut::<&mut OrbitController>() {
        orbit.yaw_rad += rate.to_radians() * ctx.time.dt;
    }
}

/// A system: every camera with a [`FlyController`] follows it.
pub fn fly_camera(world: &mut World, ctx: &Context) {
    for (camera, fly) in world.query_mut::<(&mut Camera, &mut FlyController)>() {
        fly.update(ctx.input, ctx.time.dt);
        *camera = fly.apply(camera);
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

    use super::*;
    use crate::context::Time;
    use crate::input::{Input, KeyCode, MouseButton};
    use crate::test_camera::camera_at;

    fn camera() -> Camera {
        camera_at(Vec3::new(0.0, 0.0, 5.0))
    }

    fn step(world: &mut World, input: &Input, system: fn(&mut World, &Context)) {
        let ctx = Context::new(
            input,
            Time {
                dt: 0.5,
                ..Time::default()
            },
        );
        system(world, &ctx);
    }

    #[test]
    fn the_orbit_system_turns_the_active_camera_on_a_drag() {
        let mut world = World::new();
        let start = camera();
        world.spawn((start, ActiveCamera, OrbitController::from_camera(&start)));
        let mut input = Input::default();
        step(&mut world, &input, orbit_camera);
        let still = active_camera(&world).unwrap();
        assert!(
            (still.eye() - start.eye()).length() < 1e-5,
            "no input, no motion"
        );
        input.button_down(MouseButton::Left);
        input.mouse_moved(Vec2::new(100.0, 0.0));
        step(&mut world, &input, orbit_camera);
        let turned = active_camera(&world).unwrap();
        assert!((turned.eye() - start.eye()).length() > 0.5);
        assert!(
            (turned.eye().length() - 5.0).abs() < 1e-4,
            "stays on the sphere"
        );
    }

    #[test]
    fn the_fly_system_moves_the_active_camera_forward() {
        let mut world = World::new();
        let start = camera();
        world.spawn((start, ActiveCamera, FlyController::from_camera(&start)));
        let mut input = Input::default();
        input.key_down(KeyCode::KeyW);
        step(&mut world, &input, fly_camera);
        let moved = active_camera(&world).unwrap();
        assert!(moved.eye().z < start.eye().z - 0.1, "{:?}", moved.eye());
        assert!((moved.eye().x).abs() < 1e-5);
    }

    #[test]
    fn the_turntable_turns_the_orbit_at_its_rate() {
        let mut world = World::new();
        let start = camera();
        let orbit = OrbitController::from_camera(&start);
        world.spawn((start, ActiveCamera, orbit));
        world.spawn((Turntable { deg_per_s: 90.0 },));
        let input = Input::default();
        step(&mut world, &input, turn_table);
        step(&mut world, &input, orbit_camera);
        let yaw = world
            .query::<&OrbitController>()
            .iter()
            .next()
            .unwrap()
            .yaw_rad;
        // One step of 0.5 s at 90°/s: 45°.
        assert!(
            (yaw - orbit.yaw_rad - 45f32.to_radians()).abs() < 1e-5,
            "{yaw}"
        );
        let moved = active_camera(&world).unwrap();
        assert!((moved.eye().length() - start.eye().length()).abs() < 1e-4);
        assert!((moved.eye() - start.eye()).length() > 1.0);
    }

    #[test]
    fn a_world_without_an_active_camera_has_none() {
        let mut world = World::new();
        world.spawn((camera(),));
        assert!(active_camera(&world).is_none());
    }
}
