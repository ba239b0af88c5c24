//! `umbra reference`, run as a user would: the reference image of the
//! showcase, its own sampling noise (two seeds), and `--compare`, which
//! measures Umbra's frame against it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn umbra(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the umbra binary runs")
}

fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("reference")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the target tmp dir is writable");
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path).expect("a PNG was written").to_rgb8()
}

/// The showcase's reference at two seeds: each image's sampling noise is
/// so small that the two differ by at most one level, on few pixels; and
/// `--compare` reports Umbra's error against it on one line.
#[test]
fn the_showcase_reference_is_nearly_noiseless_and_compares_umbra() {
    let dir = out_dir("showcase");
    let mut images = Vec::new();
    for seed in ["1", "2"] {
        let path = dir.join(format!("seed{seed}.png"));
        let path_text = path.to_str().unwrap();
        let mut args = vec!["reference", "--width", "160", "--height", "90"];
        args.extend(["--seed", seed, "-o", path_text]);
        if seed == "1" {
            args.push("--compare");
        }
        let output = umbra(&args);
        assert!(output.status.success(), "stderr: {}", text(&output.stderr));
        let stdout = text(&output.stdout);
        assert!(stdout.starts_with("reference: 160x90,"), "{stdout}");
        if seed == "1" {
            let line = stdout
                .lines()
                .find(|l| l.starts_with("umbra against the reference: mean "))
                .unwrap_or_else(|| panic!("no comparison in {stdout}"));
            assert!(line.contains("% of pixels more than 1 level off"), "{line}");
        }
        images.push(rgb(&path));
    }
    let (a, b) = (&images[0], &images[1]);
    assert_eq!(a.dimensions(), (160, 90));
    let mut differ = 0;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap();
        assert!(d <= 1, "two seeds {d} levels apart");
        differ += usize::from(d > 0);
    }
    // 0.29 % of the pixels at 320 × 180.
    assert!(differ * 100 < a.pixels().len(), "{differ} pixels differ");
}

/// A flag out of range is one line naming it, exit code 1.
#[test]
fn a_bad_sample_count_is_refused_by_name() {
    let output = umbra(&["reference", "--samples", "0"]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = text(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("--samples"), "{stderr}");
}

/// `umbra render --view error`: the frame's error against the reference
/// in false colour, its summary on stderr. Where the two agree within a
/// level a pixel is the reference's grey; the showcase's flat sphere and
/// Gouraud torus are coloured.
#[test]
fn render_view_error_writes_the_false_colour_error() {
    let dir = out_dir("view-error");
    let path = dir.join("error.png");
    let output = umbra(&[
        "render",
        "--view",
        "error",
        "--width",
        "96",
        "--height",
        "54",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "stderr: {}", text(&output.stderr));
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("error against the reference: mean "),
        "{stderr}"
    );
    let image = rgb(&path);
    let grey = image
        .pixels()
        .filter(|p| p[0] == p[1] && p[1] == p[2])
        .count();
    let total = (image.width() * image.height()) as usize;
    assert!(grey > total / 2 && grey < total, "{grey} grey of {total}");
}

/// The error view and the accuracy panel of `umbra view`, headless: the
/// last frame waits for the whole reference, so the error view is the
/// image `umbra render --view error` writes, pixel for pixel, and the
/// panel's figures (in `--stats`) are the ones `render` prints.
#[test]
fn the_windows_error_view_and_panel_agree_with_render() {
    let dir = out_dir("view-panel");
    let rendered = dir.join("render.png");
    let output = umbra(&[
        "render",
        "--view",
        "error",
        "--width",
        "96",
        "--height",
        "54",
        "-o",
        rendered.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "stderr: {}", text(&output.stderr));
    let summary = text(&output.stderr);

    let view = |extra: &[&str], name: &str| {
        let shown = dir.join(format!("{name}.png"));
        let stats = dir.join(format!("{name}.json"));
        let mut args = vec![
            "view",
            "--headless",
            "--frames",
            "1",
            "--size",
            "96x54",
            "--no-overlay",
            "--screenshot",
            shown.to_str().unwrap(),
            "--stats",
            stats.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let output = umbra(&args);
        assert!(output.status.success(), "stderr: {}", text(&output.stderr));
        let log: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        (rgb(&shown), log["frames"][0].clone())
    };
    let (error_view, _) = view(&["--view", "error"], "error-view");
    assert!(error_view == rgb(&rendered), "the error view is render's");

    let (panel, record) = view(&["--accuracy"], "panel");
    let lit = view(&[], "lit").0;
    let text_rows = (0..panel.height())
        .filter(|&y| (0..panel.width()).any(|x| panel.get_pixel(x, y) != lit.get_pixel(x, y)))
        .count();
    assert!(
        text_rows > 8,
        "the panel is drawn ({text_rows} rows differ)"
    );
    let accuracy = &record["accuracy"];
    assert_eq!(accuracy["reference_complete"], true, "{record}");
    assert_eq!(accuracy["pixels"], 96 * 54, "{record}");
    let line = format!(
        "error against the reference: mean {:.3} levels, p99 {}, max {}, {:.3} % of pixels more than 1 level off",
        accuracy["mean"].as_f64().unwrap(),
        accuracy["p99"],
        accuracy["max"],
        accuracy["over_one_percent"].as_f64().unwrap()
    );
    assert!(summary.contains(&line), "{summary}\nvs\n{line}");
}
