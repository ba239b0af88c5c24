//! The fuzzer as a program: a short run over the loaders finds nothing
//! on the repository's seeds, and the same seed and number of rounds
//! give the same rounds again (the promise `--seed` makes).
//!
//! This test is also why `cargo test --workspace` builds
//! `target/debug/umbra-fuzz` with the test build's features, so that
//! `.ci/run` starts the bounded fuzzing run without building again.

use std::path::Path;
use std::process::Command;

/// Runs `--rounds 60` over the loader targets with `seed`; returns the
/// summary line with the elapsed seconds cut out.
fn run(seed: &str) -> String {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fuzz/ sits in the repository");
    let findings = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-findings");
    let output = Command::new(env!("CARGO_BIN_EXE_umbra-fuzz"))
        .args(["--rounds", "60", "--seconds", "120", "--seed", seed])
        .args([
            "--target", "scene", "--target", "obj", "--target", "gltf", "--target", "glb",
        ])
        .arg("--repo")
        .arg(repo)
        .arg("--findings")
        .arg(&findings)
        .output()
        .expect("umbra-fuzz runs");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        output.status.success(),
        "umbra-fuzz --seed {seed} failed: {stderr}"
    );
    let line = stderr.lines().last().unwrap_or_default().to_owned();
    assert!(
        line.starts_with("umbra-fuzz: 60 rounds in "),
        "unexpected summary: {line}"
    );
    // "umbra-fuzz: 60 rounds in 3 s, seed 5, no finding: Gltf 14 (…), …"
    let (_, after_time) = line.split_once(" s, ").expect("the summary gives the time");
    after_time.to_owned()
}

#[test]
fn the_same_seed_gives_the_same_rounds_and_no_finding() {
    let first = run("5");
    assert_eq!(first, run("5"), "two runs of seed 5 differ");
    assert!(first.contains("no finding"), "{first}");
    // Every loader target was drawn in 60 rounds.
    for target in ["Scene", "Obj", "Gltf", "Glb"] {
        assert!(first.contains(target), "{target} never ran: {first}");
    }
}
