//! The path rules, and reading a file by its path.
//!
//! Every path written inside a scene or glTF file resolves relative to the
//! folder of that file, and may not leave it: an absolute path, a relative
//! one whose `..` steps climb above the folder, and one that leaves it
//! through a symbolic link are refused unless
//! [`LoadOptions::allow_outside_paths`] is set. The written path is checked
//! first, before the file system is asked; then the resolved path is
//! checked again with every link followed (its canonical form), so that
//! `linkdir/../secret.obj`, where `linkdir` links elsewhere, cannot reach
//! the parent of the link's target.
//!
//! Only regular files are read: a directory, a FIFO (whose reader would
//! wait forever), a device (`/dev/zero` never ends) or a socket is refused
//! by its metadata before it is opened, whether it is named directly or
//! through a link. Every read is capped by the kind of file
//! ([`FileKind::limit`]), and checked again while reading, so a file that
//! grows while it is read cannot exceed it either.
//!
//! [`LoadOptions::allow_outside_paths`]: crate::LoadOptions::allow_outside_paths

use std::fs::{File, Metadata};
use std::io::Read;
use std::path::{Component, Path, PathBuf};

use crate::error::{AssetError, Location, PathRefusal};
use crate::options::LoadOptions;

/// What a file is read as, which sets how large it may be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FileKind {
    /// A TOML scene file.
    Scene,
    /// An MTL material library.
    MaterialLibrary,
    /// A model: an OBJ file, a `.gltf` document or a `.glb` container.
    Model,
    /// A glTF file's external buffer.
    Buffer,
}

/// One mebibyte.
const MIB: u64 = 1 << 20;

impl FileKind {
    /// The largest file of this kind that is read, in bytes. Scene files and
    /// material libraries are hand-written text, a few kilobytes; 16 MiB is
    /// far beyond any real one. Models and buffers get 1 GiB: a 10-million-
    /// triangle OBJ is about 600 MB, and the memory budget bounds what the
    /// meshes become.
    pub(crate) const fn limit(self) -> u64 {
        match self {
            Self::Scene | Self::MaterialLibrary => 16 * MIB,
            Self::Model | Self::Buffer => 1024 * MIB,
        }
    }

    /// How messages call a file of this kind.
    pub(crate) const fn name(self) -> &'static str {
        match self {
            Self::Scene => "a scene file",
            Self::MaterialLibrary => "a material library",
            Self::Model => "a model file",
            Self::Buffer => "a glTF buffer",
        }
    }
}

/// What a file that is not a regular file is, for messages: "a directory",
/// "a FIFO", "a character device".
pub(crate) fn what_it_is(metadata: &Metadata) -> &'static str {
    let file_type = metadata.file_type();
    if file_type.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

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
    /// checks that it names an existing regular file.
    pub fn resolve(&self, written: &str, options: &LoadOptions) -> Result<PathBuf, AssetError> {
        if written.trim().is_empty() {
            return Err(AssetError::Syntax {
                file: self.file.to_owned(),
                at: self.at,
                message: "empty path".into(),
            });
        }
        let refused = |reason| AssetError::PathRefused {
            file: self.file.to_owned(),
            at: self.at,
            reference: written.to_owned(),
            reason,
        };
        if !options.allow_outside_paths {
            if let Some(reason) = refusal(written) {
                return Err(refused(reason));
            }
        }
        let resolved = self.base_dir.join(written);
        let missing = || AssetError::MissingFile {
            file: self.file.to_owned(),
            at: self.at,
            reference: written.to_owned(),
            resolved: resolved.clone(),
        };
        // Following every link; a dangling link is a missing file.
        let Ok(canonical) = resolved.canonicalize() else {
            return Err(missing());
        };
        if !options.allow_outside_paths {
            // The folder as the OS sees it; "" is the working directory.
            let folder = match self.base_dir.as_os_str().is_empty() {
                true => Path::new("."),
                false => self.base_dir,
            };
            let inside = folder
                .canonicalize()
                .is_ok_and(|folder| canonical.starts_with(folder));
            if !inside {
                return Err(refused(PathRefusal::LinksOut(canonical)));
            }
        }
        let metadata = std::fs::metadata(&canonical).map_err(|_| missing())?;
        if !metadata.is_file() {
            return Err(AssetError::NotAFileReferenced {
                file: self.file.to_owned(),
                at: self.at,
                reference: written.to_owned(),
                resolved,
                what: what_it_is(&metadata),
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

/// Reads a whole regular file of `kind`, refusing anything else and
/// anything over the kind's size limit; the error names the file.
pub(crate) fn read_bytes(file: &Path, kind: FileKind) -> Result<Vec<u8>, AssetError> {
    read_capped(file, kind, kind.limit())
}

/// Reads the first `len` bytes of a regular file of `kind` (a glTF buffer
/// of that `byteLength`), refusing a file shorter than that; bytes after
/// them are never read.
pub(crate) fn read_prefix(file: &Path, kind: FileKind, len: u64) -> Result<Vec<u8>, AssetError> {
    if len > kind.limit() {
        return Err(AssetError::TooLarge {
            file: file.to_owned(),
            size: len,
            limit: kind.limit(),
            kind: kind.name(),
        });
    }
    let bytes = read_capped(file, kind, len)?;
    if (bytes.len() as u64) < len {
        return Err(AssetError::Syntax {
            file: file.to_owned(),
            at: None,
            message: format!(
                "holds {} bytes, fewer than the {len} its byteLength declares",
                bytes.len()
            ),
        });
    }
    Ok(bytes)
}

/// Reads at most `cap` bytes of a regular file of `kind`. A whole-file read
/// (`cap` = the kind's limit) fails if the file holds more.
fn read_capped(file: &Path, kind: FileKind, cap: u64) -> Result<Vec<u8>, AssetError> {
    let io = |action: &'static str| {
        move |error: std::io::Error| AssetError::Io {
            file: file.to_owned(),
            action,
            error,
        }
    };
    let too_large = |size: u64| AssetError::TooLarge {
        file: file.to_owned(),
        size,
        limit: kind.limit(),
        kind: kind.name(),
    };
    // By its metadata first: opening a FIFO for reading would block.
    let regular = |metadata: &Metadata| match metadata.is_file() {
        true => Ok(()),
        false => Err(AssetError::NotAFile {
            file: file.to_owned(),
            what: what_it_is(metadata),
        }),
    };
    let metadata = std::fs::metadata(file).map_err(io("read"))?;
    regular(&metadata)?;
    let whole = cap == kind.limit();
    if whole && metadata.len() > cap {
        return Err(too_large(metadata.len()));
    }
    let handle = File::open(file).map_err(io("read"))?;
    // The same check on what was opened, in case the path changed between.
    let opened = handle.metadata().map_err(io("read"))?;
    regular(&opened)?;
    let expected = opened.len().min(cap);
    let mut bytes = Vec::new();
    bytes
        .try_reserve_exact(usize::try_from(expected).unwrap_or(usize::MAX))
        .map_err(|_| too_large(expected))?;
    // One byte past the cap tells a file that grew past it from one that
    // ends there.
    handle
        .take(cap.saturating_add(u64::from(whole)))
        .read_to_end(&mut bytes)
        .map_err(io("read"))?;
    if whole && bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Reads a whole text file of `kind`, refusing binary data.
pub(crate) fn read_text(file: &Path, kind: FileKind) -> Result<String, AssetError> {
    let bytes = read_bytes(file, kind)?;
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

    /// `folder` as a base for [`Reference::resolve`].
    fn resolve_in(folder: &Path, written: &str, allow: bool) -> Result<PathBuf, AssetError> {
        let options = LoadOptions {
            allow_outside_paths: allow,
            ..LoadOptions::default()
        };
        Reference {
            file: &folder.join("scene.toml"),
            base_dir: folder,
            at: None,
        }
        .resolve(written, &options)
    }

    #[cfg(unix)]
    #[test]
    fn links_out_of_the_folder_are_refused_by_where_they_lead() {
        use std::os::unix::fs::symlink;
        let dir = crate::tests::scratch_dir("links-out");
        let root = dir.join("root");
        let elsewhere = dir.join("elsewhere");
        std::fs::create_dir_all(root.join("models")).unwrap();
        std::fs::create_dir_all(elsewhere.join("sub")).unwrap();
        std::fs::write(elsewhere.join("secret.obj"), "v 0 0 0\n").unwrap();
        std::fs::write(root.join("models/inside.obj"), "v 0 0 0\n").unwrap();
        // `linkdir/..` is `elsewhere` to the OS, though it reads as `root`.
        symlink(elsewhere.join("sub"), root.join("linkdir")).unwrap();
        symlink(elsewhere.join("secret.obj"), root.join("direct.obj")).unwrap();
        symlink(root.join("models/inside.obj"), root.join("alias.obj")).unwrap();
        symlink(root.join("models"), root.join("models_link")).unwrap();
        for written in ["linkdir/../secret.obj", "direct.obj"] {
            let error = resolve_in(&root, written, false).unwrap_err();
            let AssetError::PathRefused {
                reason: PathRefusal::LinksOut(target),
                ..
            } = &error
            else {
                panic!("{written}: {error}");
            };
            assert_eq!(
                target,
                &elsewhere.join("secret.obj").canonicalize().unwrap()
            );
            let message = error.to_string();
            assert!(message.contains("through a symbolic link"), "{message}");
            // Allowed on request, and then it reads the file it leads to.
            assert!(resolve_in(&root, written, true).is_ok(), "{written}");
        }
        // Links that stay inside are followed like any file.
        for written in [
            "alias.obj",
            "models_link/inside.obj",
            "linkdir/../../root/alias.obj",
        ] {
            let allowed = !written.starts_with("linkdir");
            assert_eq!(
                resolve_in(&root, written, false).is_ok(),
                allowed,
                "{written}"
            );
        }
        // The folder itself may be reached through a link.
        let root_link = dir.join("root_link");
        symlink(&root, &root_link).unwrap();
        assert!(resolve_in(&root_link, "alias.obj", false).is_ok());
        assert!(resolve_in(&root_link, "direct.obj", false).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn only_regular_files_are_read_and_each_says_what_it_is() {
        let dir = crate::tests::scratch_dir("not-files");
        let fifo = dir.join("pipe.obj");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo runs");
        assert!(made.success());
        std::fs::create_dir(dir.join("folder.obj")).unwrap();
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
        let cases = [
            ("pipe.obj", "a FIFO"),
            ("folder.obj", "a directory"),
            ("zero.obj", "a character device"),
        ];
        for (name, what) in cases {
            // Read directly: refused by its metadata, before it is opened
            // (opening the FIFO would wait for a writer forever).
            let error = read_bytes(&dir.join(name), FileKind::Model).unwrap_err();
            let message = error.to_string();
            assert!(
                message.contains(&format!("it is {what}, not a regular file")),
                "{message}"
            );
            // Referenced: the link to the device leaves the folder, so it
            // is refused as that unless outside paths are allowed.
            let error = resolve_in(&dir, name, true).unwrap_err().to_string();
            assert!(
                error.contains(&format!("\"{name}\" is {what}, not a regular file")),
                "{error}"
            );
        }
        let error = resolve_in(&dir, "zero.obj", false).unwrap_err().to_string();
        assert!(error.contains("/dev/zero"), "{error}");
        let error = resolve_in(&dir, "absent.obj", false)
            .unwrap_err()
            .to_string();
        assert!(error.contains("missing referenced file"), "{error}");
    }

    #[test]
    fn reads_stop_at_the_limit_of_their_kind() {
        let dir = crate::tests::scratch_dir("limits");
        let limit = FileKind::Scene.limit();
        let set_len = |name: &str, len: u64| {
            let path = dir.join(name);
            let file = std::fs::File::create(&path).unwrap();
            // Sparse: no disk is written for the zeros.
            file.set_len(len).unwrap();
            path
        };
        let at_limit = set_len("at.toml", limit);
        assert_eq!(
            read_bytes(&at_limit, FileKind::Scene).unwrap().len() as u64,
            limit
        );
        let over = set_len("over.toml", limit + 1);
        let message = read_bytes(&over, FileKind::Scene).unwrap_err().to_string();
        assert!(
            message.contains("16777217 bytes is over the 16.0 MiB limit for a scene file"),
            "{message}"
        );
        // A model of 16 MiB + 1 is fine; a gigabyte past its limit is not,
        // and is refused without being read.
        assert!(read_bytes(&over, FileKind::Model).is_ok());
        let huge = set_len("huge.obj", FileKind::Model.limit() + 1);
        let message = read_bytes(&huge, FileKind::Model).unwrap_err().to_string();
        assert!(message.contains("limit for a model file"), "{message}");
    }

    #[test]
    fn a_prefix_read_takes_the_declared_bytes_and_refuses_a_shorter_file() {
        let dir = crate::tests::scratch_dir("prefix");
        let path = dir.join("buffer.bin");
        std::fs::write(&path, [1u8, 2, 3, 4, 5, 6, 7, 8, 9, 10]).unwrap();
        assert_eq!(
            read_prefix(&path, FileKind::Buffer, 4).unwrap(),
            [1, 2, 3, 4]
        );
        assert_eq!(read_prefix(&path, FileKind::Buffer, 10).unwrap().len(), 10);
        let message = read_prefix(&path, FileKind::Buffer, 12)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("holds 10 bytes, fewer than the 12 its byteLength declares"),
            "{message}"
        );
        let message = read_prefix(&path, FileKind::Buffer, 1 << 40)
            .unwrap_err()
            .to_string();
        assert!(message.contains("limit for a glTF buffer"), "{message}");
    }
}
