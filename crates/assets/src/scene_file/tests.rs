//! Scene text in, world or error out: a table of snippets, each with the
//! line, entity and words its message must contain.

use std::path::Path;

use glam::Vec3;
use umbra_scene::{
    AmbientLight, Camera, DirectionalLight, DoubleSided, Encoding, Material, Mesh, Name,
    PointLight, Projection, Shading, ShadowFlags, SpotLight, Transform,
};

use crate::{LoadOptions, LoadedScene, load_scene_str};

fn build(text: &str) -> Result<LoadedScene, crate::AssetError> {
    load_scene_str(
        text,
        Path::new("."),
        "snippet.toml",
        &LoadOptions::default(),
    )
}

#[test]
fn broken_snippets_name_the_line_entity_and_key() {
    // (scene text, "snippet.toml:<line>" or "snippet.toml:" prefix, words the message must contain)
    let cube = "[[object]]\nmesh = { shape = \"cube\" }\n";
    let cases: Vec<(String, &str, &[&str])> = vec![
        (
            "[[object]]\nmesh = { shape = \"sphere\" }\ncolour = [1, 0, 0]\n".into(),
            "snippet.toml:3:1: ",
            &[
                "unknown key \"colour\" in [[object]]",
                "expected one of: name, mesh, translation",
            ],
        ),
        (
            "[[object]]\nmesh = { shape = \"cube\", radius = 2 }\n".into(),
            "snippet.toml:2:",
            &[
                "object[0].mesh.radius",
                "not a parameter of a cube",
                "it takes: size",
            ],
        ),
        (
            "[[object]]\nmesh = { shape = \"cone\" }\n".into(),
            "snippet.toml:2:",
            &[
                "unknown value \"cone\" for \"shape\"",
                "sphere, plane, cube, torus",
            ],
        ),
        (
            "[[object]]\nmesh = { shape = \"sphere\", segments = 100000 }\n".into(),
            "snippet.toml:2:",
            &["object[0].mesh", "segments = 100000", "at most 1024"],
        ),
        (
            "[[object]]\nmesh = { shape = \"torus\", major_radius = 1, minor_radius = 2 }\n".into(),
            "snippet.toml:2:",
            &[
                "object[0].mesh",
                "minor_radius = 2",
                "smaller than major_radius",
            ],
        ),
        (
            "[[object]]\nmesh = { shape = \"torus\", major_radius = 3e38, minor_radius = 2e38 }\n"
                .into(),
            "snippet.toml:2:",
            &["object[0].mesh: major_radius", "must be finite"],
        ),
        (
            "[[object]]\nmesh = { shape = \"sphere\", radius = 1e39 }\n".into(),
            "snippet.toml:2:",
            &["object[0].mesh: radius = inf", "finite"],
        ),
        (
            "[[object]]\nmesh = { shape = \"sphere\", radius = \"big\" }\n".into(),
            "snippet.toml:2:",
            &["wrong type for \"radius\"", "expected a number"],
        ),
        (
            "[[object]]\ntranslation = [0, 1, 0]\n".into(),
            "snippet.toml:1:1: ",
            &["missing required key \"mesh\" in [[object]]"],
        ),
        (
            "[[object]]\nmesh = 5\n".into(),
            "snippet.toml:2:8: ",
            &["wrong type for \"mesh\"", "a model path", "a shape table"],
        ),
        (
            format!("{cube}translation = [0, 1]\n"),
            "snippet.toml:3:",
            &[
                "wrong number of values for \"translation\"",
                "three numbers",
            ],
        ),
        (
            format!("{cube}translation = [nan, 0, 0]\n"),
            "snippet.toml:3:",
            &["object[0]: translation = [NaN, 0, 0] is invalid: must be finite"],
        ),
        (
            format!("{cube}scale = [1, 0, 1]\n"),
            "snippet.toml:3:",
            &["object[0]: scale", "must not be zero"],
        ),
        (
            format!("{cube}shading = \"toon\"\n"),
            "snippet.toml:3:",
            &[
                "unknown value \"toon\" for \"shading\"",
                "flat, gouraud, phong",
            ],
        ),
        (
            format!("{cube}[object.material]\nkd = 1.5\n"),
            "snippet.toml:4:",
            &["object[0].material: k_d = 1.5 is invalid: must lie in [0, 1]"],
        ),
        (
            format!("{cube}[object.material]\nka = 0.5\nkd = 0.5\nks = 0.3\n"),
            "snippet.toml:3:",
            &[
                "object[0].material: k_a + k_d + k_s = 1.3",
                "must not exceed 1",
            ],
        ),
        (
            format!("{cube}[object.material]\ndiffuse = [1, 2, 0]\n"),
            "snippet.toml:4:",
            &["object[0].material: O_d", "[0, 1]"],
        ),
        (
            format!("{cube}[object.material]\nshine = 3\n"),
            "snippet.toml:4:",
            &["unknown key \"shine\" in [object.material]"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"laser\"\n"),
            "snippet.toml:4:",
            &[
                "unknown value \"laser\" for \"kind\"",
                "directional, point, spot",
            ],
        ),
        (
            format!("{cube}[[light]]\nposition = [0, 1, 0]\n"),
            "snippet.toml:3:1: ",
            &["missing required key \"kind\" in [[light]]"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n"
            ),
            "snippet.toml:3:1: ",
            &["light[0].cutoff_deg: required for a spot light"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"point\"\n"),
            "snippet.toml:3:1: ",
            &["light[0].position: required for a point light"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nposition = [0, 1, 0]\n"
            ),
            "snippet.toml:6:",
            &["light[0].position: not allowed for a directional light"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\ncutoff_deg = 30\n"),
            "snippet.toml:6:",
            &["light[0].cutoff_deg: not allowed for a point light"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nattenuation = [0.5, 0]\n"
            ),
            "snippet.toml:6:",
            &["light[0].attenuation: C_1 = 0.5 is invalid: must be at least 1"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nattenuation = [1, -2]\n"
            ),
            "snippet.toml:6:",
            &["light[0].attenuation: C_2 = -2", "non-negative"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nrange = 0\n"),
            "snippet.toml:6:",
            &["light[0]: range = 0 is invalid: must be above 0"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nrange = 4\n"),
            "snippet.toml:6:",
            &["light[0].range: not allowed for a directional light"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ncutoff_deg = 120\n"
            ),
            "snippet.toml:7:",
            &["light[0]: cutoff_deg = 120 is invalid"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"directional\"\ndirection = [0, 0, 0]\n"),
            "snippet.toml:5:",
            &["light[0]: direction", "non-zero"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nintensity = -1\n"
            ),
            "snippet.toml:6:",
            &["light[0]: intensity", "non-negative"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nradius = -1\n"
            ),
            "snippet.toml:6:",
            &["light[0]: radius = -1", "non-negative"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nshadow_map_size = 8\n"
            ),
            "snippet.toml:6:",
            &["light[0]: shadow_map_size = 8", "[16, 4096]"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\npcf_kernel = 4\n"),
            "snippet.toml:6:",
            &["light[0]: pcf_kernel = 4", "odd"],
        ),
        (
            format!("{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\npcss_taps = 64\n"),
            "snippet.toml:6:",
            &["light[0]: pcss_taps = 64", "[2, 48]"],
        ),
        (
            format!(
                "{cube}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nshadow_filter = \"soft\"\n"
            ),
            "snippet.toml:6:",
            &["shadow_filter"],
        ),
        (
            format!("{cube}[ambient]\nintensity = [0.1, -0.1, 0]\n"),
            "snippet.toml:4:",
            &["ambient: intensity", "non-negative"],
        ),
        (
            format!("{cube}[render]\nwidth = 0\n"),
            "snippet.toml:4:",
            &["render: width = 0 is invalid: must lie in [1, 8192]"],
        ),
        (
            format!("{cube}[render]\nwidth = -5\n"),
            "snippet.toml:4:",
            &["invalid value for \"width\"", "whole number"],
        ),
        (
            format!("{cube}[render]\nencoding = \"gamma\"\n"),
            "snippet.toml:4:",
            &["unknown value \"gamma\" for \"encoding\"", "srgb, linear"],
        ),
        (
            format!("{cube}[camera]\ntarget = [0, 0, 0]\n"),
            "snippet.toml:3:1: ",
            &["camera.eye: required"],
        ),
        (
            format!(
                "{cube}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nprojection = \"orthographic\"\n"
            ),
            "snippet.toml:3:1: ",
            &["camera.height: required for an orthographic camera"],
        ),
        (
            format!(
                "{cube}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nprojection = \"orthographic\"\nheight = 4\nfov_y_deg = 40\n"
            ),
            "snippet.toml:8:",
            &["camera.fov_y_deg: only for a perspective camera"],
        ),
        (
            format!("{cube}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 5]\n"),
            "snippet.toml:5:",
            &["camera: target", "must differ from eye"],
        ),
        (
            format!("{cube}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfar = \"forever\"\n"),
            "snippet.toml:6:",
            &["\"far\"", "a number or \"inf\""],
        ),
        (
            format!(
                "{cube}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nprojection = \"orthographic\"\nheight = 2\nfar = \"inf\"\n"
            ),
            "snippet.toml:",
            &["camera: far = inf", "finite for orthographic"],
        ),
        (
            format!("{cube}[rendering]\nwidth = 3\n"),
            "snippet.toml:3:",
            &[
                "unknown key \"rendering\" in the top level",
                "render, camera, ambient, light, object",
            ],
        ),
        (
            "[render]\nwidth = 640\n".into(),
            "snippet.toml: ",
            &["no [[object]]"],
        ),
        ("[[object]\nmesh = 1\n".into(), "snippet.toml:1:", &[]),
        (
            "[[object]]\nmesh = \"nothing.obj\"\n".into(),
            "snippet.toml:2:8: ",
            &["missing referenced file \"nothing.obj\""],
        ),
        (
            "[[object]]\nmesh = \"scene.toml\"\n".into(),
            "snippet.toml:2:8: ",
            &["missing referenced file"],
        ),
        (
            "[[object]]\nmesh = \"../x.obj\"\n".into(),
            "snippet.toml:2:8: ",
            &[
                "refusing path \"../x.obj\"",
                "climbs out",
                "allow_outside_paths",
            ],
        ),
    ];
    for (text, prefix, needles) in &cases {
        let message = match build(text) {
            Ok(_) => panic!("{text:?} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(message.starts_with(prefix), "{text:?}:\n{message}");
        for needle in *needles {
            assert!(
                message.contains(needle),
                "{text:?}:\n{message}\nlacks {needle:?}"
            );
        }
    }
}

#[test]
fn built_in_shapes_and_every_key_reach_the_world() {
    let scene = build(
        r#"
        [render]
        width = 320
        height = 200
        background = 0.5
        encoding = "linear"

        [camera]
        eye = [0, 2, 5]
        target = [0, 0, 0]
        up = [0, 1, 0]
        fov_y_deg = 40
        near = 0.5
        far = 50

        [ambient]
        intensity = [0.1, 0.2, 0.3]

        [[light]]
        kind = "spot"
        name = "torch"
        position = [0, 3, 0]
        direction = [0, -2, 0]
        intensity = 2
        attenuation = [1, 0.5]
        cutoff_deg = 30
        exponent = 8
        shadows = true
        radius = 0.2
        shadow_map_size = 512
        shadow_filter = "pcf"
        pcf_kernel = 5
        pcss_taps = 5

        [[object]]
        name = "ball"
        mesh = { shape = "sphere", radius = 2, segments = 8 }
        translation = [1, 2, 3]
        rotation_deg = [0, 90, 0]
        scale = 2
        shading = "flat"
        casts_shadows = false
        receives_shadows = false
        double_sided = true

        [object.material]
        ka = 0.2
        kd = 0.3
        ks = 0.4
        diffuse = [1, 0, 0]
        specular = 0.5
        shininess = 7
        "#,
    )
    .unwrap();
    assert_eq!(scene.settings.width, 320);
    assert_eq!(scene.settings.background, Vec3::splat(0.5));
    assert_eq!(scene.settings.encoding, Encoding::Linear);
    let expected_camera = Camera::new(
        Vec3::new(0.0, 2.0, 5.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective { fov_y_deg: 40.0 },
        0.5,
        50.0,
    )
    .unwrap();
    assert_eq!(scene.camera, expected_camera);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);

    let mut objects = scene
        .world
        .query::<(&Name, &Transform, &Mesh, &Material, &Shading, &ShadowFlags)>();
    let (name, transform, mesh, material, shading, flags) = objects.iter().next().unwrap();
    assert_eq!(name.0, "ball");
    assert_eq!(transform.translation, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(transform.scale, Vec3::splat(2.0));
    assert!((transform.rotation * Vec3::Z - Vec3::X).length() < 1e-6);
    assert!((mesh.bounds().unwrap().max.y - 2.0).abs() < 1e-5);
    assert_eq!(
        (
            material.ka(),
            material.kd(),
            material.ks(),
            material.shininess()
        ),
        (0.2, 0.3, 0.4, 7.0)
    );
    assert_eq!(material.specular(), Vec3::splat(0.5));
    assert_eq!(*shading, Shading::Flat);
    assert_eq!(
        *flags,
        ShadowFlags {
            casts: false,
            receives: false
        }
    );
    let mut double_sided = scene.world.query::<(&Name, Option<&DoubleSided>)>();
    let sides: Vec<(String, bool)> = double_sided
        .iter()
        .filter(|(name, _)| name.0 == "ball")
        .map(|(name, d)| (name.0.clone(), d.is_some()))
        .collect();
    assert_eq!(sides, [("ball".to_owned(), true)]);
    drop(double_sided);
    drop(objects);

    let mut spots = scene.world.query::<(&Name, &SpotLight)>();
    let (name, spot) = spots.iter().next().unwrap();
    assert_eq!(name.0, "torch");
    assert_eq!(spot.direction, Vec3::NEG_Y);
    assert_eq!(spot.intensity, Vec3::splat(2.0));
    assert_eq!((spot.attenuation.c1(), spot.attenuation.c2()), (1.0, 0.5));
    assert_eq!((spot.cone.cutoff_deg(), spot.cone.exponent()), (30.0, 8.0));
    assert!(spot.shadows.enabled && spot.shadows.radius == 0.2);
    assert_eq!(
        (
            spot.shadows.map_size,
            spot.shadows.soft,
            spot.shadows.pcf_kernel,
            spot.shadows.pcss_taps
        ),
        (512, false, 5, 5)
    );
    drop(spots);
    let mut ambient = scene.world.query::<&AmbientLight>();
    assert_eq!(
        ambient.iter().next().unwrap().intensity,
        Vec3::new(0.1, 0.2, 0.3)
    );
}

#[test]
fn defaults_fill_what_a_scene_leaves_out() {
    let scene = build("[[object]]\nmesh = { shape = \"torus\" }\n[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\n").unwrap();
    assert_eq!(scene.settings, umbra_scene::RenderSettings::default());
    // No [camera]: the framing camera.
    assert_eq!(
        scene.camera.projection(),
        Projection::Perspective {
            fov_y_deg: crate::framing::FRAMING_FOV_Y_DEG
        }
    );
    // Fitted to the torus's projected extent: all of it in view, centred.
    let aspect = scene.settings.aspect();
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for mesh in scene.world.query::<&umbra_scene::Mesh>().iter() {
        for p in mesh.positions() {
            let p = scene.camera.view_projection(aspect).project_point3(*p);
            (lo, hi) = (lo.min(p), hi.max(p));
        }
    }
    assert!(lo.x >= -1.0 && hi.x <= 1.0 && lo.y >= -1.0 && hi.y <= 1.0);
    assert!(
        (lo.x + hi.x).abs() < 0.02 && (lo.y + hi.y).abs() < 0.02,
        "{lo} {hi}"
    );
    let mut lights = scene.world.query::<(&Name, &DirectionalLight)>();
    let (name, light) = lights.iter().next().unwrap();
    assert_eq!(name.0, "light[0]");
    assert_eq!(light.intensity, Vec3::ONE);
    assert!(!light.shadows.enabled);
    drop(lights);
    let mut objects = scene
        .world
        .query::<(&Name, &Material, &Shading, &ShadowFlags)>();
    let (name, material, shading, flags) = objects.iter().next().unwrap();
    assert_eq!(name.0, "object[0]");
    assert_eq!(*material, Material::default());
    assert_eq!(*shading, Shading::Phong);
    assert_eq!(*flags, ShadowFlags::default());
    drop(objects);
    assert_eq!(scene.world.query::<&AmbientLight>().iter().count(), 0);
    assert_eq!(scene.world.query::<&PointLight>().iter().count(), 0);
}

#[test]
fn a_scene_without_lights_gets_the_rig_and_a_warning() {
    let scene = build("[[object]]\nmesh = { shape = \"plane\" }\n").unwrap();
    let names: Vec<String> = scene
        .world
        .query::<&Name>()
        .iter()
        .map(|n| n.0.clone())
        .filter(|n| n.starts_with("default rig/"))
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    assert_eq!(scene.warnings.len(), 1);
    assert!(scene.warnings[0].starts_with("snippet.toml: no [ambient]"));
}

#[test]
fn orthographic_cameras_default_to_a_finite_far_plane() {
    let scene = build("[camera]\neye = [0, 5, 0.1]\ntarget = [0, 0, 0]\nprojection = \"orthographic\"\nheight = 3\n[[object]]\nmesh = { shape = \"cube\" }\n").unwrap();
    assert_eq!(
        scene.camera.projection(),
        Projection::Orthographic { height: 3.0 }
    );
    assert_eq!(scene.camera.far(), 100.0);
    let perspective = build(
        "[camera]\neye = [0, 5, 1]\ntarget = [0, 0, 0]\n[[object]]\nmesh = { shape = \"cube\" }\n",
    )
    .unwrap();
    assert_eq!(perspective.camera.far(), f32::INFINITY);
}
