//! The [`App`] builder: what a program's `main` says to run a scene.
//!
//! ```no_run
//! use umbra_runtime::{App, CameraControl, Context, RunArgs};
//! use umbra_runtime::hecs::World;
//!
//! fn spin(world: &mut World, ctx: &Context) {
//!     for transform in world.query_mut::<&mut umbra_scene::Transform>() {
//!         transform.rotation *= glam::Quat::from_rotation_y(ctx.time.dt);
//!     }
//! }
//!
//! # fn main() -> std::process::ExitCode {
//! App::new("spinning")
//!     .load("assets/scenes/showcase.toml")
//!     .camera_control(CameraControl::Orbit)
//!     .system(spin)
//!     .args(RunArgs::from_env())
//!     .run_main()
//! # }
//! ```

use std::path::Path;
use std::process::ExitCode;

use hecs::World;
use umbra_assets::{LoadOptions, LoadedScene};
use umbra_scene::{Camera, RenderSettings};

use crate::args::RunArgs;
use crate::camera::{ActiveCamera, CameraControl, Turntable, fly_camera, orbit_camera, turn_table};
use crate::context::System;
use crate::error::RuntimeError;
use crate::fly::FlyController;
use crate::orbit::OrbitController;
use crate::quality::{Quality, available_threads};
use crate::session::Session;
use crate::terminal::one_line;

/// A scene, its systems and how to run them; [`App::run`] opens the window
/// (or runs headless) and returns when the user quits or the frame count
/// given by [`RunArgs::frames`] is reached.
pub struct App {
    title: String,
    scene: Result<Option<(World, Camera, RenderSettings)>, RuntimeError>,
    systems: Vec<System>,
    control: CameraControl,
    args: RunArgs,
    quality: Option<Quality>,
}

impl std::fmt::Debug for App {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("App")
            .field("title", &self.title)
            .field("systems", &self.systems.len())
            .field("control", &self.control)
            .field("args", &self.args)
            .finish_non_exhaustive()
    }
}

impl App {
    /// An app whose window is titled `title`, with no scene yet, the orbit
    /// camera and the default [`RunArgs`].
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            scene: Ok(None),
            systems: Vec::new(),
            control: CameraControl::default(),
            args: RunArgs::default(),
            quality: None,
        }
    }

    /// Runs a loaded scene file or model.
    pub fn scene(mut self, scene: LoadedScene) -> Self {
        for warning in &scene.warnings {
            eprintln!(
                "{}",
                one_line(&format!("{}: warning: {warning}", self.title))
            );
        }
        self.scene = Ok(Some((scene.world, scene.camera, scene.settings)));
        self
    }

    /// Loads and runs a scene file (`.toml`) or model (`.obj`, `.gltf`,
    /// `.glb`); a load error is reported by [`App::run`].
    pub fn load(self, path: impl AsRef<Path>) -> Self {
        match umbra_assets::load(path.as_ref(), &LoadOptions::default()) {
            Ok(scene) => self.scene(scene),
            Err(error) => Self {
                scene: Err(error.into()),
                ..self
            },
        }
    }

    /// Runs a world built in code, seen by `camera`, with `settings`'
    /// background and encoding (its size is the window's).
    pub fn world(mut self, world: World, camera: Camera, settings: RenderSettings) -> Self {
        self.scene = Ok(Some((world, camera, settings)));
        self
    }

    /// Adds a system, run on every fixed step after those added before.
    pub fn system(mut self, system: System) -> Self {
        self.systems.push(system);
        self
    }

    /// Chooses the camera controller (orbit by default).
    pub fn camera_control(mut self, control: CameraControl) -> Self {
        self.control = control;
        self
    }

    /// How to run: frame count, screenshot, fixed dt, size, headless.
    pub fn args(mut self, args: RunArgs) -> Self {
        self.args = args;
        self
    }

    /// The quality settings to start with (default: [`Quality::new`]).
    pub fn quality(mut self, quality: Quality) -> Self {
        self.quality = Some(quality);
        self
    }

    /// Runs until the user quits, the window closes or the frame count is
    /// reached; then writes the screenshot if one was asked for.
    pub fn run(self) -> Result<(), RuntimeError> {
        let (mut world, camera, settings) = self.scene?.ok_or(RuntimeError::NoScene)?;
        if let (Some(screenshot), Some(stats)) = (&self.args.screenshot, &self.args.stats) {
            if umbra_assets::same_destination(screenshot, stats) {
                return Err(RuntimeError::SameOutput {
                    first: "--screenshot",
                    second: "--stats",
                    path: stats.clone(),
                });
            }
        }
        // The controller runs first, so systems see this step's camera.
        let mut systems: Vec<System> = Vec::with_capacity(self.systems.len() + 1);
        let camera_entity = world
            .query::<(hecs::Entity, &ActiveCamera)>()
            .iter()
            .next()
            .map(|(entity, _)| entity);
        let camera_entity = camera_entity.unwrap_or_else(|| world.spawn((camera, ActiveCamera)));
        let camera = crate::camera::active_camera(&world).unwrap_or(camera);
        match self.control {
            CameraControl::Orbit => {
                // The entity was found or spawned above: inserting cannot fail.
                let _ = world.insert_one(camera_entity, OrbitController::from_camera(&camera));
                if let Some(deg_per_s) = self.args.turntable {
                    world.spawn((Turntable { deg_per_s },));
                    systems.push(turn_table);
                }
                systems.push(orbit_camera);
            }
            CameraControl::Fly => {
                let _ = world.insert_one(camera_entity, FlyController::from_camera(&camera));
                systems.push(fly_camera);
            }
            CameraControl::Scripted => {}
        }
        systems.extend(self.systems);
        let mut quality = self
            .quality
            .unwrap_or_else(|| Quality::new(available_threads()));
        if let Some(threads) = self.args.threads {
            quality.threads = threads as usize;
        }
        if let Some(shadows) = self.args.shadows {
            quality.shadows.quality = shadows.quality();
        }
        if let Some(taps) = self.args.pcss_taps {
            quality.shadows.pcss_taps = Some(taps);
        }
        quality.exhaustive |= self.args.exhaustive;
        if self.args.no_overlay {
            quality.overlay = false;
        }
        if let Some(view) = self.args.view {
            quality.view = view.view();
            quality.error_view = view == crate::args::ViewArg::Error;
        }
        quality.accuracy_panel |= self.args.accuracy;
        // The memory budget, checked before the first frame allocates:
        // the window may later grow, but never past the framebuffer's own
        // limit, which is fallible.
        let limit = self
            .args
            .memory_limit
            .unwrap_or_else(umbra_assets::default_memory_limit);
        let (width, height) = self.args.size;
        umbra_shade::estimate_memory(
            &world,
            width,
            height,
            &quality.render_options(settings.background),
        )
        .check(limit)?;
        let mut session = Session::new(self.title, world, camera, settings, systems, quality);
        if let Some(fps) = self.args.target_fps {
            session.set_target_fps(fps);
        }
        if self.args.stats.is_some() {
            session.keep_frame_log();
        }
        if self.args.headless {
            crate::headless::run(session, &self.args)
        } else {
            crate::window::run(session, &self.args)
        }
    }

    /// [`App::run`] for a `main`: prints an error as `title: error: …` and
    /// returns exit code 1 for it.
    pub fn run_main(self) -> ExitCode {
        let title = self.title.clone();
        match self.run() {
            Ok(()) => ExitCode::SUCCESS,
            Err(error) => {
                eprintln!("{}", one_line(&format!("{title}: error: {error}")));
                ExitCode::FAILURE
            }
        }
    }
}
