//! Cross-module tests: the files in `tests/data`, the broken files in
//! `tests/data/bad`, the sample models in `assets/models`, path rules.

use std::path::PathBuf;

/// A fresh, empty scratch folder under the system's temporary folder,
/// removed again when dropped.
pub(crate) struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A scratch folder named after the test and this process.
pub(crate) fn scratch_dir(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("umbra-assets-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    Scratch(dir)
}

use std::path::Path;
use std::sync::Arc;

use glam::Vec3;
use umbra_scene::{
    AmbientLight, DirectionalLight, Material, Mesh, Name, PointLight, Projection, SpotLight,
    Transform,
};

use crate::{AssetError, LoadOptions, LoadedScene, load, load_scene_str};

/// The workspace root (two levels above this crate).
fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn data(name: &str) -> PathBuf {
    workspace().join("tests/data").join(name)
}

fn load_default(path: &Path) -> Result<LoadedScene, AssetError> {
    load(path, &LoadOptions::default())
}

fn names(scene: &LoadedScene) -> Vec<String> {
    let mut names: Vec<String> = scene
        .world
        .query::<&Name>()
        .iter()
        .map(|n| n.0.clone())
        .collect();
    names.sort();
    names
}

/// Where a world point lands in normalized device coordinates.
fn ndc(scene: &LoadedScene, p: Vec3) -> Vec3 {
    scene
        .camera
        .view_projection(scene.settings.aspect())
        .project_point3(p)
}

#[test]
fn every_broken_file_fails_with_a_message_naming_it() {
    // (file in tests/data/bad, words the message must contain besides the
    // file's name; for TOML files the first is its line:column or key)
    let cases: &[(&str, &[&str])] = &[
        (
            "unknown_key.toml",
            &[
                "unknown_key.toml:4:1: ",
                "unknown key \"colour\" in [[object]]",
                "expected one of: name, mesh",
            ],
        ),
        (
            "wrong_type.toml",
            &[
                "wrong_type.toml:3:10: ",
                "wrong type for \"height\"",
                "expected a whole number",
            ],
        ),
        (
            "bad_light_kind.toml",
            &[
                "bad_light_kind.toml:5:8: ",
                "unknown value \"laser\" for \"kind\"",
            ],
        ),
        (
            "spot_without_cutoff.toml",
            &[
                "spot_without_cutoff.toml:4:1: ",
                "light[0].cutoff_deg: required for a spot light",
            ],
        ),
        (
            "position_on_directional.toml",
            &[
                "position_on_directional.toml:7:12: ",
                "light[0].position: not allowed for a directional light",
            ],
        ),
        (
            "material_sum.toml",
            &[
                "material_sum.toml:8:1: ",
                "object[1].material: k_a + k_d + k_s = 1.2",
                "must not exceed 1",
            ],
        ),
        (
            "attenuation_c1.toml",
            &[
                "attenuation_c1.toml:7:15: ",
                "light[0].attenuation: C_1 = 0.5 is invalid: must be at least 1",
            ],
        ),
        (
            "missing_mesh_file.toml",
            &[
                "missing_mesh_file.toml:2:8: ",
                "missing referenced file \"models/nope.obj\"",
                "nope.obj",
            ],
        ),
        (
            "path_climbs_out.toml",
            &[
                "path_climbs_out.toml:4:8: ",
                "refusing path \"../models/cube.obj\"",
                "climbs out",
            ],
        ),
        (
            "absolute_path.toml",
            &[
                "absolute_path.toml:2:8: ",
                "refusing path \"/usr/share/umbra/models/cube.obj\"",
                "absolute",
            ],
        ),
        (
            "toml_syntax.toml",
            &["toml_syntax.toml:5:1: ", "\"background\": missing comma"],
        ),
        ("empty.toml", &["empty.toml: ", "no [[object]]"]),
        (
            "camera_fov.toml",
            &[
                "camera_fov.toml:4:13: ",
                "camera: fov_y_deg = 200 is invalid",
            ],
        ),
        (
            "broken_model.toml",
            &[
                "broken_model.toml:3:8: object[0].mesh: ",
                "index_out_of_range.obj:12: face 3 refers to vertex 9, but only 8 vertices exist",
            ],
        ),
        (
            "truncated.obj",
            &["truncated.obj:4: ", "vertex 3 has 2 numbers"],
        ),
        (
            "index_out_of_range.obj",
            &[
                "index_out_of_range.obj:12: ",
                "face 3 refers to vertex 9, but only 8 vertices exist",
            ],
        ),
        (
            "nan_vertex.obj",
            &["nan_vertex.obj:3: ", "vertex 3 has a non-finite position"],
        ),
        ("empty.obj", &["empty.obj: ", "empty file"]),
        (
            "all_degenerate.obj",
            &[
                "all_degenerate.obj: nothing to draw: part \"mesh\" (all 3 of its faces have zero area)",
            ],
        ),
        (
            "two_index_strip.gltf",
            &[
                "two_index_strip.gltf: nothing to draw: mesh 0 primitive 0 (a triangle strip of 2 vertices makes no triangle)",
            ],
        ),
        (
            "nan_position.gltf",
            &[
                "nan_position.gltf: ",
                "mesh \"mesh 0 primitive 0\": vertex 1 has a non-finite position",
            ],
        ),
        (
            "transform_overflow.gltf",
            &[
                "transform_overflow.gltf: ",
                "node 1: its transform times its parents' overflows",
            ],
        ),
        (
            "binary_garbage.obj",
            &["binary_garbage.obj:1:", "not a text file"],
        ),
        (
            "garbage.glb",
            &["garbage.glb: ", "not a binary glTF (GLB) file"],
        ),
        ("bad_header.glb", &["bad_header.glb: ", "total length of 8"]),
        (
            "truncated.gltf",
            &["truncated.gltf:", "invalid glTF JSON: EOF while parsing"],
        ),
        ("empty.gltf", &["empty.gltf: ", "empty file"]),
        (
            "accessor_out_of_range.gltf",
            &[
                "accessor_out_of_range.gltf: ",
                "meshes[0].primitives[0].attributes: accessor 7 is out of range (the file has 1)",
            ],
        ),
        (
            "huge_count.gltf",
            &[
                "huge_count.gltf: ",
                "mesh 0 primitive 0",
                "declares 1000000000 elements",
            ],
        ),
        (
            "missing_buffer.gltf",
            &[
                "missing_buffer.gltf: ",
                "missing referenced file \"buf.bin\"",
            ],
        ),
        (
            "buffer_climbs_out.gltf",
            &[
                "buffer_climbs_out.gltf: ",
                "refusing path \"../models/split%20data.bin\"",
                "climbs out",
            ],
        ),
    ];
    let dir = data("bad");
    let mut listed: Vec<&str> = cases.iter().map(|(name, _)| *name).collect();
    listed.sort();
    let mut present: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    assert_eq!(
        listed, present,
        "every file in tests/data/bad is in this table"
    );
    for (name, needles) in cases {
        let path = dir.join(name);
        let message = match load_default(&path) {
            Ok(_) => panic!("{name} loaded"),
            Err(e) => e.to_string(),
        };
        println!("{message}");
        assert!(
            message.starts_with(&path.display().to_string()),
            "{message}"
        );
        for needle in *needles {
            assert!(
                message.contains(needle),
                "{name}:\n{message}\nlacks {needle:?}"
            );
        }
    }
}

#[test]
fn the_full_example_scene_loads_every_key() {
    let scene = load_default(&data("full.toml")).unwrap();
    assert_eq!((scene.settings.width, scene.settings.height), (800, 450));
    assert_eq!(scene.camera.eye(), Vec3::new(4.0, 3.0, 6.0));
    assert_eq!(
        scene.camera.projection(),
        Projection::Perspective { fov_y_deg: 45.0 }
    );
    assert_eq!(scene.camera.far(), 60.0);
    let names = names(&scene);
    let expected = [
        "ambient",
        "bulb",
        "crate/cube/blue",
        "crate/cube/shiny",
        "floor",
        "object[1]",
        "object[2]",
        "object[3]",
        "object[5]/cube/blue",
        "object[5]/cube/shiny",
        "object[6]",
        "object[7]",
        "sun",
        "torch",
    ];
    assert_eq!(names, expected);
    assert_eq!(scene.world.query::<&DirectionalLight>().iter().count(), 1);
    assert_eq!(scene.world.query::<&PointLight>().iter().count(), 1);
    assert_eq!(scene.world.query::<&SpotLight>().iter().count(), 1);
    assert_eq!(scene.world.query::<&AmbientLight>().iter().count(), 1);

    // cube.obj is loaded once: both objects share its meshes, and its
    // one MTL warning appears once.
    let meshes: Vec<(String, Mesh, Material)> = scene
        .world
        .query::<(&Name, &Mesh, &Material)>()
        .iter()
        .filter(|(n, ..)| n.0.ends_with("cube/blue"))
        .map(|(n, m, mat)| (n.0.clone(), m.clone(), *mat))
        .collect();
    assert_eq!(meshes.len(), 2);
    assert!(Arc::ptr_eq(&meshes[0].1.0, &meshes[1].1.0));
    let overridden = meshes
        .iter()
        .find(|(n, ..)| n.starts_with("object[5]"))
        .unwrap();
    assert_eq!(overridden.2.diffuse(), Vec3::splat(0.9));
    assert_eq!(
        overridden.2.kd(),
        0.6,
        "the override keeps the mesh's own k_d"
    );
    let mtl_warnings = scene
        .warnings
        .iter()
        .filter(|w| w.contains("cube.mtl"))
        .count();
    assert_eq!(mtl_warnings, 1, "{:#?}", scene.warnings);
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.contains("object[6].mesh") && w.contains("3 light(s) and a camera")),
        "{:#?}",
        scene.warnings
    );
}

#[test]
fn load_scene_str_resolves_paths_against_its_base_folder() {
    let text = "[[object]]\nmesh = \"models/cube.obj\"\n";
    let scene = load_scene_str(text, &data(""), "<showcase>", &LoadOptions::default()).unwrap();
    assert_eq!(scene.world.query::<&Mesh>().iter().count(), 2);
    let message = load_scene_str(
        "[[object]]\nmesh = 3\n",
        &data(""),
        "<showcase>",
        &LoadOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(message.starts_with("<showcase>:2:8: "), "{message}");
}

/// Checks what every bare model gets: a framing camera fitted to its
/// vertices' projected extent — every one in view, the extent centred and
/// filling the image along one side, less the 5 % margin.
fn assert_framed(scene: &LoadedScene) {
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for (transform, mesh) in scene.world.query::<(&Transform, &Mesh)>().iter() {
        for p in mesh.positions() {
            let p = ndc(scene, transform.matrix().transform_point3(*p));
            assert!(
                p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z),
                "{p}"
            );
            (lo, hi) = (lo.min(p), hi.max(p));
        }
    }
    assert!(
        (lo.x + hi.x).abs() < 0.02 && (lo.y + hi.y).abs() < 0.02,
        "{lo} {hi}"
    );
    let filled = (hi.x - lo.x).max(hi.y - lo.y);
    assert!(filled > 1.85, "{lo} {hi}");
}

fn assert_default_rig(scene: &LoadedScene) {
    let rig: Vec<String> = names(scene)
        .into_iter()
        .filter(|n| n.starts_with("default rig/"))
        .collect();
    assert_eq!(
        rig,
        ["default rig/ambient", "default rig/fill", "default rig/key"]
    );
}

#[test]
fn a_bare_obj_is_framed_and_lit_by_the_default_rig() {
    let scene = load_default(&data("models/cube.obj")).unwrap();
    assert_framed(&scene);
    assert_default_rig(&scene);
    assert_eq!(scene.settings, umbra_scene::RenderSettings::default());
    let parts: Vec<String> = names(&scene)
        .into_iter()
        .filter(|n| n.starts_with("cube/"))
        .collect();
    assert_eq!(parts, ["cube/blue", "cube/shiny"]);
    // Quads become two triangles each; missing normals are computed.
    let triangles: usize = scene
        .world
        .query::<&Mesh>()
        .iter()
        .map(|m| m.triangles().len())
        .sum();
    assert_eq!(triangles, 12);
    for mesh in scene.world.query::<&Mesh>().iter() {
        assert!(
            mesh.normals()
                .iter()
                .all(|n| (n.length() - 1.0).abs() < 1e-5)
        );
        assert!(mesh.uvs().is_some());
    }
}

#[test]
fn mtl_colours_map_onto_spec_5_materials_with_one_warning() {
    let scene = load_default(&data("models/cube.obj")).unwrap();
    let material = |name: &str| {
        *scene
            .world
            .query::<(&Name, &Material)>()
            .iter()
            .find(|(n, _)| n.0 == name)
            .unwrap()
            .1
    };
    let close = |a: f32, b: f32| (a - b).abs() < 1e-5;
    // blue: Ka 0.05, Kd (0.2, 0.4, 0.6), Ks 0.3 → used as they are.
    let blue = material("cube/blue");
    assert!(
        close(blue.ka(), 0.05) && close(blue.kd(), 0.6) && close(blue.ks(), 0.3),
        "{blue:?}"
    );
    assert!((blue.diffuse() - Vec3::new(1.0 / 3.0, 2.0 / 3.0, 1.0)).length() < 1e-5);
    assert_eq!((blue.specular(), blue.shininess()), (Vec3::ONE, 40.0));
    // shiny: Ka 1, Kd 0.9, Ks 0.6 sum to 2.5 → divided by 2.5.
    let shiny = material("cube/shiny");
    assert!(
        close(shiny.ka(), 0.4) && close(shiny.kd(), 0.36) && close(shiny.ks(), 0.24),
        "{shiny:?}"
    );
    assert!((shiny.diffuse() - Vec3::new(1.0, 1.0, 0.5)).length() < 1e-5);
    let warnings: Vec<&String> = scene
        .warnings
        .iter()
        .filter(|w| w.contains("docs/MODEL.md §5"))
        .collect();
    assert_eq!(warnings.len(), 1, "{:#?}", scene.warnings);
    assert!(
        warnings[0].contains("cube.mtl")
            && warnings[0].contains("\"shiny\"")
            && !warnings[0].contains("blue")
    );
}

#[test]
fn bare_gltf_and_glb_give_the_same_framed_house() {
    let models = workspace().join("assets/models");
    let gltf = load_default(&models.join("house.gltf")).unwrap();
    let glb = load_default(&models.join("house.glb")).unwrap();
    for scene in [&gltf, &glb] {
        assert_framed(scene);
        assert_default_rig(scene);
        assert!(scene.warnings.is_empty(), "{:#?}", scene.warnings);
    }
    assert_eq!(names(&gltf), names(&glb));
    assert_eq!(
        crate::framing::world_bounds(&gltf.world),
        crate::framing::world_bounds(&glb.world)
    );
    let mut parts = gltf.world.query::<(&Name, &Transform, &Mesh, &Material)>();
    let (walls, chimney) = {
        let all: Vec<_> = parts.iter().collect();
        let find = |n: &str| all.iter().find(|(name, ..)| name.0 == n).copied().unwrap();
        (find("walls"), find("chimney"))
    };
    // Node matrices compose: the walls sit on the ground, turned 20° with the root.
    assert!((walls.1.translation - Vec3::new(0.0, 0.6, 0.0)).length() < 1e-5);
    assert!((walls.1.scale - Vec3::new(2.0, 1.2, 1.6)).length() < 1e-5);
    assert!((walls.1.rotation.to_axis_angle().1.to_degrees() - 20.0).abs() < 1e-3);
    // The chimney instances the walls' accessors with another material.
    assert_eq!(walls.2.triangles(), chimney.2.triangles());
    assert_ne!(walls.3, chimney.3);
    let bounds = crate::framing::world_bounds(&gltf.world).unwrap();
    assert!(
        bounds.min.y.abs() < 1e-5 && (bounds.max.y - 2.0).abs() < 1e-4,
        "{bounds:?}"
    );
}

#[test]
fn khr_lights_and_cameras_map_onto_umbra_lights() {
    let scene = load_default(&data("models/lights.gltf")).unwrap();
    // The file's own camera: at (0, 2, 6), looking down -Z tilted towards the origin.
    assert!((scene.camera.eye() - Vec3::new(0.0, 2.0, 6.0)).length() < 1e-5);
    assert!(
        scene
            .camera
            .forward()
            .dot(-Vec3::new(0.0, 2.0, 6.0).normalize())
            > 0.9999
    );
    match scene.camera.projection() {
        Projection::Perspective { fov_y_deg } => {
            assert!((fov_y_deg - 0.8f32.to_degrees()).abs() < 1e-4)
        }
        other => panic!("{other:?}"),
    }
    assert_eq!((scene.camera.near(), scene.camera.far()), (0.1, 50.0));
    // Its own lights, no rig.
    assert!(names(&scene).iter().all(|n| !n.starts_with("default rig")));

    // Exposed together (gltf_file/lights.rs): every intensity times
    // 1 / Σ illuminance at the model's centre — the sun's 2 lux (its
    // colour's brightest channel is 1), the bulb's 100 cd at 4, the
    // torch's 50 cd at √18.
    let exposure = 1.0 / (2.0 + 100.0 / 16.0 + 50.0 / 18.0);
    let mut suns = scene.world.query::<(&Name, &DirectionalLight)>();
    let (name, sun) = suns.iter().next().unwrap();
    assert_eq!(name.0, "sun");
    assert!(
        (sun.direction - Vec3::NEG_Y).length() < 1e-5,
        "{}",
        sun.direction
    );
    assert!((sun.intensity - exposure * Vec3::new(2.0, 1.8, 1.6)).length() < 1e-5);
    drop(suns);

    // The bulb is 4 above the ground's centre: d_ref = 4, C_2 = 4 / d_ref,
    // and at d_ref it delivers 100 cd / 4² as glTF's inverse square does
    // (exposed).
    let mut bulbs = scene.world.query::<&PointLight>();
    let bulb = bulbs.iter().next().unwrap();
    assert!((bulb.position - Vec3::new(0.0, 4.0, 0.0)).length() < 1e-5);
    assert!((bulb.attenuation.c2() - 1.0).abs() < 1e-5);
    assert!(
        (bulb.intensity.x * bulb.attenuation.factor(4.0) - exposure * 100.0 / 16.0).abs() < 1e-5
    );
    assert_eq!(bulb.attenuation.range(), None);
    drop(bulbs);

    let mut torches = scene.world.query::<&SpotLight>();
    let torch = torches.iter().next().unwrap();
    let to_origin = (-torch.position).normalize();
    assert!(
        (torch.direction - to_origin).length() < 1e-4,
        "{}",
        torch.direction
    );
    assert!((torch.cone.cutoff_deg() - 45.0).abs() < 1e-3);
    assert!((torch.cone.exponent() - 8.76).abs() < 0.01);
    // Its range of 20 windows the fall-off (docs/MODEL.md §4.2), as glTF's
    // does: (1 − (d / 20)⁴)² at d, nothing from 20 on.
    let d = 18f32.sqrt();
    let window = (1.0 - (d / 20.0).powi(4)).powi(2);
    assert_eq!(torch.attenuation.range(), Some(20.0));
    assert!(
        (torch.intensity.x * torch.attenuation.factor(d) - exposure * window * 50.0 / (d * d))
            .abs()
            < 1e-5
    );
    assert_eq!(torch.attenuation.factor(20.0), 0.0);
}

#[test]
fn a_gltf_with_lights_but_no_camera_is_framed() {
    let scene = load_default(&data("models/lamp.gltf")).unwrap();
    assert_framed(&scene);
    assert_eq!(names(&scene), ["bulb", "ground"]);
    let split = load_default(&data("models/split.gltf")).unwrap();
    assert_framed(&split);
    assert_default_rig(&split);
}

#[test]
fn a_concave_obj_face_is_ear_clipped_to_its_area() {
    let scene = load_default(&data("models/concave.obj")).unwrap();
    let mut meshes = scene.world.query::<&Mesh>();
    let mesh = meshes.iter().next().unwrap();
    assert_eq!(mesh.triangles().len(), 4);
    let p = mesh.positions();
    let area: f32 = mesh
        .triangles()
        .iter()
        .map(|&[a, b, c]| {
            let (a, b, c) = (p[a as usize], p[b as usize], p[c as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    assert!((area - 3.0).abs() < 1e-4, "area {area}");
    // The winding is kept: every triangle faces the polygon's side.
    let facing = Vec3::new(0.0, -(30f32.to_radians().sin()), 30f32.to_radians().cos());
    for i in 0..mesh.triangles().len() {
        assert!(mesh.face_normal(i).dot(facing) > 0.999);
    }
}

#[test]
fn the_sample_models_load() {
    let models = workspace().join("assets/models");
    let star = load_default(&models.join("star_prism.obj")).unwrap();
    let parts = names(&star);
    assert!(parts.contains(&"star/enamel".to_owned()), "{parts:?}");
    // The enamel material's Ka 1 1 1 is scaled into range, with a warning.
    assert!(
        star.warnings
            .iter()
            .any(|w| w.contains("star_prism.mtl") && w.contains("\"enamel\""))
    );
    let triangles: usize = star
        .world
        .query::<&Mesh>()
        .iter()
        .map(|m| m.triangles().len())
        .sum();
    // Two 10-gon caps (8 triangles each) and ten quads.
    assert_eq!(triangles, 2 * 8 + 10 * 2);
    assert!(parts.contains(&"star/gold".to_owned()), "{parts:?}");
}

#[test]
fn paths_may_not_leave_the_folder_of_the_file_that_names_them() {
    let dir = scratch_dir("paths");
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::copy(data("models/cube.obj"), dir.join("models/cube.obj")).unwrap();
    std::fs::copy(data("models/cube.mtl"), dir.join("models/cube.mtl")).unwrap();
    let outside = dir.join("models/cube.obj");
    let climbing = dir.join("scenes/climbing.toml");
    std::fs::write(&climbing, "[[object]]\nmesh = \"../models/cube.obj\"\n").unwrap();
    let absolute = dir.join("scenes/absolute.toml");
    std::fs::write(
        &absolute,
        format!("[[object]]\nmesh = {:?}\n", outside.display().to_string()),
    )
    .unwrap();
    // A glTF whose buffer lies outside its folder.
    let bin = std::fs::read(data("models/split data.bin")).unwrap();
    std::fs::write(dir.join("triangle.bin"), bin).unwrap();
    let gltf_text = std::fs::read_to_string(data("models/split.gltf"))
        .unwrap()
        .replace("split%20data.bin", "../triangle.bin");
    let gltf = dir.join("scenes/outside_buffer.gltf");
    std::fs::write(&gltf, gltf_text).unwrap();

    let allow = LoadOptions {
        allow_outside_paths: true,
        ..LoadOptions::default()
    };
    for file in [&climbing, &absolute, &gltf] {
        let message = load_default(file).unwrap_err().to_string();
        assert!(
            message.starts_with(&file.display().to_string()),
            "{message}"
        );
        assert!(message.contains("refusing path"), "{message}");
        assert!(load(file, &allow).is_ok(), "{}", file.display());
    }
    // A scene inside the folder may use ./ and harmless ..
    let inside = dir.join("inside.toml");
    std::fs::write(
        &inside,
        "[[object]]\nmesh = \"./scenes/../models/cube.obj\"\n",
    )
    .unwrap();
    assert!(load_default(&inside).is_ok());
    // A missing file names both the scene and the path it looked for.
    let missing = dir.join("missing.toml");
    std::fs::write(&missing, "[[object]]\nmesh = \"models/gone.obj\"\n").unwrap();
    let message = load_default(&missing).unwrap_err().to_string();
    assert!(
        message.contains("missing.toml:2:8") && message.contains("\"models/gone.obj\""),
        "{message}"
    );
    assert!(
        message.contains(&dir.join("models/gone.obj").display().to_string()),
        "{message}"
    );
    // An MTL library outside the OBJ's folder is refused the same way.
    let obj = dir.join("scenes/outside_mtl.obj");
    std::fs::write(
        &obj,
        "mtllib ../models/cube.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let message = load_default(&obj).unwrap_err().to_string();
    assert!(
        message.contains("outside_mtl.obj")
            && message.contains("refusing path \"../models/cube.mtl\""),
        "{message}"
    );
    assert!(load(&obj, &allow).is_ok());
}

#[test]
fn unknown_extensions_and_missing_files_are_refused_by_name() {
    let cases = [
        (data("models/cube.mtl"), "unsupported file type \".mtl\""),
        (
            data("models/split data.bin"),
            "unsupported file type \".bin\"",
        ),
        (data("models/nothing.obj"), "cannot read"),
        (data("README"), "unsupported file type:"),
    ];
    for (path, needle) in cases {
        let message = load_default(&path).unwrap_err().to_string();
        assert!(
            message.starts_with(&path.display().to_string()),
            "{message}"
        );
        assert!(message.contains(needle), "{message}");
    }
}

#[test]
fn malformed_models_in_memory_never_panic() {
    // Truncations of every good model at many lengths, and byte flips: each
    // must load or fail cleanly.
    let dir = scratch_dir("fuzz");
    let sources = [
        data("models/cube.obj"),
        data("models/lights.gltf"),
        workspace().join("assets/models/house.glb"),
        workspace().join("assets/models/house.gltf"),
        data("full.toml"),
    ];
    for source in &sources {
        let bytes = std::fs::read(source).unwrap();
        let name = source.file_name().unwrap().to_string_lossy().into_owned();
        let target = dir.join(&name);
        if name.ends_with(".obj") {
            std::fs::copy(data("models/cube.mtl"), dir.join("cube.mtl")).unwrap();
        }
        let step = (bytes.len() / 40).max(1);
        for cut in (0..bytes.len()).step_by(step) {
            std::fs::write(&target, &bytes[..cut]).unwrap();
            let _ = load_default(&target);
        }
        let mut state = 0x2545_f491_u32;
        for _ in 0..60 {
            let mut flipped = bytes.clone();
            for _ in 0..4 {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                let i = state as usize % flipped.len();
                flipped[i] = (state >> 8) as u8;
            }
            std::fs::write(&target, &flipped).unwrap();
            let _ = load_default(&target);
        }
    }
}

#[test]
fn the_scene_format_page_examples_load() {
    let page =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("SCENE_FORMAT.md"))
            .unwrap();
    let blocks: Vec<&str> = page
        .split("```toml\n")
        .skip(1)
        .map(|rest| rest.split("```").next().unwrap())
        .collect();
    assert!(!blocks.is_empty());
    for block in blocks {
        let scene = load_scene_str(block, &data(""), "SCENE_FORMAT.md", &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.world.is_empty());
    }
}

#[test]
fn every_table_of_the_format_names_itself_in_unknown_key_errors() {
    let cube = "[[object]]\nmesh = { shape = \"cube\" }\n";
    let cases = [
        ("the top level", format!("bogus = 1\n{cube}")),
        ("[render]", format!("{cube}[render]\nbogus = 1\n")),
        ("[camera]", format!("{cube}[camera]\nbogus = 1\n")),
        ("[ambient]", format!("{cube}[ambient]\nbogus = 1\n")),
        (
            "[[light]]",
            format!("{cube}[[light]]\nkind = \"point\"\nbogus = 1\n"),
        ),
        ("[[object]]", format!("{cube}bogus = 1\n")),
        (
            "[object.material]",
            format!("{cube}[object.material]\nbogus = 1\n"),
        ),
        (
            "the mesh shape table",
            "[[object]]\nmesh = { shape = \"cube\", bogus = 1 }\n".to_owned(),
        ),
    ];
    assert_eq!(cases.len(), crate::scene_file::TABLES.len());
    for (table, text) in cases {
        let message = load_scene_str(&text, &data(""), "t.toml", &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            message.contains(&format!("unknown key \"bogus\" in {table} (")),
            "{message}"
        );
    }
}

/// A Z-up model (a scan, a CAD file) stands upright with `--up z`
/// (`LoadOptions::up`) or a scene object's `up = "z"`: its +Z along +Y and
/// its +Y along −Z; by default it lies as it is.
#[test]
fn a_z_up_model_is_turned_upright() {
    let dir = scratch_dir("z-up");
    // A thin wedge 3 tall along +Z, 1 deep along +Y.
    std::fs::write(
        dir.join("post.obj"),
        "v 0 0 0\nv 0.2 0 0\nv 0 1 0\nv 0 0 3\nf 1 2 4\nf 1 4 3\n",
    )
    .unwrap();
    let extent = |scene: &LoadedScene| {
        let b = crate::framing::world_bounds(&scene.world).unwrap();
        (b.min, b.max)
    };
    let as_is = load(&dir.join("post.obj"), &LoadOptions::default()).unwrap();
    let (min, max) = extent(&as_is);
    assert!((max - Vec3::new(0.2, 1.0, 3.0)).length() < 1e-6 && min.length() < 1e-6);
    let options = LoadOptions {
        up: crate::UpAxis::Z,
        ..LoadOptions::default()
    };
    let upright = load(&dir.join("post.obj"), &options).unwrap();
    let (min, max) = extent(&upright);
    assert!(
        (min - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6
            && (max - Vec3::new(0.2, 3.0, 0.0)).length() < 1e-6,
        "{min} {max}"
    );
    // The scene key, per object.
    let scene = load_scene_str(
        "[[object]]\nmesh = \"post.obj\"\nup = \"z\"\n",
        &dir,
        "scene.toml",
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(extent(&scene), (min, max));
}

/// An OBJ shared without its material library still loads, in the default
/// material, and says so (once for the library, once per `usemtl`).
#[test]
fn a_missing_material_library_leaves_the_default_material() {
    let dir = scratch_dir("missing-mtl");
    std::fs::write(
        dir.join("bug.obj"),
        "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n",
    )
    .unwrap();
    let scene = load(&dir.join("bug.obj"), &LoadOptions::default()).unwrap();
    let mut materials = scene.world.query::<&Material>();
    assert!(materials.iter().all(|m| *m == Material::default()));
    drop(materials);
    let file = dir.join("bug.obj");
    assert_eq!(
        scene.warnings,
        vec![
            format!(
                "{}: mtllib \"absent.mtl\": no such material library (looked for {}); its materials are the default material",
                file.display(),
                dir.join("absent.mtl").display()
            ),
            format!(
                "{}:5: usemtl \"paint\": no such material in the file's material libraries; using the default material",
                file.display()
            ),
        ]
    );
}
