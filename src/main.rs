//! The `umbra` command: render a scene or model headless to PNG, view it
//! in a window, time its frames, or report what a file holds.
#![forbid(unsafe_code)]

mod accuracy;
mod bench;
mod reference;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use umbra::assets::{self, LoadOptions, LoadedScene};
use umbra::raster::{Framebuffer, Interpolation};
use umbra::runtime::{
    FrameOutcome, OrbitController, ShadowsArg, ViewArg, flag_error_line, frame_record,
    frame_stats_json, one_line, option_values_as_given, parse_frames, parse_memory_limit,
    parse_size, parse_turntable, view_encoding,
};
use umbra::scene::{Encoding, RenderSettings, Shading};
use umbra::shade::{DepthPrepass, Kernel, RenderOptions, Renderer, ShadowOverrides, View};

/// The widest and tallest image, as `i64` for clap's range parsers.
const MAX_SIDE: i64 = umbra::raster::MAX_FRAMEBUFFER_SIZE as i64;

/// The embedded showcase scene, rendered when no scene is given.
const SHOWCASE: &str = include_str!("../assets/scenes/showcase.toml");

#[derive(Parser)]
#[command(
    name = "umbra",
    version,
    about = "Umbra: a real-time scene engine that renders on the CPU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file or a model (OBJ, glTF, GLB) to a PNG.
    Render(RenderArgs),
    /// Open a scene file or a model in a window with the orbit camera.
    View(ViewArgs),
    /// Time frames of a scene file or a model: median, minimum and maximum
    /// per stage and per frame.
    Bench(BenchArgs),
    /// Print what a scene or model file holds.
    Info(InfoArgs),
    /// Ray trace the image the model defines for a scene (slow, exact),
    /// and with `--compare` Umbra's error against it.
    Reference(reference::ReferenceArgs),
    /// Sweep every accuracy knob: each setting's frame time beside its
    /// error against the reference, as a report, a CSV, a Pareto plot and
    /// error images.
    Accuracy(accuracy::AccuracyArgs),
}

/// The renderer's settings that `render` and `bench` both take.
#[derive(clap::Args)]
struct RenderFlags {
    /// Shading for every object (overrides each object's own).
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    threads: Option<u64>,
    /// Shadows for every light (overrides the scene's; `scene` keeps them).
    #[arg(long, value_enum, default_value_t = ShadowsArg::Scene)]
    shadows: ShadowsArg,
    /// Texels per side of every shadow map (overrides the scene's; 16 to 4096).
    #[arg(long, value_parser = clap::value_parser!(u32).range(16..=4096))]
    shadow_map_size: Option<u32>,
    /// Side of every PCF kernel under `--shadows pcf` (odd, 3 to 15;
    /// overrides each light's `pcf_kernel`).
    #[arg(long, value_parser = parse_pcf_kernel)]
    pcf_kernel: Option<u32>,
    /// The soft-shadow budget: most taps per side of every PCSS filter
    /// (overrides each light's `pcss_taps`; 2 to 48, where 48 takes one
    /// tap per texel of the widest penumbra).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=48))]
    pcss_taps: Option<u32>,
    /// The planner's error budget: the most 8-bit levels (before
    /// rounding) the lights it skips may move a pixel (0 to 64; the
    /// default 0.5 moves the rounded output by at most one level).
    #[arg(long, value_name = "LEVELS", default_value_t = RenderOptions::DEFAULT_SKIP_LEVELS,
          value_parser = parse_skip_levels)]
    skip_levels: f32,
    /// Skip nothing: no culling, no light or term skipping (to check or time
    /// the planner).
    #[arg(long)]
    exhaustive: bool,
    /// How the Phong shader runs: `simd` (8 fragments at a time, AVX2 where
    /// the CPU has it) or `scalar` (one at a time, the reference).
    #[arg(long, value_enum, default_value_t = KernelArg::Simd)]
    kernel: KernelArg,
    /// Whether each frame first draws every triangle's depth alone, so
    /// that each pixel is shaded once: `auto` (where the last frame drew
    /// at least 1.1 fragments per pixel), `on` or `off`. The image is the
    /// same either way.
    #[arg(long, value_enum, default_value_t = PrepassArg::Auto)]
    prepass: PrepassArg,
    /// Most memory the scene may use, e.g. `512M` or `8G` (default: half
    /// of the machine's); a scene over it is refused.
    #[arg(long, value_name = "SIZE", value_parser = parse_memory_limit)]
    memory_limit: Option<u64>,
}

impl RenderFlags {
    /// The renderer's options for `view` with `interpolation` on the
    /// background of `settings`.
    fn options(
        &self,
        view: View,
        interpolation: Interpolation,
        settings: &RenderSettings,
    ) -> RenderOptions {
        RenderOptions {
            kernel: match self.kernel {
                KernelArg::Simd => Kernel::Simd,
                KernelArg::Scalar => Kernel::Scalar,
            },
            shading: self.shading.map(|s| match s {
                ShadingArg::Flat => Shading::Flat,
                ShadingArg::Gouraud => Shading::Gouraud,
                ShadingArg::Phong => Shading::Phong,
            }),
            interpolation,
            view,
            background: settings.background,
            // At most 256 (the parser's range): the cast cannot truncate.
            threads: self.threads.map(|n| n as usize),
            shadows: ShadowOverrides {
                quality: self.shadows.quality(),
                map_size: self.shadow_map_size,
                pcf_kernel: self.pcf_kernel,
                pcss_taps: self.pcss_taps,
            },
            exhaustive: self.exhaustive,
            depth_prepass: match self.prepass {
                PrepassArg::Auto => DepthPrepass::Auto,
                PrepassArg::On => DepthPrepass::On,
                PrepassArg::Off => DepthPrepass::Off,
            },
            skip_levels: self.skip_levels,
        }
    }
}

#[derive(clap::Args)]
struct BenchArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    /// Timed frames (after the untimed warm-up frames).
    #[arg(long, default_value_t = 30, value_parser = parse_frames)]
    frames: u64,
    /// Render every shadow map every frame, as renderers without a shadow
    /// cache do (by default maps are reused while their light and casters
    /// are unchanged, as in the window).
    #[arg(long)]
    cold: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "1280x720")]
    size: (u32, u32),
    /// Turn the camera about its target at this many degrees per second,
    /// frames 1/30 s apart, so that every frame differs.
    #[arg(long, value_name = "DEG_PER_S", value_parser = parse_turntable)]
    turntable: Option<f32>,
    #[command(flatten)]
    render: RenderFlags,
    #[command(flatten)]
    files: FileFlags,
}

#[derive(clap::Args)]
struct ViewArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    files: FileFlags,
    #[command(flatten)]
    run: umbra::runtime::RunArgs,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "frame.png")]
    output: PathBuf,
    /// Image width in pixels (overrides the scene's; 1 to 8192).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene's; 1 to 8192).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    height: Option<u32>,
    /// Attribute interpolation.
    #[arg(long, value_enum, default_value_t = InterpolationArg::Perspective)]
    interpolation: InterpolationArg,
    /// What to show.
    #[arg(long, value_enum, default_value_t = ViewArg::Color)]
    view: ViewArg,
    /// Output encoding (overrides the scene's; `overdraw` defaults to linear).
    #[arg(long, value_enum)]
    encoding: Option<EncodingArg>,
    #[command(flatten)]
    render: RenderFlags,
    /// Write frame statistics as JSON to this file.
    #[arg(long)]
    stats: Option<PathBuf>,
    #[command(flatten)]
    files: FileFlags,
}

#[derive(clap::Args)]
struct InfoArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb).
    file: PathBuf,
    /// Most memory the scene's meshes may use, e.g. `512M` or `8G`
    /// (default: half of the machine's).
    #[arg(long, value_name = "SIZE", value_parser = parse_memory_limit)]
    memory_limit: Option<u64>,
    #[command(flatten)]
    files: FileFlags,
}

#[derive(Clone, Copy, ValueEnum)]
enum PrepassArg {
    Auto,
    On,
    Off,
}

#[derive(Clone, Copy, ValueEnum)]
enum KernelArg {
    Simd,
    Scalar,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Copy, ValueEnum)]
enum InterpolationArg {
    Perspective,
    Affine,
}

#[derive(Clone, Copy, ValueEnum)]
enum EncodingArg {
    Srgb,
    Linear,
}

fn main() -> ExitCode {
    // Bad flags exit with 1 like every other user error (clap's own
    // default is 2); `--help` and `--version` print and exit 0.
    let cli = match parse_cli(std::env::args_os()) {
        Ok(cli) => cli,
        Err(error) if error.use_stderr() => {
            eprintln!("umbra: {}", flag_error_line(&error));
            return ExitCode::FAILURE;
        }
        Err(help) => {
            // Printing to a closed pipe is not worth a panic.
            let _ = help.print();
            return ExitCode::SUCCESS;
        }
    };
    let result = match cli.command {
        Command::Render(args) => render(&args),
        Command::View(args) => view(args),
        Command::Bench(args) => bench(&args),
        Command::Info(args) => info(&args),
        Command::Reference(args) => reference::reference(&args),
        Command::Accuracy(args) => accuracy::accuracy(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("umbra: error: {}", one_line(&message));
            ExitCode::FAILURE
        }
    }
}

/// The command line `args` (the program's name first), each flag's value
/// taken as given (see [`option_values_as_given`]).
fn parse_cli<I, T>(args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    use clap::{CommandFactory, FromArgMatches};
    let matches = option_values_as_given(Cli::command()).try_get_matches_from(args)?;
    Cli::from_arg_matches(&matches)
}

/// Prints `warning` to stderr as one line.
fn warn(warning: &impl std::fmt::Display) {
    eprintln!("umbra: warning: {}", one_line(&warning.to_string()));
}

/// The memory limit a flag gives, or the machine's default.
fn memory_limit(flag: Option<u64>) -> u64 {
    flag.unwrap_or_else(assets::default_memory_limit)
}

/// How the scene or model is read: the flags every command that loads one
/// takes.
#[derive(clap::Args, Clone, Copy)]
pub(crate) struct FileFlags {
    /// Allow paths in scene files that are absolute or leave the file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
    /// Which axis of a model file (OBJ, glTF) points up: `z` turns a Z-up
    /// scan or CAD file upright (a scene file says it per object, `up = "z"`).
    #[arg(long, value_enum, default_value_t = UpArg::Y)]
    up: UpArg,
}

/// `--up`.
#[derive(Clone, Copy, ValueEnum)]
enum UpArg {
    Y,
    Z,
}

fn load(scene: Option<&Path>, files: &FileFlags, memory_limit: u64) -> Result<LoadedScene, String> {
    let options = LoadOptions {
        allow_outside_paths: files.allow_outside_paths,
        memory_limit,
        up: match files.up {
            UpArg::Y => assets::UpAxis::Y,
            UpArg::Z => assets::UpAxis::Z,
        },
    };
    let loaded = match scene {
        Some(path) => assets::load(path, &options),
        None => {
            let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
            assets::load_scene_str(SHOWCASE, &base, "showcase.toml", &options)
        }
    };
    loaded.map_err(|e| match e {
        assets::AssetError::OverBudget { .. } => format!("{e}; raise --memory-limit"),
        e => e.to_string(),
    })
}

/// Refuses a frame over the memory limit before it allocates: what is
/// too big, by how much, and what would help.
fn check_memory(
    scene: &LoadedScene,
    (width, height): (u32, u32),
    options: &RenderOptions,
    limit: u64,
) -> Result<(), String> {
    umbra::shade::estimate_memory(&scene.world, width, height, options)
        .check(limit)
        .map_err(|e| {
            format!("{e}; lower the cost (image size, --shadow-map-size, --shadows) or raise --memory-limit")
        })
}

/// Warns when shadow maps could not get their memory: their lights were
/// drawn without shadows, which the image alone would not say.
fn warn_missing_maps(stats: &umbra::shade::FrameStats) {
    let missing = stats.shadow_maps_out_of_memory();
    if missing > 0 {
        warn(&format!(
            "{missing} shadow map(s) could not get their memory; their lights are drawn without shadows"
        ));
    }
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let progress = std::io::stderr().is_terminal();
    let say = |what: &str| {
        if progress {
            eprintln!("umbra: {what}");
        }
    };
    if let Some(stats) = &args.stats {
        if assets::same_destination(stats, &args.output) {
            return Err(format!(
                "--stats and -o both name {}; give the statistics their own file",
                stats.display()
            ));
        }
    }
    say("loading");
    let limit = memory_limit(args.render.memory_limit);
    let scene = load(args.scene.as_deref(), &args.files, limit)?;
    for warning in &scene.warnings {
        warn(warning);
    }
    let width = args.width.unwrap_or(scene.settings.width);
    let height = args.height.unwrap_or(scene.settings.height);
    // The error view renders the lit frame and compares it below.
    let view = args.view.view();
    let interpolation = match args.interpolation {
        InterpolationArg::Perspective => Interpolation::Perspective,
        InterpolationArg::Affine => Interpolation::Affine,
    };
    let options = args.render.options(view, interpolation, &scene.settings);
    check_memory(&scene, (width, height), &options, limit)?;
    let mut framebuffer =
        Framebuffer::new(width, height).map_err(|e| format!("--width/--height: {e}"))?;
    let mut renderer = Renderer::default();
    say(&format!("rendering {width}x{height}"));
    let stats = renderer.render(&scene.world, &scene.camera, &mut framebuffer, &options);
    warn_missing_maps(&stats);
    let encoding = match args.encoding {
        Some(EncodingArg::Srgb) => Encoding::Srgb,
        Some(EncodingArg::Linear) => Encoding::Linear,
        None => view_encoding(view, scene.settings.encoding),
    };
    let mut rgba = umbra::shade::encode_rgba8(&framebuffer, encoding);
    if matches!(args.view, ViewArg::Error) {
        say("tracing the reference");
        rgba = reference::error_image(
            &scene,
            (width, height),
            args.render.shadows,
            encoding,
            &rgba,
        )?;
    }
    // The image and the statistics appear together or not at all.
    let mut outputs = assets::Outputs::default();
    outputs
        .png(&args.output, width, height, &rgba)
        .map_err(|e| e.to_string())?;
    if let Some(path) = &args.stats {
        // The one frame's record, as `view --stats` writes each frame's.
        let record = frame_record(0, FrameOutcome::Rendered, || {
            frame_stats_json(&stats, renderer.plan(), &scene.world)
        });
        let json = serde_json::to_string_pretty(&record).expect("JSON values always serialize");
        outputs
            .text(path, &(json + "\n"))
            .map_err(|e| e.to_string())?;
    }
    outputs.commit().map_err(|e| e.to_string())?;
    say(&format!("wrote {}", args.output.display()));
    Ok(())
}

fn view(args: ViewArgs) -> Result<(), String> {
    let limit = memory_limit(args.run.memory_limit);
    let scene = load(args.scene.as_deref(), &args.files, limit)?;
    let title = match &args.scene {
        Some(path) => format!("umbra view {}", path.display()),
        None => "umbra view showcase".to_owned(),
    };
    umbra::runtime::App::new(title)
        .scene(scene)
        .args(args.run)
        .run()
        .map_err(|e| e.to_string())
}

/// Frames rendered before the timed ones, so that the thread pool, the
/// buffers and (unless `--cold`) the shadow maps are ready as in a window
/// that has been open a moment.
const WARM_UP_FRAMES: u64 = 2;

/// The simulated time between two frames of a `--turntable` run.
const BENCH_FRAME_SECONDS: f32 = 1.0 / 30.0;

fn bench(args: &BenchArgs) -> Result<(), String> {
    let limit = memory_limit(args.render.memory_limit);
    let scene = load(args.scene.as_deref(), &args.files, limit)?;
    for warning in &scene.warnings {
        warn(warning);
    }
    let (width, height) = args.size;
    let options = args
        .render
        .options(View::Color, Interpolation::Perspective, &scene.settings);
    check_memory(&scene, args.size, &options, limit)?;
    let mut framebuffer = Framebuffer::new(width, height).map_err(|e| format!("--size: {e}"))?;
    // The same controller `view --turntable` turns, so both orbit alike.
    let mut orbit = OrbitController::from_camera(&scene.camera);
    let mut renderer = Renderer::default();
    let mut samples = Vec::with_capacity(args.frames as usize);
    let mut threads = 0;
    for frame in 0..WARM_UP_FRAMES + args.frames {
        let camera = match args.turntable {
            Some(deg_per_s) => {
                orbit.yaw_rad += (deg_per_s * BENCH_FRAME_SECONDS).to_radians();
                orbit.apply(&scene.camera)
            }
            None => scene.camera,
        };
        if args.cold {
            renderer.forget_shadow_maps();
        }
        let stats = renderer.render(&scene.world, &camera, &mut framebuffer, &options);
        if frame == 0 {
            warn_missing_maps(&stats);
        }
        threads = stats.threads;
        if frame >= WARM_UP_FRAMES {
            samples.push(bench::FrameSample::new(&stats));
        }
    }
    let setup = bench::BenchSetup {
        scene: match &args.scene {
            Some(path) => path.display().to_string(),
            None => "showcase".to_owned(),
        },
        width,
        height,
        threads,
        cold: args.cold,
        warm_up: WARM_UP_FRAMES,
    };
    let report = bench::BenchReport::new(setup, &samples)
        .ok_or("no frame was timed (a stage's time was not a number)")?;
    if args.json {
        println!("{}", report.json());
    } else {
        print!("{}", report.table());
    }
    Ok(())
}

fn info(args: &InfoArgs) -> Result<(), String> {
    let scene = load(
        Some(&args.file),
        &args.files,
        memory_limit(args.memory_limit),
    )?;
    use umbra::scene::{AmbientLight, DirectionalLight, Material, Mesh, PointLight, SpotLight};
    let mut objects = 0;
    let mut triangles = 0;
    let mut materials = Vec::new();
    for (mesh, material) in scene.world.query::<(&Mesh, &Material)>().iter() {
        objects += 1;
        triangles += mesh.triangles().len();
        if !materials.contains(material) {
            materials.push(*material);
        }
    }
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    println!("{}", one_line(&args.file.display().to_string()));
    println!(
        "  {}, {}",
        count(objects, "object"),
        count(triangles, "triangle")
    );
    println!("  {}", count(materials.len(), "distinct material"));
    let lights = [
        (
            "ambient",
            scene.world.query::<&AmbientLight>().iter().count(),
        ),
        (
            "directional",
            scene.world.query::<&DirectionalLight>().iter().count(),
        ),
        ("point", scene.world.query::<&PointLight>().iter().count()),
        ("spot", scene.world.query::<&SpotLight>().iter().count()),
    ];
    let light_list: Vec<String> = lights.iter().map(|(k, n)| format!("{n} {k}")).collect();
    println!("  lights: {}", light_list.join(", "));
    println!(
        "  image: {}x{}, {}",
        scene.settings.width,
        scene.settings.height,
        scene.settings.encoding.name()
    );
    println!("  {}", count(scene.warnings.len(), "warning"));
    for warning in &scene.warnings {
        println!("    {}", one_line(&warning.to_string()));
    }
    Ok(())
}

/// `--pcf-kernel`: an odd side from 3 to the largest kernel.
fn parse_pcf_kernel(text: &str) -> Result<u32, String> {
    let max = umbra::scene::LightShadows::MAX_PCF_KERNEL;
    match text.trim().parse::<u32>() {
        Ok(k) if k % 2 == 1 && (3..=max).contains(&k) => Ok(k),
        _ => Err(format!("{text:?} is not an odd side from 3 to {max}")),
    }
}

/// `--skip-levels`: a budget from 0 to 64 levels.
fn parse_skip_levels(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(v) if (0.0..=64.0).contains(&v) => Ok(v),
        _ => Err(format!("{text:?} is not a number of levels from 0 to 64")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Every flag of every subcommand that takes a value, with its long
    /// name.
    fn value_flags() -> Vec<(String, String)> {
        let cli = Cli::command();
        let mut flags = Vec::new();
        for sub in cli.get_subcommands() {
            for arg in sub.get_arguments() {
                let takes_value = arg.get_num_args().is_some_and(|n| n.takes_values())
                    || arg.get_action().takes_values();
                if let (Some(long), true) = (arg.get_long(), takes_value) {
                    flags.push((sub.get_name().to_string(), long.to_string()));
                }
            }
        }
        flags
    }

    #[test]
    fn a_bad_value_for_any_flag_is_one_line_that_names_the_flag() {
        let flags = value_flags();
        // Sanity: the walk found the flags this test is about.
        for expected in ["width", "threads", "frames", "size", "shadow-map-size"] {
            assert!(flags.iter().any(|(_, f)| f == expected), "{expected}");
        }
        for (sub, flag) in &flags {
            for bad in ["-1", "-5x3", "1e99", "\u{1b}[2J\nnext"] {
                let args = ["umbra", sub.as_str(), &format!("--{flag}"), bad];
                let numeric = ["width", "height", "threads", "frames", "size", "fixed-dt"];
                let error = match parse_cli(args) {
                    Err(error) => error,
                    Ok(_) if bad == "-1" && numeric.contains(&flag.as_str()) => {
                        panic!("{sub} --{flag} -1 was accepted")
                    }
                    // Paths take any text.
                    Ok(_) => continue,
                };
                let line = flag_error_line(&error);
                assert!(
                    line.contains(&format!("--{flag}")),
                    "{sub} --{flag} {bad:?}: {line}"
                );
                assert!(
                    !line.chars().any(char::is_control),
                    "{sub} --{flag} {bad:?}: {line}"
                );
            }
        }
    }

    #[test]
    fn thread_counts_are_bounded() {
        for sub in ["render", "bench", "view"] {
            for bad in ["0", "257", "100000"] {
                let Err(error) = parse_cli(["umbra", sub, "--threads", bad]) else {
                    panic!("{sub} --threads {bad} was accepted");
                };
                let line = flag_error_line(&error);
                assert!(line.contains("1..=256"), "{line}");
            }
        }
    }

    #[test]
    fn kernel_sides_and_budgets_are_checked() {
        assert_eq!(parse_pcf_kernel("5"), Ok(5));
        for bad in ["1", "4", "17", "x", "-3"] {
            assert!(parse_pcf_kernel(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_skip_levels("0"), Ok(0.0));
        assert_eq!(parse_skip_levels("8"), Ok(8.0));
        for bad in ["-1", "65", "NaN", "inf", ""] {
            assert!(parse_skip_levels(bad).is_err(), "{bad}");
        }
    }
}
