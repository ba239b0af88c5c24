//! The README's scene-file examples load: every `toml` block of README.md
//! is parsed as a scene, with paths resolved against `tests/data` (where the
//! models it names live), so the documentation cannot drift from the format.

use std::path::Path;

use umbra::assets::{LoadOptions, load_scene_str};

#[test]
fn every_toml_block_in_the_readme_is_a_valid_scene() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md is readable");
    let blocks: Vec<&str> = readme
        .split("```toml\n")
        .skip(1)
        .map(|rest| rest.split("```").next().expect("a closed code block"))
        .collect();
    assert!(!blocks.is_empty(), "the README shows a scene file");
    for (i, block) in blocks.iter().enumerate() {
        let scene = load_scene_str(
            block,
            &root.join("tests/data"),
            "README.md",
            &LoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("README toml block {i}: {e}"));
        assert!(
            !scene.world.is_empty(),
            "README toml block {i} declares nothing"
        );
    }
}
