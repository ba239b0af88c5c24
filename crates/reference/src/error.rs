//! How far one 8-bit image lies from another: per pixel the largest
//! difference of its three colour channels, in 8-bit levels, summarized
//! over the image.

/// The error of an image against a reference of the same size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageError {
    /// Pixels compared.
    pub pixels: usize,
    /// Mean over the pixels of the largest channel difference.
    pub mean: f64,
    /// The 99th percentile of it (the smallest value that at least 99 %
    /// of the pixels do not exceed).
    pub p99: u8,
    /// The largest.
    pub max: u8,
    /// Percentage of pixels more than one level off.
    pub over_one_percent: f64,
}

impl ImageError {
    /// The error of `image` against `reference`, both RGBA8 of the same
    /// length (a whole number of pixels); `None` when they differ in
    /// length or hold no pixel.
    pub fn between(image: &[u8], reference: &[u8]) -> Option<Self> {
        if image.len() != reference.len() || image.len() % 4 != 0 {
            return None;
        }
        Self::from_differences(
            image
                .chunks_exact(4)
                .zip(reference.chunks_exact(4))
                .map(|(a, b)| pixel_difference([a[0], a[1], a[2]], [b[0], b[1], b[2]])),
        )
    }

    /// The summary of per-pixel differences (each a
    /// [`pixel_difference`]); `None` when there are none.
    pub fn from_differences(differences: impl IntoIterator<Item = u8>) -> Option<Self> {
        let mut counts = [0usize; 256];
        for d in differences {
            counts[d as usize] += 1;
        }
        let pixels: usize = counts.iter().sum();
        if pixels == 0 {
            return None;
        }
        let sum: usize = counts.iter().enumerate().map(|(d, n)| d * n).sum();
        let over_one: usize = counts[2..].iter().sum();
        let max = counts.iter().rposition(|&n| n > 0).unwrap_or(0) as u8;
        let mut seen = 0;
        let mut p99 = 0u8;
        for (d, &n) in counts.iter().enumerate() {
            seen += n;
            if seen * 100 >= pixels * 99 {
                p99 = d as u8;
                break;
            }
        }
        Some(Self {
            pixels,
            mean: sum as f64 / pixels as f64,
            p99,
            max,
            over_one_percent: 100.0 * over_one as f64 / pixels as f64,
        })
    }
}

/// One pixel's error: the largest difference of its three channels, in
/// 8-bit levels.
pub fn pixel_difference(image: [u8; 3], reference: [u8; 3]) -> u8 {
    (0..3)
        .map(|c| image[c].abs_diff(reference[c]))
        .max()
        .unwrap_or(0)
}

/// The colour stops of [`false_colour`]: a difference in levels and its
/// colour, interpolated on a log₂ scale between stops and saturating at
/// the last.
pub const FALSE_COLOUR_STOPS: [(u8, [u8; 3]); 6] = [
    (1, [40, 40, 150]),
    (2, [30, 110, 230]),
    (4, [40, 200, 200]),
    (8, [230, 220, 40]),
    (16, [250, 120, 20]),
    (32, [255, 20, 20]),
];

/// The colour of a difference of `levels` (above 0) on the
/// [`FALSE_COLOUR_STOPS`] scale.
pub fn false_colour_of(levels: u8) -> [u8; 3] {
    let x = f64::from(levels.max(1)).log2();
    for pair in FALSE_COLOUR_STOPS.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (xa, xb) = (f64::from(a.0).log2(), f64::from(b.0).log2());
        if x <= xb {
            let f = ((x - xa) / (xb - xa)).clamp(0.0, 1.0);
            return std::array::from_fn(|c| {
                let (ca, cb) = (f64::from(a.1[c]), f64::from(b.1[c]));
                (ca + (cb - ca) * f).round() as u8
            });
        }
    }
    FALSE_COLOUR_STOPS[FALSE_COLOUR_STOPS.len() - 1].1
}

/// The error of `image` against `reference` (RGBA8 of one size, as
/// [`ImageError::between`] takes them) as an RGBA8 image: a pixel within
/// one level of the reference shows the reference's grey, dimmed to a
/// third so that the errors stand out; one further off shows its largest
/// channel difference by [`false_colour_of`]. `None` when the sizes
/// differ.
pub fn false_colour(image: &[u8], reference: &[u8]) -> Option<Vec<u8>> {
    if image.len() != reference.len() || image.len() % 4 != 0 {
        return None;
    }
    let mut out = Vec::with_capacity(image.len());
    for (a, b) in image.chunks_exact(4).zip(reference.chunks_exact(4)) {
        let [r, g, bl] = false_colour_pixel([a[0], a[1], a[2]], [b[0], b[1], b[2]]);
        out.extend_from_slice(&[r, g, bl, 255]);
    }
    Some(out)
}

/// One pixel of [`false_colour`]: `image`'s error against `reference`.
pub fn false_colour_pixel(image: [u8; 3], reference: [u8; 3]) -> [u8; 3] {
    let d = pixel_difference(image, reference);
    if d <= 1 {
        // Rec. 709 luma of the reference, a third as bright.
        let luma = (0.2126 * f64::from(reference[0])
            + 0.7152 * f64::from(reference[1])
            + 0.0722 * f64::from(reference[2]))
            / 3.0;
        let grey = luma.round() as u8;
        [grey, grey, grey]
    } else {
        false_colour_of(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scale hits its stops, rises between them and saturates; a
    /// pixel within a level shows the dimmed reference.
    #[test]
    fn false_colours_follow_the_scale() {
        for (levels, colour) in FALSE_COLOUR_STOPS {
            assert_eq!(false_colour_of(levels), colour);
        }
        assert_eq!(false_colour_of(255), FALSE_COLOUR_STOPS[5].1);
        // Halfway (on log₂) from 2 to 4: blue to cyan.
        let mid = false_colour_of(3);
        assert!(mid[1] > 110 && mid[1] < 200, "{mid:?}");
        let reference = [90, 90, 90, 255, 0, 0, 0, 255];
        let image = [91, 90, 89, 255, 0, 40, 0, 255];
        let out = false_colour(&image, &reference).unwrap();
        assert_eq!(&out[..4], &[30, 30, 30, 255]);
        // 40 levels off in green: past the last stop.
        assert_eq!(&out[4..], &[255, 20, 20, 255]);
        assert!(false_colour(&image, &reference[4..]).is_none());
    }

    /// Of 100 pixels, one 10 levels off in green and two 2 levels off in
    /// red; alpha is not compared.
    #[test]
    fn the_error_summarizes_the_channel_differences() {
        let reference = vec![100u8; 400];
        let mut image = reference.clone();
        image[1] = 110;
        image[4] = 98;
        image[8] = 102;
        image[15] = 0;
        let e = ImageError::between(&image, &reference).unwrap();
        assert_eq!(e.pixels, 100);
        assert!((e.mean - 0.14).abs() < 1e-12);
        assert_eq!((e.p99, e.max), (2, 10));
        assert!((e.over_one_percent - 3.0).abs() < 1e-12);
        assert!(ImageError::between(&image, &reference[4..]).is_none());
        assert!(ImageError::between(&[], &[]).is_none());
        assert_eq!(
            ImageError::from_differences([0, 3, 3, 255]).unwrap().max,
            255
        );
    }
}
