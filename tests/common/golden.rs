//! Golden-image comparison shared by the root tests.
//!
//! References live in `tests/golden/<name>.png` (8-bit sRGB RGB). A render
//! may differ from its reference by at most [`TOLERANCE`] levels per
//! channel. On a mismatch `<name>.actual.png` and `<name>.diff.png` are
//! written beside the reference (git ignores both). A missing reference is
//! written and the comparison FAILS, asking for the image to be looked at;
//! with `UMBRA_BLESS=1` new or changed references are written and accepted.

use std::path::PathBuf;

/// Largest per-channel difference accepted, in 8-bit levels.
pub const TOLERANCE: u8 = 1;

/// Where the reference images live.
fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Compares `rgb` with the reference `name`, writing the reference, the
/// actual image and a diff as described at the top. Returns the failure
/// message, if any.
pub fn check_golden(name: &str, rgb: &[u8], width: u32, height: u32) -> Option<String> {
    let dir = golden_dir();
    let reference_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    let bless = std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1");
    let save = |path: &PathBuf, pixels: &[u8]| {
        std::fs::create_dir_all(&dir).expect("tests/golden can be created");
        image::save_buffer(path, pixels, width, height, image::ColorType::Rgb8)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    };
    let reference = match image::open(&reference_path) {
        Ok(image) => image.to_rgb8(),
        Err(_) => {
            save(&reference_path, rgb);
            return (!bless).then(|| {
                format!(
                    "{name}: no reference existed; wrote {}. Look at it, then run with \
                     UMBRA_BLESS=1 to accept it",
                    reference_path.display()
                )
            });
        }
    };
    if reference.dimensions() != (width, height) {
        if bless {
            save(&reference_path, rgb);
            return None;
        }
        save(&actual_path, rgb);
        return Some(format!(
            "{name}: reference is {:?}, render is {width}x{height}; wrote {}",
            reference.dimensions(),
            actual_path.display()
        ));
    }
    let mut worst = 0u8;
    let mut bad_pixels = 0usize;
    let diff: Vec<u8> = rgb
        .chunks_exact(3)
        .zip(reference.as_raw().chunks_exact(3))
        .flat_map(|(a, b)| {
            let d = std::array::from_fn::<u8, 3, _>(|c| a[c].abs_diff(b[c]));
            let max = d.into_iter().max().unwrap_or(0);
            worst = worst.max(max);
            if max > TOLERANCE {
                bad_pixels += 1;
            }
            // Differences within tolerance dimly, beyond it brightly.
            d.map(|d| if d > TOLERANCE { 255 } else { d * 60 })
        })
        .collect();
    if bad_pixels == 0 {
        return None;
    }
    if bless {
        save(&reference_path, rgb);
        return None;
    }
    save(&actual_path, rgb);
    save(&diff_path, &diff);
    Some(format!(
        "{name}: {bad_pixels} pixels differ from {} by more than {TOLERANCE} level(s) \
         (worst {worst}); wrote {} and {}",
        reference_path.display(),
        actual_path.display(),
        diff_path.display()
    ))
}
