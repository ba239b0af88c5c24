//! `umbra accuracy`: every accuracy knob swept from the scene's own
//! settings, each point's frame time beside its error against the exact
//! reference (docs/MODEL.md §12), written as a report, a CSV, a Pareto
//! plot and one false-colour error image per point.

mod plot;
mod report;
mod sweep;

use std::path::PathBuf;
use std::time::Instant;

use umbra::assets;
use umbra::raster::Framebuffer;
use umbra::reference::{
    Geometry, ImageError, ReferenceOptions, ReferenceScene, ShadowMode, false_colour,
    shadow_edge_error,
};
use umbra::scene::hecs::{Entity, World};
use umbra::scene::{Camera, Encoding, Mesh, Shape};
use umbra::shade::{RenderOptions, Renderer, Stage, View};

use crate::{check_memory, load, memory_limit, warn, warn_missing_maps};
use report::{Heading, Row};
use sweep::{Knob, Measured, Point, Settings};

#[derive(clap::Args)]
pub(crate) struct AccuracyArgs {
    /// Scene (.toml) or model (.obj, .gltf, .glb); the built-in showcase
    /// scene when omitted.
    scene: Option<PathBuf>,
    /// Folder to write the report into (made if missing): report.md,
    /// points.csv, pareto.png, reference.png, error-<point>.png and
    /// error-scale.png.
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// A coarse sweep: fewer values per knob, a quarter of the scene's
    /// image size, 3 frames a point, 16² reference samples.
    #[arg(long)]
    quick: bool,
    /// Image size, WIDTHxHEIGHT (default: the scene's; a quarter of it
    /// with --quick).
    #[arg(long, value_name = "WxH", value_parser = umbra::runtime::parse_size)]
    size: Option<(u32, u32)>,
    /// Timed frames per point, each rendering its shadow maps (default 15;
    /// 3 with --quick).
    #[arg(long, value_parser = umbra::runtime::parse_frames)]
    frames: Option<u64>,
    /// Strata per side of the reference's soft lights (default 32; 16
    /// with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    samples: Option<u32>,
    /// Most memory the scene may use, e.g. `512M` or `8G` (default: half
    /// of the machine's).
    #[arg(long, value_name = "SIZE", value_parser = umbra::runtime::parse_memory_limit)]
    memory_limit: Option<u64>,
    #[command(flatten)]
    files: crate::FileFlags,
}

/// The built-in shapes' meshes as loaded, to re-tessellate from and to
/// restore.
struct Shapes {
    entities: Vec<(Entity, Mesh, Shape)>,
}

impl Shapes {
    fn of(world: &World) -> Self {
        let entities = world
            .query::<(Entity, &Mesh, &Shape)>()
            .iter()
            .map(|(entity, mesh, shape)| (entity, mesh.clone(), *shape))
            .collect();
        Self { entities }
    }

    /// Gives every shape `factor` times its segments (1: the loaded
    /// meshes), if their meshes fit `limit` bytes.
    fn tessellate(&self, world: &mut World, factor: f32, limit: u64) -> Result<(), String> {
        // Identical shapes share one mesh, as the loader builds them.
        let mut distinct: Vec<Shape> = Vec::new();
        for (_, _, shape) in &self.entities {
            let shape = shape.tessellated(factor);
            if !distinct.contains(&shape) {
                distinct.push(shape);
            }
        }
        let bytes = distinct.iter().fold(0u64, |sum, s| {
            sum.saturating_add(s.mesh_size().mesh_bytes())
        });
        if factor != 1.0 && bytes > limit {
            return Err(format!(
                "{factor}× tessellation needs {} of meshes, over the memory limit of {}",
                umbra::scene::Bytes(bytes),
                umbra::scene::Bytes(limit)
            ));
        }
        let mut built: Vec<(Shape, Mesh)> = Vec::new();
        for (entity, loaded, shape) in &self.entities {
            let mesh = if factor == 1.0 {
                loaded.clone()
            } else {
                let shape = shape.tessellated(factor);
                match built.iter().find(|(s, _)| *s == shape) {
                    Some((_, mesh)) => mesh.clone(),
                    None => {
                        let mesh = Mesh::new(
                            shape
                                .mesh()
                                .map_err(|e| format!("{factor}× tessellation: {e}"))?,
                        );
                        built.push((shape, mesh.clone()));
                        mesh
                    }
                }
            };
            world
                .insert_one(*entity, mesh)
                .map_err(|_| "a shape's entity is gone".to_owned())?;
        }
        Ok(())
    }
}

/// One point's frames: the median, fastest and slowest frame in ms, and
/// the last frame encoded.
struct Frames {
    ms: Vec<f64>,
    rgba: Vec<u8>,
    /// The shadow-mask view of the same frame: per pixel the visibility
    /// of the shadowed lights.
    shadow_mask: Vec<f64>,
}

/// Renders `frames` timed frames (after one untimed) of `world`, each
/// rendering its shadow maps, as `umbra bench --cold` does.
fn time_frames(
    world: &World,
    camera: &Camera,
    (width, height): (u32, u32),
    options: &RenderOptions,
    frames: u64,
    encoding: Encoding,
) -> Result<Frames, String> {
    let mut framebuffer = Framebuffer::new(width, height).map_err(|e| format!("--size: {e}"))?;
    let mut renderer = Renderer::default();
    let mut ms = Vec::with_capacity(frames as usize);
    for frame in 0..=frames {
        renderer.forget_shadow_maps();
        let stats = renderer.render(world, camera, &mut framebuffer, options);
        if frame == 0 {
            warn_missing_maps(&stats);
        } else {
            ms.push(Stage::ALL.iter().map(|&s| stats.timings_ms.ms(s)).sum());
        }
    }
    let rgba = umbra::shade::encode_rgba8(&framebuffer, encoding);
    // The same frame's shadow mask, untimed, for the shadow edges.
    let mask_options = RenderOptions {
        view: View::ShadowMask,
        ..*options
    };
    renderer.render(world, camera, &mut framebuffer, &mask_options);
    let shadow_mask = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| framebuffer.color(x, y).map_or(0.0, |c| f64::from(c.x)))
        .collect();
    Ok(Frames {
        ms,
        rgba,
        shadow_mask,
    })
}

pub(crate) fn accuracy(args: &AccuracyArgs) -> Result<(), String> {
    let limit = memory_limit(args.memory_limit);
    let mut scene = load(args.scene.as_deref(), &args.files, limit)?;
    for warning in &scene.warnings {
        warn(warning);
    }
    let quick = args.quick;
    let (width, height) = args.size.unwrap_or(if quick {
        (
            (scene.settings.width / 4).max(1),
            (scene.settings.height / 4).max(1),
        )
    } else {
        (scene.settings.width, scene.settings.height)
    });
    let frames = args.frames.unwrap_or(if quick { 3 } else { 15 });
    let samples = args.samples.unwrap_or(if quick { 16 } else { 32 });
    let encoding = scene.settings.encoding;
    let base = RenderOptions {
        view: View::Color,
        background: scene.settings.background,
        ..RenderOptions::default()
    };
    check_memory(&scene, (width, height), &base, limit)?;
    std::fs::create_dir_all(&args.output)
        .map_err(|e| format!("{}: cannot make the folder: {e}", args.output.display()))?;
    let scene_name = match &args.scene {
        Some(path) => path.display().to_string(),
        None => "showcase".to_owned(),
    };

    // The exact image: the shapes' true surfaces, the lights as authored.
    let started = Instant::now();
    let reference_scene = ReferenceScene::new(
        &scene.world,
        &scene.camera,
        (width, height),
        scene.settings.background,
        ShadowMode::Scene,
        Geometry::Analytic,
    );
    let options = ReferenceOptions {
        samples_per_side: samples,
        seed: 0,
    };
    eprintln!(
        "umbra: accuracy: the reference, {width}x{height}, {} triangles and {} exact shapes, {samples}² samples per soft light",
        reference_scene.triangle_count(),
        reference_scene.analytic_shape_count()
    );
    let reference = crate::reference::trace(&reference_scene, &options, None)?;
    let reference_seconds = started.elapsed().as_secs_f64();
    let reference_rgba = reference.encode_rgba8(encoding);

    let shapes = Shapes::of(&scene.world);
    let rounds = if quick { 1 } else { ROUNDS };
    let context = Context {
        shapes: &shapes,
        camera: &scene.camera,
        size: (width, height),
        base: &base,
        frames_per_round: frames.div_ceil(rounds),
        rounds,
        encoding,
        limit,
    };
    let one_knob = sweep::points(quick);
    let mut measured = measure_all(&one_knob, &mut scene.world, &context);
    let own_rounds_ms = measured
        .iter()
        .find(|(p, _)| p.knob == Knob::Own)
        .map(|(_, m)| m.round_medians.clone())
        .unwrap_or_default();
    // The machine's noise: per point, how far apart its rounds' medians
    // lie, relative to their middle one; the median of that over points.
    let noise = crate::bench::Spread::of(measured.iter().filter_map(|(_, m)| {
        let rounds = crate::bench::Spread::of(m.round_medians.iter().copied())?;
        (m.round_medians.len() > 1 && rounds.median > 0.0)
            .then(|| (rounds.max - rounds.min) / rounds.median)
    }))
    .map_or(0.0, |s| s.median);
    // Every knob measured: now the combinations of their values.
    let errors: Vec<(Point, f64, f64)> = measured
        .iter()
        .map(|(p, m)| {
            let error = ImageError::between(&m.rgba, &reference_rgba).map_or(f64::NAN, |e| e.mean);
            (p.clone(), m.ms.median, error)
        })
        .collect();
    let summary: Vec<Measured<'_>> = errors
        .iter()
        .map(|(point, ms, mean)| Measured {
            point,
            ms: *ms,
            mean: *mean,
        })
        .collect();
    let combinations = sweep::combinations(&summary);
    measured.extend(measure_all(&combinations, &mut scene.world, &context));
    shapes.tessellate(&mut scene.world, 1.0, limit)?;

    let own_rgba = measured
        .iter()
        .find(|(p, _)| p.knob == Knob::Own)
        .map(|(_, m)| m.rgba.clone());
    let mut rows: Vec<Row> = Vec::new();
    let mut error_images: Vec<(String, Vec<u8>)> = Vec::new();
    for (point, m) in measured {
        let error = ImageError::between(&m.rgba, &reference_rgba)
            .ok_or("the frame and the reference differ in size")?;
        let same_as_own = own_rgba.as_ref() == Some(&m.rgba);
        if point.knob == Knob::Threads && !same_as_own {
            warn(&format!(
                "{}: the image differs from the one on every core (a bug: please report it)",
                point.name
            ));
        }
        let edge_px = shadow_edge_error(&m.shadow_mask, reference.shadow_mask(), width, height);
        let edge_text = edge_px.map_or("—".to_owned(), |px| format!("{px:.2} px"));
        eprintln!(
            "umbra: accuracy: {:<22} {:>8.1} ms  mean {:.3}  p99 {:>3}  max {:>3}  {:.2} % > 1 level  shadow edges {edge_text}",
            point.name, m.ms.median, error.mean, error.p99, error.max, error.over_one_percent
        );
        let image = false_colour(&m.rgba, &reference_rgba)
            .ok_or("the frame and the reference differ in size")?;
        error_images.push((point.name.clone(), image));
        rows.push(Row {
            point,
            ms_median: m.ms.median,
            ms_min: m.ms.min,
            ms_max: m.ms.max,
            error,
            edge_px,
            same_as_own,
        });
    }

    let heading = Heading {
        scene: scene_name.clone(),
        width,
        height,
        frames,
        samples,
        reference_seconds,
        threads: rayon::current_num_threads(),
        rounds,
        own_rounds_ms,
        noise,
    };
    let dir = &args.output;
    let mut outputs = assets::Outputs::default();
    let text = |outputs: &mut assets::Outputs, name: &str, text: &str| {
        outputs
            .text(&dir.join(name), text)
            .map_err(|e| e.to_string())
    };
    text(
        &mut outputs,
        "report.md",
        &report::markdown(&heading, &rows),
    )?;
    text(&mut outputs, "points.csv", &report::csv(&rows))?;
    let png = |outputs: &mut assets::Outputs, name: &str, (w, h): (u32, u32), rgba: &[u8]| {
        outputs
            .png(&dir.join(name), w, h, rgba)
            .map_err(|e| e.to_string())
    };
    let (plot_w, plot_h) = (1100, 720);
    let title = format!("{scene_name}: error against time ({width}x{height})");
    png(
        &mut outputs,
        "pareto.png",
        (plot_w, plot_h),
        &plot::pareto(&rows, &title, plot_w, plot_h)?,
    )?;
    png(
        &mut outputs,
        "error-scale.png",
        (520, 72),
        &plot::error_scale(520, 72)?,
    )?;
    png(
        &mut outputs,
        "reference.png",
        (width, height),
        &reference_rgba,
    )?;
    // The reference's shadow mask, as `--view shadow-mask` shows Umbra's.
    let mask_rgba: Vec<u8> = reference
        .shadow_mask()
        .iter()
        .flat_map(|v| {
            let grey = umbra::reference::encode(v.unwrap_or(0.0), Encoding::Linear);
            [grey, grey, grey, 255]
        })
        .collect();
    png(
        &mut outputs,
        "reference-shadow-mask.png",
        (width, height),
        &mask_rgba,
    )?;
    for (name, image) in &error_images {
        png(
            &mut outputs,
            &format!("error-{name}.png"),
            (width, height),
            image,
        )?;
    }
    outputs.commit().map_err(|e| e.to_string())?;
    println!(
        "accuracy: {} points of {scene_name} at {width}x{height} written to {}",
        rows.len(),
        dir.display()
    );
    Ok(())
}

/// Rounds of timing: every point is timed for a share of its frames in
/// each, so that a slow spell of a shared machine falls on all points
/// alike rather than on the few timed during it.
const ROUNDS: u64 = 3;

/// What every point is measured in.
struct Context<'a> {
    shapes: &'a Shapes,
    camera: &'a Camera,
    size: (u32, u32),
    base: &'a RenderOptions,
    frames_per_round: u64,
    rounds: u64,
    encoding: Encoding,
    limit: u64,
}

/// One point's figures over every round.
struct PointFrames {
    /// The spread of every timed frame.
    ms: crate::bench::Spread,
    /// The median of each round.
    round_medians: Vec<f64>,
    /// The last frame, encoded.
    rgba: Vec<u8>,
    /// Its shadow mask.
    shadow_mask: Vec<f64>,
}

/// Measures `points` in interleaved rounds; a point that cannot be
/// rendered (its tessellation over the memory limit) is left out with a
/// warning.
fn measure_all(
    points: &[Point],
    world: &mut World,
    context: &Context<'_>,
) -> Vec<(Point, PointFrames)> {
    // Per point: every frame's ms, each round's median, the last frame
    // and its shadow mask.
    type Samples = (Vec<f64>, Vec<f64>, Vec<u8>, Vec<f64>);
    let mut samples: Vec<Option<Samples>> =
        vec![Some((Vec::new(), Vec::new(), Vec::new(), Vec::new())); points.len()];
    for _ in 0..context.rounds {
        for (point, slot) in points.iter().zip(samples.iter_mut()) {
            let Some((ms, medians, rgba, shadow_mask)) = slot else {
                continue;
            };
            match measure_point(point, world, context) {
                Ok(frames) => {
                    if let Some(spread) = crate::bench::Spread::of(frames.ms.iter().copied()) {
                        medians.push(spread.median);
                    }
                    ms.extend(frames.ms);
                    *rgba = frames.rgba;
                    *shadow_mask = frames.shadow_mask;
                }
                Err(message) => {
                    warn(&format!("{}: left out: {message}", point.name));
                    *slot = None;
                }
            }
        }
    }
    points
        .iter()
        .zip(samples)
        .filter_map(|(point, slot)| {
            let (ms, round_medians, rgba, shadow_mask) = slot?;
            let ms = crate::bench::Spread::of(ms)?;
            Some((
                point.clone(),
                PointFrames {
                    ms,
                    round_medians,
                    rgba,
                    shadow_mask,
                },
            ))
        })
        .collect()
}

/// One round of a point's frames, its tessellation applied to the world
/// (and left there for the next point, which sets its own).
fn measure_point(
    point: &Point,
    world: &mut World,
    context: &Context<'_>,
) -> Result<Frames, String> {
    let settings: Settings = point.settings;
    context
        .shapes
        .tessellate(world, settings.tessellation, context.limit)?;
    let options = settings.options(context.base);
    time_frames(
        world,
        context.camera,
        context.size,
        &options,
        context.frames_per_round,
        context.encoding,
    )
}
