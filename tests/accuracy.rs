//! `umbra accuracy`, run as a user would: a quick sweep of the showcase
//! writes the report, the CSV, the plot and one error image per point;
//! the thread count changes no pixel; the combination of every knob's
//! most accurate value is at least as accurate as the scene's own
//! settings and the one of every fastest value at most as accurate.

use std::collections::HashMap;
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
        .join("accuracy")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The largest mean shadow edge distance any point of the quick sweep
/// may have at 96 × 54 (measured 0.47 to 0.74 px).
const EDGE_PX_LIMIT: f64 = 1.5;

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn a_quick_sweep_writes_the_report_the_plot_and_the_error_images() {
    let dir = out_dir("quick");
    let dir_text = dir.to_str().unwrap();
    let output = umbra(&[
        "accuracy",
        "--quick",
        "--size",
        "96x54",
        "--frames",
        "1",
        "--samples",
        "4",
        "-o",
        dir_text,
    ]);
    assert!(output.status.success(), "stderr: {}", text(&output.stderr));
    let stdout = text(&output.stdout);
    assert!(stdout.starts_with("accuracy: "), "{stdout}");

    let csv = std::fs::read_to_string(dir.join("points.csv")).expect("points.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<HashMap<&str, &str>> = lines
        .map(|line| header.iter().copied().zip(line.split(',')).collect())
        .collect();
    let row = |name: &str| {
        rows.iter()
            .find(|r| r["point"] == name)
            .unwrap_or_else(|| panic!("no point {name} in {csv}"))
    };
    let mean = |name: &str| row(name)["mean_levels"].parse::<f64>().unwrap();
    for name in [
        "own",
        "shading-flat",
        "shading-phong",
        "filter-hard",
        "cheapest",
        "best",
    ] {
        assert!(mean(name).is_finite(), "{name}");
    }
    // Threads change the time, never the image.
    for name in ["threads-1", "threads-2"] {
        assert_eq!(row(name)["same_image_as_own"], "true", "{name}");
        assert_eq!(mean(name), mean("own"), "{name}");
    }
    assert!(mean("best") <= mean("own"), "{csv}");
    // The showcase has shadows: every point's shadow edges are measured,
    // and they lie near the reference's.
    for r in &rows {
        let px: f64 = r["shadow_edge_px"]
            .parse()
            .unwrap_or_else(|_| panic!("{}: no shadow edge figure in {csv}", r["point"]));
        assert!(
            px.is_finite() && px < EDGE_PX_LIMIT,
            "{}: {px} px",
            r["point"]
        );
    }
    assert!(mean("cheapest") >= mean("best"), "{csv}");
    // Some point is on the Pareto front, and every point has its image.
    assert!(rows.iter().any(|r| r["pareto"] == "true"), "{csv}");
    for r in &rows {
        let path = dir.join(format!("error-{}.png", r["point"]));
        let image = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!((image.width(), image.height()), (96, 54));
    }
    for (name, size) in [
        ("pareto.png", (1100, 720)),
        ("error-scale.png", (520, 72)),
        ("reference.png", (96, 54)),
    ] {
        let image = image::open(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!((image.width(), image.height()), size, "{name}");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert_eq!(
        report.lines().filter(|l| l.starts_with("| ")).count(),
        rows.len() + 1,
        "{report}"
    );
    assert!(report.contains("## Reading"), "{report}");
}

#[test]
fn a_missing_output_folder_argument_is_one_line_and_exit_1() {
    let output = umbra(&["accuracy", "--quick"]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = text(&output.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("--output"), "{stderr}");
}
