//! `umbra reference`: the image docs/MODEL.md defines for a scene, ray
//! traced in `f64` (the `umbra-reference` crate), and with `--compare`
//! how far Umbra's own frame of it lies from that.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use umbra::assets;
use umbra::raster::{Framebuffer, Interpolation};
use umbra::reference::{
    Geometry, ImageError, ReferenceImage, ReferenceOptions, ReferenceScene, ShadowMode,
};
use umbra::runtime::{ShadowsArg, reference_shadow_mode};
use umbra::shade::{Renderer, View};

use crate::{MAX_SIDE, RenderFlags, check_memory, load, memory_limit, warn, warn_missing_maps};

#[derive(clap::Args)]
pub(crate) struct ReferenceArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "reference.png")]
    output: PathBuf,
    /// Image width in pixels (overrides the scene's; 1 to 8192).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene's; 1 to 8192).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    height: Option<u32>,
    /// Strata per side of a soft light's samples: n² shadow rays per
    /// point where a caster may hide part of the light (1 to 256).
    #[arg(long, default_value_t = ReferenceOptions::DEFAULT_SAMPLES_PER_SIDE,
          value_parser = clap::value_parser!(u32).range(1..=256))]
    samples: u32,
    /// What built-in shapes are traced as: their exact surfaces
    /// (`analytic`, the geometry itself) or their triangles (`mesh`, what
    /// the rasterizer draws).
    #[arg(long, value_enum, default_value_t = GeometryArg::Analytic)]
    geometry: GeometryArg,
    /// Seed of the samples' jitter.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also render Umbra's frame with the same flags and print its error
    /// against the reference.
    #[arg(long)]
    compare: bool,
    #[command(flatten)]
    render: RenderFlags,
    #[command(flatten)]
    files: crate::FileFlags,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum GeometryArg {
    Analytic,
    Mesh,
}

/// The reference's shadows for the renderer's `--shadows`: the light as
/// the scene (or the override) makes it, whatever filter approximates it.
fn shadow_mode(shadows: ShadowsArg) -> ShadowMode {
    reference_shadow_mode(shadows.quality())
}

pub(crate) fn reference(args: &ReferenceArgs) -> Result<(), String> {
    let limit = memory_limit(args.render.memory_limit);
    let scene = load(args.scene.as_deref(), &args.files, limit)?;
    for warning in &scene.warnings {
        warn(warning);
    }
    let width = args.width.unwrap_or(scene.settings.width);
    let height = args.height.unwrap_or(scene.settings.height);
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = args.render.threads {
        // At most 256 (the parser's range).
        pool = pool.num_threads(threads as usize);
    }
    let pool = pool
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))?;
    let reference_scene = ReferenceScene::new(
        &scene.world,
        &scene.camera,
        (width, height),
        scene.settings.background,
        shadow_mode(args.render.shadows),
        match args.geometry {
            GeometryArg::Analytic => Geometry::Analytic,
            GeometryArg::Mesh => Geometry::Mesh,
        },
    );
    let options = ReferenceOptions {
        samples_per_side: args.samples,
        seed: args.seed,
    };
    let started = Instant::now();
    let image = trace(&reference_scene, &options, Some(&pool))?;
    let seconds = started.elapsed().as_secs_f64();
    let reference_rgba = image.encode_rgba8(scene.settings.encoding);
    println!(
        "reference: {width}x{height}, {} triangles and {} exact shapes, {}² samples per soft light, {seconds:.1} s",
        reference_scene.triangle_count(),
        reference_scene.analytic_shape_count(),
        args.samples
    );
    let mut outputs = assets::Outputs::default();
    outputs
        .png(&args.output, width, height, &reference_rgba)
        .map_err(|e| e.to_string())?;
    outputs.commit().map_err(|e| e.to_string())?;
    if args.compare {
        let render_options =
            args.render
                .options(View::Color, Interpolation::Perspective, &scene.settings);
        check_memory(&scene, (width, height), &render_options, limit)?;
        let mut framebuffer =
            Framebuffer::new(width, height).map_err(|e| format!("--width/--height: {e}"))?;
        let stats = Renderer::default().render(
            &scene.world,
            &scene.camera,
            &mut framebuffer,
            &render_options,
        );
        warn_missing_maps(&stats);
        let rgba = umbra::shade::encode_rgba8(&framebuffer, scene.settings.encoding);
        let error =
            ImageError::between(&rgba, &reference_rgba).ok_or("the two images differ in size")?;
        println!(
            "umbra against the reference: mean {:.3} levels, p99 {}, max {}, {:.3} % of pixels more than 1 level off",
            error.mean, error.p99, error.max, error.over_one_percent
        );
    }
    Ok(())
}

/// The false-colour error (`umbra render --view error`) of `frame`
/// (RGBA8 in `encoding`, `width × height`) against the
/// reference of `scene`, traced with the built-in shapes' exact surfaces
/// and the shadows `--shadows` asks for, with the default samples; the
/// error's summary goes to stderr.
pub(crate) fn error_image(
    scene: &assets::LoadedScene,
    (width, height): (u32, u32),
    shadows: ShadowsArg,
    encoding: umbra::scene::Encoding,
    frame: &[u8],
) -> Result<Vec<u8>, String> {
    let reference_scene = ReferenceScene::new(
        &scene.world,
        &scene.camera,
        (width, height),
        scene.settings.background,
        shadow_mode(shadows),
        Geometry::Analytic,
    );
    let image = trace(&reference_scene, &ReferenceOptions::default(), None)?;
    let reference_rgba = image.encode_rgba8(encoding);
    let error = ImageError::between(frame, &reference_rgba)
        .ok_or("the frame and the reference differ in size")?;
    eprintln!(
        "umbra: error against the reference: mean {:.3} levels, p99 {}, max {}, {:.3} % of pixels more than 1 level off",
        error.mean, error.p99, error.max, error.over_one_percent
    );
    umbra::reference::false_colour(frame, &reference_rgba)
        .ok_or_else(|| "the frame and the reference differ in size".to_owned())
}

/// The reference image of `scene` on `pool` (rayon's global pool when
/// `None`), with a progress bar on a terminal.
pub(crate) fn trace(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    pool: Option<&rayon::ThreadPool>,
) -> Result<ReferenceImage, String> {
    let rows_done = AtomicUsize::new(0);
    let height = scene.height();
    std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let render = || umbra::reference::render(scene, options, &rows_done);
            match pool {
                Some(pool) => pool.install(render),
                None => render(),
            }
        });
        show_progress(&rows_done, height, || worker.is_finished());
        worker.join()
    })
    .map_err(|_| "the reference renderer stopped unexpectedly".to_string())
}

/// A progress bar of the rows done on a terminal (nothing elsewhere),
/// until `finished`.
fn show_progress(rows_done: &AtomicUsize, height: u32, finished: impl Fn() -> bool) {
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(u64::from(height))
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("reference {bar:40} {pos}/{len} rows, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    while !finished() {
        bar.set_position(rows_done.load(Ordering::Relaxed) as u64);
        std::thread::sleep(Duration::from_millis(100));
    }
    bar.finish_and_clear();
}
