//! Running one input, and what counts as a finding.
//!
//! Loader inputs are written in their seed's place inside a scratch copy
//! of the seed folders (so that the meshes, MTL libraries and buffers they
//! name resolve beside them) and loaded in-process on a worker thread;
//! what loads within a 256 MiB memory limit is rendered at 48 × 32 and
//! every pixel of the linear framebuffer must be finite. A panic, a
//! non-finite pixel, or an input still running after [`HANG`] is a
//! finding. `cli` inputs run the `umbra` binary in the scratch folder and
//! hold it to docs/GUARANTEES.md: exit code 0 or 1, an error as exactly
//! one `umbra: error: ` line (the last: warnings may come first), every
//! line of stderr `umbra: ` and free of control characters, no temporary
//! file left behind.

use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use umbra_assets::{LoadOptions, LoadedScene};
use umbra_raster::Framebuffer;
use umbra_shade::{RenderOptions, Renderer, encode_rgba8, estimate_memory};

use crate::corpus::Corpus;
use crate::mutate::Input;

/// What is fuzzed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// TOML scene files (and the models they name).
    Scene,
    /// OBJ models and their MTL libraries.
    Obj,
    /// glTF (JSON) models.
    Gltf,
    /// Binary glTF (GLB) models.
    Glb,
    /// The `umbra` command's flags.
    Cli,
}

impl Target {
    /// Every target.
    pub const ALL: [Target; 5] = [
        Target::Scene,
        Target::Obj,
        Target::Gltf,
        Target::Glb,
        Target::Cli,
    ];
}

/// What became of one input.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// It loaded (and rendered), or the command exited 0.
    Accepted,
    /// It was refused cleanly.
    Refused,
    /// It broke a promise: what happened.
    Finding(String),
}

/// How long one input may run before it counts as a hang: far above the
/// slowest legitimate round (a 256 MiB scene rendered at 48 × 32).
const HANG: Duration = Duration::from_secs(60);

/// The memory limit inputs are loaded and rendered under.
const MEMORY_LIMIT: u64 = 256 << 20;

/// The frame every loaded input is rendered at.
const FRAME: (u32, u32) = (48, 32);

/// A job for the worker: load (and render) these files.
type Job = Vec<PathBuf>;

/// Runs inputs: the scratch folder, the loader worker, the `umbra` binary.
pub struct Runner {
    scratch: tempfile::TempDir,
    umbra: PathBuf,
    jobs: mpsc::Sender<Job>,
    results: mpsc::Receiver<Outcome>,
}

impl Runner {
    /// A runner over a scratch copy of `corpus`'s folders; `umbra` is the
    /// binary the `cli` target runs.
    pub fn new(corpus: &Corpus, umbra: PathBuf) -> Result<Self, String> {
        let scratch = tempfile::Builder::new()
            .prefix("umbra-fuzz-")
            .tempdir()
            .map_err(|e| format!("cannot make a scratch folder: {e}"))?;
        for seed in corpus
            .scenes
            .iter()
            .chain(&corpus.objs)
            .chain(&corpus.gltfs)
            .chain(&corpus.glbs)
        {
            write(&scratch.path().join(&seed.path), &seed.bytes)?;
        }
        // The models scene seeds name, which are not seeds themselves
        // (large ones): copy every other file of the seed folders too.
        copy_rest(&corpus.repo, scratch.path(), Path::new("tests/data"))?;
        copy_rest(&corpus.repo, scratch.path(), Path::new("assets"))?;
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (result_tx, results) = mpsc::channel();
        let panic_message = Arc::new(Mutex::new(String::new()));
        let hook_message = panic_message.clone();
        std::panic::set_hook(Box::new(move |info| {
            if let Ok(mut m) = hook_message.lock() {
                *m = info.to_string().replace('\n', " ");
            }
        }));
        std::thread::spawn(move || {
            let mut renderer = Renderer::default();
            for files in job_rx {
                let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| {
                    load_and_render(&files, &mut renderer)
                }))
                .unwrap_or_else(|_| {
                    let message = panic_message.lock().map(|m| m.clone()).unwrap_or_default();
                    Outcome::Finding(format!("panic: {message}"))
                });
                if result_tx.send(outcome).is_err() {
                    return;
                }
            }
        });
        Ok(Self {
            scratch,
            umbra,
            jobs,
            results,
        })
    }

    /// Runs `input` as `target` wants.
    pub fn run(&self, target: Target, input: &Input) -> Outcome {
        if target == Target::Cli {
            return self.run_cli(input);
        }
        let place = self.scratch.path().join(&input.seed.path);
        if let Err(e) = write(&place, &input.bytes) {
            return Outcome::Finding(format!("harness: {e}"));
        }
        // An MTL library is read through the OBJ files beside it.
        let files = if place
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mtl"))
        {
            objs_beside(&place)
        } else {
            vec![place.clone()]
        };
        let outcome = if self.jobs.send(files).is_err() {
            Outcome::Finding("the worker stopped".into())
        } else {
            match self.results.recv_timeout(HANG) {
                Ok(outcome) => outcome,
                Err(_) => Outcome::Finding(format!("hang: still loading after {HANG:?}")),
            }
        };
        // The seed back in its place, for the next input that names it.
        if let Err(e) = write(&place, &input.seed.bytes) {
            return Outcome::Finding(format!("harness: {e}"));
        }
        outcome
    }

    fn run_cli(&self, input: &Input) -> Outcome {
        let mut child = match Command::new(&self.umbra)
            .args(&input.args)
            .current_dir(self.scratch.path())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
        {
            Ok(child) => child,
            Err(e) => {
                return Outcome::Finding(format!(
                    "harness: cannot run {}: {e} (give --umbra)",
                    self.umbra.display()
                ));
            }
        };
        let start = Instant::now();
        loop {
            match child.try_wait() {
                Ok(Some(_)) => break,
                Ok(None) if start.elapsed() > HANG => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Outcome::Finding(format!(
                        "hang: umbra {:?} ran for {HANG:?}",
                        input.args
                    ));
                }
                Ok(None) => std::thread::sleep(Duration::from_millis(5)),
                Err(e) => return Outcome::Finding(format!("harness: {e}")),
            }
        }
        let output = match child.wait_with_output() {
            Ok(output) => output,
            Err(e) => return Outcome::Finding(format!("harness: {e}")),
        };
        let stderr = String::from_utf8_lossy(&output.stderr);
        let lines: Vec<&str> = stderr.lines().collect();
        let args = &input.args;
        let leftover = std::fs::read_dir(self.scratch.path())
            .into_iter()
            .flatten()
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .find(|n| n.starts_with('.') && n.ends_with(".tmp"));
        if let Some(name) = leftover {
            return Outcome::Finding(format!("umbra {args:?} left {name} behind"));
        }
        if lines.iter().any(|l| l.chars().any(char::is_control)) {
            return Outcome::Finding(format!(
                "umbra {args:?} printed a control character: {stderr:?}"
            ));
        }
        match output.status.code() {
            Some(0) if lines.iter().all(|l| l.starts_with("umbra: ")) => Outcome::Accepted,
            // Warnings may come first; the error is the one last line.
            Some(1)
                if lines
                    .last()
                    .is_some_and(|l| l.starts_with("umbra: error: "))
                    && lines
                        .iter()
                        .filter(|l| l.starts_with("umbra: error: "))
                        .count()
                        == 1
                    && lines.iter().all(|l| l.starts_with("umbra: ")) =>
            {
                Outcome::Refused
            }
            code => Outcome::Finding(format!(
                "umbra {args:?} exited with {code:?} and stderr {stderr:?}"
            )),
        }
    }
}

/// Loads every file of `files`; renders what loads and fits the limit.
fn load_and_render(files: &[PathBuf], renderer: &mut Renderer) -> Outcome {
    let options = LoadOptions {
        allow_outside_paths: false,
        memory_limit: MEMORY_LIMIT,
        ..LoadOptions::default()
    };
    let mut outcome = Outcome::Refused;
    for file in files {
        let Ok(scene) = umbra_assets::load(file, &options) else {
            continue;
        };
        if let Some(finding) = render(&scene, renderer) {
            return Outcome::Finding(format!("{}: {finding}", file.display()));
        }
        outcome = Outcome::Accepted;
    }
    outcome
}

/// Renders `scene` small; a finding if any pixel is not finite.
fn render(scene: &LoadedScene, renderer: &mut Renderer) -> Option<String> {
    let (width, height) = FRAME;
    let options = RenderOptions {
        threads: Some(1),
        background: scene.settings.background,
        ..RenderOptions::default()
    };
    if estimate_memory(&scene.world, width, height, &options)
        .check(MEMORY_LIMIT)
        .is_err()
    {
        return None;
    }
    let mut framebuffer = Framebuffer::new(width, height).ok()?;
    renderer.render(&scene.world, &scene.camera, &mut framebuffer, &options);
    let colors = framebuffer.color_rows();
    if let Some(i) = colors.iter().position(|c| !c.is_finite()) {
        return Some(format!(
            "pixel ({}, {}) is {:?}",
            i % width as usize,
            i / width as usize,
            colors[i]
        ));
    }
    let _ = encode_rgba8(&framebuffer, scene.settings.encoding);
    None
}

/// The `.obj` files in `mtl`'s folder.
fn objs_beside(mtl: &Path) -> Vec<PathBuf> {
    let Some(folder) = mtl.parent() else {
        return Vec::new();
    };
    let mut objs: Vec<PathBuf> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")))
        .collect();
    objs.sort();
    objs
}

/// Writes `bytes` to `path`, making its folder.
fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    }
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// Copies every regular file under `repo/folder` not yet in `scratch`.
fn copy_rest(repo: &Path, scratch: &Path, folder: &Path) -> Result<(), String> {
    let Ok(entries) = std::fs::read_dir(repo.join(folder)) else {
        return Ok(());
    };
    for entry in entries.filter_map(Result::ok) {
        let relative = folder.join(entry.file_name());
        let Ok(meta) = std::fs::symlink_metadata(entry.path()) else {
            continue;
        };
        if meta.is_dir() {
            copy_rest(repo, scratch, &relative)?;
        } else if meta.is_file() && !scratch.join(&relative).exists() {
            let bytes =
                std::fs::read(entry.path()).map_err(|e| format!("{}: {e}", relative.display()))?;
            write(&scratch.join(&relative), &bytes)?;
        }
    }
    Ok(())
}

/// Saves a finding's input (and for `cli`, its arguments) under
/// `findings`; returns the file.
pub fn save_finding(
    findings: &Path,
    target: Target,
    input: &Input,
    what: &str,
) -> Result<PathBuf, String> {
    let name = input
        .seed
        .path
        .file_name()
        .map_or_else(|| "input".into(), |n| n.to_string_lossy().into_owned());
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let file = findings.join(format!("{target:?}-{stamp}-{name}").to_lowercase());
    write(&file, &input.bytes)?;
    let note = format!(
        "seed: {}\nargs: {:?}\nfinding: {what}\n",
        input.seed.path.display(),
        input.args
    );
    write(&file.with_extension("txt"), note.as_bytes())?;
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::corpus::Seed;

    /// A runner whose `umbra` is a shell script printing `stderr` and
    /// exiting with `code`.
    fn runner_with_fake_umbra(name: &str, stderr: &str, code: i32) -> Runner {
        let dir =
            std::env::temp_dir().join(format!("umbra-fuzz-test-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let script = dir.join("umbra");
        std::fs::write(
            &script,
            format!("#!/bin/sh\nprintf '{stderr}' >&2\nexit {code}\n"),
        )
        .unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).unwrap();
        }
        let corpus = Corpus::default();
        Runner::new(&corpus, script).unwrap()
    }

    fn cli_input() -> Input {
        Input {
            seed: Seed {
                path: "a.toml".into(),
                bytes: Vec::new(),
            },
            bytes: Vec::new(),
            args: vec!["render".into()],
        }
    }

    #[test]
    fn the_cli_oracle_holds_the_command_to_its_promises() {
        let cases = [
            ("ok", "umbra: warning: w\\n", 0, Outcome::Accepted),
            (
                "refused",
                "umbra: warning: w\\numbra: error: e\\n",
                1,
                Outcome::Refused,
            ),
        ];
        for (name, stderr, code, expected) in cases {
            let runner = runner_with_fake_umbra(name, stderr, code);
            assert_eq!(runner.run(Target::Cli, &cli_input()), expected, "{name}");
        }
        let findings = [
            ("two-errors", "umbra: error: a\\numbra: error: b\\n", 1),
            ("split", "umbra: error: a\\nb\\n", 1),
            ("escape", "umbra: error: \\033[2J\\n", 1),
            ("abort", "", 134),
            ("panic", "thread main panicked\\n", 101),
        ];
        for (name, stderr, code) in findings {
            let runner = runner_with_fake_umbra(name, stderr, code);
            let outcome = runner.run(Target::Cli, &cli_input());
            assert!(
                matches!(outcome, Outcome::Finding(_)),
                "{name}: {outcome:?}"
            );
        }
    }
}
