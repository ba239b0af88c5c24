//! The command-line flags every windowed program shares: `umbra view` and
//! every example take them, so each can be run for N frames, screenshot and
//! compared headlessly.

use std::path::PathBuf;
use std::time::Duration;

use crate::terminal::one_line;

/// How a run is driven and when it ends.
///
/// Parse it on its own with [`RunArgs::from_env`] (the examples) or
/// flatten it into a larger clap command (`umbra view`).
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct RunArgs {
    /// Most memory the scene may use, e.g. `512M` or `8G` (default: half
    /// of the machine's); a scene over it is refused.
    #[arg(long, value_name = "SIZE", value_parser = parse_memory_limit)]
    pub memory_limit: Option<u64>,
    /// Quit after this many displayed frames (1 to 1000000).
    #[arg(long, value_name = "N", value_parser = parse_frames)]
    pub frames: Option<u64>,
    /// Write the last presented frame to this PNG on exit (F12 writes
    /// `umbra-<frame>.png` at any time).
    #[arg(long, value_name = "PATH")]
    pub screenshot: Option<PathBuf>,
    /// Advance the clock by exactly this many seconds per frame instead of
    /// the wall clock, so that N frames always give the same image.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub fixed_dt: Option<Duration>,
    /// Window (or headless image) size in physical pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "1280x720")]
    pub size: (u32, u32),
    /// Render threads (default: one per core); F7/F8 change it live.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: Option<u64>,
    /// Turn the orbit camera about its target at this many degrees per
    /// second (a turntable: for demos, and to measure the frame rate of a
    /// scene that changes every frame).
    #[arg(long, value_name = "DEG_PER_S", value_parser = parse_turntable)]
    pub turntable: Option<f32>,
    /// Start with these shadows for every light instead of the scene's
    /// (F4 cycles them live).
    #[arg(long, value_enum, value_name = "QUALITY")]
    pub shadows: Option<ShadowsArg>,
    /// Start with this soft-shadow budget: most taps per side of every
    /// PCSS filter, 2 to 48 (F11 steps through 3, 5, 9 and 48 live).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=48))]
    pub pcss_taps: Option<u32>,
    /// Write every frame's record (rendered, overlay_redrawn or unchanged,
    /// and the rendered frames' counts, timings, passes and plan) as JSON
    /// to this file on exit.
    #[arg(long, value_name = "PATH")]
    pub stats: Option<PathBuf>,
    /// Skip nothing: no culling, no light or term skipping, and every frame
    /// rendered even when nothing changed (to check or time the planner).
    #[arg(long)]
    pub exhaustive: bool,
    /// Start with the overlay hidden (F1 toggles it).
    #[arg(long)]
    pub no_overlay: bool,
    /// Start with this view (F9 cycles them live); `error` is the lit
    /// frame's error against the exact reference, in false colour.
    #[arg(long, value_enum, value_name = "VIEW")]
    pub view: Option<ViewArg>,
    /// Hold this many frames per second (1 to 1000): the window measures
    /// a ladder of settings on this scene and uses the most accurate that
    /// fits, stepping down or up as it runs (Tab toggles it; without this
    /// flag Tab holds 30).
    #[arg(long, value_name = "FPS", value_parser = parse_target_fps)]
    pub target_fps: Option<f64>,
    /// Start with the accuracy panel open (F10 toggles it): the frame's
    /// error against the exact reference, traced in the background once
    /// the scene holds still.
    #[arg(long)]
    pub accuracy: bool,
    /// Run without a window: same systems, clock and renderer, nothing
    /// presented. Needs `--frames`.
    #[arg(long, requires = "frames")]
    pub headless: bool,
}

impl Default for RunArgs {
    /// An interactive window of 1280×720 on the wall clock.
    fn default() -> Self {
        Self {
            memory_limit: None,
            frames: None,
            screenshot: None,
            fixed_dt: None,
            size: (1280, 720),
            threads: None,
            turntable: None,
            shadows: None,
            pcss_taps: None,
            stats: None,
            exhaustive: false,
            no_overlay: false,
            view: None,
            target_fps: None,
            accuracy: false,
            headless: false,
        }
    }
}

/// The `--shadows` choices (of `umbra render` too).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ShadowsArg {
    /// Each light's own settings.
    Scene,
    /// No shadows.
    Off,
    /// One tap.
    Hard,
    /// Percentage-closer filtering.
    Pcf,
    /// PCSS from each light's radius.
    Soft,
}

impl ShadowsArg {
    /// The renderer's override.
    pub fn quality(self) -> umbra_shade::ShadowQuality {
        use umbra_shade::ShadowQuality;
        match self {
            ShadowsArg::Scene => ShadowQuality::Scene,
            ShadowsArg::Off => ShadowQuality::Off,
            ShadowsArg::Hard => ShadowQuality::Hard,
            ShadowsArg::Pcf => ShadowQuality::Pcf,
            ShadowsArg::Soft => ShadowQuality::Soft,
        }
    }
}

/// The `--view` choices (of `umbra render` too): the renderer's views and
/// the error view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewArg {
    /// The lit image.
    Color,
    /// Depth.
    Depth,
    /// Normals.
    Normals,
    /// Fragments per pixel.
    Overdraw,
    /// The shadowed lights' mean visibility.
    ShadowMask,
    /// Lights that reach each pixel.
    LightCount,
    /// The lit frame's error against the reference, in false colour.
    Error,
}

impl ViewArg {
    /// What the renderer draws for it (the error view: the lit frame).
    pub fn view(self) -> umbra_shade::View {
        use umbra_shade::View;
        match self {
            ViewArg::Color | ViewArg::Error => View::Color,
            ViewArg::Depth => View::Depth,
            ViewArg::Normals => View::Normals,
            ViewArg::Overdraw => View::Overdraw,
            ViewArg::ShadowMask => View::ShadowMask,
            ViewArg::LightCount => View::LightCount,
        }
    }
}

/// A program that takes nothing but [`RunArgs`] (the examples).
#[derive(Debug, clap::Parser)]
struct RunOnly {
    #[command(flatten)]
    run: RunArgs,
}

impl RunArgs {
    /// The flags of this process's command line; on a bad flag, prints
    /// clap's message and exits with 1 (`--help` exits with 0).
    pub fn from_env() -> Self {
        use clap::{CommandFactory, FromArgMatches};
        let parsed = option_values_as_given(RunOnly::command())
            .try_get_matches()
            .and_then(|matches| RunOnly::from_arg_matches(&matches));
        match parsed {
            Ok(parsed) => parsed.run,
            Err(error) if error.use_stderr() => {
                let program = std::env::args().next().unwrap_or_default();
                eprintln!("{}: {}", one_line(&program), flag_error_line(&error));
                std::process::exit(1);
            }
            Err(help) => {
                // Printing to a closed pipe is not worth a panic.
                let _ = help.print();
                std::process::exit(0);
            }
        }
    }
}

/// `command` with every flag that takes a value taking the next word as
/// it, whatever it starts with, as `getopt` does: `--width -1` is then a
/// bad value for `--width` (and its error says so) rather than an unknown
/// flag `-1`, and `-o -out.png` names a file. Applies to every subcommand.
pub fn option_values_as_given(command: clap::Command) -> clap::Command {
    command
        .mut_args(|arg| {
            let is_option = arg.get_long().is_some() || arg.get_short().is_some();
            if is_option && arg.get_action().takes_values() {
                arg.allow_hyphen_values(true)
            } else {
                arg
            }
        })
        .mut_subcommands(option_values_as_given)
}

/// A bad flag's error as one line, escaped for the terminal: clap's first
/// paragraph, which names the flag, the value and what it accepts (the
/// usage hint after it is what `--help` shows anyway). clap breaks that
/// paragraph with an indented newline; any other newline is the user's
/// and is escaped with the rest.
pub fn flag_error_line(error: &clap::Error) -> String {
    let rendered = error.render().to_string();
    let paragraph = rendered.split("\n\n").next().unwrap_or_default();
    let joined = paragraph.trim_end().replace("\n  ", " ");
    one_line(&joined).into_owned()
}

/// `--target-fps`: frames per second from 1 to 1000.
fn parse_target_fps(text: &str) -> Result<f64, String> {
    let fps: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of frames per second"))?;
    if !(1.0..=1000.0).contains(&fps) {
        return Err(format!("{text} must be from 1 to 1000 frames per second"));
    }
    Ok(fps)
}

/// A positive, finite number of seconds.
fn parse_seconds(text: &str) -> Result<Duration, String> {
    let seconds: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 10.0) {
        return Err(format!("{text} must be above 0 and at most 10 seconds"));
    }
    Ok(Duration::from_secs_f64(seconds))
}

/// The most frames a run can be asked for: `--frames` of `view` and of
/// `umbra bench` (whose per-frame samples it bounds).
pub const MAX_FRAMES: u64 = 1_000_000;

/// A whole number of frames from 1 to [`MAX_FRAMES`]: the `--frames`
/// parser, shared with `umbra bench`.
pub fn parse_frames(text: &str) -> Result<u64, String> {
    match text.trim().parse::<u64>() {
        Ok(n) if (1..=MAX_FRAMES).contains(&n) => Ok(n),
        _ => Err(format!(
            "{text:?} is not a whole number from 1 to {MAX_FRAMES}"
        )),
    }
}

/// The smallest `--memory-limit`: below it not even an empty frame fits.
pub const MIN_MEMORY_LIMIT: u64 = 16 << 20;

/// A memory size: a number of bytes, or a number (decimals allowed)
/// followed by `K`, `M`, `G` or `T`, each a power of 1024 (`KiB`, `MB`
/// and the like are read the same way): `512M`, `1.5G`, `4GiB`. At least
/// [`MIN_MEMORY_LIMIT`]. The `--memory-limit` parser, shared with `umbra
/// render`, `bench` and `info`.
pub fn parse_memory_limit(text: &str) -> Result<u64, String> {
    let bad = || {
        format!(
            "{text:?} is not a memory size such as 512M, 1.5G or 4GiB (at least {}M)",
            MIN_MEMORY_LIMIT >> 20
        )
    };
    let trimmed = text.trim();
    let digits_end = trimmed
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(trimmed.len());
    let (number, unit) = trimmed.split_at(digits_end);
    let number: f64 = number.parse().map_err(|_| bad())?;
    let unit = unit.trim().to_ascii_lowercase();
    let power = match unit.trim_end_matches("ib").trim_end_matches('b') {
        "" if unit.is_empty() || unit == "b" => 0,
        "k" => 1,
        "m" => 2,
        "g" => 3,
        "t" => 4,
        _ => return Err(bad()),
    };
    let bytes = number * 1024f64.powi(power);
    if !(bytes.is_finite() && bytes >= MIN_MEMORY_LIMIT as f64 && bytes < u64::MAX as f64) {
        return Err(bad());
    }
    Ok(bytes as u64)
}

/// A finite rate of at most 3600 degrees per second either way: the
/// `--turntable` parser, shared with `umbra bench`.
pub fn parse_turntable(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if v.is_finite() && v.abs() <= 3600.0 => Ok(v),
        _ => Err(format!(
            "{text:?} is not a rate from -3600 to 3600 degrees per second"
        )),
    }
}

/// `WIDTHxHEIGHT`, each in 1..=8192 (the framebuffer's limits): the
/// `--size` parser, shared with `umbra bench`.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{text:?} is not WIDTHxHEIGHT"))?;
    let side = |s: &str| -> Result<u32, String> {
        match s.trim().parse::<u32>() {
            Ok(v) if (1..=8192).contains(&v) => Ok(v),
            _ => Err(format!("{s:?} in {text:?} is not a size from 1 to 8192")),
        }
    };
    Ok((side(w)?, side(h)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<RunArgs, clap::Error> {
        use clap::{CommandFactory, FromArgMatches};
        let matches = option_values_as_given(RunOnly::command())
            .try_get_matches_from(std::iter::once("prog").chain(args.iter().copied()))?;
        RunOnly::from_arg_matches(&matches).map(|p| p.run)
    }

    #[test]
    fn memory_sizes_read_in_powers_of_1024() {
        let cases = [
            ("16M", Some(16 << 20)),
            ("512m", Some(512 << 20)),
            ("1.5G", Some(3 << 29)),
            ("4GiB", Some(4 << 30)),
            ("4 GB", Some(4 << 30)),
            ("2T", Some(2 << 40)),
            ("16777216", Some(16 << 20)),
            ("16777216b", Some(16 << 20)),
            ("15M", None),
            ("-1G", None),
            ("G", None),
            ("1.5.2G", None),
            ("4X", None),
            ("4ib", None),
            ("1e400", None),
            ("99999999999T", None),
        ];
        for (text, expected) in cases {
            assert_eq!(parse_memory_limit(text).ok(), expected, "{text}");
        }
        assert!(parse_memory_limit("lots").unwrap_err().contains("512M"));
    }

    #[test]
    fn defaults_are_an_interactive_window() {
        assert_eq!(parse(&[]).unwrap(), RunArgs::default());
    }

    #[test]
    fn every_flag_parses() {
        let args = parse(&[
            "--frames",
            "30",
            "--screenshot",
            "a.png",
            "--fixed-dt",
            "0.015625",
            "--size",
            "320x240",
            "--threads",
            "2",
            "--no-overlay",
            "--headless",
            "--turntable",
            "-20",
            "--shadows",
            "pcf",
            "--view",
            "error",
            "--accuracy",
            "--target-fps",
            "24",
        ])
        .unwrap();
        assert_eq!(args.frames, Some(30));
        assert_eq!(args.screenshot, Some(PathBuf::from("a.png")));
        assert_eq!(args.fixed_dt, Some(Duration::from_nanos(15_625_000)));
        assert_eq!(args.size, (320, 240));
        assert_eq!(args.threads, Some(2));
        assert!(args.no_overlay && args.headless);
        assert_eq!(args.turntable, Some(-20.0));
        assert_eq!(args.shadows, Some(ShadowsArg::Pcf));
        assert_eq!(args.view, Some(ViewArg::Error));
        assert!(args.accuracy);
        assert_eq!(args.target_fps, Some(24.0));
    }

    #[test]
    fn bad_values_are_refused() {
        for bad in [
            &["--size", "0x10"][..],
            &["--size", "10"],
            &["--size", "9000x10"],
            &["--fixed-dt", "0"],
            &["--fixed-dt", "nan"],
            &["--fixed-dt", "-1"],
            &["--threads", "0"],
            &["--frames", "-3"],
            &["--headless"],
            &["--turntable", "inf"],
            &["--turntable", "5000"],
            &["--view", "errors"],
            &["--target-fps", "0"],
            &["--target-fps", "nan"],
        ] {
            assert!(parse(bad).is_err(), "{bad:?} was accepted");
        }
    }
}
