//! Writing images: 8-bit RGBA PNG files.

use std::io::{BufWriter, Write};
use std::path::Path;

use image::ImageEncoder;

use crate::error::AssetError;

/// Writes `rgba8` (row-major from the top-left, 4 bytes per pixel) as a PNG
/// file of `width` × `height`, replacing any file at `path`.
pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<(), AssetError> {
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
    let io = |action: &'static str| {
        move |error: std::io::Error| AssetError::Io {
            file: path.to_owned(),
            action,
            error,
        }
    };
    let file = std::fs::File::create(path).map_err(io("create"))?;
    let mut writer = BufWriter::new(file);
    image::codecs::png::PngEncoder::new(&mut writer)
        .write_image(rgba8, width, height, image::ExtendedColorType::Rgba8)
        .map_err(|e| match e {
            image::ImageError::IoError(error) => AssetError::Io {
                file: path.to_owned(),
                action: "write",
                error,
            },
            other => fail(other.to_string()),
        })?;
    writer.flush().map_err(io("write"))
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
            (dir.join("missing/c.png"), 1, 1, vec![0; 4], "cannot create"),
        ];
        for (path, w, h, pixels, needle) in cases {
            let message = write_png(&path, w, h, &pixels).unwrap_err().to_string();
            assert!(message.contains(&path.display().to_string()), "{message}");
            assert!(message.contains(needle), "{message}");
        }
    }
}
