//! The frame planner proves itself: every scene renders the same, within
//! `SKIP_BUDGET` in linear light and so within one 8-bit level per
//! channel, with the planner on and with `RenderOptions::exhaustive`; and
//! the counters show what was skipped.

use std::path::Path;

use umbra::assets::{LoadOptions, LoadedScene, load, load_scene_str};
use umbra::raster::Framebuffer;
use umbra::scene::{Camera, Encoding, Projection, Shading};
use umbra::shade::{FrameStats, Pass, RenderOptions, Renderer, SKIP_BUDGET, encode_rgb8};

/// Width and height of the test renders: small enough for debug builds,
/// large enough for many 32-pixel tiles.
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

fn scene_file(name: &str) -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/scenes")
        .join(name);
    load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn scene_text(text: &str) -> LoadedScene {
    load_scene_str(text, Path::new("."), "inline.toml", &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The linear frame and stats of `scene` seen by `camera`.
fn frame(
    scene: &LoadedScene,
    camera: &Camera,
    options: &RenderOptions,
) -> (Framebuffer, FrameStats) {
    let mut framebuffer = Framebuffer::new(WIDTH, HEIGHT).unwrap();
    let stats = Renderer::default().render(&scene.world, camera, &mut framebuffer, options);
    (framebuffer, stats)
}

/// The image (8-bit sRGB) and stats of `scene` seen by `camera`.
fn render(scene: &LoadedScene, camera: &Camera, options: &RenderOptions) -> (Vec<u8>, FrameStats) {
    let (framebuffer, stats) = frame(scene, camera, options);
    (encode_rgb8(&framebuffer, Encoding::Srgb), stats)
}

/// How far a planned frame lies from the exhaustive one.
struct Difference {
    /// The largest difference of a linear colour channel.
    linear: f32,
    /// The largest difference of an 8-bit sRGB channel, in levels.
    levels: u8,
}

/// Renders planned and exhaustive and returns their difference, with the
/// planned frame's stats.
fn compare(
    scene: &LoadedScene,
    camera: &Camera,
    options: RenderOptions,
) -> (Difference, FrameStats) {
    let (planned, stats) = frame(scene, camera, &options);
    let (exhaustive, reference) = frame(
        scene,
        camera,
        &RenderOptions {
            exhaustive: true,
            ..options
        },
    );
    assert!(!stats.plan.exhaustive && reference.plan.exhaustive);
    assert_eq!(reference.plan.objects_culled, 0);
    assert_eq!(reference.plan.light_object_pairs_skipped, 0);
    let linear = planned
        .color_rows()
        .iter()
        .zip(exhaustive.color_rows())
        .map(|(a, b)| (*a - b).abs().max_element())
        .fold(0.0, f32::max);
    let levels = encode_rgb8(&planned, Encoding::Srgb)
        .iter()
        .zip(encode_rgb8(&exhaustive, Encoding::Srgb))
        .map(|(a, b)| a.abs_diff(b))
        .max()
        .unwrap_or(0);
    (Difference { linear, levels }, stats)
}

const DOUBLE_SIDED: &str = r#"
[camera]
eye = [0.0, -2.5, 4.0]
target = [0.0, 0.0, 0.0]

[ambient]
intensity = 0.1

[[light]]
kind = "spot"
position = [0.0, -3.0, 0.5]
direction = [0.0, 1.0, -0.1]
intensity = [1.2, 1.0, 0.8]
attenuation = [1.0, 0.2]
cutoff_deg = 40
exponent = 4

[[light]]
kind = "point"
position = [1.5, 2.0, 1.0]
intensity = 1
attenuation = [1.0, 0.5]

# Seen from below: only its back faces, drawn and lit because double-sided.
[[object]]
mesh = { shape = "plane", size = 4, subdivisions = 8 }
double_sided = true
[object.material]
ka = 0.2
kd = 0.6
ks = 0.2
diffuse = [0.8, 0.4, 0.3]

[[object]]
mesh = { shape = "sphere", radius = 0.5, segments = 16 }
translation = [0.0, -1.0, 0.0]
shading = "gouraud"
double_sided = true
"#;

const INSIDE: &str = r#"
[camera]
eye = [0.5, 0.8, 0.3]
target = [3.0, 0.0, -2.0]

[ambient]
intensity = 0.05

[[light]]
kind = "point"
position = [0.0, 1.5, 0.0]
intensity = 1.5
attenuation = [1.0, 0.6]

[[light]]
kind = "spot"
position = [-2.0, 3.0, -2.0]
direction = [1.0, -1.0, 0.0]
intensity = 1
cutoff_deg = 30

# A room: the camera is inside its bounding sphere (and its box).
[[object]]
mesh = { shape = "cube", size = 8 }
double_sided = true

[[object]]
mesh = { shape = "torus", major_radius = 0.8, minor_radius = 0.25 }
translation = [2.0, 0.0, -1.5]
"#;

/// Spheres in a row across the left edge of the view: some inside, some
/// just outside, one straddling it.
fn edge_scene(projection: &str) -> String {
    let lens = if projection == "orthographic" {
        "height = 6"
    } else {
        "fov_y_deg = 40"
    };
    let mut text = format!(
        r#"
[camera]
eye = [0.0, 0.0, 8.0]
target = [0.0, 0.0, 0.0]
projection = "{projection}"
{lens}

[[light]]
kind = "directional"
direction = [0.3, -0.5, -1.0]
intensity = 1
"#
    );
    for i in 0..10 {
        let x = -3.5 - 0.5 * i as f32;
        text += &format!(
            "\n[[object]]\nmesh = {{ shape = \"sphere\", radius = 0.5, segments = 12 }}\n\
             translation = [{x}, {}, 0.0]\n",
            0.3 * i as f32 - 1.5
        );
    }
    text
}

fn orthographic(camera: &Camera, height: f32) -> Camera {
    Camera::new(
        camera.eye(),
        camera.target(),
        camera.up(),
        Projection::Orthographic { height },
        camera.near(),
        camera.far(),
    )
    .unwrap()
}

/// Every scene, planned vs exhaustive: what the planner leaves out stays
/// below the plan's largest budget in linear light (`skip_budget` of a
/// draw's ambient floor, `SKIP_BUDGET` for a dark one), the budget that
/// bounds the output to one level per channel. The bound stays the budget
/// rather than a margin on what is measured: the planner may leave out
/// up to it.
#[test]
fn planned_frames_match_exhaustive_ones_within_the_skip_budget() {
    let showcase = scene_file("showcase.toml");
    let many = scene_file("many_lights.toml");
    let double_sided = scene_text(DOUBLE_SIDED);
    let inside = scene_text(INSIDE);
    let edge = scene_text(&edge_scene("perspective"));
    let edge_ortho = scene_text(&edge_scene("orthographic"));
    let flat = |shading| RenderOptions {
        shading: Some(shading),
        ..RenderOptions::default()
    };
    let cases: Vec<(&str, &LoadedScene, Camera, RenderOptions)> = vec![
        (
            "showcase",
            &showcase,
            showcase.camera,
            RenderOptions::default(),
        ),
        (
            "showcase, all flat",
            &showcase,
            showcase.camera,
            flat(Shading::Flat),
        ),
        (
            "showcase, all Gouraud",
            &showcase,
            showcase.camera,
            flat(Shading::Gouraud),
        ),
        ("many lights", &many, many.camera, RenderOptions::default()),
        (
            "many lights, all Phong",
            &many,
            many.camera,
            flat(Shading::Phong),
        ),
        (
            "many lights, orthographic",
            &many,
            orthographic(&many.camera, 16.0),
            flat(Shading::Phong),
        ),
        (
            "double-sided",
            &double_sided,
            double_sided.camera,
            RenderOptions::default(),
        ),
        (
            "double-sided, all Phong",
            &double_sided,
            double_sided.camera,
            flat(Shading::Phong),
        ),
        (
            "camera inside a bounding sphere",
            &inside,
            inside.camera,
            RenderOptions::default(),
        ),
        (
            "just outside the frustum",
            &edge,
            edge.camera,
            RenderOptions::default(),
        ),
        (
            "just outside, orthographic",
            &edge_ortho,
            edge_ortho.camera,
            RenderOptions::default(),
        ),
    ];
    let mut report = Vec::new();
    for (name, scene, camera, options) in cases {
        let (difference, stats) = compare(scene, &camera, options);
        let plan = stats.plan;
        let Difference { linear, levels } = difference;
        report.push(format!(
            "{name}: max difference {linear:.2e} linear, {levels}/255; {} drawn, {} culled; \
             light-object pairs {} evaluated, {} skipped; light-tile pairs {} evaluated, \
             {} skipped",
            plan.objects_drawn,
            plan.objects_culled,
            plan.light_object_pairs_evaluated,
            plan.light_object_pairs_skipped,
            plan.light_tile_pairs_evaluated,
            plan.light_tile_pairs_skipped,
        ));
        assert!(
            plan.light_budget >= SKIP_BUDGET && plan.light_budget < 10.0 * SKIP_BUDGET,
            "{name}: budget {:e}",
            plan.light_budget
        );
        assert!(
            linear < plan.light_budget && levels <= 1,
            "{name}: planned and exhaustive differ by {linear:e} (linear), {levels} levels"
        );
    }
    println!("{}", report.join("\n"));
}

#[test]
fn the_planner_skips_what_the_scenes_do_not_need() {
    // Objects just outside the frustum are culled (and, above, the image
    // is that of drawing them).
    let edge = scene_text(&edge_scene("perspective"));
    let (_, stats) = render(&edge, &edge.camera, &RenderOptions::default());
    assert!(stats.plan.objects_culled > 0, "{:?}", stats.plan);
    assert!(stats.plan.objects_drawn > 0, "{:?}", stats.plan);
    assert_eq!(stats.plan.objects_drawn, stats.draws);

    // The many-lights floor evaluates few of its lamps per tile; the
    // objects few per object.
    let many = scene_file("many_lights.toml");
    let (_, stats) = render(&many, &many.camera, &RenderOptions::default());
    let plan = stats.plan;
    // Its spots' cones miss most objects; its point lights (docs/MODEL.md §4's
    // 1/r fall-off) reach every object within the 8-bit budget.
    let pairs = plan.light_object_pairs_evaluated + plan.light_object_pairs_skipped;
    assert!(4 * plan.light_object_pairs_skipped > pairs, "{plan:?}");
    assert!(plan.light_tile_pairs_skipped > 0, "{plan:?}");
    // A quarter of its materials have k_s = 0.
    assert!(plan.terms.specular < plan.terms.diffuse, "{plan:?}");
}

#[test]
fn no_shadowed_light_runs_no_shadow_pass() {
    let scene = scene_text(INSIDE);
    let (_, stats) = render(&scene, &scene.camera, &RenderOptions::default());
    assert!(
        stats.passes.iter().all(|p| p.pass == Pass::Main || !p.ran),
        "{:?}",
        stats.passes
    );
    assert_eq!(stats.plan.terms.shadows, 0);
}

#[test]
fn materials_without_specular_evaluate_no_specular_term() {
    let scene = scene_text(
        r#"
[[light]]
kind = "directional"
direction = [0, -1, -1]
intensity = 1

[[object]]
mesh = { shape = "sphere" }
[object.material]
ks = 0
kd = 0.8

[[object]]
mesh = { shape = "cube" }
translation = [2, 0, 0]
shading = "gouraud"
[object.material]
ka = 0.1
kd = 0.4
ks = 0.5
specular = 0
"#,
    );
    let (_, stats) = render(&scene, &scene.camera, &RenderOptions::default());
    assert_eq!(stats.plan.objects_drawn, 2);
    assert_eq!(stats.plan.terms.specular, 0, "{:?}", stats.plan);
    assert_eq!(stats.plan.terms.diffuse, 2, "{:?}", stats.plan);
}

#[test]
fn a_strongly_attenuated_far_point_light_is_skipped() {
    let scene = scene_text(
        r#"
[camera]
eye = [0, 0, 5]
target = [0, 0, 0]

[[light]]
kind = "directional"
direction = [0, -1, -1]
intensity = 1

[[light]]
kind = "point"
position = [40, 0, 0]
intensity = 1
attenuation = [1, 1000]

[[object]]
mesh = { shape = "sphere" }
"#,
    );
    let (_, stats) = render(&scene, &scene.camera, &RenderOptions::default());
    assert_eq!(
        stats.plan.light_object_pairs_evaluated, 1,
        "{:?}",
        stats.plan
    );
    assert_eq!(stats.plan.light_object_pairs_skipped, 1, "{:?}", stats.plan);
}

/// A bright point light whose range (docs/MODEL.md §4.2) ends short of the
/// sphere adds nothing to it, so the planner skips it there — and the frame
/// equals the exhaustive one; moved within range, it is evaluated and lights
/// the sphere.
#[test]
fn a_point_light_out_of_its_range_is_skipped() {
    let scene_with = |x: f32| {
        scene_text(&format!(
            r#"
[camera]
eye = [0, 0, 5]
target = [0, 0, 0]

[[light]]
kind = "directional"
direction = [0, -1, -1]
intensity = 0.5

[[light]]
kind = "point"
position = [{x}, 0, 0]
intensity = 4
range = 3

[[object]]
mesh = {{ shape = "sphere" }}
"#
        ))
    };
    let far = scene_with(5.0);
    let (image, stats) = render(&far, &far.camera, &RenderOptions::default());
    assert_eq!(
        (
            stats.plan.light_object_pairs_evaluated,
            stats.plan.light_object_pairs_skipped
        ),
        (1, 1),
        "{:?}",
        stats.plan
    );
    let exhaustive = RenderOptions {
        exhaustive: true,
        ..RenderOptions::default()
    };
    let (every_pair, _) = render(&far, &far.camera, &exhaustive);
    assert_eq!(image, every_pair);
    // Within range (the sphere's near side is 1 from the light): lit.
    let near = scene_with(2.0);
    let (lit, stats) = render(&near, &near.camera, &RenderOptions::default());
    assert_eq!(
        stats.plan.light_object_pairs_evaluated, 2,
        "{:?}",
        stats.plan
    );
    assert_ne!(lit, image);
}

/// A double-sided plane seen from below is drawn, and lit by a light
/// below it (its normal turned towards the eye); a one-sided one is
/// culled, leaving the background.
#[test]
fn a_double_sided_back_face_is_drawn_and_lit_from_its_side() {
    let text = |double_sided: bool, shading: &str| {
        format!(
            r#"
[render]
background = 0

[camera]
eye = [0.0, -3.0, 0.01]
target = [0.0, 0.0, 0.0]

[[light]]
kind = "directional"
direction = [0.0, 1.0, 0.0]
intensity = 1

[[object]]
mesh = {{ shape = "plane", size = 4 }}
double_sided = {double_sided}
shading = "{shading}"
[object.material]
ka = 0
kd = 1
ks = 0
diffuse = 1
"#
        )
    };
    let centre = ((HEIGHT / 2 * WIDTH + WIDTH / 2) * 3) as usize;
    for shading in ["flat", "gouraud", "phong"] {
        let scene = scene_text(&text(true, shading));
        let options = RenderOptions {
            background: glam::Vec3::ZERO,
            ..RenderOptions::default()
        };
        let (image, _) = render(&scene, &scene.camera, &options);
        assert!(image[centre] > 200, "{shading}: {}", image[centre]);
        let one_sided = scene_text(&text(false, shading));
        let (image, stats) = render(&one_sided, &one_sided.camera, &options);
        assert_eq!(image[centre], 0, "{shading}");
        assert_eq!(stats.raster.fragments_shaded, 0, "{shading}");
    }
}
