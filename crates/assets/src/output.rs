//! Writing output files so that none is ever half-written.
//!
//! Each file is written in full to a temporary file beside its destination
//! (`.<name>.<random>.tmp`, in the same folder, so that the final step is a
//! rename within one file system), and the files of one [`Outputs`] are
//! renamed into place only when every one of them has been written. If any
//! write fails — a full disk, a file-size limit, a folder that does not
//! exist — every temporary file is removed and nothing at a destination is
//! touched: an older file there stays as it was.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use image::ImageEncoder;
use tempfile::TempPath;

use crate::error::AssetError;

/// A set of output files that appear together or not at all.
///
/// ```no_run
/// use std::path::Path;
/// let mut outputs = umbra_assets::Outputs::default();
/// outputs.png(Path::new("out.png"), 1, 1, &[255, 0, 0, 255])?;
/// outputs.text(Path::new("stats.json"), "{}\n")?;
/// outputs.commit()?; // both files appear now, or (on error) neither
/// # Ok::<(), umbra_assets::AssetError>(())
/// ```
#[derive(Default)]
pub struct Outputs {
    /// Written temporary files and where each goes; dropping one removes it.
    staged: Vec<(TempPath, PathBuf)>,
}

impl Outputs {
    /// Writes `rgba8` (row-major from the top-left, 4 bytes per pixel) as an
    /// 8-bit RGBA PNG of `width` × `height`, to appear at `path` on
    /// [`Outputs::commit`].
    pub fn png(
        &mut self,
        path: &Path,
        width: u32,
        height: u32,
        rgba8: &[u8],
    ) -> Result<(), AssetError> {
        let fail = |message: String| AssetError::Png {
            file: path.to_owned(),
            message,
        };
        if width == 0 || height == 0 {
            return Err(fail(format!(
                "an image of {width}×{height} pixels has no pixels"
            )));
        }
        let expected = (width as u64) * (height as u64) * 4;
        if rgba8.len() as u64 != expected {
            return Err(fail(format!(
                "{} bytes given for {width}×{height} RGBA pixels, which need {expected}",
                rgba8.len()
            )));
        }
        self.stage(path, |writer| {
            image::codecs::png::PngEncoder::new(writer)
                .write_image(rgba8, width, height, image::ExtendedColorType::Rgba8)
                .map_err(|e| match e {
                    image::ImageError::IoError(error) => Staging::Io(error),
                    other => Staging::Other(fail(other.to_string())),
                })
        })
    }

    /// Writes `text`, to appear at `path` on [`Outputs::commit`].
    pub fn text(&mut self, path: &Path, text: &str) -> Result<(), AssetError> {
        self.stage(path, |writer| {
            writer.write_all(text.as_bytes()).map_err(Staging::Io)
        })
    }

    /// Moves every written file to its destination, replacing what is there.
    /// All were written in full before the first rename; a rename within a
    /// folder does not run out of space, so once the first succeeds the
    /// others do too, short of the folder being changed meanwhile.
    pub fn commit(self) -> Result<(), AssetError> {
        for (temporary, destination) in self.staged {
            temporary
                .persist(&destination)
                .map_err(|e| AssetError::Io {
                    file: destination.clone(),
                    action: "write",
                    error: e.error,
                })?;
        }
        Ok(())
    }

    /// Writes one temporary file beside `path` with `write`, flushed and
    /// synced, and keeps it for the commit.
    fn stage(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut BufWriter<std::fs::File>) -> Result<(), Staging>,
    ) -> Result<(), AssetError> {
        let io = |action: &'static str| {
            move |error: std::io::Error| AssetError::Io {
                file: path.to_owned(),
                action,
                error,
            }
        };
        let folder = match crate::paths::folder_of(path) {
            folder if folder.as_os_str().is_empty() => Path::new("."),
            folder => folder,
        };
        let name = path.file_name().ok_or_else(|| AssetError::Io {
            file: path.to_owned(),
            action: "create",
            error: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        })?;
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // As `File::create` would make it (0666 less the umask), not the
        // private 0600 of a temporary file: it becomes the output.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        // tempfile's error names its temporary path, which the user never
        // gave: report the operating system's own error for `path`.
        let file = builder
            .tempfile_in(folder)
            .map_err(|e| io("create")(without_temporary_path(e, folder)))?;
        let (file, temporary) = file.into_parts();
        let mut writer = BufWriter::new(file);
        write(&mut writer).map_err(|e| match e {
            Staging::Io(error) => io("write")(error),
            Staging::Other(error) => error,
        })?;
        let file = writer
            .into_inner()
            .map_err(|e| io("write")(e.into_error()))?;
        file.sync_all().map_err(io("write"))?;
        self.staged.push((temporary, path.to_owned()));
        Ok(())
    }
}

/// `error` without the temporary file's path that tempfile's message
/// names (and that the user never gave): the folder's own error when it
/// cannot be reached (missing, not a folder), else the error's kind.
fn without_temporary_path(error: std::io::Error, folder: &Path) -> std::io::Error {
    match std::fs::metadata(folder) {
        Err(folder_error) => folder_error,
        Ok(_) => std::io::Error::from(error.kind()),
    }
}

/// Why writing a temporary file failed.
enum Staging {
    /// The operating system refused a write.
    Io(std::io::Error),
    /// The data could not be encoded.
    Other(AssetError),
}

/// Whether two output paths name the same file, so that writing both would
/// leave only the one written last: equal once made absolute with their
/// folders' links followed (a folder that does not exist compares as
/// written, and fails when written).
pub fn same_destination(a: &Path, b: &Path) -> bool {
    let normal = |path: &Path| -> Option<PathBuf> {
        let absolute = std::path::absolute(path).ok()?;
        let name = absolute.file_name()?.to_owned();
        let folder = absolute.parent()?;
        let folder = folder.canonicalize().unwrap_or_else(|_| folder.to_owned());
        Some(folder.join(name))
    };
    match (normal(a), normal(b)) {
        (Some(a), Some(b)) => a == b,
        _ => a == b,
    }
}

/// Writes `rgba8` as a PNG file of `width` × `height` at `path`, replacing
/// any file there only once it is written in full.
pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<(), AssetError> {
    let mut outputs = Outputs::default();
    outputs.png(path, width, height, rgba8)?;
    outputs.commit()
}

/// Writes `text` to `path`, replacing any file there only once it is
/// written in full.
pub fn write_text(path: &Path, text: &str) -> Result<(), AssetError> {
    let mut outputs = Outputs::default();
    outputs.text(path, text)?;
    outputs.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_png_reads_back_pixel_for_pixel() {
        let dir = crate::tests::scratch_dir("png");
        let path = dir.join("out.png");
        let pixels: Vec<u8> = (0..3 * 2 * 4).map(|i| (i * 10) as u8).collect();
        write_png(&path, 3, 2, &pixels).unwrap();
        let read = image::open(&path).unwrap().into_rgba8();
        assert_eq!(read.dimensions(), (3, 2));
        assert_eq!(read.into_raw(), pixels);
    }

    #[test]
    fn text_is_written_and_a_bad_path_is_an_error_naming_it() {
        let dir = crate::tests::scratch_dir("text");
        let path = dir.join("stats.json");
        write_text(&path, "{}\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{}\n");
        let bad = dir.join("missing-folder").join("stats.json");
        let error = write_text(&bad, "x").unwrap_err().to_string();
        assert!(error.contains("missing-folder"), "{error}");
    }

    #[test]
    fn bad_sizes_and_paths_name_the_file() {
        let dir = crate::tests::scratch_dir("png-bad");
        let cases = [
            (dir.join("a.png"), 0, 1, vec![], "no pixels"),
            (
                dir.join("b.png"),
                2,
                2,
                vec![0; 15],
                "15 bytes given for 2×2",
            ),
            (
                dir.join("missing/c.png"),
                1,
                1,
                vec![0; 4],
                "cannot create: No such file or directory (os error 2)",
            ),
        ];
        for (path, w, h, pixels, needle) in cases {
            let message = write_png(&path, w, h, &pixels).unwrap_err().to_string();
            assert!(message.contains(&path.display().to_string()), "{message}");
            assert!(message.contains(needle), "{message}");
            // Only the path the caller gave, never the temporary one.
            assert!(!message.contains(".tmp"), "{message}");
        }
    }

    #[test]
    fn the_same_file_is_recognized_however_it_is_written() {
        let dir = crate::tests::scratch_dir("same");
        let a = dir.join("out.png");
        assert!(same_destination(&a, &dir.join("./out.png")));
        std::fs::create_dir(dir.join("sub")).unwrap();
        assert!(same_destination(&a, &dir.join("sub/../out.png")));
        assert!(!same_destination(&a, &dir.join("stats.json")));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&*dir, dir.join("link")).unwrap();
            assert!(same_destination(&a, &dir.join("link/out.png")));
        }
    }

    /// The names in `dir`, sorted.
    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn files_appear_together_on_commit_and_not_at_all_on_failure() {
        let dir = crate::tests::scratch_dir("outputs");
        let png = dir.join("out.png");
        let json = dir.join("stats.json");
        std::fs::write(&png, "the old image").unwrap();
        // Written but not committed: only temporary files, then none.
        let mut outputs = Outputs::default();
        outputs.png(&png, 1, 1, &[1, 2, 3, 4]).unwrap();
        outputs.text(&json, "{}\n").unwrap();
        let staged = listing(&dir);
        assert_eq!(staged.len(), 3, "{staged:?}");
        assert!(
            staged
                .iter()
                .any(|n| n.starts_with(".out.png.") && n.ends_with(".tmp"))
        );
        assert_eq!(std::fs::read(&png).unwrap(), b"the old image");
        drop(outputs);
        assert_eq!(listing(&dir), ["out.png"]);
        // A failing second file: the first is not committed either.
        let mut outputs = Outputs::default();
        outputs.png(&png, 1, 1, &[1, 2, 3, 4]).unwrap();
        assert!(outputs.text(&dir.join("no/stats.json"), "{}").is_err());
        drop(outputs);
        assert_eq!(listing(&dir), ["out.png"]);
        assert_eq!(std::fs::read(&png).unwrap(), b"the old image");
        // Committed: both, and no temporary file left.
        let mut outputs = Outputs::default();
        outputs.png(&png, 1, 1, &[1, 2, 3, 4]).unwrap();
        outputs.text(&json, "{}\n").unwrap();
        outputs.commit().unwrap();
        assert_eq!(listing(&dir), ["out.png", "stats.json"]);
        assert_eq!(
            image::open(&png).unwrap().into_rgba8().into_raw(),
            [1, 2, 3, 4]
        );
    }
}
