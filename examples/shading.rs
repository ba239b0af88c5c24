//! Flat, Gouraud and Phong shading side by side, with what each costs.
//!
//! The same torus three times, left to right flat, Gouraud and Phong (a
//! [`Shading`] component per entity), turning slowly under a key light
//! and a point light placed for highlights. Flat fills each triangle with
//! one colour, Gouraud interpolates lit vertex colours (its highlight
//! smears along the triangles), Phong lights every pixel.
//!
//! ```text
//! cargo run --release --example shading
//! cargo run --release --example shading -- --headless --frames 30 --fixed-dt 0.015625 --screenshot shading.png
//! ```
//!
//! The costs on screen are **measured, not guessed**: before the window
//! opens, each torus is rendered alone, at the window's size and thread
//! count, with an offscreen [`Renderer`] — [`RENDERS`] timed frames after
//! one warm-up — and the median of an empty frame (the same lights, no
//! object: gathering and clearing) is subtracted from the median of each.
//! The figures therefore depend on the machine, the build profile and the
//! size; a release build at 1280×720 is the one to quote.
//!
//! Left-drag orbits, the wheel zooms. (F2 overrides every object's shading
//! at once; the labels keep describing the objects' own modes.)

use std::process::ExitCode;
use std::time::Instant;

use glam::{Quat, Vec3};
use umbra::raster::Framebuffer;
use umbra::runtime::hecs::World;
use umbra::runtime::{App, CameraControl, Context, OverlayText, RunArgs};
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, FieldError, Material, MaterialParams,
    Mesh, PointLight, Projection, RenderSettings, Shading, Transform, shapes,
};
use umbra::shade::{RenderOptions, Renderer};

/// Timed renders per measurement (after one untimed warm-up).
const RENDERS: usize = 5;
/// The three objects: shading mode and x position.
const OBJECTS: [(Shading, f32); 3] = [
    (Shading::Flat, -2.7),
    (Shading::Gouraud, 0.0),
    (Shading::Phong, 2.7),
];
/// How fast the tori turn about the vertical.
const TURN_RAD_PER_S: f32 = 0.4;
/// The tori's tilt towards the camera, so their holes show.
const TILT_DEG: Vec3 = Vec3::new(60.0, 0.0, 0.0);

/// The objects turn: each knows its resting orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Turning {
    rest: Quat,
}

/// A system: every [`Turning`] object turns about the world's vertical.
fn turn_objects(world: &mut World, ctx: &Context) {
    let angle = TURN_RAD_PER_S * (ctx.time.elapsed as f32 + ctx.time.dt);
    for (transform, turning) in world.query_mut::<(&mut Transform, &Turning)>() {
        transform.rotation = Quat::from_rotation_y(angle) * turning.rest;
    }
}

/// The lights every measurement and the shown scene share.
fn spawn_lights(world: &mut World) -> Result<(), FieldError> {
    world.spawn((AmbientLight::new(Vec3::splat(0.1))?,));
    world.spawn((DirectionalLight::new(
        Vec3::new(-0.5, -0.8, -0.6),
        Vec3::new(0.8, 0.78, 0.72),
    )?,));
    world.spawn((PointLight::new(
        Vec3::new(0.5, 2.5, 3.5),
        Vec3::new(0.7, 0.7, 0.8),
        Attenuation::new(1.0, 0.1)?,
    )?,));
    Ok(())
}

/// One torus at `x` shaded with `shading`.
fn spawn_object(world: &mut World, shading: Shading, x: f32) -> Result<(), FieldError> {
    let transform = Transform::from_translation(Vec3::new(x, 0.0, 0.0)).with_rotation_deg(TILT_DEG);
    world.spawn((
        transform,
        Turning {
            rest: transform.rotation,
        },
        Mesh::new(shapes::torus(0.9, 0.38, 32, 16)?),
        Material::new(MaterialParams {
            ka: 0.15,
            kd: 0.5,
            ks: 0.35,
            diffuse: Vec3::new(0.25, 0.5, 0.9),
            specular: Vec3::ONE,
            shininess: 40.0,
        })?,
        shading,
    ));
    Ok(())
}

/// The lights and the given objects.
fn build_world(objects: &[(Shading, f32)]) -> Result<World, FieldError> {
    let mut world = World::new();
    spawn_lights(&mut world)?;
    for &(shading, x) in objects {
        spawn_object(&mut world, shading, x)?;
    }
    Ok(world)
}

fn camera() -> Result<Camera, FieldError> {
    Camera::new(
        Vec3::new(0.0, 1.2, 7.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 45.0 },
        0.1,
        f32::INFINITY,
    )
}

/// The median of `samples` (the mean of the middle two for an even count);
/// `None` for no samples.
fn median(samples: &mut [f64]) -> Option<f64> {
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(samples[n / 2]),
        _ => Some(0.5 * (samples[n / 2 - 1] + samples[n / 2])),
    }
}

/// Median milliseconds of `renders` frames of `world` (after one warm-up).
fn median_frame_ms(
    world: &World,
    camera: &Camera,
    framebuffer: &mut Framebuffer,
    options: &RenderOptions,
    renders: usize,
) -> f64 {
    let mut renderer = Renderer::default();
    // The first frame builds the thread pool and grows the buffers.
    renderer.render(world, camera, framebuffer, options);
    let mut samples: Vec<f64> = (0..renders.max(1))
        .map(|_| {
            let start = Instant::now();
            renderer.render(world, camera, framebuffer, options);
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(&mut samples).unwrap_or(0.0)
}

/// What each object costs alone, in milliseconds per frame, in the order of
/// [`OBJECTS`]: the median frame with only that object, less the median
/// empty frame.
fn measure_costs(
    (width, height): (u32, u32),
    threads: usize,
    renders: usize,
) -> Result<[f64; 3], Box<dyn std::error::Error>> {
    let camera = camera()?;
    let mut framebuffer = Framebuffer::new(width, height)?;
    let options = RenderOptions {
        threads: Some(threads),
        ..RenderOptions::default()
    };
    let empty = build_world(&[])?;
    let baseline = median_frame_ms(&empty, &camera, &mut framebuffer, &options, renders);
    let mut costs = [0.0; 3];
    for (cost, object) in costs.iter_mut().zip(OBJECTS) {
        let world = build_world(&[object])?;
        let frame = median_frame_ms(&world, &camera, &mut framebuffer, &options, renders);
        *cost = (frame - baseline).max(0.0);
    }
    Ok(costs)
}

/// "flat 2.1 ms | gouraud 3.0 ms | phong 9.8 ms".
fn cost_label(costs: &[f64; 3]) -> String {
    OBJECTS
        .iter()
        .zip(costs)
        .map(|((shading, _), ms)| format!("{} {ms:.1} ms", shading.name()))
        .collect::<Vec<_>>()
        .join(" | ")
}

fn main() -> ExitCode {
    let title = "Umbra - shading";
    let args = RunArgs::from_env();
    // The same thread count the app will render with.
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |n| n as usize,
    );
    let costs = match measure_costs(args.size, threads, RENDERS) {
        Ok(costs) => costs,
        Err(error) => {
            eprintln!("{title}: error: {error}");
            return ExitCode::FAILURE;
        }
    };
    let label = cost_label(&costs);
    println!("{title}: {label}");
    let (world, camera) = match build_world(&OBJECTS).and_then(|w| Ok((w, camera()?))) {
        Ok(scene) => scene,
        Err(error) => {
            eprintln!("{title}: error: {error}");
            return ExitCode::FAILURE;
        }
    };
    let mut world = world;
    let (width, height) = args.size;
    world.spawn((OverlayText::new(0, "left to right: flat, gouraud, phong"),));
    world.spawn((OverlayText::new(1, label),));
    world.spawn((OverlayText::new(
        2,
        format!(
            "measured: each alone, median of {RENDERS} renders at {width}x{height}, {threads} threads"
        ),
    ),));
    App::new(title)
        .world(world, camera, RenderSettings::default())
        .camera_control(CameraControl::Orbit)
        .system(turn_objects)
        .args(args)
        .run_main()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_is_the_middle_sample() {
        let cases: [(&[f64], Option<f64>); 5] = [
            (&[], None),
            (&[4.0], Some(4.0)),
            (&[9.0, 1.0, 5.0], Some(5.0)),
            (&[3.0, 1.0, 100.0, 2.0], Some(2.5)),
            (&[7.0, 7.0, 0.5, 7.0, 1e9], Some(7.0)),
        ];
        for (samples, expected) in cases {
            assert_eq!(median(&mut samples.to_vec()), expected, "{samples:?}");
        }
    }

    #[test]
    fn the_measurement_gives_a_finite_cost_per_mode_and_a_label_for_each() {
        let costs = measure_costs((64, 36), 1, 3).unwrap();
        assert!(
            costs.iter().all(|ms| ms.is_finite() && *ms >= 0.0),
            "{costs:?}"
        );
        let label = cost_label(&[2.06, 3.0, 9.76]);
        assert_eq!(label, "flat 2.1 ms | gouraud 3.0 ms | phong 9.8 ms");
    }

    #[test]
    fn each_measured_world_holds_one_object_of_its_mode() {
        for object in OBJECTS {
            let mut world = build_world(&[object]).unwrap();
            let modes: Vec<Shading> = world.query_mut::<&Shading>().into_iter().copied().collect();
            assert_eq!(modes, [object.0]);
        }
        let mut shown = build_world(&OBJECTS).unwrap();
        assert_eq!(shown.query_mut::<&Mesh>().into_iter().count(), 3);
    }

    #[test]
    fn the_objects_turn_about_the_vertical() {
        let mut world = build_world(&OBJECTS).unwrap();
        let input = umbra::runtime::Input::default();
        let time = umbra::runtime::Time {
            dt: 0.25,
            elapsed: 1.0,
            ..Default::default()
        };
        turn_objects(&mut world, &Context::new(&input, time));
        for (transform, turning) in world.query_mut::<(&Transform, &Turning)>() {
            let (axis, angle) = (transform.rotation * turning.rest.inverse()).to_axis_angle();
            assert!(axis.abs().dot(Vec3::Y) > 0.999, "{axis}");
            assert!((angle - 1.25 * TURN_RAD_PER_S).abs() < 1e-5, "{angle}");
        }
    }
}
