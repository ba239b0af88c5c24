//! A small game: roll the ball onto the spinning gems. Shows what a game
//! needs from the runtime — input, fixed-step movement, spawning and
//! despawning entities through `ctx.commands()`, a score on screen, and a
//! scripted camera that follows the player.
//!
//! ```text
//! cargo run --release --example game
//! cargo run --release --example game -- --headless --frames 30 --fixed-dt 0.015625 --screenshot game.png
//! ```
//!
//! WASD or the arrow keys roll the ball. Gems appear every
//! [`SPAWN_EVERY_S`] seconds (at most [`MAX_GEMS`] at a time) at places
//! drawn from a small seeded generator ([`Lcg`]): every run of the game
//! deals the same gems, which keeps headless runs and tests repeatable.
//!
//! Each rule is a system — a plain `fn(&mut World, &Context)` — run in
//! order on the 64 Hz fixed step: [`move_player`], [`spin_gems`],
//! [`collect_gems`], [`spawn_gems`], [`follow_player`], [`show_score`].

use std::process::ExitCode;

use glam::{Quat, Vec3};
use umbra::runtime::hecs::{self, CommandBuffer, World};
use umbra::runtime::{ActiveCamera, App, CameraControl, Context, KeyCode, OverlayText, RunArgs};
use umbra::scene::{
    AmbientLight, Camera, DirectionalLight, FieldError, LightShadows, Material, MaterialParams,
    Mesh, Projection, RenderSettings, Shading, Transform, shapes,
};

/// Half the side of the square floor; walls stand on its edge.
const FLOOR_HALF: f32 = 6.0;
/// Thickness of the walls around the floor.
const WALL: f32 = 0.3;
/// The ball's radius and speed (world units per second).
const PLAYER_RADIUS: f32 = 0.4;
const PLAYER_SPEED: f32 = 4.0;
/// How far the ball's centre may go from the middle along x or z.
const PLAYER_LIMIT: f32 = FLOOR_HALF - WALL - PLAYER_RADIUS;
/// A gem's size (the cube's edge), and how close the ball must come to it.
const GEM_SIZE: f32 = 0.5;
const PICKUP_DISTANCE: f32 = PLAYER_RADIUS + 0.5 * GEM_SIZE;
/// A gem's spin and bob.
const GEM_SPIN_RAD_PER_S: f32 = 2.5;
const GEM_HEIGHT: f32 = 0.55;
const GEM_BOB: f32 = 0.12;
/// Gems: how many at the start, how often a new one comes, how many at most.
const START_GEMS: usize = 3;
const SPAWN_EVERY_S: f32 = 1.5;
const MAX_GEMS: usize = 6;
/// New gems keep at least this far from the ball.
const SPAWN_CLEARANCE: f32 = 1.5;
/// The camera's place relative to what it looks at, and how quickly (per
/// second) it catches up with the ball.
const CAMERA_OFFSET: Vec3 = Vec3::new(0.0, 7.5, 7.5);
const CAMERA_FOLLOW_RATE: f32 = 3.0;
/// The seed of the gem generator.
const SEED: u64 = 0x5eed_9e35;

/// The ball the player rolls.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Player;

/// A gem: spinning since `age_s`, bobbing around [`GEM_HEIGHT`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Gem {
    age_s: f32,
}

/// The score, on the entity whose overlay line shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Score {
    gems: u32,
}

/// The camera follows the ball from [`CAMERA_OFFSET`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct FollowPlayer;

/// A 64-bit linear congruential generator (Knuth's MMIX constants): tiny,
/// seedable and the same on every machine, which is all a game's dealing
/// of gems needs (no `rand` dependency).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Lcg {
    state: u64,
}

impl Lcg {
    fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next number in [0, 1), from the state's high 24 bits (an LCG's
    /// low bits are its weakest).
    fn next_unit(&mut self) -> f32 {
        self.state = self
            .state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.state >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// Deals the gems: the generator, the time to the next one, and what a gem
/// looks like. One entity holds it, so systems (plain functions) keep
/// their state in the world.
#[derive(Debug, Clone)]
struct Spawner {
    rng: Lcg,
    next_in_s: f32,
    mesh: Mesh,
    material: Material,
}

impl Spawner {
    /// A place on the floor for a new gem, away from the ball at `player`
    /// (if a few draws cannot find one, the last is taken: the ball then
    /// simply collects it).
    fn next_place(&mut self, player: Vec3) -> Vec3 {
        let limit = FLOOR_HALF - WALL - GEM_SIZE;
        let mut place = Vec3::ZERO;
        for _ in 0..8 {
            let x = (2.0 * self.rng.next_unit() - 1.0) * limit;
            let z = (2.0 * self.rng.next_unit() - 1.0) * limit;
            place = Vec3::new(x, GEM_HEIGHT, z);
            if flat_distance(place, player) >= SPAWN_CLEARANCE {
                break;
            }
        }
        place
    }

    /// Records a new gem at `place`.
    fn spawn_gem(&self, commands: &mut CommandBuffer, place: Vec3) {
        commands.spawn((
            Gem { age_s: 0.0 },
            Transform::from_translation(place).with_rotation_deg(GEM_TILT_DEG),
            self.mesh.clone(),
            self.material,
            Shading::Phong,
        ));
    }
}

/// A gem stands on a corner: the cube tilted so its long diagonal is upright.
const GEM_TILT_DEG: Vec3 = Vec3::new(45.0, 0.0, 35.264_39);

/// Distance in the floor's plane (heights differ: the ball rolls, gems float).
fn flat_distance(a: Vec3, b: Vec3) -> f32 {
    (a - b).with_y(0.0).length()
}

/// The ball's position, if there is a ball.
fn player_position(world: &mut World) -> Option<Vec3> {
    world
        .query_mut::<(&Transform, &Player)>()
        .into_iter()
        .next()
        .map(|(transform, _)| transform.translation)
}

/// A system: WASD or the arrows roll the ball at [`PLAYER_SPEED`], the same
/// speed on a diagonal, never past the walls.
fn move_player(world: &mut World, ctx: &Context) {
    let input = ctx.input;
    let x = input.axis(KeyCode::KeyA, KeyCode::KeyD)
        + input.axis(KeyCode::ArrowLeft, KeyCode::ArrowRight);
    let z =
        input.axis(KeyCode::KeyW, KeyCode::KeyS) + input.axis(KeyCode::ArrowUp, KeyCode::ArrowDown);
    let direction = Vec3::new(x.clamp(-1.0, 1.0), 0.0, z.clamp(-1.0, 1.0)).normalize_or_zero();
    if direction == Vec3::ZERO {
        return;
    }
    for (transform, _) in world.query_mut::<(&mut Transform, &Player)>() {
        let start = transform.translation;
        let mut end = start + direction * PLAYER_SPEED * ctx.time.dt;
        end.x = end.x.clamp(-PLAYER_LIMIT, PLAYER_LIMIT);
        end.z = end.z.clamp(-PLAYER_LIMIT, PLAYER_LIMIT);
        transform.translation = end;
        // Roll without slipping: turn about the axis across the motion by
        // the distance travelled over the radius.
        let travelled = end - start;
        if let Some(axis) = Vec3::Y.cross(travelled).try_normalize() {
            let angle = travelled.length() / PLAYER_RADIUS;
            transform.rotation =
                (Quat::from_axis_angle(axis, angle) * transform.rotation).normalize();
        }
    }
}

/// A system: gems turn about the vertical and bob up and down.
fn spin_gems(world: &mut World, ctx: &Context) {
    let tilt = Transform::default()
        .with_rotation_deg(GEM_TILT_DEG)
        .rotation;
    for (transform, gem) in world.query_mut::<(&mut Transform, &mut Gem)>() {
        gem.age_s += ctx.time.dt;
        transform.rotation = Quat::from_rotation_y(GEM_SPIN_RAD_PER_S * gem.age_s) * tilt;
        transform.translation.y = GEM_HEIGHT + GEM_BOB * (3.0 * gem.age_s).sin();
    }
}

/// A system: gems the ball touches are despawned and scored.
fn collect_gems(world: &mut World, ctx: &Context) {
    let Some(player) = player_position(world) else {
        return;
    };
    let mut collected = 0;
    for (entity, transform, _) in world.query::<(hecs::Entity, &Transform, &Gem)>().iter() {
        if flat_distance(transform.translation, player) < PICKUP_DISTANCE {
            ctx.commands().despawn(entity);
            collected += 1;
        }
    }
    for score in world.query_mut::<&mut Score>() {
        score.gems += collected;
    }
}

/// A system: every [`SPAWN_EVERY_S`] a new gem, unless [`MAX_GEMS`] are out.
fn spawn_gems(world: &mut World, ctx: &Context) {
    let player = player_position(world).unwrap_or(Vec3::ZERO);
    let mut out = world.query_mut::<&Gem>().into_iter().count();
    for spawner in world.query_mut::<&mut Spawner>() {
        spawner.next_in_s -= ctx.time.dt;
        while spawner.next_in_s <= 0.0 {
            spawner.next_in_s += SPAWN_EVERY_S;
            if out < MAX_GEMS {
                let place = spawner.next_place(player);
                spawner.spawn_gem(&mut ctx.commands(), place);
                out += 1;
            }
        }
    }
}

/// A system: the camera glides after the ball, looking at it from
/// [`CAMERA_OFFSET`]. The app runs with [`CameraControl::Scripted`], so
/// nothing else moves the camera.
fn follow_player(world: &mut World, ctx: &Context) {
    let Some(player) = player_position(world) else {
        return;
    };
    // The same glide for any step length: the gap shrinks by e^(−rate·t).
    let catch_up = 1.0 - (-CAMERA_FOLLOW_RATE * ctx.time.dt).exp();
    for (camera, _) in world.query_mut::<(&mut Camera, &FollowPlayer)>() {
        let target = camera.target().lerp(player.with_y(0.0), catch_up);
        let eye = target + CAMERA_OFFSET;
        let moved = Camera::new(
            eye,
            target,
            camera.up(),
            camera.projection(),
            camera.near(),
            camera.far(),
        );
        // The eye stays CAMERA_OFFSET away from the target: always valid.
        if let Ok(moved) = moved {
            *camera = moved;
        }
    }
}

/// A system: the score line says how many gems the ball has collected.
fn show_score(world: &mut World, _ctx: &Context) {
    for (score, line) in world.query_mut::<(&Score, &mut OverlayText)>() {
        line.text = score_text(score);
    }
}

fn score_text(score: &Score) -> String {
    format!("score {}", score.gems)
}

fn material(diffuse: Vec3, ks: f32, shininess: f32) -> Result<Material, FieldError> {
    Material::new(MaterialParams {
        ka: 0.2,
        kd: 0.75 - ks,
        ks,
        diffuse,
        specular: Vec3::ONE,
        shininess,
    })
}

/// The arena (floor, walls, lights), the ball, the first gems, the
/// spawner, the score and help lines, and the following camera.
fn build_world() -> Result<World, FieldError> {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(2.0 * FLOOR_HALF, 12)?),
        material(Vec3::new(0.35, 0.45, 0.55), 0.05, 8.0)?,
        Shading::Phong,
    ));
    let wall_mesh = Mesh::new(shapes::cube(1.0)?);
    let wall_material = material(Vec3::new(0.75, 0.7, 0.6), 0.05, 8.0)?;
    let middle = FLOOR_HALF - 0.5 * WALL;
    for (centre, long_along_x) in [
        (Vec3::new(0.0, 0.0, -middle), true),
        (Vec3::new(0.0, 0.0, middle), true),
        (Vec3::new(-middle, 0.0, 0.0), false),
        (Vec3::new(middle, 0.0, 0.0), false),
    ] {
        let scale = if long_along_x {
            Vec3::new(2.0 * FLOOR_HALF, 0.4, WALL)
        } else {
            Vec3::new(WALL, 0.4, 2.0 * FLOOR_HALF)
        };
        world.spawn((
            Transform::from_translation(centre.with_y(0.2)).with_scale(scale),
            wall_mesh.clone(),
            wall_material,
            Shading::Flat,
        ));
    }
    world.spawn((AmbientLight::new(Vec3::new(0.16, 0.17, 0.2))?,));
    let mut sun = DirectionalLight::new(Vec3::new(-0.45, -1.0, -0.35), Vec3::new(0.9, 0.86, 0.78))?;
    sun.shadows = LightShadows::new(true, 0.0)?
        .with_map_size(1024)?
        .with_filter(false, 3)?;
    world.spawn((sun,));

    // A coarse, flat-shaded sphere: its facets show the ball roll.
    world.spawn((
        Player,
        Transform::from_translation(Vec3::new(0.0, PLAYER_RADIUS, 0.0)),
        Mesh::new(shapes::sphere(PLAYER_RADIUS, 12)?),
        material(Vec3::new(0.9, 0.3, 0.2), 0.25, 32.0)?,
        Shading::Flat,
    ));

    let mut spawner = Spawner {
        rng: Lcg::new(SEED),
        // The first new gem comes soon, so even a short run sees one appear.
        next_in_s: 0.25,
        mesh: Mesh::new(shapes::cube(GEM_SIZE)?),
        material: material(Vec3::new(1.0, 0.8, 0.15), 0.2, 48.0)?,
    };
    let mut commands = CommandBuffer::new();
    for _ in 0..START_GEMS {
        let place = spawner.next_place(Vec3::ZERO);
        spawner.spawn_gem(&mut commands, place);
    }
    commands.run_on(&mut world);
    world.spawn((spawner,));

    let score = Score { gems: 0 };
    world.spawn((score, OverlayText::new(1, score_text(&score))));
    world.spawn((OverlayText::new(0, "WASD or arrows: roll onto the gems"),));

    let camera = Camera::new(
        CAMERA_OFFSET,
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 50.0 },
        0.1,
        f32::INFINITY,
    )?;
    world.spawn((camera, ActiveCamera, FollowPlayer));
    Ok(world)
}

fn main() -> ExitCode {
    let title = "Umbra - game";
    let world = match build_world() {
        Ok(world) => world,
        Err(error) => {
            eprintln!("{title}: error: {error}");
            return ExitCode::FAILURE;
        }
    };
    // The world already holds its active camera; `App::world` still wants
    // one (it is used only if the world has none).
    let Some(camera) = umbra::runtime::active_camera(&world) else {
        unreachable!("build_world spawns the active camera");
    };
    App::new(title)
        .world(world, camera, RenderSettings::default())
        .camera_control(CameraControl::Scripted)
        .system(move_player)
        .system(spin_gems)
        .system(collect_gems)
        .system(spawn_gems)
        .system(follow_player)
        .system(show_score)
        .args(RunArgs::from_env())
        .run_main()
}

#[cfg(test)]
mod tests {
    use umbra::runtime::{Input, System, Time, run_systems};

    use super::*;

    const SYSTEMS: [System; 6] = [
        move_player,
        spin_gems,
        collect_gems,
        spawn_gems,
        follow_player,
        show_score,
    ];
    const DT: f32 = 1.0 / 64.0;

    fn run(world: &mut World, input: &Input, systems: &[System], steps: u32) {
        for step in 0..steps {
            let time = Time {
                dt: DT,
                elapsed: f64::from(step) * f64::from(DT),
                step: u64::from(step),
                frame: u64::from(step),
            };
            run_systems(systems, world, &Context::new(input, time));
        }
    }

    fn gem_places(world: &mut World) -> Vec<Vec3> {
        let mut places: Vec<Vec3> = world
            .query_mut::<(&Transform, &Gem)>()
            .into_iter()
            .map(|(t, _)| t.translation.with_y(0.0))
            .collect();
        places.sort_by(|a, b| a.x.total_cmp(&b.x));
        places
    }

    fn score(world: &mut World) -> u32 {
        world.query_mut::<&Score>().into_iter().next().unwrap().gems
    }

    fn place_player(world: &mut World, at: Vec3) {
        for (transform, _) in world.query_mut::<(&mut Transform, &Player)>() {
            transform.translation = at;
        }
    }

    #[test]
    fn reaching_a_gem_despawns_it_and_scores() {
        let mut world = build_world().unwrap();
        let gems = gem_places(&mut world);
        assert_eq!(gems.len(), START_GEMS);
        // Put the ball just inside pick-up range of the first gem.
        let target = gems[0];
        place_player(
            &mut world,
            target + Vec3::new(0.9 * PICKUP_DISTANCE, PLAYER_RADIUS, 0.0),
        );
        run(
            &mut world,
            &Input::default(),
            &[collect_gems, show_score],
            1,
        );
        let left = gem_places(&mut world);
        assert_eq!(left.len(), START_GEMS - 1);
        assert!(!left.contains(&target));
        assert_eq!(score(&mut world), 1);
        let line = world
            .query_mut::<(&Score, &OverlayText)>()
            .into_iter()
            .next()
            .unwrap()
            .1
            .text
            .clone();
        assert_eq!(line, "score 1");
        // Just outside the range nothing happens.
        place_player(
            &mut world,
            left[0] + Vec3::new(0.0, 0.0, 1.1 * PICKUP_DISTANCE),
        );
        run(&mut world, &Input::default(), &[collect_gems], 1);
        assert_eq!(gem_places(&mut world).len(), START_GEMS - 1);
        assert_eq!(score(&mut world), 1);
    }

    #[test]
    fn gems_spin_about_the_vertical_at_their_rate() {
        let mut world = build_world().unwrap();
        let rotations = |world: &mut World| -> Vec<Quat> {
            world
                .query_mut::<(&Transform, &Gem)>()
                .into_iter()
                .map(|(t, _)| t.rotation)
                .collect()
        };
        run(&mut world, &Input::default(), &[spin_gems], 1);
        let before = rotations(&mut world);
        run(&mut world, &Input::default(), &[spin_gems], 8);
        let after = rotations(&mut world);
        for (a, b) in before.iter().zip(&after) {
            let turn = *b * a.inverse();
            let (axis, angle) = turn.to_axis_angle();
            assert!(axis.abs().dot(Vec3::Y) > 0.999, "{axis}");
            assert!(
                (angle - 8.0 * DT * GEM_SPIN_RAD_PER_S).abs() < 1e-4,
                "{angle}"
            );
        }
    }

    #[test]
    fn the_generator_is_deterministic_and_spread_over_the_unit_interval() {
        let draw = |seed| {
            let mut rng = Lcg::new(seed);
            (0..4000).map(|_| rng.next_unit()).collect::<Vec<f32>>()
        };
        let a = draw(SEED);
        assert_eq!(a, draw(SEED), "same seed, same numbers");
        assert_ne!(a, draw(SEED + 1), "another seed, other numbers");
        assert!(a.iter().all(|&u| (0.0..1.0).contains(&u)));
        // Every tenth of [0, 1) gets roughly its share.
        let mut buckets = [0u32; 10];
        for &u in &a {
            buckets[(u * 10.0) as usize] += 1;
        }
        assert!(
            buckets.iter().all(|&n| (300..500).contains(&n)),
            "{buckets:?}"
        );
    }

    #[test]
    fn gems_keep_coming_up_to_the_limit_and_the_same_each_run() {
        let play = || {
            let mut world = build_world().unwrap();
            run(&mut world, &Input::default(), &SYSTEMS, 64 * 30);
            gem_places(&mut world)
        };
        let places = play();
        assert_eq!(places.len(), MAX_GEMS);
        assert_eq!(places, play(), "the same gems every run");
        let limit = FLOOR_HALF - WALL;
        for place in &places {
            assert!(place.x.abs() < limit && place.z.abs() < limit, "{place}");
            assert!(
                flat_distance(*place, Vec3::ZERO) >= SPAWN_CLEARANCE,
                "{place}"
            );
        }
        // One second in: the first new gem (due at 0.25 s) has come.
        let mut world = build_world().unwrap();
        run(&mut world, &Input::default(), &SYSTEMS, 64);
        assert_eq!(gem_places(&mut world).len(), START_GEMS + 1);
    }

    #[test]
    fn the_ball_moves_at_its_speed_stops_at_the_wall_and_the_camera_follows() {
        let cases = [
            (KeyCode::KeyD, Vec3::X),
            (KeyCode::KeyA, Vec3::NEG_X),
            (KeyCode::KeyW, Vec3::NEG_Z),
            (KeyCode::ArrowDown, Vec3::Z),
        ];
        for (key, direction) in cases {
            let mut world = build_world().unwrap();
            let start = player_position(&mut world).unwrap();
            let mut input = Input::default();
            input.key_down(key);
            run(&mut world, &input, &[move_player], 32);
            let moved = player_position(&mut world).unwrap() - start;
            let expected = direction * PLAYER_SPEED * 32.0 * DT;
            assert!((moved - expected).length() < 1e-4, "{key:?}: {moved}");
            // Ten seconds on, it rests against the wall.
            run(&mut world, &input, &SYSTEMS, 640);
            let at = player_position(&mut world).unwrap();
            assert!(
                (at.dot(direction) - PLAYER_LIMIT).abs() < 1e-5,
                "{key:?}: {at}"
            );
            let camera = umbra::runtime::active_camera(&world).unwrap();
            assert!(
                flat_distance(camera.target(), at) < 0.05,
                "{key:?}: {}",
                camera.target()
            );
        }
        // A diagonal is no faster than a straight line.
        let mut world = build_world().unwrap();
        let mut input = Input::default();
        input.key_down(KeyCode::KeyW);
        input.key_down(KeyCode::KeyD);
        run(&mut world, &input, &[move_player], 32);
        let moved = player_position(&mut world).unwrap().with_y(0.0).length();
        assert!((moved - PLAYER_SPEED * 32.0 * DT).abs() < 1e-4, "{moved}");
    }
}
