//! The path rules: every path written inside a scene or glTF file resolves
//! relative to the folder of that file, and may not leave it.
//!
//! An absolute path, or a relative one whose `..` steps climb above the
//! file's folder, is refused unless [`LoadOptions::allow_outside_paths`] is
//! set. The check is lexical (on the written path, before the file system
//! is asked), so a refused path never touches the disk; a symbolic link
//! inside the folder is followed like any file.
//!
//! [`LoadOptions::allow_outside_paths`]: crate::LoadOptions::allow_outside_paths

use std::path::{Component, Path, PathBuf};

use crate::error::{AssetError, Location, PathRefusal};
use crate::options::LoadOptions;

/// Where a path written in a file is, for error messages.
pub(crate) struct Reference<'a> {
    /// The file the path is written in (as shown in messages).
    pub file: &'a Path,
    /// The folder paths in it resolve against.
    pub base_dir: &'a Path,
    /// Where in the file the path is written.
    pub at: Option<Location>,
}

impl Reference<'_> {
    /// Resolves `written` against the base folder under the path rules and
    /// checks that it names an existing file.
    pub fn resolve(&self, written: &str, options: &LoadOptions) -> Result<PathBuf, AssetError> {
        if written.trim().is_empty() {
            return Err(AssetError::Syntax {
                file: self.file.to_owned(),
                at: self.at,
                message: "empty path".into(),
            });
        }
        if !options.allow_outside_paths {
            if let Some(reason) = refusal(written) {
                return Err(AssetError::PathRefused {
                    file: self.file.to_owned(),
                    at: self.at,
                    reference: written.to_owned(),
                    reason,
                });
            }
        }
        let resolved = self.base_dir.join(written);
        if !resolved.is_file() {
            return Err(AssetError::MissingFile {
                file: self.file.to_owned(),
                at: self.at,
                reference: written.to_owned(),
                resolved,
            });
        }
        Ok(resolved)
    }
}

/// Why `written` breaks the path rules, if it does.
pub(crate) fn refusal(written: &str) -> Option<PathRefusal> {
    let bytes = written.as_bytes();
    // `\x` and `C:\x` / `C:/x` are absolute on Windows; refuse them on every
    // platform so a scene means the same everywhere.
    let windows_absolute = bytes.first() == Some(&b'\\')
        || (bytes.len() >= 3
            && bytes[0].is_ascii_alphabetic()
            && bytes[1] == b':'
            && matches!(bytes[2], b'\\' | b'/'));
    let path = Path::new(written);
    if windows_absolute || path.has_root() || path.is_absolute() {
        return Some(PathRefusal::Absolute);
    }
    let mut depth: usize = 0;
    for component in path.components() {
        match component {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => match depth.checked_sub(1) {
                Some(up) => depth = up,
                None => return Some(PathRefusal::ClimbsOut),
            },
            Component::RootDir | Component::Prefix(_) => return Some(PathRefusal::Absolute),
        }
    }
    None
}

/// The folder a file's relative paths resolve against.
pub(crate) fn folder_of(file: &Path) -> &Path {
    file.parent().unwrap_or(Path::new(""))
}

/// Reads a whole file; the error names it.
pub(crate) fn read_bytes(file: &Path) -> Result<Vec<u8>, AssetError> {
    std::fs::read(file).map_err(|error| AssetError::Io {
        file: file.to_owned(),
        action: "read",
        error,
    })
}

/// Reads a whole text file, refusing binary data.
pub(crate) fn read_text(file: &Path) -> Result<String, AssetError> {
    let bytes = read_bytes(file)?;
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..offset]).into_owned();
        AssetError::Syntax {
            file: file.to_owned(),
            at: Some(Location::from_offset(&text, offset)),
            message: "not a text file: invalid UTF-8".into(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_inside_the_folder_of_the_file_that_names_them() {
        let cases: [(&str, Option<PathRefusal>); 12] = [
            ("model.obj", None),
            ("models/model.obj", None),
            ("./models/../model.obj", None),
            ("models/sub/../../model.obj", None),
            ("../model.obj", Some(PathRefusal::ClimbsOut)),
            ("models/../../model.obj", Some(PathRefusal::ClimbsOut)),
            ("./../x", Some(PathRefusal::ClimbsOut)),
            ("/etc/passwd", Some(PathRefusal::Absolute)),
            ("\\server\\share", Some(PathRefusal::Absolute)),
            ("C:\\models\\x.obj", Some(PathRefusal::Absolute)),
            ("c:/models/x.obj", Some(PathRefusal::Absolute)),
            ("c_models/x.obj", None),
        ];
        for (written, expected) in cases {
            assert_eq!(refusal(written), expected, "{written}");
        }
    }
}
