//! `umbra view --target-fps`, headless: the budget measures its ladder of
//! settings on the scene, then holds the most accurate that fits — for a
//! budget no rung fits, the fastest it measured; for one every rung fits,
//! the top of the ladder. (The choice itself, with errors and hysteresis,
//! is tested on measured points in `crates/runtime/src/budget.rs`.)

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
        .join("budget")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the target tmp dir is writable");
    dir
}

/// The last budget record of a headless run of the showcase at `fps`.
fn last_budget(fps: &str, test: &str) -> serde_json::Value {
    let stats = out_dir(test).join("stats.json");
    let output = umbra(&[
        "view",
        "--headless",
        "--frames",
        "24",
        "--fixed-dt",
        "0.015625",
        "--size",
        "320x180",
        "--target-fps",
        fps,
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let log: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let frames = log["frames"].as_array().unwrap();
    let budgets: Vec<&serde_json::Value> = frames.iter().filter_map(|f| f.get("budget")).collect();
    // Eight rungs, each rendered twice, then the chosen one.
    assert!(budgets.len() >= 16, "{} budget records", budgets.len());
    assert_eq!(budgets[0]["reason"], "calibrating");
    (*budgets.last().unwrap()).clone()
}

#[test]
fn a_budget_nothing_fits_takes_the_fastest_rung() {
    let budget = last_budget("1000", "none-fits");
    assert_eq!(budget["reason"], "none_fits", "{budget}");
    let points = budget["points"].as_array().unwrap();
    assert_eq!(points.len(), 8);
    let fastest = points
        .iter()
        .min_by(|a, b| {
            a["ms"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["ms"].as_f64().unwrap())
        })
        .unwrap();
    assert_eq!(budget["rung"], fastest["name"], "{budget}");
}

#[test]
fn a_budget_everything_fits_takes_the_top_of_the_ladder() {
    let budget = last_budget("1", "all-fit");
    assert_eq!(budget["reason"], "highest_that_fits", "{budget}");
    assert_eq!(budget["rung"], "phong, soft 2048", "{budget}");
    for point in budget["points"].as_array().unwrap() {
        let ms = point["ms"].as_f64().unwrap();
        assert!(ms > 0.0 && ms < 900.0, "{point}");
    }
}

#[test]
fn a_bad_target_is_refused_by_name() {
    let output = umbra(&["view", "--headless", "--frames", "1", "--target-fps", "0"]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("--target-fps"), "{stderr}");
}
