//! The `umbra` command, run as a user would: rendering scenes and models,
//! reporting on files, and refusing broken input with exit code 1 and a
//! message that names the file — never a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn umbra(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the umbra binary runs")
}

/// A fresh output folder for one test.
fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the target tmp dir is writable");
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn assert_success(output: &Output, what: &str) {
    assert!(
        output.status.success(),
        "{what}: exit {:?}\nstderr: {}",
        output.status.code(),
        text(&output.stderr)
    );
}

/// The decoded PNG's size, and whether any pixel differs from the first.
fn png_summary(path: &Path) -> (u32, u32, bool) {
    let image = image::open(path).expect("a readable PNG").to_rgb8();
    let first = *image.get_pixel(0, 0);
    let varied = image.pixels().any(|p| *p != first);
    (image.width(), image.height(), varied)
}

#[test]
fn render_without_a_scene_draws_the_showcase() {
    let dir = out_dir("showcase");
    let png = dir.join("frame.png");
    let stats = dir.join("stats.json");
    let output = umbra(&[
        "render",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "320",
        "--height",
        "180",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert_success(&output, "umbra render");
    assert_eq!(png_summary(&png), (320, 180, true));
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).expect("valid JSON");
    // The record of one rendered frame, as `view --stats` writes each frame's.
    assert_eq!(record["frame"], 0);
    assert_eq!(record["outcome"], "rendered");
    let json = &record;
    assert_eq!(json["width"], 320);
    assert_eq!(json["height"], 180);
    for key in ["submitted", "culled", "clipped", "rasterized"] {
        assert!(json["triangles"][key].is_u64(), "triangles.{key}");
    }
    assert!(json["fragments"]["shaded"].as_u64().unwrap() > 0);
    assert!(json["timings_ms"].is_object());
    let passes = json["passes"].as_array().expect("passes is a list");
    assert!(
        passes
            .iter()
            .all(|p| p["name"].is_string() && p["ran"].is_boolean() && p["reason"].is_string())
    );
}

#[test]
fn scene_files_and_bare_models_render() {
    let dir = out_dir("models");
    let inputs = [
        "tests/data/full.toml",
        "tests/data/ortho.toml",
        "assets/models/star_prism.obj",
        "assets/models/house.gltf",
        "assets/models/house.glb",
    ];
    for input in inputs {
        let png = dir
            .join(Path::new(input).file_name().unwrap())
            .with_extension("png");
        let output = umbra(&[
            "render",
            input,
            "-o",
            png.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "72",
        ]);
        assert_success(&output, input);
        let (w, h, varied) = png_summary(&png);
        assert_eq!((w, h), (96, 72), "{input}");
        assert!(varied, "{input}: the image is one flat colour");
    }
}

#[test]
fn every_view_and_option_renders() {
    let dir = out_dir("views");
    let runs: [&[&str]; 13] = [
        &["--view", "depth"],
        &["--view", "normals"],
        &["--view", "overdraw"],
        &["--view", "shadow-mask"],
        &["--view", "light-count"],
        &["--shading", "flat"],
        &["--shading", "gouraud", "--interpolation", "affine"],
        &["--encoding", "linear"],
        &["--threads", "1"],
        &["--threads", "2", "--shading", "phong"],
        &["--shadows", "off"],
        &["--shadows", "hard", "--shadow-map-size", "256"],
        &["--shadows", "soft"],
    ];
    for (i, extra) in runs.iter().enumerate() {
        let png = dir.join(format!("{i}.png"));
        let mut args = vec![
            "render",
            "-o",
            png.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
        ];
        args.extend_from_slice(extra);
        assert_success(&umbra(&args), &format!("{extra:?}"));
        assert_eq!(png_summary(&png).0, 64);
    }
}

#[test]
fn shadow_overrides_reach_the_frame() {
    let dir = out_dir("shadow-overrides");
    let passes = |extra: &[&str]| {
        let stats = dir.join("stats.json");
        let png = dir.join("frame.png");
        let mut args = vec!["render", "-o", png.to_str().unwrap()];
        args.extend(["--width", "64", "--height", "48", "--stats"]);
        args.push(stats.to_str().unwrap());
        args.extend(extra);
        assert_success(&umbra(&args), &format!("{extra:?}"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        json["passes"].as_array().unwrap().clone()
    };
    let ran = |passes: &[serde_json::Value]| {
        passes
            .iter()
            .filter(|p| p["name"].as_str().unwrap().starts_with("shadow:"))
            .filter(|p| p["ran"].as_bool().unwrap())
            .count()
    };
    // The showcase has three shadowed lights.
    assert_eq!(ran(&passes(&[])), 3);
    let off = passes(&["--shadows", "off"]);
    assert_eq!(ran(&off), 0, "{off:?}");
    assert!(off[0]["reason"].as_str().unwrap().contains("shadows off"));
    for bad in [&["--shadow-map-size", "8"][..], &["--shadows", "blurry"]] {
        let mut args = vec!["render", "-o", "/dev/null"];
        args.extend(bad);
        assert_eq!(umbra(&args).status.code(), Some(1), "{bad:?}");
    }
}

#[test]
fn an_unchanged_scene_is_rendered_once_over_three_frames() {
    let dir = out_dir("view-stats");
    let stats = dir.join("frames.json");
    let output = umbra(&[
        "view",
        "--headless",
        "--frames",
        "3",
        "--fixed-dt",
        "0.015625",
        "--size",
        "64x48",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert_success(&output, "view --headless --stats");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let outcomes: Vec<&str> = json["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["outcome"].as_str().unwrap())
        .collect();
    assert_eq!(outcomes, ["rendered", "unchanged", "unchanged"]);
    let counts = ["rendered", "overlay_redrawn", "unchanged"].map(|name| json[name].as_u64());
    assert_eq!(counts, [Some(1), Some(0), Some(2)]);
    // The showcase's three shadow maps were rendered in the one rendered frame.
    let rendered_maps = json["frames"][0]["passes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["name"].as_str().unwrap().starts_with("shadow:") && p["reason"] == "rendered")
        .count();
    assert_eq!(rendered_maps, 3);
    // The same schema as `umbra render --stats`: the plan per object too.
    let draws = json["frames"][0]["plan"]["draws"].as_array();
    assert_eq!(draws.map(Vec::len), Some(5), "the showcase's five objects");
    // The window's own costs: the rendered frame was encoded and composed;
    // headless, nothing is presented.
    let window_ms = &json["frames"][0]["window_ms"];
    assert!(
        window_ms["encode"].as_f64().is_some_and(|ms| ms > 0.0),
        "{window_ms}"
    );
    assert!(
        window_ms["compose"].as_f64().is_some_and(|ms| ms > 0.0),
        "{window_ms}"
    );
    assert_eq!(window_ms["present"].as_f64(), Some(0.0), "{window_ms}");
}

#[test]
fn stats_report_the_plan_and_exhaustive_skips_nothing() {
    let dir = out_dir("plan-stats");
    let plan = |extra: &[&str]| {
        let stats = dir.join("stats.json");
        let png = dir.join("frame.png");
        let mut args = vec!["render", "assets/scenes/many_lights.toml", "-o"];
        args.push(png.to_str().unwrap());
        args.extend(["--width", "96", "--height", "54", "--stats"]);
        args.push(stats.to_str().unwrap());
        args.extend(extra);
        assert_success(&umbra(&args), &format!("{extra:?}"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        json["plan"].clone()
    };
    let planned = plan(&[]);
    assert_eq!(planned["exhaustive"], false);
    // Per object: the floor and 20 objects, each with its own light list.
    let draws = planned["draws"].as_array().unwrap();
    assert_eq!(draws.len(), 21);
    let floor = draws.iter().find(|d| d["object"] == "floor").unwrap();
    assert_eq!(floor["drawn"], true);
    let fewest = draws
        .iter()
        .map(|d| d["lights"].as_u64().unwrap())
        .min()
        .unwrap();
    let most = draws
        .iter()
        .map(|d| d["lights"].as_u64().unwrap())
        .max()
        .unwrap();
    assert!(fewest < most, "lists differ per object: {fewest}..{most}");
    let skipped = planned["light_object_pairs"]["skipped"].as_u64().unwrap();
    assert!(
        skipped > 0,
        "short-reach lights are skipped for far objects: {planned}"
    );
    let all = plan(&["--exhaustive"]);
    assert_eq!(all["exhaustive"], true);
    assert_eq!(all["light_object_pairs"]["skipped"], 0);
    assert_eq!(all["light_tile_pairs"]["skipped"], 0);
    assert_eq!(all["objects"]["culled"], 0);
    let evaluated = |p: &serde_json::Value| p["light_object_pairs"]["evaluated"].as_u64().unwrap();
    assert!(evaluated(&all) > evaluated(&planned));
}

#[test]
fn broken_files_exit_1_with_a_message_naming_the_file() {
    let dir = out_dir("bad");
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad"))
            .expect("tests/data/bad exists")
            .map(|e| e.unwrap().path())
            .collect();
    files.sort();
    assert!(files.len() >= 12, "only {} broken files", files.len());
    for file in &files {
        let relative = file.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap();
        let name = relative.to_str().unwrap();
        for command in ["render", "info"] {
            let png = dir.join("never.png");
            let output = if command == "render" {
                umbra(&["render", name, "-o", png.to_str().unwrap()])
            } else {
                umbra(&["info", name])
            };
            let stderr = text(&output.stderr);
            assert_eq!(output.status.code(), Some(1), "{command} {name}: {stderr}");
            assert!(
                stderr.starts_with("umbra: error: "),
                "{command} {name}: {stderr}"
            );
            assert!(
                stderr.contains(name),
                "{command} {name}: message does not name the file: {stderr}"
            );
            assert!(!stderr.contains("panicked"), "{command} {name}: {stderr}");
            assert!(!png.exists(), "{name}: a PNG was written despite the error");
        }
    }
}

#[test]
fn bad_flags_exit_1_and_help_exits_0() {
    let bad: [&[&str]; 7] = [
        &["render", "--width", "0"],
        &["render", "--width", "9000"],
        &["render", "--threads", "0"],
        &["render", "--view", "x-ray"],
        &["render", "--width", "many"],
        &["render", "no/such/scene.toml"],
        &["frobnicate"],
    ];
    for args in bad {
        let output = umbra(args);
        assert_eq!(
            output.status.code(),
            Some(1),
            "{args:?}: {}",
            text(&output.stderr)
        );
        assert!(!text(&output.stderr).contains("panicked"), "{args:?}");
    }
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["bench", "--help"],
        &["info", "--help"],
        &["--version"],
    ] {
        let output = umbra(args);
        assert_success(&output, &format!("{args:?}"));
        assert!(!output.stdout.is_empty(), "{args:?} prints something");
    }
}

/// `umbra bench … --json`'s object, after checking it exited 0 and that
/// every figure is present and finite.
fn bench_json(args: &[&str]) -> serde_json::Value {
    let output = umbra(&[&["bench", "--size", "64x48", "--json"][..], args].concat());
    assert_success(&output, &format!("umbra bench {args:?}"));
    let json: serde_json::Value =
        serde_json::from_str(&text(&output.stdout)).expect("one JSON object");
    let finite = |value: &serde_json::Value, what: &str| {
        let figure = value.as_f64().unwrap_or(f64::NAN);
        assert!(
            figure.is_finite() && figure >= 0.0,
            "{args:?} {what}: {value}"
        );
    };
    let spread = |value: &serde_json::Value, what: &str| {
        for key in ["median", "min", "max"] {
            finite(&value[key], &format!("{what}.{key}"));
        }
        assert!(value["min"].as_f64() <= value["median"].as_f64(), "{what}");
        assert!(value["median"].as_f64() <= value["max"].as_f64(), "{what}");
    };
    for stage in [
        "gather",
        "clear",
        "shadow",
        "plan",
        "vertex",
        "raster+shade",
    ] {
        spread(&json["stages_ms"][stage], stage);
    }
    spread(&json["frame_ms"], "frame_ms");
    spread(&json["shadow_maps_rendered_per_frame"], "shadow maps");
    for key in [
        "fragments_shaded_median",
        "ns_per_fragment_median",
        "threads",
    ] {
        finite(&json[key], key);
    }
    assert!(
        json["fragments_shaded_median"].as_f64() > Some(0.0),
        "{args:?}"
    );
    assert!(
        json["scene"].is_string() && json["cold"].is_boolean(),
        "{json}"
    );
    assert_eq!(
        (json["width"].as_u64(), json["height"].as_u64()),
        (Some(64), Some(48))
    );
    json
}

#[test]
fn bench_reports_every_stage_of_the_showcase_and_a_small_model() {
    let showcase = bench_json(&["--frames", "3"]);
    assert_eq!(showcase["scene"], "showcase");
    assert_eq!(showcase["frames"], 3);
    assert_eq!(showcase["cold"], false);
    let model = bench_json(&[
        "assets/models/star_prism.obj",
        "--frames",
        "3",
        "--turntable",
        "90",
        "--shadows",
        "hard",
        "--shading",
        "gouraud",
        "--threads",
        "1",
        "--shadow-map-size",
        "128",
        "--exhaustive",
    ]);
    assert_eq!(model["threads"], 1);
    // The table has a row per stage and one for the frame.
    let output = umbra(&["bench", "--frames", "2", "--size", "32x24"]);
    assert_success(&output, "umbra bench (table)");
    let table = text(&output.stdout);
    for row in [
        "gather",
        "shadow",
        "raster+shade",
        "frame",
        "ns per fragment",
    ] {
        assert!(table.contains(row), "no {row:?} in:\n{table}");
    }
}

#[test]
fn bench_cold_renders_every_shadow_map_every_frame() {
    // The showcase's sun, point light and spot light are all shadowed.
    let shadowed_lights = 3.0;
    let cold = bench_json(&["--frames", "3", "--cold"]);
    assert_eq!(cold["cold"], true);
    let rendered = &cold["shadow_maps_rendered_per_frame"];
    assert_eq!(
        rendered["min"].as_f64(),
        Some(shadowed_lights),
        "{rendered}"
    );
    assert_eq!(
        rendered["max"].as_f64(),
        Some(shadowed_lights),
        "{rendered}"
    );
    // Without it, a still scene keeps the maps of the warm-up frames.
    let cached = bench_json(&["--frames", "3"]);
    assert_eq!(
        cached["shadow_maps_rendered_per_frame"]["max"].as_f64(),
        Some(0.0)
    );
}

#[test]
fn bench_refuses_bad_flags_with_one_line() {
    for args in [
        &["bench", "--frames", "0"][..],
        &["bench", "--frames", "many"],
        &["bench", "--size", "0x48"],
        &["bench", "--size", "64"],
        &["bench", "--threads", "0"],
        &["bench", "--shadows", "blurry"],
        &["bench", "--shadow-map-size", "8"],
        &["bench", "--turntable", "nan"],
        &["bench", "--shading", "toon"],
        &["bench", "--bogus"],
        &["bench", "no/such/scene.toml"],
    ] {
        let output = umbra(args);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("umbra: error: "), "{args:?}: {stderr}");
    }
}

#[test]
fn info_reports_objects_triangles_materials_and_lights() {
    let output = umbra(&["info", "assets/scenes/showcase.toml"]);
    assert_success(&output, "umbra info");
    let stdout = text(&output.stdout);
    for expected in [
        "5 objects",
        "triangles",
        "distinct materials",
        "1 directional",
        "1 point",
        "1 spot",
        "0 warnings",
    ] {
        assert!(
            stdout.contains(expected),
            "missing {expected:?} in:\n{stdout}"
        );
    }
}
