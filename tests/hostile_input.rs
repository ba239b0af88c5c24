//! The `umbra` command against hostile input: files that are not files,
//! paths that leave their folder through links, writes that fail part-way,
//! flags that collide. Each must end at once, with exit code 1, one line on
//! stderr that says what is wrong, and nothing half-written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a refusal may take before the test calls it a hang: it is
/// decided by metadata, so a second would do; this is for a busy machine.
const HANG: Duration = Duration::from_secs(60);

/// Runs `command`, killing it (and failing the test) if it outlives
/// [`HANG`].
fn bounded(mut command: Command, what: &str) -> Output {
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the command runs");
    let start = Instant::now();
    while child.try_wait().expect("the child can be polled").is_none() {
        if start.elapsed() > HANG {
            let _ = child.kill();
            panic!("{what}: still running after {HANG:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("the output is read")
}

/// `umbra ARGS` in `dir`.
fn umbra_in(dir: &Path, args: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_umbra"));
    command.args(args).current_dir(dir);
    bounded(command, &format!("umbra {args:?}"))
}

/// A fresh folder for one test.
fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the target tmp dir is writable");
    dir
}

/// Asserts exit code 1 and one line of error on stderr containing every
/// needle; returns the line.
fn assert_refused(output: &Output, what: &str, needles: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(1), "{what}: {stderr}");
    assert!(stderr.starts_with("umbra: error: "), "{what}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{what}: not one line: {stderr}");
    let body = stderr.strip_suffix('\n').unwrap_or(&stderr);
    assert!(
        !body.chars().any(char::is_control),
        "{what}: raw control characters: {stderr:?}"
    );
    for needle in needles {
        assert!(stderr.contains(needle), "{what}: no {needle:?} in {stderr}");
    }
    stderr
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("the folder exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_as_the_input_is_refused_at_once() {
    let dir = out_dir("not-files");
    let made = Command::new("mkfifo")
        .arg(dir.join("pipe.toml"))
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
    std::os::unix::fs::symlink("/dev/urandom", dir.join("noise.glb")).unwrap();
    std::fs::create_dir(dir.join("folder.gltf")).unwrap();
    let cases = [
        ("pipe.toml", "a FIFO"),
        ("zero.obj", "a character device"),
        ("noise.glb", "a character device"),
        ("folder.gltf", "a directory"),
    ];
    for (name, what) in cases {
        for command in ["render", "info", "bench"] {
            let output = umbra_in(&dir, &[command, name]);
            assert_refused(
                &output,
                &format!("{command} {name}"),
                &[name, &format!("it is {what}, not a regular file")],
            );
        }
    }
    assert_eq!(
        listing(&dir),
        ["folder.gltf", "noise.glb", "pipe.toml", "zero.obj"]
    );
}

#[cfg(unix)]
#[test]
fn a_scene_cannot_leave_its_folder_through_a_link() {
    use std::os::unix::fs::symlink;
    let dir = out_dir("links");
    let root = dir.join("scene");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&root).unwrap();
    std::fs::create_dir_all(elsewhere.join("sub")).unwrap();
    let triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(elsewhere.join("secret.obj"), triangle).unwrap();
    symlink(elsewhere.join("sub"), root.join("linkdir")).unwrap();
    symlink(elsewhere.join("secret.obj"), root.join("model.obj")).unwrap();
    symlink("/dev/zero", root.join("zero.obj")).unwrap();
    let scene = |mesh: &str| {
        format!("[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n\n[[object]]\nmesh = \"{mesh}\"\n")
    };
    // `linkdir/..` reads as the scene's folder but is `elsewhere` to the OS.
    for mesh in ["linkdir/../secret.obj", "model.obj", "zero.obj"] {
        std::fs::write(root.join("scene.toml"), scene(mesh)).unwrap();
        for command in ["render", "info"] {
            let output = match command {
                "render" => umbra_in(&root, &["render", "scene.toml", "-o", "out.png"]),
                _ => umbra_in(&root, &["info", "scene.toml"]),
            };
            assert_refused(
                &output,
                &format!("{command} {mesh}"),
                &["scene.toml:6:8", mesh, "through a symbolic link"],
            );
        }
        assert!(!root.join("out.png").exists());
    }
    // The flag allows it, and then the link's target is what is read.
    std::fs::write(root.join("scene.toml"), scene("linkdir/../secret.obj")).unwrap();
    let output = umbra_in(&root, &["info", "scene.toml", "--allow-outside-paths"]);
    assert!(output.status.success(), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stdout).contains("1 triangle"));
    // A device stays refused, allowed or not.
    std::fs::write(root.join("scene.toml"), scene("zero.obj")).unwrap();
    let output = umbra_in(&root, &["info", "scene.toml", "--allow-outside-paths"]);
    assert_refused(&output, "allowed zero.obj", &["is a character device"]);
}

/// `umbra render` of a 320×180 showcase in `dir` under a file-size limit of
/// a few kilobytes (with SIGXFSZ ignored, so that the write fails with
/// EFBIG instead of killing the process).
#[cfg(unix)]
fn render_under_a_size_limit(dir: &Path, extra: &str) -> Output {
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 4; exec \"$0\" render --width 320 --height 180 -o out.png {extra}"
        ))
        .arg(env!("CARGO_BIN_EXE_umbra"))
        .current_dir(dir);
    bounded(command, "render under ulimit -f")
}

#[cfg(unix)]
#[test]
fn a_write_that_fails_part_way_leaves_the_old_file_and_nothing_else() {
    let dir = out_dir("interrupted");
    std::fs::write(dir.join("out.png"), "the old image").unwrap();
    let output = render_under_a_size_limit(&dir, "");
    assert_refused(&output, "ulimit -f", &["out.png", "cannot write"]);
    assert_eq!(listing(&dir), ["out.png"]);
    assert_eq!(
        std::fs::read(dir.join("out.png")).unwrap(),
        b"the old image"
    );
    // With no older file, none appears.
    std::fs::remove_file(dir.join("out.png")).unwrap();
    let output = render_under_a_size_limit(&dir, "--stats stats.json");
    assert_refused(&output, "ulimit -f with stats", &["cannot write"]);
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    // The same render without the limit writes the image, and only it.
    let output = umbra_in(
        &dir,
        &[
            "render", "--width", "320", "--height", "180", "-o", "out.png",
        ],
    );
    assert!(output.status.success(), "{output:?}");
    assert_eq!(listing(&dir), ["out.png"]);
}

#[test]
fn the_image_and_its_statistics_appear_together_or_not_at_all() {
    let dir = out_dir("together");
    let small = ["render", "--width", "32", "--height", "18", "-o", "out.png"];
    // The statistics cannot be written: no image either.
    let output = umbra_in(&dir, &[&small[..], &["--stats", "no/stats.json"]].concat());
    assert_refused(&output, "stats in a missing folder", &["no/stats.json"]);
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    // The same file for both is refused before anything is rendered.
    for stats in ["out.png", "./out.png", "sub/../out.png"] {
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let output = umbra_in(&dir, &[&small[..], &["--stats", stats]].concat());
        assert_refused(&output, stats, &["--stats and -o both name"]);
        assert_eq!(listing(&dir), ["sub"]);
    }
    let output = umbra_in(&dir, &[&small[..], &["--stats", "stats.json"]].concat());
    assert!(output.status.success(), "{output:?}");
    assert_eq!(listing(&dir), ["out.png", "stats.json", "sub"]);
    // `view`'s screenshot and frame record may not collide either.
    let output = umbra_in(
        &dir,
        &[
            "view",
            "--headless",
            "--frames",
            "1",
            "--size",
            "32x18",
            "--screenshot",
            "shot.png",
            "--stats",
            "./shot.png",
        ],
    );
    assert_refused(&output, "view", &["--screenshot and --stats both name"]);
    assert!(!dir.join("shot.png").exists());
}

/// Whether `text`'s lines hold any control character (other than the
/// newlines that end them).
fn has_raw_controls(text: &str) -> bool {
    text.lines().any(|line| line.chars().any(char::is_control))
}

#[cfg(unix)]
#[test]
fn control_characters_in_names_keys_and_values_are_echoed_escaped() {
    let dir = out_dir("controls");
    // A file name with a newline and an escape that would clear the screen.
    let name = "evil\n\u{1b}[2Jname.toml";
    std::fs::write(dir.join(name), "mesh = 1\n").unwrap();
    let line = assert_refused(
        &umbra_in(&dir, &["info", name]),
        "file name",
        &["evil\\n\\u{1b}[2Jname.toml"],
    );
    assert!(!line.contains('\u{1b}'));
    // A key and a path value with a NUL, a carriage return and a bidi
    // override.
    std::fs::write(
        dir.join("keys.toml"),
        "[[object]]\n\"sh\\u0000ape\\r\" = \"sphere\"\n",
    )
    .unwrap();
    assert_refused(
        &umbra_in(&dir, &["info", "keys.toml"]),
        "key",
        &["sh\\0ape\\r"],
    );
    std::fs::write(
        dir.join("path.toml"),
        "[[object]]\nmesh = \"a\\nb\\u202Ec.obj\"\n",
    )
    .unwrap();
    assert_refused(
        &umbra_in(&dir, &["info", "path.toml"]),
        "path",
        &["a\\nb\\u{202e}c.obj"],
    );
    // A warning that echoes a material name, on stderr (render) and on
    // stdout (info).
    std::fs::write(
        dir.join("warn.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\u{1b}[31m\nf 1 2 3\n",
    )
    .unwrap();
    let rendered = umbra_in(
        &dir,
        &["render", "warn.obj", "--width", "8", "--height", "8"],
    );
    let stderr = String::from_utf8_lossy(&rendered.stderr);
    assert_eq!(rendered.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("red\\u{1b}[31m"), "{stderr}");
    assert!(!has_raw_controls(&stderr), "{stderr:?}");
    let info = umbra_in(&dir, &["info", "warn.obj"]);
    let stdout = String::from_utf8_lossy(&info.stdout);
    assert!(stdout.contains("red\\u{1b}[31m"), "{stdout}");
    assert!(!has_raw_controls(&stdout), "{stdout:?}");
    // A flag's value (clap drops the escape sequence itself).
    assert_refused(
        &umbra_in(&dir, &["render", "--shading", "flat\nsmooth\u{1b}[2J"]),
        "flag value",
        &["--shading", "flat\\nsmooth", "possible values"],
    );
}

/// A scene of `count` point lights with shadow maps of `map_size` over a
/// floor and a sphere.
fn shadowed_lights_scene(count: usize, map_size: u32) -> String {
    let mut text = String::from(
        "[[object]]\nmesh = { shape = \"plane\", size = 20 }\n\n\
         [[object]]\nmesh = { shape = \"sphere\" }\ntranslation = [0, 1, 0]\n\n",
    );
    for i in 0..count {
        text += &format!(
            "[[light]]\nkind = \"point\"\nposition = [{}, 3, {}]\nintensity = [0.05, 0.05, 0.05]\n\
             shadows = true\nshadow_map_size = {map_size}\n\n",
            i % 8,
            i / 8
        );
    }
    text
}

#[test]
fn a_scene_over_the_memory_limit_is_refused_before_it_allocates() {
    let dir = out_dir("memory");
    // 300 distinct tori at the documented detail limit: about 16 GiB of
    // meshes, sized before any is built.
    let mut tori = String::new();
    for i in 0..300 {
        tori += &format!(
            "[[object]]\nmesh = {{ shape = \"torus\", major_radius = {:.2}, segments = 1024, sides = 1024 }}\n\n",
            1.0 + f64::from(i) * 0.01
        );
    }
    std::fs::write(dir.join("tori.toml"), &tori).unwrap();
    for command in ["render", "info", "bench"] {
        let start = Instant::now();
        let output = umbra_in(&dir, &[command, "tori.toml", "--memory-limit", "4G"]);
        assert_refused(
            &output,
            command,
            &[
                "tori.toml:2:8: the scene's meshes need 16.4 GiB, over the 4.0 GiB memory limit by 12.4 GiB",
                "300 distinct built-in shape(s)",
                "a torus of 1024 segments × 1024 sides, at 56.1 MiB",
                "raise --memory-limit",
            ],
        );
        // Refused from the parameters, not after building 16 GiB.
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "{command}: {:?}",
            start.elapsed()
        );
    }
    assert!(!dir.join("frame.png").exists());
    // The same torus 300 times is one mesh, counted once: it loads.
    let same =
        "[[object]]\nmesh = { shape = \"torus\", segments = 1024, sides = 1024 }\n\n".repeat(300);
    std::fs::write(dir.join("same.toml"), same).unwrap();
    let info = umbra_in(&dir, &["info", "same.toml", "--memory-limit", "4G"]);
    assert_eq!(
        info.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );

    // 64 point lights with 4096² cube maps: 26.5 GiB of shadow maps,
    // refused before the first frame in render, bench and view alike.
    std::fs::write(dir.join("lights.toml"), shadowed_lights_scene(64, 4096)).unwrap();
    let needles = [
        "rendering needs 26.6 GiB, over the 8.0 GiB memory limit by 18.6 GiB",
        "shadow maps (64 point lights, 4096² × 6 faces) 26.5 GiB",
        "raise --memory-limit",
    ];
    let runs: [&[&str]; 3] = [
        &["render", "lights.toml", "--memory-limit", "8G"],
        &[
            "bench",
            "lights.toml",
            "--frames",
            "1",
            "--size",
            "640x480",
            "--memory-limit",
            "8G",
        ],
        &[
            "view",
            "lights.toml",
            "--headless",
            "--frames",
            "1",
            "--size",
            "640x480",
            "--memory-limit",
            "8G",
        ],
    ];
    for args in runs {
        assert_refused(&umbra_in(&dir, args), args[0], &needles);
    }
    // Smaller maps fit; and a limit can be raised past what a scene needs.
    let fits = umbra_in(
        &dir,
        &[
            "render",
            "lights.toml",
            "--shadow-map-size",
            "64",
            "--memory-limit",
            "8G",
            "-o",
            "ok.png",
        ],
    );
    assert_eq!(
        fits.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&fits.stderr)
    );
    std::fs::write(dir.join("16.toml"), shadowed_lights_scene(16, 1024)).unwrap();
    let small = [
        "render", "16.toml", "--width", "64", "--height", "48", "-o", "ok.png",
    ];
    let over = umbra_in(&dir, &[&small[..], &["--memory-limit", "256M"]].concat());
    assert_refused(
        &over,
        "256M",
        &[
            "over the 256.0 MiB memory limit",
            "16 point lights, 1024² × 6 faces",
        ],
    );
    let raised = umbra_in(&dir, &[&small[..], &["--memory-limit", "1G"]].concat());
    assert_eq!(
        raised.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&raised.stderr)
    );
    // A limit that is not a size names the flag.
    assert_refused(
        &umbra_in(&dir, &["render", "lights.toml", "--memory-limit", "1K"]),
        "tiny limit",
        &["--memory-limit", "at least 16M"],
    );
}

#[cfg(unix)]
#[test]
fn a_shadow_map_that_cannot_get_its_memory_is_said_on_stderr() {
    // The limit raised past the estimate, the address space capped at
    // 1.5 GB: 64 point lights with 4096² cube maps want about 3.5 GB, so
    // some maps cannot get theirs. The frame is still drawn (those lights
    // unshadowed), and stderr says so.
    let dir = out_dir("map-oom");
    std::fs::write(dir.join("lights.toml"), shadowed_lights_scene(64, 4096)).unwrap();
    let mut command = Command::new("sh");
    command.current_dir(&dir).args([
        "-c",
        &format!(
            "ulimit -v 1500000; exec '{}' render lights.toml --memory-limit 64G --width 64 --height 48 -o out.png",
            env!("CARGO_BIN_EXE_umbra")
        ),
    ]);
    let output = bounded(command, "render under ulimit -v");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains(
            "shadow map(s) could not get their memory; their lights are drawn without shadows"
        ),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(dir.join("out.png").exists());
}
