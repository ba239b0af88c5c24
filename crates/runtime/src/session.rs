//! One running scene, independent of any window: the world and its
//! systems on the fixed-step clock, the renderer, the presented image and
//! its overlay. The window driver and the headless driver both feed it
//! time and input and take its pixels, so a headless run computes exactly
//! the frames a window would show.
//!
//! The session only puts its parts together, each with one job: the
//! [`Simulation`] moves the world, the [`RenderCache`] says whether a
//! frame is current, the [`SceneImage`] renders, the [`PresentedImage`]
//! carries the overlay, the [`FrameRate`] measures and the [`FrameLog`]
//! records.

use std::path::Path;
use std::time::{Duration, Instant};

use hecs::World;
use umbra_assets::Outputs;
use umbra_scene::{Camera, RenderSettings};
use umbra_shade::{FrameStats, View};

use crate::accuracy::{Accuracy, ReferenceKey, ReferenceProgress, reference_shadow_mode};
use crate::budget::Budget;
use crate::camera::active_camera;
use crate::context::System;
use crate::error::RuntimeError;
use crate::frame_log::FrameLog;
use crate::frame_rate::FrameRate;
use crate::input::{Input, KeyCode};
use crate::outcome::FrameOutcome;
use crate::overlay_lines::{AccuracyFigures, OverlayFigures, OverlayLines};
use crate::presented::PresentedImage;
use crate::quality::{KeyAction, Quality, available_threads, view_encoding};
use crate::render_cache::{RenderCache, RenderKey};
use crate::scene_image::SceneImage;
use crate::simulation::Simulation;
use crate::stats_json::frame_stats_json;
use crate::terminal::one_line;

/// A scene running: see the module documentation.
pub struct Session {
    title: String,
    simulation: Simulation,
    settings: RenderSettings,
    quality: Quality,
    /// The most threads F8 may ask for.
    max_threads: usize,
    /// The camera of the last frame (the starting one until a system
    /// sets an [`ActiveCamera`](crate::camera::ActiveCamera)).
    camera: Camera,
    cache: RenderCache,
    scene: SceneImage,
    presented: PresentedImage,
    /// The overlay's text of the frame being shown, rebuilt in place.
    lines: OverlayLines,
    frame_rate: FrameRate,
    /// Milliseconds the window took to present the last image.
    present_ms: f64,
    /// Milliseconds the last overlay composition took (the encoded image
    /// to `0RGB` words with the overlay drawn in).
    compose_ms: f64,
    /// Text scale of the overlay.
    ui_scale: u32,
    /// Displayed frames so far.
    frame: u64,
    /// Per-frame records, when `--stats` asked for them.
    log: Option<FrameLog>,
    /// Whether a shadow map that could not get its memory was reported.
    warned_out_of_memory: bool,
    /// The frame's error against the reference, for the accuracy panel
    /// and the error view.
    accuracy: Accuracy,
    /// Whether the reference changed since the error view was last
    /// drawn.
    accuracy_changed: bool,
    /// Quality for a frame budget (`--target-fps`, Tab), once asked for.
    budget: Option<Budget>,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("title", &self.title)
            .field("frame", &self.frame)
            .field("step", &self.simulation.steps())
            .field("size", &self.presented.size())
            .field("quality", &self.quality)
            .finish_non_exhaustive()
    }
}

impl Session {
    /// A session over `world`, seen by `camera` until a system changes the
    /// [`ActiveCamera`](crate::camera::ActiveCamera), with `systems` run in
    /// order on every fixed step.
    pub fn new(
        title: impl Into<String>,
        world: World,
        camera: Camera,
        settings: RenderSettings,
        systems: Vec<System>,
        quality: Quality,
    ) -> Self {
        Self {
            title: title.into(),
            simulation: Simulation::new(world, systems),
            settings,
            quality,
            max_threads: available_threads(),
            camera,
            cache: RenderCache::default(),
            scene: SceneImage::default(),
            presented: PresentedImage::default(),
            lines: OverlayLines::default(),
            frame_rate: FrameRate::default(),
            present_ms: 0.0,
            compose_ms: 0.0,
            ui_scale: 1,
            frame: 0,
            log: None,
            warned_out_of_memory: false,
            accuracy: Accuracy::default(),
            accuracy_changed: false,
            budget: None,
        }
    }

    /// The window title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The world the systems run on.
    pub fn world(&self) -> &World {
        &self.simulation.world
    }

    /// The input state the window fills in.
    pub fn input_mut(&mut self) -> &mut Input {
        &mut self.simulation.input
    }

    /// The live quality settings.
    pub fn quality(&self) -> &Quality {
        &self.quality
    }

    /// Displayed frames so far.
    pub fn frame(&self) -> u64 {
        self.frame
    }

    /// The length of one fixed step of the clock.
    pub fn step_length(&self) -> Duration {
        self.simulation.step_length()
    }

    /// The statistics of the last rendered frame.
    pub fn stats(&self) -> &FrameStats {
        self.scene.stats()
    }

    /// A key went down (not a repeat): quality keys act at once; every key
    /// also reaches the systems through [`Input`].
    pub fn press(&mut self, key: KeyCode) -> KeyAction {
        if key == KeyCode::Tab {
            match &mut self.budget {
                Some(budget) => budget.toggle(&mut self.quality),
                None => self.budget = Some(Budget::new(DEFAULT_TARGET_FPS)),
            }
            return KeyAction::None;
        }
        self.quality.press(key, self.max_threads)
    }

    /// Holds `fps` frames per second by choosing the settings
    /// (`--target-fps`; see [`crate::budget`]).
    pub fn set_target_fps(&mut self, fps: f64) {
        self.budget = Some(Budget::new(fps));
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
        self.simulation.update(dt, self.frame);
    }

    /// Shows the world at `width` × `height`: renders it if anything the
    /// image depends on changed since the last rendered frame — the
    /// components the renderer reads, the camera, the size or a quality
    /// setting ([`FrameInputs`](umbra_shade::FrameInputs)) — and otherwise
    /// keeps the last image. The overlay is redrawn when its text changed,
    /// and the error view when more of the reference came in. The image
    /// is then [`Session::pixels`].
    pub fn render(&mut self, width: u32, height: u32) -> Result<FrameOutcome, RuntimeError> {
        let start = Instant::now();
        if let Some(budget) = &mut self.budget {
            budget.apply(&mut self.quality);
        }
        let next = self.next_frame((width, height));
        self.camera = next.camera;
        let mut outcome = FrameOutcome::Unchanged;
        if !next.current {
            self.scene
                .render(&self.simulation.world, &next.camera, &next.key)?;
            self.cache.mark_rendered();
            self.frame_rate.rendered(start, Instant::now());
            outcome = FrameOutcome::Rendered;
            let missing = self.scene.stats().shadow_maps_out_of_memory();
            if missing > 0 && !self.warned_out_of_memory {
                // Once a run: the overlay and the statistics say it every
                // frame.
                self.warned_out_of_memory = true;
                eprintln!(
                    "{}",
                    one_line(&format!(
                        "{}: warning: {missing} shadow map(s) could not get their memory; \
                         their lights are drawn without shadows",
                        self.title
                    ))
                );
            }
        }
        let recompose = self.update_accuracy(&next, outcome == FrameOutcome::Rendered);
        self.update_budget(outcome == FrameOutcome::Rendered);
        self.refresh_overlay_lines(next.key.size);
        if outcome == FrameOutcome::Rendered || recompose || !self.presented.shows(&self.lines) {
            let compose_start = Instant::now();
            if outcome == FrameOutcome::Rendered || recompose {
                self.presented.compose(
                    self.scene.pixels_mut(),
                    next.key.size,
                    &self.lines,
                    self.ui_scale,
                );
                if outcome != FrameOutcome::Rendered {
                    // The error view changed over the same frame.
                    outcome = FrameOutcome::OverlayRedrawn;
                }
            } else {
                self.presented.redraw(&self.lines, self.ui_scale);
                outcome = FrameOutcome::OverlayRedrawn;
            }
            self.compose_ms = compose_start.elapsed().as_secs_f64() * 1e3;
        }
        self.end_frame(outcome);
        Ok(outcome)
    }

    /// Whether [`Session::render`] at this size would keep the last image
    /// and overlay (nothing to present).
    pub fn is_current(&mut self, width: u32, height: u32) -> bool {
        let next = self.next_frame((width, height));
        if !next.current {
            return false;
        }
        if self.wants_accuracy() {
            self.poll_accuracy(&next);
            if self.quality.error_view && self.accuracy_changed {
                return false;
            }
        }
        if let Some(budget) = &mut self.budget {
            // A reference completed while idle: the budget measures its
            // rungs' errors now, not at the next change.
            if self.accuracy.progress() == ReferenceProgress::Complete {
                budget.reference_complete();
            }
            if budget.active && budget.calibrating() {
                return false;
            }
        }
        self.refresh_overlay_lines(next.key.size);
        self.presented.shows(&self.lines)
    }

    /// Traces the rest of the reference for the next frame at this size
    /// now and waits for it, when the accuracy panel or the error view
    /// wants it: the headless driver's last frame, so that its figures
    /// and screenshot are those of the whole reference on every run.
    pub fn complete_reference(&mut self, width: u32, height: u32) {
        if !self.wants_accuracy() {
            return;
        }
        let next = self.next_frame((width, height));
        let key = self.reference_key(next.key.size);
        self.accuracy.complete(
            &self.simulation.world,
            &next.camera,
            key,
            self.simulation.steps(),
            self.max_threads,
        );
        self.accuracy_changed = true;
    }

    /// Counts a frame in which nothing changed without calling
    /// [`Session::render`] (the window keeps showing the last image).
    pub fn skip_frame(&mut self) {
        self.end_frame(FrameOutcome::Unchanged);
    }

    /// Starts keeping a record of every frame ([`Session::frame_log`]).
    pub fn keep_frame_log(&mut self) {
        self.log.get_or_insert_with(FrameLog::default);
    }

    /// The record of every frame since [`Session::keep_frame_log`].
    pub fn frame_log(&self) -> Option<&FrameLog> {
        self.log.as_ref()
    }

    /// Writes the files of the end of a run, both or neither: the presented
    /// image to `screenshot` as a PNG, and the frame record (if one is kept)
    /// to `frame_log` as JSON. Each is written in full before either
    /// replaces a file (see [`Outputs`]).
    pub fn write_run_files(
        &self,
        screenshot: Option<&Path>,
        frame_log: Option<&Path>,
    ) -> Result<(), RuntimeError> {
        let mut outputs = Outputs::default();
        if let Some(path) = screenshot {
            self.presented.stage_png(&mut outputs, path)?;
        }
        if let (Some(path), Some(log)) = (frame_log, &self.log) {
            outputs.text(path, &log.to_json())?;
        }
        Ok(outputs.commit()?)
    }

    /// Frames rendered (not kept from the frame before) so far.
    pub fn frames_rendered(&self) -> u64 {
        self.scene.rendered()
    }

    /// The presented image (row-major `0x00RRGGBB`) and its size.
    pub fn pixels(&self) -> (&[u32], u32, u32) {
        self.presented.pixels()
    }

    /// Writes the presented image to a PNG at `path`.
    pub fn screenshot(&self, path: &Path) -> Result<(), RuntimeError> {
        self.presented.write_png(path)
    }

    /// A line for the end of a run: frames shown and rendered, and the
    /// median time between consecutive rendered frames (wall clock from one
    /// start to the next, so it includes presenting), or `None` before two
    /// consecutive rendered frames.
    pub fn summary(&self) -> Option<String> {
        let (median, slowest) = self.frame_rate.median_and_slowest()?;
        let (width, height) = self.presented.size();
        Some(format!(
            "{}: {} frames ({} rendered) at {width}x{height}, median {:.1} ms/frame ({:.1} fps), slowest {:.1} ms",
            self.title,
            self.frame,
            self.scene.rendered(),
            median * 1e3,
            if median > 0.0 { 1.0 / median } else { 0.0 },
            slowest * 1e3
        ))
    }

    /// The next frame at `size`: its camera, what it is rendered with, and
    /// whether the image already rendered is its image. Both
    /// [`Session::render`] and [`Session::is_current`] ask here, so they
    /// cannot disagree.
    fn next_frame(&mut self, size: (u32, u32)) -> NextFrame {
        let camera = active_camera(&self.simulation.world).unwrap_or(self.camera);
        let key = RenderKey {
            size,
            options: self.quality.render_options(self.settings.background),
            encoding: self.quality.encoding(self.settings.encoding),
            error_view: self.quality.error_view,
            accuracy: self.wants_accuracy(),
        };
        // Calibrating a budget renders (and times) every frame.
        let calibrating = self
            .budget
            .as_ref()
            .is_some_and(|b| b.active && b.calibrating());
        let current = self.cache.is_current(&self.simulation.world, &camera, key) && !calibrating;
        NextFrame {
            camera,
            key,
            current,
        }
    }

    /// Whether anything shown needs the error against the reference: the
    /// accuracy panel, the error view or an active budget.
    fn wants_accuracy(&self) -> bool {
        self.quality.wants_accuracy() || self.budget.as_ref().is_some_and(Budget::wants_reference)
    }

    /// Milliseconds the last rendered frame took, encoding included.
    fn frame_ms(&self) -> f64 {
        let stats = self.scene.stats();
        stats.timings_ms.iter().map(|(_, ms)| ms).sum::<f64>() + self.scene.encode_ms()
    }

    /// Tells the budget what the frame just rendered cost (and its error
    /// once the reference is complete).
    fn update_budget(&mut self, rendered: bool) {
        if self.budget.is_none() {
            return;
        }
        let ms = rendered.then(|| self.frame_ms());
        let Some(budget) = &mut self.budget else {
            return;
        };
        let complete = self.accuracy.progress() == ReferenceProgress::Complete;
        if let Some(ms) = ms {
            let error = if complete {
                self.accuracy.error().map(|e| e.mean)
            } else {
                None
            };
            budget.rendered(ms, error);
        }
        if complete {
            budget.reference_complete();
        }
    }

    /// What the reference of a frame of `size` is traced from: the
    /// scene's truth with the shadows the user asked for (under a budget,
    /// those before it took over, so that its rungs are measured against
    /// one reference).
    fn reference_key(&self, size: (u32, u32)) -> ReferenceKey {
        let shadows = self
            .budget
            .as_ref()
            .and_then(Budget::user_shadows)
            .unwrap_or(self.quality.shadows.quality);
        ReferenceKey {
            size,
            shadows: reference_shadow_mode(shadows),
            background: self.settings.background,
            encoding: view_encoding(View::Color, self.settings.encoding),
        }
    }

    /// Threads the reference is traced on in the background: one fewer
    /// than the machine has, at least one (it runs while the renderer is
    /// idle, and the frame loop keeps a core).
    fn reference_threads(&self) -> usize {
        self.max_threads.saturating_sub(1).max(1)
    }

    /// Brings the reference up to date for `next` (see
    /// [`Accuracy::poll`]), noting whether it changed.
    fn poll_accuracy(&mut self, next: &NextFrame) {
        let key = self.reference_key(next.key.size);
        let timing = self.budget.as_ref().is_some_and(Budget::timing);
        self.accuracy_changed |= self.accuracy.poll(
            &self.simulation.world,
            &next.camera,
            key,
            self.simulation.steps(),
            self.reference_threads(),
            !timing,
        );
    }

    /// The accuracy figures' part of a frame: gives the accuracy the frame
    /// just rendered (if `rendered`), brings the reference up to date,
    /// and in the error view writes the error image where the presented
    /// image is composed from. Returns whether the presented image must
    /// be composed again (the error view changed without a render).
    fn update_accuracy(&mut self, next: &NextFrame, rendered: bool) -> bool {
        if !self.wants_accuracy() {
            self.accuracy.pause();
            return false;
        }
        if rendered {
            let lit = self.quality.view == View::Color;
            self.accuracy
                .set_frame(self.scene.pixels_mut(), next.key.size, lit);
        }
        self.poll_accuracy(next);
        let redraw = self.quality.error_view && (rendered || self.accuracy_changed);
        if redraw {
            self.accuracy.write_error_view(self.scene.pixels_mut());
        }
        self.accuracy_changed = false;
        redraw && !rendered
    }

    /// Rebuilds `self.lines`, the overlay's text at `size`.
    /// Statistics are those of the last rendered frame, so an idle
    /// scene's text does not change.
    fn refresh_overlay_lines(&mut self, size: (u32, u32)) {
        let accuracy = self.quality.accuracy_panel.then(|| AccuracyFigures {
            error: self.accuracy.error(),
            progress: self.accuracy.progress(),
            lit: self.accuracy.frame_is_lit(),
            frame_ms: self.frame_ms(),
            threads: self.reference_threads(),
        });
        let figures = OverlayFigures {
            title: &self.title,
            frame_rate: self.frame_rate.recent(),
            size,
            ui_scale: self.ui_scale,
            stats: self.scene.stats(),
            encode_ms: self.scene.encode_ms(),
            present_ms: self.present_ms,
            quality: &self.quality,
            accuracy,
            budget: self.budget.as_ref(),
        };
        self.lines.fill(&figures, &self.simulation.world);
    }

    /// Counts a displayed frame made as `outcome`.
    fn end_frame(&mut self, outcome: FrameOutcome) {
        if outcome != FrameOutcome::Rendered {
            self.frame_rate.kept();
        }
        let wants_accuracy = self.wants_accuracy();
        if let Some(log) = &mut self.log {
            let accuracy = wants_accuracy.then(|| {
                let complete = self.accuracy.progress() == ReferenceProgress::Complete;
                match self.accuracy.error() {
                    Some(e) => serde_json::json!({
                        "mean": e.mean,
                        "p99": e.p99,
                        "max": e.max,
                        "over_one_percent": e.over_one_percent,
                        "pixels": e.pixels,
                        "reference_complete": complete,
                    }),
                    None => serde_json::json!({ "reference_complete": complete }),
                }
            });
            let budget = self.budget.as_ref().map(Budget::to_json);
            let (scene, world) = (&self.scene, &self.simulation.world);
            let window_ms = serde_json::json!({
                "encode": scene.encode_ms(),
                "compose": self.compose_ms,
                "present": self.present_ms,
            });
            log.record(self.frame, outcome, || {
                let mut record = frame_stats_json(scene.stats(), scene.plan(), world);
                // The window's own costs of the image shown: its encoding,
                // the overlay and 0RGB conversion, the last present.
                record["window_ms"] = window_ms;
                if let Some(accuracy) = accuracy {
                    // The error against the reference's rows done so far
                    // (all of them on a scripted run's last frame).
                    record["accuracy"] = accuracy;
                }
                if let Some(budget) = budget {
                    record["budget"] = budget;
                }
                record
            });
        }
        self.frame += 1;
    }
}

/// The budget Tab starts when `--target-fps` did not set one.
const DEFAULT_TARGET_FPS: f64 = 30.0;

/// What [`Session::next_frame`] found.
struct NextFrame {
    camera: Camera,
    key: RenderKey,
    /// Whether the image already rendered is this frame's.
    current: bool,
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};
    use umbra_scene::{
        AmbientLight, DirectionalLight, DoubleSided, Material, Mesh, Transform, shapes,
    };

    use super::*;
    use crate::camera::ActiveCamera;
    use crate::context::Context;
    use crate::overlay::OverlayText;
    use crate::test_camera::camera_at;
    use umbra_shade::{PassOutcome, PassReason};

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

    /// Makes every mesh double-sided on one step and single-sided again
    /// on the next.
    fn toggle_double_sided(world: &mut World, _: &Context) {
        let meshes: Vec<(hecs::Entity, bool)> = world
            .query::<(hecs::Entity, &Mesh, Option<&DoubleSided>)>()
            .iter()
            .map(|(entity, _, double_sided)| (entity, double_sided.is_some()))
            .collect();
        for (entity, double_sided) in meshes {
            if double_sided {
                world.remove_one::<DoubleSided>(entity).unwrap();
            } else {
                world.insert_one(entity, DoubleSided).unwrap();
            }
        }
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
        let step = session.step_length();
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
        assert_eq!(session.simulation.steps(), 5);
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
        session.simulation.world.spawn((sun,));
        session.simulation.world.spawn((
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
            .filter(|p| p.reason == PassReason::Map(PassOutcome::Rendered))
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

    /// A system that adds or removes `DoubleSided` changes what the
    /// planner draws (the cull mode), so each step it runs re-renders.
    #[test]
    fn a_system_toggling_double_sided_re_renders() {
        let dt = Duration::from_nanos(15_625_000);
        let mut session = scene(vec![toggle_double_sided]);
        let mut outcomes = Vec::new();
        for _ in 0..3 {
            session.update(dt);
            outcomes.push(session.render(64, 48).unwrap());
        }
        use FrameOutcome::*;
        assert_eq!(outcomes, [Rendered, Rendered, Rendered]);
        // Without the system, the same scene is unchanged after its first
        // frame.
        let mut still = scene(Vec::new());
        for _ in 0..2 {
            still.update(dt);
            still.render(64, 48).unwrap();
        }
        assert_eq!(still.frames_rendered(), 1);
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
        still.simulation.world.spawn((camera, ActiveCamera));
        assert_eq!(
            still.render(64, 48).unwrap(),
            FrameOutcome::Rendered,
            "camera"
        );
    }

    /// New text over an unchanged image puts back the scene's pixels under
    /// the old text first: turning the statistics off (F1) without a new
    /// render shows exactly the image a session that never drew them shows,
    /// and turning them on again draws them over the same image.
    #[test]
    fn redrawn_text_leaves_no_trace_of_the_old() {
        let mut toggled = shadowed_scene(Vec::new());
        toggled.quality.overlay = true;
        assert_eq!(toggled.render(96, 64).unwrap(), FrameOutcome::Rendered);
        let with_stats = toggled.pixels().0.to_vec();
        toggled.press(KeyCode::F1);
        assert_eq!(
            toggled.render(96, 64).unwrap(),
            FrameOutcome::OverlayRedrawn
        );
        let mut plain = shadowed_scene(Vec::new());
        plain.render(96, 64).unwrap();
        assert_ne!(with_stats, plain.pixels().0, "the statistics show");
        assert_eq!(toggled.pixels().0, plain.pixels().0);
        toggled.press(KeyCode::F1);
        assert_eq!(
            toggled.render(96, 64).unwrap(),
            FrameOutcome::OverlayRedrawn
        );
        let changed = (toggled.pixels().0.iter())
            .zip(plain.pixels().0)
            .filter(|(a, b)| a != b)
            .count();
        assert!(changed > 100, "{changed} pixels of text");
    }

    #[test]
    fn text_from_systems_is_drawn_with_the_overlay_off() {
        let mut plain = scene(Vec::new());
        plain.render(96, 32).unwrap();
        let mut with_text = scene(Vec::new());
        with_text
            .simulation
            .world
            .spawn((OverlayText::new(0, "score 3"),));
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
