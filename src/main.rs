//! The `umbra` command: render a scene or model headless to PNG, or report
//! what a file holds.
#![forbid(unsafe_code)]

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use umbra::assets::{self, LoadOptions, LoadedScene};
use umbra::raster::{Framebuffer, Interpolation};
use umbra::runtime::{FrameOutcome, ShadowsArg, frame_record, frame_stats_json, view_encoding};
use umbra::scene::{Encoding, Shading};
use umbra::shade::{RenderOptions, Renderer, ShadowOverrides, View};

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
    /// Print what a scene or model file holds.
    Info(InfoArgs),
}

#[derive(clap::Args)]
struct ViewArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    /// Allow paths in scene files that are absolute or leave the file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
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
    /// Image width in pixels (overrides the scene's).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene's).
    #[arg(long)]
    height: Option<u32>,
    /// Shading for every object (overrides each object's own).
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// Attribute interpolation.
    #[arg(long, value_enum, default_value_t = InterpolationArg::Perspective)]
    interpolation: InterpolationArg,
    /// What to show.
    #[arg(long, value_enum, default_value_t = ViewArg::Color)]
    view: ViewArg,
    /// Output encoding (overrides the scene's; `overdraw` defaults to linear).
    #[arg(long, value_enum)]
    encoding: Option<EncodingArg>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Shadows for every light (overrides the scene's; `scene` keeps them).
    #[arg(long, value_enum, default_value_t = ShadowsArg::Scene)]
    shadows: ShadowsArg,
    /// Texels per side of every shadow map (overrides the scene's; 16 to 4096).
    #[arg(long, value_parser = clap::value_parser!(u32).range(16..=4096))]
    shadow_map_size: Option<u32>,
    /// Skip nothing: no culling, no light or term skipping (to check or time
    /// the planner).
    #[arg(long)]
    exhaustive: bool,
    /// Write frame statistics as JSON to this file.
    #[arg(long)]
    stats: Option<PathBuf>,
    /// Allow paths in scene files that are absolute or leave the file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
}

#[derive(clap::Args)]
struct InfoArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb).
    file: PathBuf,
    /// Allow paths in scene files that are absolute or leave the file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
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
enum ViewArg {
    Color,
    Depth,
    Normals,
    Overdraw,
    ShadowMask,
    LightCount,
}

#[derive(Clone, Copy, ValueEnum)]
enum EncodingArg {
    Srgb,
    Linear,
}

fn main() -> ExitCode {
    // Bad flags exit with 1 like every other user error (clap's own
    // default is 2); `--help` and `--version` print and exit 0.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            let code = if error.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
            // Printing to a closed pipe is not worth a panic.
            let _ = error.print();
            return code;
        }
    };
    let result = match cli.command {
        Command::Render(args) => render(&args),
        Command::View(args) => view(args),
        Command::Info(args) => info(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("umbra: error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn load(scene: Option<&Path>, allow_outside_paths: bool) -> Result<LoadedScene, String> {
    let options = LoadOptions {
        allow_outside_paths,
    };
    let loaded = match scene {
        Some(path) => assets::load(path, &options),
        None => {
            let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
            assets::load_scene_str(SHOWCASE, &base, "showcase.toml", &options)
        }
    };
    loaded.map_err(|e| e.to_string())
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let progress = std::io::stderr().is_terminal();
    let say = |what: &str| {
        if progress {
            eprintln!("umbra: {what}");
        }
    };
    say("loading");
    let scene = load(args.scene.as_deref(), args.allow_outside_paths)?;
    for warning in &scene.warnings {
        eprintln!("umbra: warning: {warning}");
    }
    let width = args.width.unwrap_or(scene.settings.width);
    let height = args.height.unwrap_or(scene.settings.height);
    let mut framebuffer =
        Framebuffer::new(width, height).map_err(|e| format!("--width/--height: {e}"))?;
    let view = match args.view {
        ViewArg::Color => View::Color,
        ViewArg::Depth => View::Depth,
        ViewArg::Normals => View::Normals,
        ViewArg::Overdraw => View::Overdraw,
        ViewArg::ShadowMask => View::ShadowMask,
        ViewArg::LightCount => View::LightCount,
    };
    let options = RenderOptions {
        shading: args.shading.map(|s| match s {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        }),
        interpolation: match args.interpolation {
            InterpolationArg::Perspective => Interpolation::Perspective,
            InterpolationArg::Affine => Interpolation::Affine,
        },
        view,
        background: scene.settings.background,
        threads: args.threads,
        shadows: ShadowOverrides {
            quality: args.shadows.quality(),
            map_size: args.shadow_map_size,
        },
        exhaustive: args.exhaustive,
    };
    if args.threads == Some(0) {
        return Err("--threads: must be at least 1".into());
    }
    let mut renderer = Renderer::default();
    say(&format!("rendering {width}x{height}"));
    let stats = renderer.render(&scene.world, &scene.camera, &mut framebuffer, &options);
    let encoding = match args.encoding {
        Some(EncodingArg::Srgb) => Encoding::Srgb,
        Some(EncodingArg::Linear) => Encoding::Linear,
        None => view_encoding(view, scene.settings.encoding),
    };
    let rgba = umbra::shade::encode_rgba8(&framebuffer, encoding);
    assets::write_png(&args.output, width, height, &rgba).map_err(|e| e.to_string())?;
    say(&format!("wrote {}", args.output.display()));
    if let Some(path) = &args.stats {
        // The one frame's record, as `view --stats` writes each frame's.
        let record = frame_record(0, FrameOutcome::Rendered, || {
            frame_stats_json(&stats, renderer.plan(), &scene.world)
        });
        let json = serde_json::to_string_pretty(&record).expect("JSON values always serialize");
        assets::write_text(path, &(json + "\n")).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn view(args: ViewArgs) -> Result<(), String> {
    let scene = load(args.scene.as_deref(), args.allow_outside_paths)?;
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

fn info(args: &InfoArgs) -> Result<(), String> {
    let scene = load(Some(&args.file), args.allow_outside_paths)?;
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
    println!("{}", args.file.display());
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
        println!("    {warning}");
    }
    Ok(())
}
