//! Golden images of model files as a user opens them (`umbra render
//! model.gltf`): the loader's mapping of what real files use, each in a
//! small test file of `tests/data/models/` (written by
//! `tests/data/make_gltf_tests.py`), rendered bare — its own camera and
//! lights, or the framing camera and the default rig — at 160×120.
//! References in `tests/golden/model_<name>.png`, compared as the other
//! golden images are (`common/golden.rs`).

use std::path::Path;

use crate::common;

use common::golden::check_golden;
use umbra::assets::{LoadOptions, load};
use umbra::raster::Framebuffer;
use umbra::scene::{DoubleSided, Encoding, Name};
use umbra::shade::{RenderOptions, encode_rgb8, render};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

/// The model file `name` of `tests/data/models/`, rendered bare with its
/// own camera, as `umbra render` renders it.
fn render_model(name: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/models")
        .join(name);
    let scene = load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(scene.warnings.is_empty(), "{name}: {:?}", scene.warnings);
    let mut framebuffer = Framebuffer::new(WIDTH, HEIGHT).unwrap();
    let stats = render(
        &scene.world,
        &scene.camera,
        &mut framebuffer,
        &RenderOptions::default(),
    );
    assert!(stats.fragments_shaded() > 0, "{name}: nothing drawn");
    encode_rgb8(&framebuffer, Encoding::Srgb)
}

/// glTF `doubleSided`: a ground seen from below and lit by a lamp under
/// it is drawn (a one-sided ground would be culled, leaving the
/// background) and lit on the side the eye sees.
#[test]
fn a_double_sided_gltf_material_is_drawn_from_behind() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models/two_sided.gltf");
    let scene = load(&path, &LoadOptions::default()).unwrap();
    let mut sided = scene.world.query::<(&Name, Option<&DoubleSided>)>();
    let sides: Vec<(String, bool)> = sided
        .iter()
        .filter(|(name, _)| name.0 == "ground")
        .map(|(name, two)| (name.0.clone(), two.is_some()))
        .collect();
    assert_eq!(sides, [("ground".to_owned(), true)]);
    drop(sided);
    let rgb = render_model("two_sided.gltf");
    if let Some(failure) = check_golden("model_two_sided", &rgb, WIDTH, HEIGHT) {
        panic!("{failure}");
    }
}

/// An OBJ without normals (a cube and a cylinder): the normals computed
/// at load are split at the 60° crease angle, so the cube's faces are flat
/// and its edges hard while the cylinder is shaded round, with hard rims.
#[test]
fn an_obj_without_normals_keeps_its_hard_edges() {
    let rgb = render_model("crease.obj");
    if let Some(failure) = check_golden("model_crease", &rgb, WIDTH, HEIGHT) {
        panic!("{failure}");
    }
}
