//! A model on a turntable: `assets/models/house.glb` with the orbit camera
//! and the statistics overlay. The loader frames the model and, since the
//! file has no lights of its own, adds the default light rig (a shadowed
//! key light and a fill light). A ground plane under the model catches the
//! key light's shadow.
//!
//! ```text
//! cargo run --release --example orbit
//! cargo run --release --example orbit -- --headless --frames 30 --fixed-dt 0.015625 --screenshot orbit.png
//! ```
//!
//! Left-drag turns around the model, the wheel zooms. Space starts or stops
//! a slow automatic turn (on at start, so a headless run shows motion too).
//! The function keys are the runtime's: F1 overlay, F2 shading, F9 view,
//! F12 screenshot, Esc quit.

use std::process::ExitCode;

use glam::Vec3;
use umbra::assets::LoadOptions;
use umbra::runtime::hecs::World;
use umbra::runtime::{App, CameraControl, Context, KeyCode, OrbitController, OverlayText, RunArgs};
use umbra::scene::{Aabb, Material, Mesh, ShadowFlags, Transform, shapes};

/// Radians per second the camera turns while the turntable is on.
const TURN_RAD_PER_S: f32 = 0.35;

/// The turntable: whether the camera turns by itself. Lives on the
/// overlay entity whose help line it keeps up to date.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Turntable {
    on: bool,
}

impl Turntable {
    fn help(self) -> String {
        let state = if self.on { "on" } else { "off" };
        format!("left-drag orbit  wheel zoom  Space auto-turn: {state}")
    }
}

/// A system: Space toggles the turntable; while it is on, every orbit
/// controller turns by [`TURN_RAD_PER_S`] × dt. The runtime's orbit system
/// ran before this one, so a drag and the turn add up.
fn turntable(world: &mut World, ctx: &Context) {
    let mut on = false;
    for (table, line) in world.query_mut::<(&mut Turntable, &mut OverlayText)>() {
        if ctx.input.pressed(KeyCode::Space) {
            table.on = !table.on;
            line.text = table.help();
        }
        on |= table.on;
    }
    if on {
        for orbit in world.query_mut::<&mut OrbitController>() {
            orbit.yaw_rad += TURN_RAD_PER_S * ctx.time.dt;
        }
    }
}

/// A ground plane just under the model, three times its size, so the key
/// light's shadow has somewhere to fall. `None` for a world without meshes.
fn ground_under(world: &World) -> Option<(Transform, Mesh, Material, ShadowFlags)> {
    let corners: Vec<Vec3> = world
        .query::<(&Transform, &Mesh)>()
        .iter()
        .filter_map(|(transform, mesh)| Some((transform.matrix(), mesh.bounds()?)))
        .flat_map(|(matrix, bounds)| bounds.corners().map(|c| matrix.transform_point3(c)))
        .collect();
    let bounds = Aabb::around(corners)?;
    let plane = shapes::plane(6.0 * bounds.radius().max(1e-3), 8).ok()?;
    let mut at = bounds.center();
    // A hair below the lowest point, so the model's base does not fight it.
    at.y = bounds.min.y - 1e-3 * bounds.radius();
    Some((
        Transform::from_translation(at),
        Mesh::new(plane),
        Material::matte(Vec3::new(0.45, 0.5, 0.42)),
        ShadowFlags {
            casts: false,
            receives: true,
        },
    ))
}

fn main() -> ExitCode {
    let title = "Umbra - orbit";
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models/house.glb");
    // Loading here rather than with `App::load` lets the example add its
    // own entity (the help line) to the loaded world before the run.
    let mut scene = match umbra::assets::load(path.as_ref(), &LoadOptions::default()) {
        Ok(scene) => scene,
        Err(error) => {
            eprintln!("{title}: error: {error}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(ground) = ground_under(&scene.world) {
        scene.world.spawn(ground);
    }
    let table = Turntable { on: true };
    scene
        .world
        .spawn((table, OverlayText::new(0, table.help())));
    App::new(title)
        .scene(scene)
        .camera_control(CameraControl::Orbit)
        .system(turntable)
        .args(RunArgs::from_env())
        .run_main()
}

#[cfg(test)]
mod tests {
    use umbra::runtime::{Input, Time};

    use super::*;

    fn step(world: &mut World, input: &Input) {
        let ctx = Context::new(
            input,
            Time {
                dt: 0.5,
                ..Time::default()
            },
        );
        turntable(world, &ctx);
    }

    fn yaw(world: &mut World) -> f32 {
        world
            .query_mut::<&OrbitController>()
            .into_iter()
            .next()
            .unwrap()
            .yaw_rad
    }

    #[test]
    fn the_turntable_turns_until_space_stops_it() {
        let mut world = World::new();
        let orbit = OrbitController {
            target: glam::Vec3::ZERO,
            yaw_rad: 1.0,
            pitch_rad: 0.3,
            distance: 4.0,
            radians_per_pixel: 0.01,
            zoom_per_line: 0.9,
        };
        world.spawn((orbit,));
        let table = Turntable { on: true };
        world.spawn((table, OverlayText::new(0, table.help())));
        let mut input = Input::default();
        step(&mut world, &input);
        let after_one = yaw(&mut world);
        assert!((after_one - (1.0 + 0.5 * TURN_RAD_PER_S)).abs() < 1e-6);
        input.key_down(KeyCode::Space);
        step(&mut world, &input);
        assert_eq!(yaw(&mut world), after_one, "Space stops the turn at once");
        let help = world
            .query_mut::<&OverlayText>()
            .into_iter()
            .next()
            .unwrap()
            .text
            .clone();
        assert!(help.ends_with("off"), "{help}");
        input.end_frame();
        step(&mut world, &input);
        assert_eq!(yaw(&mut world), after_one, "it stays stopped");
        assert_eq!(world.query_mut::<&Turntable>().into_iter().count(), 1);
    }
}
