//! The soft-shadow budget (`pcss_taps`, docs/MODEL.md §8.6): what each
//! budget costs in accuracy on the showcase, measured against the
//! exhaustive budget (48 taps per side: one per texel of the widest
//! penumbra and of the widest blocker search), the value PCSS's sampling
//! converges to. README's soft-shadow budget table quotes these figures
//! (its times come from `umbra bench --pcss-taps N`).

use crate::common;

use umbra::raster::Framebuffer;
use umbra::scene::{Encoding, LightShadows};
use umbra::shade::{RenderOptions, ShadowOverrides, encode_rgb8, render};

/// The showcase at 640×360 with every PCSS filter held to `taps` per side,
/// in 8-bit sRGB.
fn showcase(taps: u32) -> Vec<u8> {
    let scene = common::scenes::showcase();
    let mut framebuffer = Framebuffer::new(640, 360).expect("a small framebuffer");
    let options = RenderOptions {
        shadows: ShadowOverrides {
            pcss_taps: Some(taps),
            ..ShadowOverrides::default()
        },
        background: scene.settings.background,
        ..RenderOptions::default()
    };
    render(&scene.world, &scene.camera, &mut framebuffer, &options);
    assert!(
        framebuffer.color_rows().iter().all(|c| c.is_finite()),
        "{taps} taps: a pixel is not finite"
    );
    encode_rgb8(&framebuffer, Encoding::Srgb)
}

/// Per pixel, the largest difference of its three channels, in levels.
fn pixel_errors(image: &[u8], reference: &[u8]) -> Vec<u8> {
    image
        .chunks_exact(3)
        .zip(reference.chunks_exact(3))
        .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0))
        .collect()
}

/// The error of one budget: the mean per-pixel error in levels and the
/// share of pixels more than one level off, in percent.
fn error(image: &[u8], reference: &[u8]) -> (f64, f64) {
    let errors = pixel_errors(image, reference);
    let n = errors.len() as f64;
    let mean = errors.iter().map(|&e| f64::from(e)).sum::<f64>() / n;
    let off = errors.iter().filter(|&&e| e > 1).count() as f64 / n * 100.0;
    (mean, off)
}

#[test]
fn each_soft_shadow_budget_is_as_close_to_the_exhaustive_one_as_the_docs_say() {
    let reference = showcase(LightShadows::MAX_PCSS_TAPS);
    // (budget, the mean and the share > 1 level that README quotes for
    // it, each a bound a little above the measured figure).
    let quoted = [(3, 0.042, 0.83), (5, 0.022, 0.26), (9, 0.0115, 0.040)];
    let mut last = (f64::INFINITY, f64::INFINITY);
    for (taps, mean_bound, off_bound) in quoted {
        let (mean, off) = error(&showcase(taps), &reference);
        println!("{taps} taps: mean {mean:.4} levels, {off:.3} % of pixels > 1 level");
        assert!(
            mean <= mean_bound && off <= off_bound,
            "{taps} taps: mean {mean:.4} levels, {off:.3} % > 1 level; \
             the docs say at most {mean_bound} and {off_bound} %"
        );
        // A larger budget is closer: the knob buys accuracy.
        assert!(
            mean < last.0 && off < last.1,
            "{taps} taps are no closer than fewer: {mean} / {off} %"
        );
        // And every budget below the exhaustive one is still an
        // approximation of it (the budget reaches the lookups at all).
        assert!(mean > 0.0, "{taps} taps match the exhaustive budget");
        last = (mean, off);
    }
}
