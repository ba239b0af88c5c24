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
        if image.len() != reference.len() || image.is_empty() || image.len() % 4 != 0 {
            return None;
        }
        let mut counts = [0usize; 256];
        for (a, b) in image.chunks_exact(4).zip(reference.chunks_exact(4)) {
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
            counts[d as usize] += 1;
        }
        let pixels = image.len() / 4;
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

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
