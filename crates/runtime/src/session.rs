//! One running scene, independent of any window: the world and its
//! systems on the fixed-step clock, the renderer, the presented image and
//! its overlay. The window driver and the headless driver both feed it
//! time and input and take its pixels, so a headless run computes exactly
//! the frames a window would show.

use std::path::Path;
use std::time::{Duration, Instant};

use hecs::World;
use umbra_raster::Framebuffer;
use umbra_scene::{Camera, Encoding, RenderSettings};
use umbra_shade::{FrameInputs, FrameStats, RenderOptions, Renderer, encode_xrgb8888_into};

use crate::camera::active_camera;
use crate::context::{Context, System, Time, run_systems};
use crate::error::RuntimeError;
use crate::fixed_step::FixedStep;
use crate::input::{Input, KeyCode};
use crate::overlay::{GLYPH, OverlayText, draw_lines, wrap_items};
use crate::quality::{KeyAction, Quality};
use crate::report::FrameLog;

/// Fixed steps per second of simulated time.
pub const STEP_RATE_HZ: f64 = 64.0;
/// Most fixed steps one displayed frame may run (see [`FixedStep`]).
pub const MAX_STEPS_PER_FRAME: u32 = 8;

/// Frames the frame-rate figure averages over.
const FPS_WINDOW: usize = 32;

/// Text colour of the overlay.
const OVERLAY_COLOR: u32 = 0x00f0_f0a0;
/// Colour of lines that systems write ([`OverlayText`]).
const HUD_COLOR: u32 = 0x00ff_ffff;

/// A scene running: see the module documentation.
pub struct Session {
    title: String,
    world: World,
    systems: Vec<System>,
    clock: FixedStep,
    input: Input,
    step: u64,
    elapsed: f64,
    frame: u64,
    settings: RenderSettings,
    quality: Quality,
    max_threads: usize,
    renderer: Renderer,
    framebuffer: Option<Framebuffer>,
    pixels: Vec<u32>,
    size: (u32, u32),
    camera: Camera,
    stats: FrameStats,
    encode_ms: f64,
    present_ms: f64,
    ui_scale: u32,
    last_frame_start: Option<Instant>,
    frame_times: [f64; FPS_WINDOW],
    /// What the last rendered frame was rendered from and with.
    inputs: FrameInputs,
    rendered_inputs: FrameInputs,
    rendered_with: Option<(RenderOptions, Encoding)>,
    /// The last rendered image without the overlay.
    scene_pixels: Vec<u32>,
    drawn_lines: OverlayLines,
    last_outcome: FrameOutcome,
    rendered: u64,
    /// Per-frame records, when `--stats` asked for them.
    log: Option<FrameLog>,
    /// Every frame's duration (start to next start), seconds, for the
    /// summary on exit; at most [`FRAME_LOG_LEN`].
    frame_log: Vec<f32>,
}

/// Frames whose durations are kept for the summary (about 4 hours at 60 Hz).
const FRAME_LOG_LEN: usize = 1 << 20;

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("title", &self.title)
            .field("frame", &self.frame)
            .field("step", &self.step)
            .field("size", &self.size)
            .field("quality", &self.quality)
            .finish_non_exhaustive()
    }
}

impl Session {
    /// A session over `world`, seen by `camera` until a system changes the
    /// [`ActiveCamera`](crate::ActiveCamera), with `systems` run in order
    /// on every fixed step.
    pub fn new(
        title: impl Into<String>,
        world: World,
        camera: Camera,
        settings: RenderSettings,
        systems: Vec<System>,
        quality: Quality,
    ) -> Self {
        let max_threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self {
            title: title.into(),
            world,
            systems,
            clock: FixedStep::new(STEP_RATE_HZ, MAX_STEPS_PER_FRAME),
            input: Input::default(),
            step: 0,
            elapsed: 0.0,
            frame: 0,
            settings,
            quality,
            max_threads,
            renderer: Renderer::default(),
            framebuffer: None,
            pixels: Vec::new(),
            size: (0, 0),
            camera,
            stats: FrameStats::default(),
            encode_ms: 0.0,
            present_ms: 0.0,
            ui_scale: 1,
            last_frame_start: None,
            frame_times: [0.0; FPS_WINDOW],
            frame_log: Vec::new(),
            inputs: FrameInputs::default(),
            rendered_inputs: FrameInputs::default(),
            rendered_with: None,
            scene_pixels: Vec::new(),
            drawn_lines: OverlayLines::default(),
            last_outcome: FrameOutcome::Unchanged,
            rendered: 0,
            log: None,
        }
    }

    /// The window title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The world the systems run on.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The input state the window fills in.
    pub fn input_mut(&mut self) -> &mut Input {
        &mut self.input
    }

    /// The live quality settings.
    pub fn quality(&self) -> &Quality {
        &self.quality
    }

    /// Displayed frames so far.
    pub fn frame(&self) -> u64 {
        self.frame
    }

    /// The statistics of the last rendered frame.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// A key went down (not a repeat): quality keys act at once; every key
    /// also reaches the systems through [`Input`].
    pub fn press(&mut self, key: KeyCode) -> KeyAction {
        self.quality.press(key, self.max_threads)
    }

    /// Text scale for the overlay from the window's scale factor.
    pub fn set_scale_factor(&mut self, scale_factor: f64) {
        self.ui_scale = if scale_factor.is_finite() {
            scale_factor.round().clamp(1.0, 4.0) as u32
        } else {
            1
        };
    }

    /// Records how long presenting the last image took, for the overlay.
    pub fn set_present_time(&mut self, present: Duration) {
        self.present_ms = present.as_secs_f64() * 1e3;
    }

    /// Advances simulated time by `dt`: runs every fixed step now due,
    /// each system in order, then forgets the input's presses, motion and
    /// wheel once a step has seen them (a press between two steps waits
    /// for the next one, and is seen exactly once).
    pub fn update(&mut self, dt: Duration) {
        let steps = self.clock.advance(dt);
        let step_seconds = self.clock.step().as_secs_f64();
        for _ in 0..steps {
            let time = Time {
                dt: step_seconds as f32,
                elapsed: self.elapsed,
                step: self.step,
                frame: self.frame,
            };
            let ctx = Context::new(&self.input, time);
            run_systems(&self.systems, &mut self.world, &ctx);
            drop(ctx);
            self.input.end_frame();
            self.step += 1;
            self.elapsed = self.step as f64 * step_seconds;
        }
    }

    /// Shows the world at `width` × `height`: renders it if anything the
    /// image depends on changed since the last rendered frame — the
    /// components the renderer reads, the camera, the size or a quality
    /// setting ([`FrameInputs`]) — and otherwise keeps the last image.
    /// The overlay is redrawn when its text changed. The image is then
    /// [`Session::pixels`].
    pub fn render(&mut self, width: u32, height: u32) -> Result<FrameOutcome, RuntimeError> {
        let start = Instant::now();
        if self.size != (width, height) || self.framebuffer.is_none() {
            let framebuffer =
                Framebuffer::new(width, height).map_err(|source| RuntimeError::Framebuffer {
                    width,
                    height,
                    source,
                })?;
            self.framebuffer = Some(framebuffer);
            let pixels = width as usize * height as usize;
            self.pixels = vec![0; pixels];
            self.scene_pixels = vec![0; pixels];
            self.size = (width, height);
            self.rendered_with = None;
        }
        let Some(framebuffer) = self.framebuffer.as_mut() else {
            unreachable!("the framebuffer was made above");
        };
        if let Some(camera) = active_camera(&self.world) {
            self.camera = camera;
        }
        let options = self.quality.render_options(self.settings.background);
        let encoding = self.quality.encoding(self.settings.encoding);
        self.inputs.capture(&self.world, &self.camera);
        let current = !options.exhaustive
            && self.rendered_with == Some((options, encoding))
            && self.inputs == self.rendered_inputs;
        let mut outcome = FrameOutcome::Unchanged;
        if !current {
            // Frame rate over consecutive rendered frames only: an idle
            // stretch is not a slow frame.
            if let Some(last) = self.last_frame_start.replace(start)
                && self.last_outcome == FrameOutcome::Rendered
            {
                let seconds = start.duration_since(last).as_secs_f64();
                self.frame_times[self.frame_log.len() % FPS_WINDOW] = seconds;
                if self.frame_log.len() < FRAME_LOG_LEN {
                    self.frame_log.push(seconds as f32);
                }
            }
            self.stats = self
                .renderer
                .render(&self.world, &self.camera, framebuffer, &options);
            let encode_start = Instant::now();
            encode_xrgb8888_into(framebuffer, encoding, &mut self.scene_pixels);
            self.encode_ms = encode_start.elapsed().as_secs_f64() * 1e3;
            std::mem::swap(&mut self.inputs, &mut self.rendered_inputs);
            self.rendered_with = Some((options, encoding));
            self.rendered += 1;
            outcome = FrameOutcome::Rendered;
        }
        let lines = self.overlay_lines();
        if outcome == FrameOutcome::Rendered || lines != self.drawn_lines {
            self.pixels.copy_from_slice(&self.scene_pixels);
            self.draw_overlay(&lines);
            self.drawn_lines = lines;
            if outcome == FrameOutcome::Unchanged {
                outcome = FrameOutcome::OverlayRedrawn;
            }
        }
        self.last_outcome = outcome;
        if let Some(log) = &mut self.log {
            log.record(self.frame, outcome, &self.stats);
        }
        self.frame += 1;
        Ok(outcome)
    }

    /// Whether [`Session::render`] at this size would keep the last image
    /// and overlay (nothing to present).
    pub fn is_current(&mut self, width: u32, height: u32) -> bool {
        if self.size != (width, height) || self.framebuffer.is_none() {
            return false;
        }
        let camera = active_camera(&self.world).unwrap_or(self.camera);
        let options = self.quality.render_options(self.settings.background);
        let encoding = self.quality.encoding(self.settings.encoding);
        self.inputs.capture(&self.world, &camera);
        !options.exhaustive
            && self.rendered_with == Some((options, encoding))
            && self.inputs == self.rendered_inputs
            && self.overlay_lines() == self.drawn_lines
    }

    /// Counts a frame in which nothing changed without calling
    /// [`Session::render`] (the window keeps showing the last image).
    pub fn skip_frame(&mut self) {
        self.last_outcome = FrameOutcome::Unchanged;
        if let Some(log) = &mut self.log {
            log.record(self.frame, FrameOutcome::Unchanged, &self.stats);
        }
        self.frame += 1;
    }

    /// Starts keeping a record of every frame ([`Session::frame_log`]).
    pub fn keep_frame_log(&mut self) {
        self.log.get_or_insert_with(FrameLog::default);
    }

    /// The record of every frame since [`Session::keep_frame_log`].
    pub fn frame_log(&self) -> Option<&FrameLog> {
        self.log.as_ref()
    }

    /// Writes the frame record to `path` as JSON, if one is kept.
    pub fn write_frame_log(&self, path: &Path) -> Result<(), RuntimeError> {
        let Some(log) = &self.log else {
            return Ok(());
        };
        umbra_assets::write_text(path, &log.to_json())?;
        Ok(())
    }

    /// How the last frame was made.
    pub fn last_outcome(&self) -> FrameOutcome {
        self.last_outcome
    }

    /// Frames rendered (not kept from the frame before) so far.
    pub fn frames_rendered(&self) -> u64 {
        self.rendered
    }

    /// The last rendered image (row-major `0x00RRGGBB`) and its size.
    pub fn pixels(&self) -> (&[u32], u32, u32) {
        (&self.pixels, self.size.0, self.size.1)
    }

    /// Writes the last rendered image to a PNG at `path`.
    pub fn screenshot(&self, path: &Path) -> Result<(), RuntimeError> {
        if self.pixels.is_empty() {
            return Err(RuntimeError::NoFrame(path.to_owned()));
        }
        let rgba: Vec<u8> = self
            .pixels
            .iter()
            .flat_map(|&p| {
                let [_, r, g, b] = p.to_be_bytes();
                [r, g, b, 255]
            })
            .collect();
        umbra_assets::write_png(path, self.size.0, self.size.1, &rgba)?;
        Ok(())
    }

    /// A line for the end of a run: frames shown and rendered, and the
    /// median time between consecutive rendered frames (wall clock from one
    /// start to the next, so it includes presenting), or `None` before two
    /// consecutive rendered frames.
    pub fn summary(&self) -> Option<String> {
        let mut times = self.frame_log.clone();
        if times.is_empty() {
            return None;
        }
        times.sort_by(f32::total_cmp);
        let median = f64::from(times[times.len() / 2]);
        let worst = f64::from(times[times.len() - 1]);
        Some(format!(
            "{}: {} frames ({} rendered) at {}x{}, median {:.1} ms/frame ({:.1} fps), slowest {:.1} ms",
            self.title,
            self.frame,
            self.rendered,
            self.size.0,
            self.size.1,
            median * 1e3,
            if median > 0.0 { 1.0 / median } else { 0.0 },
            worst * 1e3
        ))
    }

    /// Frames per second and milliseconds per frame over the last frames.
    fn frame_rate(&self) -> (f64, f64) {
        let measured = self.frame_log.len().min(FPS_WINDOW);
        if measured == 0 {
            return (0.0, 0.0);
        }
        let total: f64 = self.frame_times.iter().take(measured).sum();
        let mean = total / measured as f64;
        (if mean > 0.0 { 1.0 / mean } else { 0.0 }, mean * 1e3)
    }

    /// The overlay's text: the statistics lines (when the overlay is on),
    /// then the systems' [`OverlayText`] lines. Statistics are those of
    /// the last rendered frame, so an idle scene's text does not change.
    fn overlay_lines(&self) -> OverlayLines {
        let (width, _) = self.size;
        let margin = 6 * self.ui_scale;
        let mut stats = Vec::new();
        if self.quality.overlay {
            let (fps, ms) = self.frame_rate();
            let max_chars = (width.saturating_sub(2 * margin) / (GLYPH * self.ui_scale)) as usize;
            let max_chars = max_chars.saturating_sub(1).max(1);
            let raster = &self.stats.raster;
            stats = wrap_items(
                &[
                    self.title.clone(),
                    format!("{fps:.1} fps"),
                    format!("{ms:.1} ms/frame"),
                    format!("{}x{}", self.size.0, self.size.1),
                    format!("{} threads", self.stats.threads),
                ],
                max_chars,
            );
            let stages: Vec<String> = std::iter::once("ms:".to_owned())
                .chain(
                    self.stats
                        .timings_ms
                        .iter()
                        .map(|(name, ms)| format!("{name} {ms:.1}")),
                )
                .chain([
                    format!("encode {:.1}", self.encode_ms),
                    format!("present {:.1}", self.present_ms),
                ])
                .collect();
            stats.extend(wrap_items(&stages, max_chars));
            stats.extend(wrap_items(
                &[
                    format!(
                        "{} of {} triangles drawn,",
                        raster.visible, raster.submitted
                    ),
                    format!("{} fragments shaded", self.stats.fragments_shaded()),
                ],
                max_chars,
            ));
            if let Some(shadow) = self.stats.passes.iter().find(|p| p.name == "shadow") {
                stats.extend(wrap_items(
                    &[format!("shadows: {}", shadow.reason)],
                    max_chars,
                ));
            }
            stats.extend(wrap_items(&self.quality.describe(), max_chars));
        }
        let mut hud: Vec<&OverlayText> = Vec::new();
        let mut query = self.world.query::<&OverlayText>();
        hud.extend(query.iter());
        hud.sort_by(|a, b| a.order.cmp(&b.order).then_with(|| a.text.cmp(&b.text)));
        let hud = hud.iter().map(|t| t.text.clone()).collect();
        OverlayLines { stats, hud }
    }

    fn draw_overlay(&mut self, lines: &OverlayLines) {
        let (width, height) = self.size;
        let margin = 6 * self.ui_scale;
        let mut y = margin;
        for (text, color) in [(&lines.stats, OVERLAY_COLOR), (&lines.hud, HUD_COLOR)] {
            if text.is_empty() {
                continue;
            }
            let text: Vec<&str> = text.iter().map(String::as_str).collect();
            draw_lines(
                &mut self.pixels,
                width,
                height,
                (margin, y),
                self.ui_scale,
                &text,
                color,
            );
            y += (text.len() as u32 * (GLYPH + 2) + 8) * self.ui_scale;
        }
    }
}

/// The text drawn over a frame.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
struct OverlayLines {
    stats: Vec<String>,
    hud: Vec<String>,
}

/// How a frame's image was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameOutcome {
    /// Rendered: something the image depends on changed.
    Rendered,
    /// The last rendered image kept, with new overlay text over it.
    OverlayRedrawn,
    /// Nothing changed: the last image stands (re-presented as it was).
    Unchanged,
}

impl FrameOutcome {
    /// `"rendered"`, `"overlay"` or `"re-presented"`, for statistics.
    pub fn name(self) -> &'static str {
        match self {
            FrameOutcome::Rendered => "rendered",
            FrameOutcome::OverlayRedrawn => "overlay",
            FrameOutcome::Unchanged => "re-presented",
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};
    use umbra_scene::{
        AmbientLight, DirectionalLight, Material, Mesh, Projection, Transform, shapes,
    };

    use super::*;

    /// Counts the steps that saw a press of W.
    struct Presses(u32);

    fn count_presses(world: &mut World, ctx: &Context) {
        for presses in world.query_mut::<&mut Presses>() {
            presses.0 += u32::from(ctx.input.pressed(KeyCode::KeyW));
        }
    }

    fn spin(world: &mut World, ctx: &Context) {
        for transform in world.query_mut::<&mut Transform>() {
            transform.rotation = Quat::from_rotation_y(ctx.time.dt) * transform.rotation;
        }
    }

    /// A 50° camera at `eye` looking at the origin.
    fn camera_at(eye: Vec3) -> Camera {
        Camera::new(
            eye,
            Vec3::ZERO,
            Vec3::Y,
            Projection::Perspective { fov_y_deg: 50.0 },
            0.1,
            20.0,
        )
        .unwrap()
    }

    fn scene(systems: Vec<System>) -> Session {
        let mut world = World::new();
        world.spawn((
            Transform::default(),
            Mesh::new(shapes::cube(1.0).unwrap()),
            Material::matte(Vec3::new(0.8, 0.3, 0.2)),
        ));
        world.spawn((AmbientLight::new(Vec3::splat(0.1)).unwrap(),));
        world.spawn((DirectionalLight::new(Vec3::new(-1.0, -2.0, -1.5), Vec3::ONE).unwrap(),));
        world.spawn((Presses(0),));
        let camera = camera_at(Vec3::new(1.5, 1.2, 2.5));
        let mut quality = Quality::new(1);
        quality.overlay = false;
        Session::new(
            "test",
            world,
            camera,
            RenderSettings::default(),
            systems,
            quality,
        )
    }

    fn presses(session: &Session) -> u32 {
        session
            .world()
            .query::<&Presses>()
            .iter()
            .map(|p| p.0)
            .sum()
    }

    #[test]
    fn a_press_is_seen_by_exactly_one_step() {
        let mut session = scene(vec![count_presses]);
        let step = session.clock.step();
        session.input_mut().key_down(KeyCode::KeyW);
        // A frame too short for a step: the press waits.
        session.update(step / 2);
        assert_eq!(presses(&session), 0);
        // A frame of three steps: only the first sees it.
        session.update(step * 3);
        assert_eq!(presses(&session), 1);
        // Still held, not pressed again.
        session.update(step * 2);
        assert_eq!(presses(&session), 1);
        assert_eq!(session.step, 5);
    }

    #[test]
    fn fixed_dt_runs_give_identical_frames_that_move() {
        let dt = Duration::from_nanos(15_625_000);
        let run = |frames: u32| {
            let mut session = scene(vec![spin]);
            for _ in 0..frames {
                session.update(dt);
                session.render(64, 48).unwrap();
            }
            session.pixels().0.to_vec()
        };
        let (first, a, b) = (run(1), run(20), run(20));
        assert_eq!(a, b, "same frames, same image");
        assert_ne!(first, a, "the cube turned");
    }

    #[test]
    fn a_size_the_framebuffer_cannot_hold_is_an_error() {
        let mut session = scene(Vec::new());
        assert!(matches!(
            session.render(0, 10),
            Err(RuntimeError::Framebuffer { width: 0, .. })
        ));
        assert!(session.render(9000, 10).is_err());
        assert!(matches!(
            session.screenshot(Path::new("never.png")),
            Err(RuntimeError::NoFrame(_))
        ));
        // And it still renders afterwards.
        assert_eq!(session.render(16, 8).unwrap(), FrameOutcome::Rendered);
        assert_eq!(session.pixels().0.len(), 16 * 8);
    }

    fn shadowed_scene(systems: Vec<System>) -> Session {
        let mut session = scene(systems);
        let mut sun = DirectionalLight::new(Vec3::new(-1.0, -2.0, -1.5), Vec3::ONE).unwrap();
        sun.shadows = umbra_scene::LightShadows::new(true, 0.0).unwrap();
        session.world.spawn((sun,));
        session.world.spawn((
            Transform::from_translation(Vec3::new(0.0, -0.5, 0.0)),
            Mesh::new(shapes::plane(6.0, 1).unwrap()),
            Material::matte(Vec3::splat(0.7)),
        ));
        session
    }

    fn rendered_shadow_maps(session: &Session) -> usize {
        session
            .stats()
            .passes
            .iter()
            .filter(|p| p.name.starts_with("shadow:") && p.reason == "rendered")
            .count()
    }

    #[test]
    fn an_unchanged_scene_renders_its_shadow_maps_and_frame_once() {
        let mut session = shadowed_scene(Vec::new());
        let dt = Duration::from_nanos(15_625_000);
        let mut outcomes = Vec::new();
        let mut maps = 0;
        for _ in 0..3 {
            session.update(dt);
            outcomes.push(session.render(64, 48).unwrap());
            if outcomes.last() == Some(&FrameOutcome::Rendered) {
                maps += rendered_shadow_maps(&session);
            }
        }
        use FrameOutcome::*;
        assert_eq!(outcomes, [Rendered, Unchanged, Unchanged]);
        assert_eq!(maps, 1, "one shadow map, rendered once");
        assert_eq!(session.frames_rendered(), 1);
        assert!(session.is_current(64, 48));
        assert!(!session.is_current(65, 48), "a new size is a change");
    }

    #[test]
    fn exhaustive_sessions_render_every_frame() {
        let mut session = shadowed_scene(Vec::new());
        session.quality.exhaustive = true;
        for _ in 0..3 {
            assert_eq!(session.render(64, 48).unwrap(), FrameOutcome::Rendered);
        }
        assert!(!session.is_current(64, 48));
    }

    #[test]
    fn skipping_an_unchanged_frame_changes_no_pixel() {
        // What the idle frames show is what rendering them would give.
        let dt = Duration::from_nanos(15_625_000);
        let mut idle = shadowed_scene(Vec::new());
        idle.update(dt);
        idle.render(64, 48).unwrap();
        idle.update(dt);
        assert_eq!(idle.render(64, 48).unwrap(), FrameOutcome::Unchanged);
        let mut fresh = shadowed_scene(Vec::new());
        fresh.update(dt);
        fresh.update(dt);
        assert_eq!(fresh.render(64, 48).unwrap(), FrameOutcome::Rendered);
        assert_eq!(idle.pixels().0, fresh.pixels().0);
    }

    #[test]
    fn systems_quality_and_camera_changes_re_render() {
        let dt = Duration::from_nanos(15_625_000);
        let mut session = shadowed_scene(vec![spin]);
        session.update(dt);
        assert_eq!(session.render(64, 48).unwrap(), FrameOutcome::Rendered);
        session.update(dt);
        assert_eq!(
            session.render(64, 48).unwrap(),
            FrameOutcome::Rendered,
            "spinning"
        );

        let mut still = shadowed_scene(Vec::new());
        still.render(64, 48).unwrap();
        still.press(KeyCode::F2);
        assert_eq!(still.render(64, 48).unwrap(), FrameOutcome::Rendered, "F2");
        assert_eq!(still.render(64, 48).unwrap(), FrameOutcome::Unchanged);
        // The overlay's own key redraws the text only.
        still.press(KeyCode::F1);
        assert_eq!(still.render(64, 48).unwrap(), FrameOutcome::OverlayRedrawn);
        assert_eq!(
            still.render(64, 48).unwrap(),
            FrameOutcome::Unchanged,
            "idle text is stable"
        );
        // A new active camera (the session had only its starting one).
        let camera = camera_at(Vec3::new(2.0, 1.0, 2.0));
        still.world.spawn((camera, crate::ActiveCamera));
        assert_eq!(
            still.render(64, 48).unwrap(),
            FrameOutcome::Rendered,
            "camera"
        );
    }

    #[test]
    fn text_from_systems_is_drawn_with_the_overlay_off() {
        let mut plain = scene(Vec::new());
        plain.render(96, 32).unwrap();
        let mut with_text = scene(Vec::new());
        with_text.world.spawn((OverlayText::new(0, "score 3"),));
        with_text.render(96, 32).unwrap();
        let changed = plain
            .pixels()
            .0
            .iter()
            .zip(with_text.pixels().0)
            .filter(|(a, b)| a != b)
            .count();
        assert!(changed > 20, "{changed} pixels changed");
        // The statistics overlay changes more again.
        let mut overlay = scene(Vec::new());
        overlay.quality.overlay = true;
        overlay.render(96, 32).unwrap();
        assert_ne!(overlay.pixels().0, plain.pixels().0);
    }
}
