//! The crate's error type. Every message names the file, and where it can
//! the line and column, the entity (`object[2]`, `light[0]`, a glTF node) and
//! the key or field at fault.
//!
//! The `Display` text is the whole story: inner errors (a [`FieldError`], a
//! [`MeshError`], an I/O error, the error of a file this one references) are
//! part of the message rather than a separate `source()`, so printing an
//! `AssetError` once says everything.

use std::fmt;
use std::path::PathBuf;

use umbra_scene::{Bytes, FieldError, MeshError};

/// A place in a text file: a 1-based line and, where known, a 1-based
/// column (counted in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Location {
    /// 1-based line.
    pub line: u32,
    /// 1-based column, if known.
    pub column: Option<u32>,
}

impl Location {
    /// The line only.
    pub fn line(line: usize) -> Self {
        Self {
            line: saturate(line),
            column: None,
        }
    }

    /// The location of byte `offset` in `text` (clamped to the text; an
    /// offset inside a multi-byte character counts as that character).
    pub fn from_offset(text: &str, offset: usize) -> Self {
        let offset = offset.min(text.len());
        let before = text.as_bytes().get(..offset).unwrap_or_default();
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
        // Count characters, not bytes: UTF-8 continuation bytes start with 0b10.
        let column = 1 + before[line_start..]
            .iter()
            .filter(|&&b| b & 0xC0 != 0x80)
            .count();
        Self {
            line: saturate(line),
            column: Some(saturate(column)),
        }
    }
}

/// Counts beyond `u32::MAX` (a 4-billion-line file) print as the maximum.
pub(crate) fn saturate(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// Formats an optional location as `:line:column`, `:line` or nothing, to
/// follow a file name.
pub(crate) struct At(pub Option<Location>);

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            None => Ok(()),
            Some(Location { line, column: None }) => write!(f, ":{line}"),
            Some(Location {
                line,
                column: Some(column),
            }) => write!(f, ":{line}:{column}"),
        }
    }
}

/// Why a path inside a file was refused (see [`LoadOptions`]).
///
/// [`LoadOptions`]: crate::LoadOptions
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathRefusal {
    /// An absolute path (`/x`, `\x`, `C:\x`).
    Absolute,
    /// A relative path whose `..` steps leave the referencing file's folder.
    ClimbsOut,
    /// A URI with a scheme other than `data:` (glTF), e.g. `http:`.
    Scheme(String),
    /// A path that leaves the referencing file's folder through a symbolic
    /// link: where it leads, every link followed.
    LinksOut(PathBuf),
}

impl fmt::Display for PathRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Absolute => f.write_str(
                "absolute paths are not allowed, paths resolve relative to the file that names them \
                 (`umbra --allow-outside-paths` or LoadOptions::allow_outside_paths permits it)",
            ),
            Self::ClimbsOut => f.write_str(
                "it climbs out of the folder of the file that names it \
                 (`umbra --allow-outside-paths` or LoadOptions::allow_outside_paths permits it)",
            ),
            Self::Scheme(scheme) => write!(
                f,
                "\"{scheme}:\" URIs are not read; only relative paths and data: URIs are"
            ),
            Self::LinksOut(target) => write!(
                f,
                "through a symbolic link it leads to {}, outside the folder of the file that names it \
                 (`umbra --allow-outside-paths` or LoadOptions::allow_outside_paths permits it)",
                target.display()
            ),
        }
    }
}

/// Why a file could not be loaded or written.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// The file could not be read or written.
    #[error("{}: cannot {action}: {error}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// What was attempted: `read`, `write`, `create`.
        action: &'static str,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// A file refers to another file that does not exist.
    #[error("{}{}: missing referenced file \"{reference}\" (looked for {})", file.display(), At(*at), resolved.display())]
    MissingFile {
        /// The referencing file.
        file: PathBuf,
        /// Where in it the reference is.
        at: Option<Location>,
        /// The path as written in the file.
        reference: String,
        /// The path it resolved to.
        resolved: PathBuf,
    },
    /// A file to be read is not a regular file: a directory, a FIFO, a
    /// device or a socket (named directly or through a link).
    #[error("{}: cannot read: it is {what}, not a regular file", file.display())]
    NotAFile {
        /// The file.
        file: PathBuf,
        /// What it is instead: "a directory", "a FIFO", "a character device".
        what: &'static str,
    },
    /// A file refers to a path that exists but is not a regular file.
    #[error("{}{}: referenced file \"{reference}\" is {what}, not a regular file ({})", file.display(), At(*at), resolved.display())]
    NotAFileReferenced {
        /// The referencing file.
        file: PathBuf,
        /// Where in it the reference is.
        at: Option<Location>,
        /// The path as written in the file.
        reference: String,
        /// The path it resolved to.
        resolved: PathBuf,
        /// What it is instead: "a directory", "a FIFO", "a character device".
        what: &'static str,
    },
    /// A file is larger than its kind may be.
    #[error("{}: {size} bytes is over the {} limit for {kind}", file.display(), Bytes(*limit))]
    TooLarge {
        /// The file.
        file: PathBuf,
        /// Its size in bytes (or the size it declares).
        size: u64,
        /// The limit in bytes.
        limit: u64,
        /// The kind of file: "a scene file", "a glTF buffer".
        kind: &'static str,
    },
    /// A scene's meshes would need more memory than its limit
    /// ([`LoadOptions::memory_limit`](crate::LoadOptions::memory_limit)).
    #[error("{}{}: the scene's meshes need {}, over the {} memory limit by {}: {what}", file.display(), At(*at), Bytes(*needed), Bytes(*limit), Bytes(needed.saturating_sub(*limit)))]
    OverBudget {
        /// The scene (or model) file.
        file: PathBuf,
        /// Where in it the mesh that went over is named, if it is one.
        at: Option<Location>,
        /// The bytes its meshes need (at least: loading stopped here).
        needed: u64,
        /// The limit.
        limit: u64,
        /// What is too big: "300 distinct built-in shapes, the largest …".
        what: String,
    },
    /// A path inside a file breaks the path rules.
    #[error("{}{}: refusing path \"{reference}\": {reason}", file.display(), At(*at))]
    PathRefused {
        /// The referencing file.
        file: PathBuf,
        /// Where in it the reference is.
        at: Option<Location>,
        /// The path as written in the file.
        reference: String,
        /// Which rule it breaks.
        reason: PathRefusal,
    },
    /// The file's extension names no format this crate reads.
    #[error("{}: unsupported file type{}: expected a .toml scene, an .obj, .gltf or .glb model", file.display(), extension.as_ref().map(|e| format!(" \".{e}\"")).unwrap_or_default())]
    UnsupportedFormat {
        /// The file.
        file: PathBuf,
        /// Its extension, if it has one.
        extension: Option<String>,
    },
    /// The file is not well-formed: a syntax error, a wrong type, an unknown
    /// key, a truncated or garbled file.
    #[error("{}{}: {message}", file.display(), At(*at))]
    Syntax {
        /// The file.
        file: PathBuf,
        /// Where in it.
        at: Option<Location>,
        /// What is wrong.
        message: String,
    },
    /// Something about one entity is wrong: a missing or misplaced key, a
    /// reference that does not fit.
    #[error("{}{}: {entity}: {message}", file.display(), At(*at))]
    Entity {
        /// The file.
        file: PathBuf,
        /// Where in it.
        at: Option<Location>,
        /// The entity and key, e.g. `light[1].cutoff_deg` or `node "Lamp"`.
        entity: String,
        /// What is wrong.
        message: String,
    },
    /// A value outside its allowed range (the scene crate's validation).
    #[error("{}{}: {entity}: {error}", file.display(), At(*at))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// Where in it.
        at: Option<Location>,
        /// The entity and key, e.g. `object[1].material`.
        entity: String,
        /// The field, its value and the rule it breaks.
        error: FieldError,
    },
    /// Mesh data that the scene crate refused (an out-of-range index, a
    /// non-finite position).
    #[error("{}: mesh \"{mesh}\": {error}", file.display())]
    Mesh {
        /// The file.
        file: PathBuf,
        /// The mesh (an OBJ object, a glTF mesh and primitive).
        mesh: String,
        /// What is wrong.
        error: MeshError,
    },
    /// A file referenced by this one failed to load.
    #[error("{}{}: {entity}: {inner}", file.display(), At(*at))]
    Referenced {
        /// The referencing file.
        file: PathBuf,
        /// Where in it the reference is.
        at: Option<Location>,
        /// The entity that references it, e.g. `object[2].mesh`.
        entity: String,
        /// The referenced file's own error.
        inner: Box<AssetError>,
    },
    /// An image could not be encoded or its pixels do not fit its size.
    #[error("{}: cannot write PNG: {message}", file.display())]
    Png {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl AssetError {
    /// The error of a file this one references, or `self`: the innermost
    /// error, e.g. to test for its kind.
    pub fn innermost(&self) -> &AssetError {
        match self {
            Self::Referenced { inner, .. } => inner.innermost(),
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_one_based_lines_and_character_columns() {
        let text = "ab\nçd = 1\n\nx";
        let cases = [
            (0, 1, 1),
            (2, 1, 3),
            (3, 2, 1),
            (6, 2, 3),
            (11, 3, 1),
            (12, 4, 1),
            (99, 4, 2),
        ];
        for (offset, line, column) in cases {
            let at = Location::from_offset(text, offset);
            assert_eq!(
                (at.line, at.column),
                (line, Some(column)),
                "offset {offset}"
            );
        }
    }

    #[test]
    fn locations_print_after_the_file_name() {
        let at = |a| At(a).to_string();
        assert_eq!(at(None), "");
        assert_eq!(at(Some(Location::line(4))), ":4");
        assert_eq!(
            at(Some(Location {
                line: 4,
                column: Some(2)
            })),
            ":4:2"
        );
    }
}
