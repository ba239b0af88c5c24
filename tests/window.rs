//! The window, for real: programs run under Xvfb (a virtual X server) and
//! present through softbuffer; their screenshots must be the scene (not
//! black, equal to the headless render of the same frames), and a grab of
//! the X window itself (`xwd`) must equal the screenshot, which proves that
//! what softbuffer presented is that image.
//!
//! Needs `xvfb-run`, `xwd`, `xdotool` and ImageMagick's `convert`, and the
//! X client libraries winit loads at run time — the README's setup line
//! installs them, and `.ci/run` does too.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// One fixed step per frame: frame N always shows the same world.
const FIXED_DT: &str = "0.015625";
/// Small, so that a debug build renders 30 frames quickly.
const SIZE: (u32, u32) = (320, 240);
/// A program that takes longer than this is hung (a panic in the event
/// loop, an X server that never answers).
const TIMEOUT: Duration = Duration::from_secs(240);

fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("window")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the target tmp dir is writable");
    dir
}

/// Fails with the install line when a tool the test needs is missing.
fn require_tools() {
    for tool in ["xvfb-run", "xwd", "xdotool", "convert"] {
        let found = Command::new("sh")
            .args(["-c", &format!("command -v {tool}")])
            .stdout(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        assert!(
            found,
            "`{tool}` is missing; install the window-test tools with\n  \
             apt-get install -y xvfb x11-apps xdotool imagemagick libxkbcommon-x11-0 libxcursor1 libxi6"
        );
    }
}

/// What a client prints when the X server `xvfb-run` started cannot be
/// reached: a fault of the machine's test setup (seen under heavy load),
/// not of the program under test.
const NO_X_SERVER: &str = "Failed to open connection to X server";

/// Runs the command `make` builds under X ([`xvfb_run`]) with
/// [`run_bounded`], again (at most three times in all) when the run could
/// not reach its X server ([`NO_X_SERVER`]); every other outcome is the
/// first run's.
fn run_under_x(make: impl Fn() -> Command, what: &str) -> Output {
    for _ in 0..2 {
        match try_run_bounded(make(), what) {
            Ok(output) => return output,
            Err(stderr) if stderr.contains(NO_X_SERVER) => {
                eprintln!("{what}: no X server reached, retrying: {stderr}")
            }
            Err(stderr) => panic!("{what}: {stderr}"),
        }
    }
    run_bounded(make(), what)
}

/// [`run_bounded`], returning a failed run's exit and output as text
/// instead of panicking.
fn try_run_bounded(command: Command, what: &str) -> Result<Output, String> {
    let output = run_to_exit(command, what);
    if output.status.success() {
        Ok(output)
    } else {
        Err(failure(&output))
    }
}

/// A failed run's exit status and output, for a panic message.
fn failure(output: &Output) -> String {
    format!(
        "exit {:?}\nstdout: {}\nstderr: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Runs `command` to completion, killing it after [`TIMEOUT`].
fn run_bounded(command: Command, what: &str) -> Output {
    let output = run_to_exit(command, what);
    assert!(output.status.success(), "{what}: {}", failure(&output));
    output
}

/// Runs `command` until it exits, killing it (and failing) after
/// [`TIMEOUT`].
fn run_to_exit(mut command: Command, what: &str) -> Output {
    // winit prefers Wayland whenever these are set, with no X11 fallback.
    command
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    let mut child = command.spawn().unwrap_or_else(|e| panic!("{what}: {e}"));
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let output = child.wait_with_output().expect("a killed child is reaped");
                panic!(
                    "{what}: no exit after {TIMEOUT:?}\nstderr: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => panic!("{what}: {e}"),
        }
    }
    child.wait_with_output().expect("an exited child is reaped")
}

/// `xvfb-run` starting its own virtual X server with a 24-bit screen
/// (softbuffer needs 24-bit colour) for the test `test`.
///
/// `xvfb-run -a` picks the first free display from the one it is given;
/// two runs starting at the same moment from the same number can pick the
/// same one and one fails ("Failed to open connection to X server"). So
/// each test starts its search from its own number, spread by the process
/// id from other test runs on the machine.
fn xvfb_run(test: &str) -> Command {
    const TESTS: [&str; 7] = ["view", "xwd", "input", "orbit", "lights", "game", "shading"];
    let slot = TESTS.iter().position(|&t| t == test).unwrap_or(TESTS.len()) as u32;
    // Each test's search starts 8 displays after the previous one's.
    let base = 200 + (std::process::id() % 100) * 64 + slot * 8;
    let mut command = Command::new("xvfb-run");
    command.args([
        "-a",
        "-n",
        &base.to_string(),
        "-s",
        "-screen 0 1280x1024x24",
    ]);
    command
}

/// `program args…` under [`xvfb_run`].
fn under_xvfb(program: &Path, args: &[&str], test: &str) -> Command {
    let mut command = xvfb_run(test);
    command.arg(program).args(args);
    command
}

fn frame_args(frames: u32, screenshot: &Path) -> Vec<String> {
    vec![
        "--frames".into(),
        frames.to_string(),
        "--fixed-dt".into(),
        FIXED_DT.into(),
        "--size".into(),
        format!("{}x{}", SIZE.0, SIZE.1),
        "--no-overlay".into(),
        "--screenshot".into(),
        screenshot.display().to_string(),
    ]
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// Largest per-channel difference, and the fraction of pixels that differ
/// by more than 2 levels in some channel.
fn difference(a: &image::RgbImage, b: &image::RgbImage) -> (u8, f64) {
    assert_eq!(a.dimensions(), b.dimensions(), "image sizes differ");
    let mut worst = 0u8;
    let mut off = 0usize;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        worst = worst.max(d);
        off += usize::from(d > 2);
    }
    (worst, off as f64 / (a.width() * a.height()) as f64)
}

/// The image shows a scene: not one flat colour, and not mostly black.
fn assert_is_a_scene(image: &image::RgbImage, what: &str) {
    let first = image.pixels().next().copied();
    assert!(
        image.pixels().any(|p| Some(*p) != first),
        "{what}: one flat colour"
    );
    let lit = image
        .pixels()
        .filter(|p| p.0.iter().any(|&c| c > 40))
        .count();
    assert!(
        lit * 4 > image.pixels().len(),
        "{what}: only {lit} of {} pixels are lit",
        image.pixels().len()
    );
}

/// A windowed run and a headless run of the same program and frames give
/// the same image, and it is a scene.
fn window_matches_headless(program: &Path, extra: &[&str], test: &str) -> image::RgbImage {
    let dir = out_dir(test);
    let windowed = dir.join("window.png");
    let headless = dir.join("headless.png");
    let mut args: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    args.extend(frame_args(30, &windowed));
    let args_ref: Vec<&str> = args.iter().map(String::as_str).collect();
    run_under_x(
        || under_xvfb(program, &args_ref, test),
        &format!("{test} in a window"),
    );

    let mut args: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    args.extend(frame_args(30, &headless));
    args.push("--headless".into());
    let mut command = Command::new(program);
    command.args(&args);
    run_bounded(command, &format!("{test} headless"));

    let (window_image, headless_image) = (rgb(&windowed), rgb(&headless));
    assert_eq!(window_image.dimensions(), SIZE, "{test}: window size");
    assert_is_a_scene(&window_image, test);
    let (worst, off) = difference(&window_image, &headless_image);
    // The same frames through the same renderer: identical but for the
    // examples' measured timings printed in their text.
    assert!(
        off < 0.01,
        "{test}: {:.2} % of pixels differ from the headless run (worst {worst})",
        off * 100.0
    );
    window_image
}

fn umbra() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_umbra"))
}

#[test]
fn umbra_view_shows_the_showcase_as_umbra_render_does() {
    require_tools();
    let window = window_matches_headless(umbra(), &["view"], "view");
    // And that frame is the scene `umbra render` draws headless.
    let dir = out_dir("view-render");
    let rendered = dir.join("render.png");
    let size = (SIZE.0.to_string(), SIZE.1.to_string());
    let mut command = Command::new(umbra());
    command.args(["render", "--width", &size.0, "--height", &size.1, "-o"]);
    command.arg(&rendered);
    run_bounded(command, "umbra render");
    let (worst, off) = difference(&window, &rgb(&rendered));
    assert!(
        off < 0.002 && worst < 64,
        "view vs render: {:.3} % of pixels differ by more than 2 levels, worst {worst}",
        off * 100.0
    );
}

#[test]
fn the_x_window_holds_exactly_the_presented_frame() {
    require_tools();
    let dir = out_dir("xwd");
    let screenshot = dir.join("screenshot.png");
    let grab = dir.join("xwd.png");
    // Run until the window is closed; grab it once a lit frame is up; the
    // scene is static, so every presented frame is the same image.
    let script = r#"
        "$UMBRA" view --fixed-dt 0.015625 --size 320x240 --no-overlay --screenshot "$SHOT" &
        pid=$!
        for i in $(seq 1 600); do
            wid=$(xdotool search --name 'umbra view showcase' 2>/dev/null | head -n 1)
            if [ -n "$wid" ]; then
                xwd -id "$wid" -silent | convert xwd:- png:"$GRAB" 2>/dev/null
                lit=$(convert "$GRAB" -format '%[fx:mean>0.05]' info: 2>/dev/null)
                [ "$lit" = 1 ] && break
            fi
            kill -0 "$pid" 2>/dev/null || { echo "umbra exited early"; exit 3; }
            sleep 0.2
        done
        [ -n "$wid" ] || { kill "$pid"; echo "no window"; exit 4; }
        # A frame drawn after the grab: the grab is not of a half-presented one.
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$GRAB"
        xdotool windowclose "$wid"
        wait "$pid"
    "#;
    let command = || {
        let mut command = xvfb_run("xwd");
        command
            .args(["sh", "-c", script])
            .env("UMBRA", umbra())
            .env("SHOT", &screenshot)
            .env("GRAB", &grab);
        command
    };
    run_under_x(command, "view with an xwd grab");
    let (grabbed, saved) = (rgb(&grab), rgb(&screenshot));
    assert_is_a_scene(&grabbed, "xwd grab");
    let (worst, off) = difference(&grabbed, &saved);
    assert!(
        worst == 0,
        "the X window differs from the screenshot: worst {worst}, {:.2} % of pixels",
        off * 100.0
    );
}

#[test]
fn the_window_answers_keys_drags_and_resizes() {
    require_tools();
    let dir = out_dir("input");
    // Grab the window until it shows something other than `$1` (bounded),
    // into `$2`.
    let script = r#"
        grab_until_changed() {
            for i in $(seq 1 150); do
                xwd -id "$wid" -silent | convert xwd:- png:"$2" 2>/dev/null
                changed=$(compare -metric AE "$1" "$2" null: 2>&1 >/dev/null || true)
                [ -n "$changed" ] && [ "$changed" != 0 ] && return 0
                kill -0 "$pid" 2>/dev/null || { echo "umbra exited early"; exit 3; }
                sleep 0.2
            done
            echo "the window did not change after $3"; exit 5
        }
        "$UMBRA" view --fixed-dt 0.015625 --size 320x240 --no-overlay --screenshot "$OUT/final.png" &
        pid=$!
        for i in $(seq 1 600); do
            wid=$(xdotool search --name 'umbra view showcase' 2>/dev/null | head -n 1)
            [ -n "$wid" ] && break
            kill -0 "$pid" 2>/dev/null || { echo "umbra exited early"; exit 3; }
            sleep 0.2
        done
        [ -n "$wid" ] || { kill "$pid"; echo "no window"; exit 4; }
        convert -size 320x240 xc:black "$OUT/black.png"
        grab_until_changed "$OUT/black.png" "$OUT/start.png" "the first frame"
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/start.png"
        xdotool windowfocus --sync "$wid"
        xdotool mousemove --window "$wid" 160 120
        xdotool key F2
        grab_until_changed "$OUT/start.png" "$OUT/flat.png" "F2"
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/flat.png"
        xdotool mousedown 1 mousemove_relative --sync 60 0 mouseup 1
        grab_until_changed "$OUT/flat.png" "$OUT/turned.png" "a drag"
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/turned.png"
        # A resize: the next frames are rendered at the new size.
        xdotool windowsize --sync "$wid" 200 150
        for i in $(seq 1 150); do
            xwd -id "$wid" -silent | convert xwd:- png:"$OUT/resized.png" 2>/dev/null
            [ "$(convert "$OUT/resized.png" -format '%w %[fx:mean>0.05]' info:)" = "200 1" ] && break
            sleep 0.2
        done
        sleep 1
        xdotool key Escape
        wait "$pid"
    "#;
    let command = || {
        let mut command = xvfb_run("input");
        command
            .args(["sh", "-c", script])
            .env("UMBRA", umbra())
            .env("OUT", &dir);
        command
    };
    run_under_x(command, "view answering input");
    let start = rgb(&dir.join("start.png"));
    let flat = rgb(&dir.join("flat.png"));
    let turned = rgb(&dir.join("turned.png"));
    let final_frame = rgb(&dir.join("final.png"));
    assert_is_a_scene(&flat, "after F2");
    assert_is_a_scene(&turned, "after the drag");
    // The last frame (saved on Esc) was rendered at the resized size.
    assert_eq!(final_frame.dimensions(), (200, 150), "after the resize");
    assert_is_a_scene(&final_frame, "after the resize");
    // F2 switched every object to flat shading: the curved surfaces change
    // but the framing does not (most pixels stay close).
    let (_, off) = difference(&start, &flat);
    assert!(
        off > 0.01 && off < 0.6,
        "F2 changed {:.1} % of pixels",
        off * 100.0
    );
    // The drag turned the camera: that differs from the flat frame more.
    let (_, moved) = difference(&flat, &turned);
    assert!(
        moved > off,
        "the drag changed {:.1} % of pixels",
        moved * 100.0
    );
}

/// An example program, built by `cargo test` next to the `umbra` binary.
fn example(name: &str) -> PathBuf {
    let path = umbra()
        .parent()
        .expect("the binary lives in the target folder")
        .join("examples")
        .join(name);
    assert!(
        path.exists(),
        "{} is missing: `cargo test` builds the examples",
        path.display()
    );
    path
}

#[test]
fn the_orbit_example_runs_in_a_window() {
    require_tools();
    window_matches_headless(&example("orbit"), &[], "orbit");
}

#[test]
fn the_lights_example_runs_in_a_window() {
    require_tools();
    window_matches_headless(&example("lights"), &[], "lights");
}

#[test]
fn the_game_example_runs_in_a_window() {
    require_tools();
    window_matches_headless(&example("game"), &[], "game");
}

#[test]
fn the_shading_example_runs_in_a_window() {
    require_tools();
    window_matches_headless(&example("shading"), &[], "shading");
}

/// `--view error` in a window: a scripted run's last frame waits for the
/// whole reference, so the window shows exactly the image `umbra render
/// --view error` writes.
#[test]
fn the_window_shows_the_error_view_as_render_writes_it() {
    require_tools();
    let dir = out_dir("view-error");
    let windowed = dir.join("window.png");
    let mut args = vec!["view".to_owned(), "--view".into(), "error".into()];
    args.extend(frame_args(30, &windowed));
    let args_ref: Vec<&str> = args.iter().map(String::as_str).collect();
    run_under_x(
        || under_xvfb(umbra(), &args_ref, "view-error"),
        "the error view in a window",
    );
    let rendered = dir.join("render.png");
    let size = (SIZE.0.to_string(), SIZE.1.to_string());
    let mut command = Command::new(umbra());
    command.args(["render", "--view", "error", "--width", &size.0]);
    command.args(["--height", &size.1, "-o"]).arg(&rendered);
    run_bounded(command, "umbra render --view error");
    let (worst, off) = difference(&rgb(&windowed), &rgb(&rendered));
    assert_eq!((worst, off), (0, 0.0), "window vs render");
}

/// F10 opens the accuracy panel over the image, and F9 past the shadow
/// mask shows the error view, live in a window.
#[test]
fn the_window_opens_the_accuracy_panel_and_the_error_view_on_keys() {
    require_tools();
    let dir = out_dir("accuracy-keys");
    let script = r#"
        grab_until_changed() {
            for i in $(seq 1 150); do
                xwd -id "$wid" -silent | convert xwd:- png:"$2" 2>/dev/null
                changed=$(compare -metric AE "$1" "$2" null: 2>&1 >/dev/null || true)
                [ -n "$changed" ] && [ "$changed" != 0 ] && return 0
                kill -0 "$pid" 2>/dev/null || { echo "umbra exited early"; exit 3; }
                sleep 0.2
            done
            echo "the window did not change after $3"; exit 5
        }
        "$UMBRA" view --fixed-dt 0.015625 --size 320x240 --no-overlay &
        pid=$!
        for i in $(seq 1 600); do
            wid=$(xdotool search --name 'umbra view showcase' 2>/dev/null | head -n 1)
            [ -n "$wid" ] && break
            kill -0 "$pid" 2>/dev/null || { echo "umbra exited early"; exit 3; }
            sleep 0.2
        done
        [ -n "$wid" ] || { kill "$pid"; echo "no window"; exit 4; }
        convert -size 320x240 xc:black "$OUT/black.png"
        grab_until_changed "$OUT/black.png" "$OUT/start.png" "the first frame"
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/start.png"
        xdotool windowfocus --sync "$wid"
        xdotool key F10
        grab_until_changed "$OUT/start.png" "$OUT/panel.png" "F10"
        xdotool key F10
        sleep 1
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/closed.png"
        xdotool key F9 F9 F9 F9 F9 F9
        grab_until_changed "$OUT/closed.png" "$OUT/error.png" "F9 to the error view"
        sleep 2
        xwd -id "$wid" -silent | convert xwd:- png:"$OUT/error.png"
        xdotool key Escape
        wait "$pid"
    "#;
    let command = || {
        let mut command = xvfb_run("accuracy-keys");
        command
            .args(["sh", "-c", script])
            .env("UMBRA", umbra())
            .env("OUT", &dir);
        command
    };
    run_under_x(command, "view answering F10 and F9");
    let start = rgb(&dir.join("start.png"));
    let panel = rgb(&dir.join("panel.png"));
    let closed = rgb(&dir.join("closed.png"));
    let error = rgb(&dir.join("error.png"));
    // The panel is text over the same image: some pixels change, most
    // do not; closing it gives the image back.
    let (_, off) = difference(&start, &panel);
    assert!(off > 0.005 && off < 0.3, "F10 changed {:.1} %", off * 100.0);
    assert_eq!(difference(&start, &closed), (0, 0.0), "F10 again");
    // The error view: dim grey where Umbra is within a level of the
    // reference (or the reference is not yet traced), false colour
    // elsewhere — far darker than the lit image.
    let mean = |image: &image::RgbImage| {
        image.pixels().map(|p| u64::from(p[1])).sum::<u64>() as f64 / image.pixels().len() as f64
    };
    assert!(
        mean(&error) < 0.6 * mean(&start),
        "error view mean {} vs lit {}",
        mean(&error),
        mean(&start)
    );
}

/// `--target-fps` in a window: the same calibration as headless, and a
/// budget every rung fits holds the top of the ladder.
#[test]
fn the_window_holds_a_frame_budget() {
    require_tools();
    let dir = out_dir("target-fps");
    let stats = dir.join("stats.json");
    let screenshot = dir.join("window.png");
    let mut args = vec!["view".to_owned(), "--target-fps".into(), "1".into()];
    args.extend(frame_args(24, &screenshot));
    args.extend(["--stats".to_owned(), stats.display().to_string()]);
    let args_ref: Vec<&str> = args.iter().map(String::as_str).collect();
    run_under_x(
        || under_xvfb(umbra(), &args_ref, "target-fps"),
        "a frame budget in a window",
    );
    let log: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let last = log["frames"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|f| f.get("budget"))
        .next_back()
        .expect("budget records")
        .clone();
    assert_eq!(last["reason"], "highest_that_fits", "{last}");
    assert_eq!(last["rung"], "phong, soft 2048", "{last}");
    assert_is_a_scene(&rgb(&screenshot), "under the budget");
}
