//! How far an image's shadow edges lie from the reference's: where each
//! shadow mask crosses one half, and the mean distance from each edge
//! pixel of one to the nearest of the other.

/// The edge pixels of a mask: covered pixels with a covered 4-neighbour
/// on the other side of one half (`lit` says which side a pixel is on).
fn edge_pixels(w: usize, h: usize, covered: &[bool], lit: impl Fn(usize) -> bool) -> Vec<bool> {
    let mut edges = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if !covered[i] {
                continue;
            }
            for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                if nx < w && ny < h {
                    let j = ny * w + nx;
                    if covered[j] && lit(i) != lit(j) {
                        edges[i] = true;
                        edges[j] = true;
                    }
                }
            }
        }
    }
    edges
}

/// Per pixel the distance in pixels to the nearest `edges` pixel, by the
/// two-pass chamfer transform with steps 1 and √2 (within 8 % of the
/// Euclidean distance); +∞ without any edge pixel.
fn distance_to(w: usize, h: usize, edges: &[bool]) -> Vec<f64> {
    let mut d: Vec<f64> = edges
        .iter()
        .map(|&e| if e { 0.0 } else { f64::INFINITY })
        .collect();
    let diagonal = std::f64::consts::SQRT_2;
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let mut best = d[i];
            if x > 0 {
                best = best.min(d[i - 1] + 1.0);
            }
            if y > 0 {
                best = best.min(d[i - w] + 1.0);
                if x > 0 {
                    best = best.min(d[i - w - 1] + diagonal);
                }
                if x + 1 < w {
                    best = best.min(d[i - w + 1] + diagonal);
                }
            }
            d[i] = best;
        }
    }
    for y in (0..h).rev() {
        for x in (0..w).rev() {
            let i = y * w + x;
            let mut best = d[i];
            if x + 1 < w {
                best = best.min(d[i + 1] + 1.0);
            }
            if y + 1 < h {
                best = best.min(d[i + w] + 1.0);
                if x + 1 < w {
                    best = best.min(d[i + w + 1] + diagonal);
                }
                if x > 0 {
                    best = best.min(d[i + w - 1] + diagonal);
                }
            }
            d[i] = best;
        }
    }
    d
}

/// The shadow edge error of `mask` (Umbra's shadow-mask view: per pixel
/// the visibility of the shadowed lights, 0 to 1) against `reference`'s
/// (the same, `None` where the reference's pixel sees no surface), both
/// `width × height`: the mean, over the edge pixels of both, of the
/// distance in pixels to the nearest edge pixel of the other, an edge
/// pixel being one whose mask lies on the other side of one half from a
/// neighbour's (only pixels where the reference sees a surface count, so
/// that silhouettes against the background are no shadow edges). A
/// distance is at most the image's diagonal (an edge that the other
/// image lacks altogether). `None` when neither has a shadow edge, or
/// the sizes differ.
pub fn shadow_edge_error(
    mask: &[f64],
    reference: &[Option<f64>],
    width: u32,
    height: u32,
) -> Option<f64> {
    let (w, h) = (width as usize, height as usize);
    if mask.len() != w * h || reference.len() != w * h {
        return None;
    }
    let covered: Vec<bool> = reference.iter().map(Option::is_some).collect();
    let ours = edge_pixels(w, h, &covered, |i| mask[i] >= 0.5);
    let theirs = edge_pixels(w, h, &covered, |i| reference[i].is_some_and(|v| v >= 0.5));
    let count = |e: &[bool]| e.iter().filter(|&&b| b).count();
    let (n_ours, n_theirs) = (count(&ours), count(&theirs));
    if n_ours + n_theirs == 0 {
        return None;
    }
    let cap = ((w * w + h * h) as f64).sqrt();
    let to_theirs = distance_to(w, h, &theirs);
    let to_ours = distance_to(w, h, &ours);
    let sum = |edges: &[bool], distance: &[f64]| -> f64 {
        edges
            .iter()
            .zip(distance)
            .filter(|(e, _)| **e)
            .map(|(_, d)| d.min(cap))
            .sum()
    };
    let total = sum(&ours, &to_theirs) + sum(&theirs, &to_ours);
    Some(total / (n_ours + n_theirs) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mask lit right of column `edge`, over a fully covered image.
    fn step(w: usize, h: usize, edge: usize) -> Vec<f64> {
        (0..w * h)
            .map(|i| if i % w >= edge { 1.0 } else { 0.0 })
            .collect()
    }

    #[test]
    fn a_shifted_edge_is_off_by_the_shift() {
        let (w, h) = (40, 20);
        let reference: Vec<Option<f64>> = step(w, h, 20).into_iter().map(Some).collect();
        let size = (w as u32, h as u32);
        assert_eq!(
            shadow_edge_error(&step(w, h, 20), &reference, size.0, size.1),
            Some(0.0)
        );
        // Edge pixels 19|20 against 22|23: each of the four columns is 2
        // or 3 pixels from the nearest of the other two, 2.5 on average...
        // precisely: 19→22 is 3, 20→22 is 2, 22→20 is 2, 23→20 is 3.
        let e = shadow_edge_error(&step(w, h, 23), &reference, size.0, size.1).unwrap();
        assert!((e - 2.5).abs() < 1e-12, "{e}");
        // No shadow edge in either: nothing to measure.
        let lit = vec![1.0; w * h];
        let lit_reference = vec![Some(1.0); w * h];
        assert_eq!(
            shadow_edge_error(&lit, &lit_reference, size.0, size.1),
            None
        );
        // Pixels the reference does not cover make no edges.
        let uncovered: Vec<Option<f64>> = reference
            .iter()
            .enumerate()
            .map(|(i, v)| if i % w < 21 { None } else { *v })
            .collect();
        assert_eq!(
            shadow_edge_error(&step(w, h, 20), &uncovered, size.0, size.1),
            None
        );
        assert!(shadow_edge_error(&lit, &reference[1..], size.0, size.1).is_none());
    }
}
