//! Cross-module tests: the files in `tests/data`, the broken files in
//! `tests/data/bad`, the sample models in `assets/models`, path rules.

use std::path::PathBuf;

/// A fresh, empty scratch folder under the system's temporary folder.
pub(crate) fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("umbra-assets-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    dir
}
