//! `umbra-fuzz`: a mutation fuzzer over every loader (TOML scenes, OBJ +
//! MTL, glTF, GLB) and over the `umbra` command's flags, on stable Rust.
//!
//! Seeds are the repository's own files (`tests/data`, `assets/scenes`,
//! `assets/models`):
//! the good ones and the broken ones of `tests/data/bad`. Each round takes
//! a seed, mutates it (bytes, numbers, tokens, splices; see `mutate`) and
//! runs it (see `targets`): a loader in-process, then — if it loaded and
//! fits the memory budget — a small frame rendered from it, every pixel
//! checked finite; or the `umbra` binary with mutated flags, its exit code
//! and stderr checked against docs/GUARANTEES.md. A panic, a hang, a
//! non-finite pixel or a broken promise is a finding: the input is saved
//! under `--findings` and the run ends with exit code 2.
//!
//! Runs are reproducible: the same `--seed` and number of rounds give the
//! same inputs. `.ci/run` runs it for a minute and a half; for hours, see
//! `fuzz/README.md`.
#![forbid(unsafe_code)]

mod corpus;
mod mutate;
mod targets;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use rand::{Rng, SeedableRng};
use rand_xorshift::XorShiftRng;

use crate::corpus::Corpus;
use crate::targets::{Outcome, Target};

/// Fuzz Umbra's loaders and command line for a bounded time.
#[derive(Parser)]
#[command(name = "umbra-fuzz")]
struct Args {
    /// Run for this many seconds (at most one round longer).
    #[arg(long, default_value_t = 60)]
    seconds: u64,
    /// Stop after this many rounds, if sooner.
    #[arg(long)]
    rounds: Option<u64>,
    /// The random seed: the same seed gives the same inputs.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Which targets to fuzz (every one by default).
    #[arg(long, value_enum)]
    target: Vec<Target>,
    /// The `umbra` binary for the `cli` target (default: the one built
    /// beside this program).
    #[arg(long)]
    umbra: Option<PathBuf>,
    /// Where findings are saved.
    #[arg(long, default_value = "target/fuzz-findings")]
    findings: PathBuf,
    /// The repository, whose files are the seeds.
    #[arg(long, default_value = ".")]
    repo: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let corpus = match Corpus::load(&args.repo) {
        Ok(corpus) => corpus,
        Err(error) => {
            eprintln!("umbra-fuzz: {error}");
            return ExitCode::FAILURE;
        }
    };
    let targets = if args.target.is_empty() {
        Target::ALL.to_vec()
    } else {
        args.target.clone()
    };
    let umbra = args.umbra.clone().unwrap_or_else(|| {
        let me = std::env::current_exe().unwrap_or_default();
        me.with_file_name("umbra")
    });
    // Absolute: the command runs in the scratch folder, not here.
    let umbra = std::path::absolute(&umbra).unwrap_or(umbra);
    let runner = match targets::Runner::new(&corpus, umbra) {
        Ok(runner) => runner,
        Err(error) => {
            eprintln!("umbra-fuzz: {error}");
            return ExitCode::FAILURE;
        }
    };
    let mut rng = XorShiftRng::seed_from_u64(args.seed);
    let deadline = Instant::now() + Duration::from_secs(args.seconds);
    let start = Instant::now();
    let mut rounds = 0u64;
    let mut counts = std::collections::BTreeMap::<String, (u64, u64)>::new();
    while Instant::now() < deadline && args.rounds.is_none_or(|r| rounds < r) {
        let target = targets[rng.random_range(0..targets.len())];
        let input = mutate::input_for(target, &corpus, &mut rng);
        let outcome = runner.run(target, &input);
        rounds += 1;
        let entry = counts.entry(format!("{target:?}")).or_default();
        entry.0 += 1;
        match outcome {
            Outcome::Accepted => entry.1 += 1,
            Outcome::Refused => {}
            Outcome::Finding(what) => {
                let saved = targets::save_finding(&args.findings, target, &input, &what);
                eprintln!(
                    "umbra-fuzz: finding after {rounds} rounds (seed {}): {what}; input saved as {}",
                    args.seed,
                    saved.map_or_else(|e| format!("(not saved: {e})"), |p| p.display().to_string())
                );
                return ExitCode::from(2);
            }
        }
    }
    let summary: Vec<String> = counts
        .iter()
        .map(|(t, (n, ok))| format!("{t} {n} ({ok} accepted)"))
        .collect();
    eprintln!(
        "umbra-fuzz: {rounds} rounds in {:.0} s, seed {}, no finding: {}",
        start.elapsed().as_secs_f64(),
        args.seed,
        summary.join(", ")
    );
    ExitCode::SUCCESS
}
