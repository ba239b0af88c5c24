//! Animated lights on a scene built in code: a sun that crosses the sky
//! from a warm, low dawn to a white noon and sets into the night (an
//! ambient light keeps the night from going black), a lamp circling among
//! the objects, and a searchlight sweeping the floor. Every light casts
//! shadows — the sun and searchlight through 3×3 PCF maps, the lamp
//! through a cube map — and each can be switched off on its own.
//!
//! ```text
//! cargo run --release --example lights
//! cargo run --release --example lights -- --headless --frames 30 --fixed-dt 0.015625 --screenshot lights.png
//! ```
//!
//! | key | does |
//! |---|---|
//! | 1 / 2 / 3 | sun / lamp / searchlight shadows on or off |
//! | Space | stop or restart the clock |
//! | left-drag, wheel | orbit, zoom |
//!
//! The animation is plain functions of the scene clock ([`sun_at`],
//! [`lamp_at`], [`searchlight_at`]) and the systems only write their
//! results into the light components, so the tests below can check the
//! motion without rendering.

use std::f32::consts::TAU;
use std::process::ExitCode;

use glam::Vec3;
use umbra::runtime::hecs::World;
use umbra::runtime::{App, CameraControl, Context, KeyCode, OverlayText, RunArgs};
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, FieldError, LightShadows, Material,
    MaterialParams, Mesh, PointLight, Projection, RenderSettings, Shading, SpotCone, SpotLight,
    Transform, shapes,
};

/// Seconds of a whole day, sunrise to sunrise.
const DAY_S: f32 = 40.0;
/// Where the clock starts: a little after sunrise, so the first frames are
/// of a low morning sun.
const START_S: f32 = 0.07 * DAY_S;
/// The tilt of the sun's path away from the zenith (towards +z, the
/// camera's side), so that noon shadows still fall somewhere.
const SUN_PATH_TILT_RAD: f32 = 0.6;
/// Ambient light at night; the day adds [`DAY_AMBIENT`] on top.
const NIGHT_AMBIENT: Vec3 = Vec3::new(0.05, 0.06, 0.1);
/// The sky's extra ambient light at full day.
const DAY_AMBIENT: Vec3 = Vec3::new(0.07, 0.07, 0.06);
/// The sun's colour on the horizon and at its highest.
const SUN_LOW: Vec3 = Vec3::new(1.0, 0.42, 0.12);
const SUN_HIGH: Vec3 = Vec3::new(1.0, 0.95, 0.88);

/// The lamp's circle: centre, radius, and radians per second.
const LAMP_CENTRE: Vec3 = Vec3::new(0.0, 1.7, 0.0);
const LAMP_RADIUS: f32 = 3.2;
const LAMP_RAD_PER_S: f32 = 0.7;

/// The searchlight's mast top, and the seconds of one sweep there and back.
const SEARCHLIGHT_AT: Vec3 = Vec3::new(-5.5, 6.0, -4.5);
const SWEEP_S: f32 = 7.0;

/// The scene's own clock, which Space stops; all animation reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SceneClock {
    seconds: f32,
    running: bool,
}

/// The light an entity is, for the animation systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Sun,
    Lamp,
    Searchlight,
}

/// The key that switches a light's shadows, and the light's name on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ShadowToggle {
    key: KeyCode,
    key_label: &'static str,
    name: &'static str,
}

/// The sun at `seconds` on the clock: the unit direction its light travels
/// and its intensity (zero while it is below the horizon).
fn sun_at(seconds: f32) -> (Vec3, Vec3) {
    // Phase 0 is sunrise, ¼ noon, ½ sunset; the second half of the day is
    // night. The sun runs on a great circle: a unit vector for any angle.
    let angle = TAU * (seconds / DAY_S).rem_euclid(1.0);
    let to_sun = Vec3::new(
        angle.cos(),
        angle.sin() * SUN_PATH_TILT_RAD.cos(),
        angle.sin() * SUN_PATH_TILT_RAD.sin(),
    );
    let elevation_sin = to_sun.y;
    // Fades in just above the horizon; reddest there, whitest high up.
    let brightness = smoothstep(0.0, 0.25, elevation_sin);
    let colour = SUN_LOW.lerp(SUN_HIGH, smoothstep(0.0, 0.7, elevation_sin));
    (-to_sun, colour * brightness)
}

/// How much of the day's sky light there is at `seconds` (0 at night).
fn daylight_at(seconds: f32) -> f32 {
    let (direction, _) = sun_at(seconds);
    smoothstep(-0.1, 0.3, -direction.y)
}

/// The lamp's position at `seconds`: once round its circle every
/// `TAU / LAMP_RAD_PER_S` seconds.
fn lamp_at(seconds: f32) -> Vec3 {
    let angle = LAMP_RAD_PER_S * seconds;
    LAMP_CENTRE + LAMP_RADIUS * Vec3::new(angle.cos(), 0.0, angle.sin())
}

/// The searchlight's unit axis at `seconds`: its spot runs across the
/// floor and back, and drifts nearer and farther on a slower beat.
fn searchlight_at(seconds: f32) -> Vec3 {
    let phase = TAU * seconds / SWEEP_S;
    let spot_on_floor = Vec3::new(4.5 * phase.sin(), 0.0, 1.0 + 2.0 * (0.5 * phase).cos());
    (spot_on_floor - SEARCHLIGHT_AT).normalize()
}

/// 0 below `edge0`, 1 above `edge1`, a smooth S-curve between.
fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A system: advances the scene clock unless it is stopped; Space stops
/// and restarts it.
fn advance_clock(world: &mut World, ctx: &Context) {
    for (clock, line) in world.query_mut::<(&mut SceneClock, &mut OverlayText)>() {
        if ctx.input.pressed(KeyCode::Space) {
            clock.running = !clock.running;
        }
        if clock.running {
            clock.seconds += ctx.time.dt;
        }
        line.text = clock_text(clock);
    }
}

/// "time 07:12" as a 24-hour clock with sunrise at 06:00.
fn clock_text(clock: &SceneClock) -> String {
    let day_fraction = (clock.seconds / DAY_S).rem_euclid(1.0);
    let minutes = ((day_fraction * 24.0 + 6.0) * 60.0) as u32 % (24 * 60);
    let state = if clock.running { "" } else { " (stopped)" };
    format!(
        "time {:02}:{:02}{state}  Space stop/start",
        minutes / 60,
        minutes % 60
    )
}

/// The scene clock's reading (the start time if there is no clock).
fn clock_seconds(world: &mut World) -> f32 {
    world
        .query_mut::<&SceneClock>()
        .into_iter()
        .next()
        .map_or(START_S, |clock| clock.seconds)
}

/// A system: moves every light to where the clock says.
fn animate_lights(world: &mut World, _ctx: &Context) {
    let seconds = clock_seconds(world);
    let (sun_direction, sun_intensity) = sun_at(seconds);
    for (role, sun) in world.query_mut::<(&Role, &mut DirectionalLight)>() {
        if *role == Role::Sun {
            sun.direction = sun_direction;
            sun.intensity = sun_intensity;
        }
    }
    for ambient in world.query_mut::<&mut AmbientLight>() {
        ambient.intensity = NIGHT_AMBIENT + DAY_AMBIENT * daylight_at(seconds);
    }
    for (role, lamp) in world.query_mut::<(&Role, &mut PointLight)>() {
        if *role == Role::Lamp {
            lamp.position = lamp_at(seconds);
        }
    }
    for (role, spot) in world.query_mut::<(&Role, &mut SpotLight)>() {
        if *role == Role::Searchlight {
            spot.direction = searchlight_at(seconds);
        }
    }
}

/// A system: each light's key switches its shadows; its overlay line says
/// what they are now.
fn toggle_shadows(world: &mut World, ctx: &Context) {
    for (toggle, line, sun, lamp, spot) in world.query_mut::<(
        &ShadowToggle,
        &mut OverlayText,
        Option<&mut DirectionalLight>,
        Option<&mut PointLight>,
        Option<&mut SpotLight>,
    )>() {
        let shadows = match (sun, lamp, spot) {
            (Some(sun), _, _) => &mut sun.shadows,
            (_, Some(lamp), _) => &mut lamp.shadows,
            (_, _, Some(spot)) => &mut spot.shadows,
            _ => continue,
        };
        if ctx.input.pressed(toggle.key) {
            shadows.enabled = !shadows.enabled;
        }
        line.text = shadow_text(toggle, shadows.enabled);
    }
}

fn shadow_text(toggle: &ShadowToggle, enabled: bool) -> String {
    let state = if enabled { "on" } else { "off" };
    format!("{}  {:<12} shadows {state}", toggle.key_label, toggle.name)
}

/// Shadows on, hard-edged but smoothed by a 3×3 PCF (cheaper than soft
/// PCSS shadows, which this example is not about).
fn pcf_shadows(map_size: u32) -> Result<LightShadows, FieldError> {
    LightShadows::new(true, 0.0)?
        .with_map_size(map_size)?
        .with_filter(false, 3)
}

fn material(
    ka: f32,
    kd: f32,
    ks: f32,
    diffuse: Vec3,
    shininess: f32,
) -> Result<Material, FieldError> {
    Material::new(MaterialParams {
        ka,
        kd,
        ks,
        diffuse,
        specular: Vec3::ONE,
        shininess,
    })
}

/// The floor, a few objects, the three animated lights with their overlay
/// lines, the ambient light and the clock; and the camera.
fn build_scene() -> Result<(World, Camera), FieldError> {
    let mut world = World::new();

    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(16.0, 16)?),
        material(0.3, 0.65, 0.05, Vec3::new(0.55, 0.55, 0.5), 8.0)?,
        Shading::Phong,
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-2.0, 0.8, 0.2)),
        Mesh::new(shapes::sphere(0.8, 32)?),
        material(0.15, 0.45, 0.4, Vec3::new(0.85, 0.22, 0.18), 60.0)?,
        Shading::Phong,
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.6, 0.6, -1.0))
            .with_rotation_deg(Vec3::new(0.0, 30.0, 0.0)),
        Mesh::new(shapes::cube(1.2)?),
        material(0.15, 0.75, 0.1, Vec3::new(0.3, 0.75, 0.35), 16.0)?,
        Shading::Phong,
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.6, 0.75, 2.0))
            .with_rotation_deg(Vec3::new(70.0, 0.0, 0.0)),
        Mesh::new(shapes::torus(0.6, 0.22, 36, 16)?),
        material(0.15, 0.55, 0.3, Vec3::new(0.95, 0.75, 0.2), 40.0)?,
        Shading::Gouraud,
    ));
    // Four pillars: tall casters whose shadows show each light's direction.
    let pillar = Mesh::new(shapes::cube(1.0)?);
    let stone = material(0.2, 0.7, 0.1, Vec3::new(0.7, 0.68, 0.62), 12.0)?;
    for (x, z) in [(-4.5, -3.0), (4.5, -3.0), (-4.5, 3.5), (4.5, 3.5)] {
        world.spawn((
            Transform::from_translation(Vec3::new(x, 1.25, z))
                .with_scale(Vec3::new(0.45, 2.5, 0.45)),
            pillar.clone(),
            stone,
            Shading::Flat,
        ));
    }

    world.spawn((AmbientLight::new(NIGHT_AMBIENT)?,));
    let (sun_direction, sun_intensity) = sun_at(START_S);
    let mut sun = DirectionalLight::new(sun_direction, Vec3::ONE)?;
    sun.intensity = sun_intensity;
    sun.shadows = pcf_shadows(1024)?;
    let mut lamp = PointLight::new(
        lamp_at(START_S),
        Vec3::new(1.3, 0.75, 0.4),
        Attenuation::new(1.0, 0.3)?,
    )?;
    lamp.shadows = pcf_shadows(512)?;
    let mut searchlight = SpotLight::new(
        SEARCHLIGHT_AT,
        searchlight_at(START_S),
        Vec3::new(0.7, 0.9, 1.8),
        Attenuation::new(1.0, 0.04)?,
        SpotCone::new(11.0, 30.0)?,
    )?;
    searchlight.shadows = pcf_shadows(1024)?;

    let toggle = |key, key_label, name| ShadowToggle {
        key,
        key_label,
        name,
    };
    let sun_toggle = toggle(KeyCode::Digit1, "1", "sun");
    let lamp_toggle = toggle(KeyCode::Digit2, "2", "lamp");
    let spot_toggle = toggle(KeyCode::Digit3, "3", "searchlight");
    world.spawn((
        sun,
        Role::Sun,
        sun_toggle,
        OverlayText::new(1, shadow_text(&sun_toggle, true)),
    ));
    world.spawn((
        lamp,
        Role::Lamp,
        lamp_toggle,
        OverlayText::new(2, shadow_text(&lamp_toggle, true)),
    ));
    world.spawn((
        searchlight,
        Role::Searchlight,
        spot_toggle,
        OverlayText::new(3, shadow_text(&spot_toggle, true)),
    ));
    let clock = SceneClock {
        seconds: START_S,
        running: true,
    };
    world.spawn((clock, OverlayText::new(0, clock_text(&clock))));

    let camera = Camera::new(
        Vec3::new(0.0, 6.0, 11.0),
        Vec3::new(0.0, 0.6, 0.0),
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 45.0 },
        0.1,
        f32::INFINITY,
    )?;
    Ok((world, camera))
}

fn main() -> ExitCode {
    let title = "Umbra - lights";
    let (world, camera) = match build_scene() {
        Ok(scene) => scene,
        Err(error) => {
            eprintln!("{title}: error: {error}");
            return ExitCode::FAILURE;
        }
    };
    let settings = RenderSettings {
        background: Vec3::new(0.01, 0.012, 0.02),
        ..RenderSettings::default()
    };
    App::new(title)
        .world(world, camera, settings)
        .camera_control(CameraControl::Orbit)
        .system(advance_clock)
        .system(animate_lights)
        .system(toggle_shadows)
        .args(RunArgs::from_env())
        .run_main()
}

#[cfg(test)]
mod tests {
    use umbra::runtime::{Input, Time, run_systems};

    use super::*;

    const SYSTEMS: [umbra::runtime::System; 3] = [advance_clock, animate_lights, toggle_shadows];

    fn step(world: &mut World, input: &Input, dt: f32) {
        let ctx = Context::new(
            input,
            Time {
                dt,
                ..Time::default()
            },
        );
        run_systems(&SYSTEMS, world, &ctx);
    }

    /// Times spread over three days, including negative ones.
    fn times() -> impl Iterator<Item = f32> {
        (-50..250).map(|i| i as f32 * DAY_S / 97.0)
    }

    #[test]
    fn the_sun_direction_is_always_a_unit_vector_and_dark_below_the_horizon() {
        for t in times() {
            let (direction, intensity) = sun_at(t);
            assert!(
                (direction.length() - 1.0).abs() < 1e-5,
                "t = {t}: {direction}"
            );
            assert!(intensity.min_element() >= 0.0, "t = {t}: {intensity}");
            // The light travels upwards when the sun is under the horizon.
            if direction.y >= 0.0 {
                assert_eq!(intensity, Vec3::ZERO, "t = {t}: night must be dark");
            }
        }
        // Noon (a quarter day after sunrise) is bright, midnight dark.
        assert!(sun_at(0.25 * DAY_S).1.min_element() > 0.5);
        assert_eq!(sun_at(0.75 * DAY_S).1, Vec3::ZERO);
        // The sun rises on one side and sets on the other.
        assert!(sun_at(0.05 * DAY_S).0.x < 0.0 && sun_at(0.45 * DAY_S).0.x > 0.0);
    }

    #[test]
    fn a_low_sun_is_warmer_than_a_high_one() {
        let ratio = |t: f32| {
            let (_, i) = sun_at(t);
            i.x / i.z
        };
        let low = ratio(0.04 * DAY_S);
        let high = ratio(0.25 * DAY_S);
        assert!(low > 2.0 * high, "low {low}, high {high}");
    }

    #[test]
    fn the_night_keeps_an_ambient_light() {
        let (mut world, _) = build_scene().unwrap();
        for clock in world.query_mut::<&mut SceneClock>() {
            clock.seconds = 0.75 * DAY_S;
        }
        step(&mut world, &Input::default(), 0.0);
        let ambient = world
            .query_mut::<&AmbientLight>()
            .into_iter()
            .next()
            .unwrap()
            .intensity;
        assert!(ambient.min_element() > 0.0, "{ambient}");
        let sun = world
            .query_mut::<&DirectionalLight>()
            .into_iter()
            .next()
            .unwrap()
            .intensity;
        assert_eq!(sun, Vec3::ZERO);
        // And the day adds sky light to it.
        assert!(NIGHT_AMBIENT.x + DAY_AMBIENT.x * daylight_at(0.25 * DAY_S) > ambient.x + 0.05);
    }

    #[test]
    fn the_lamp_circles_and_the_searchlight_sweeps_downwards() {
        let mut previous = lamp_at(-1.0);
        for t in times() {
            let lamp = lamp_at(t);
            let offset = lamp - LAMP_CENTRE;
            assert!(offset.y.abs() < 1e-6);
            assert!(
                (offset.length() - LAMP_RADIUS).abs() < 1e-4,
                "t = {t}: {lamp}"
            );
            assert!(lamp.distance(previous) > 0.0, "it moves");
            previous = lamp;
            let axis = searchlight_at(t);
            assert!(
                (axis.length() - 1.0).abs() < 1e-5 && axis.y < -0.3,
                "t = {t}: {axis}"
            );
        }
        // Half a sweep apart, the beam points to opposite sides.
        let a = searchlight_at(0.25 * SWEEP_S);
        let b = searchlight_at(0.75 * SWEEP_S);
        let hit_x = |axis: Vec3| SEARCHLIGHT_AT.x - SEARCHLIGHT_AT.y * axis.x / axis.y;
        assert!(
            hit_x(a) > 3.0 && hit_x(b) < -3.0,
            "{} {}",
            hit_x(a),
            hit_x(b)
        );
    }

    /// Each light's shadows, in the order sun, lamp, searchlight.
    fn shadow_states(world: &mut World) -> [bool; 3] {
        let sun = world
            .query_mut::<&DirectionalLight>()
            .into_iter()
            .next()
            .unwrap()
            .shadows
            .enabled;
        let lamp = world
            .query_mut::<&PointLight>()
            .into_iter()
            .next()
            .unwrap()
            .shadows
            .enabled;
        let spot = world
            .query_mut::<&SpotLight>()
            .into_iter()
            .next()
            .unwrap()
            .shadows
            .enabled;
        [sun, lamp, spot]
    }

    fn overlay(world: &mut World) -> Vec<String> {
        let mut lines: Vec<(i32, String)> = world
            .query_mut::<&OverlayText>()
            .into_iter()
            .map(|line| (line.order, line.text.clone()))
            .collect();
        lines.sort();
        lines.into_iter().map(|(_, text)| text).collect()
    }

    #[test]
    fn each_key_toggles_its_own_lights_shadows_and_says_so() {
        let cases = [
            (KeyCode::Digit1, [false, true, true]),
            (KeyCode::Digit2, [true, false, true]),
            (KeyCode::Digit3, [true, true, false]),
            (KeyCode::KeyX, [true, true, true]),
        ];
        for (key, expected) in cases {
            let (mut world, _) = build_scene().unwrap();
            assert_eq!(shadow_states(&mut world), [true; 3]);
            let mut input = Input::default();
            input.key_down(key);
            step(&mut world, &input, 0.01);
            assert_eq!(shadow_states(&mut world), expected, "{key:?}");
            let lines = overlay(&mut world);
            for (i, enabled) in expected.into_iter().enumerate() {
                let line = &lines[i + 1];
                let state = if enabled { "shadows on" } else { "shadows off" };
                assert!(line.starts_with(&(i + 1).to_string()), "{line}");
                assert!(line.ends_with(state), "{key:?}: {line}");
            }
            // Held down, it does not toggle again; pressed again, it does.
            input.end_frame();
            step(&mut world, &input, 0.01);
            assert_eq!(shadow_states(&mut world), expected, "{key:?} held");
            input.key_up(key);
            input.end_frame();
            input.key_down(key);
            step(&mut world, &input, 0.01);
            assert_eq!(shadow_states(&mut world), [true; 3], "{key:?} twice");
        }
    }

    #[test]
    fn space_stops_the_clock_and_the_lights_with_it() {
        let (mut world, _) = build_scene().unwrap();
        let mut input = Input::default();
        step(&mut world, &input, 0.5);
        assert!((clock_seconds(&mut world) - (START_S + 0.5)).abs() < 1e-5);
        input.key_down(KeyCode::Space);
        step(&mut world, &input, 0.5);
        let stopped_at = clock_seconds(&mut world);
        let lamp = world
            .query_mut::<&PointLight>()
            .into_iter()
            .next()
            .unwrap()
            .position;
        input.end_frame();
        step(&mut world, &input, 0.5);
        assert_eq!(clock_seconds(&mut world), stopped_at);
        let still = world
            .query_mut::<&PointLight>()
            .into_iter()
            .next()
            .unwrap()
            .position;
        assert_eq!(lamp, still);
        assert!(overlay(&mut world)[0].contains("(stopped)"));
    }

    #[test]
    fn the_clock_reads_sunrise_noon_and_midnight() {
        let text = |fraction: f32| {
            clock_text(&SceneClock {
                seconds: fraction * DAY_S,
                running: true,
            })
        };
        assert!(text(0.0).starts_with("time 06:00"), "{}", text(0.0));
        assert!(text(0.25).starts_with("time 12:00"), "{}", text(0.25));
        assert!(text(0.75).starts_with("time 00:00"), "{}", text(0.75));
    }
}
