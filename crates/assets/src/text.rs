//! Writing text files: statistics reports.

use std::path::Path;

use crate::error::AssetError;

/// Writes `text` to `path`, replacing any file there.
pub fn write_text(path: &Path, text: &str) -> Result<(), AssetError> {
    std::fs::write(path, text).map_err(|error| AssetError::Io {
        file: path.to_owned(),
        action: "write",
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_written_and_a_bad_path_is_an_error_naming_it() {
        let dir = std::env::temp_dir().join(format!("umbra-text-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("stats.json");
        write_text(&path, "{}\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{}\n");
        let bad = dir.join("missing-folder").join("stats.json");
        let error = write_text(&bad, "x").unwrap_err().to_string();
        assert!(error.contains("missing-folder"), "{error}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
