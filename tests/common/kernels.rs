//! The SIMD kernel against the scalar reference on one scene.

use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{Camera, Encoding};
use umbra::shade::{Kernel, RenderOptions, encode_rgb8, render};

/// Renders `world` through `camera` with `options` (whatever their
/// kernel), once with the SIMD kernel and once with the scalar reference,
/// at `width`×`height`, and checks that every linear
/// pixel of both is finite and that the 8-bit sRGB images differ by at
/// most one level per channel. Returns the failure, if any, else the
/// number of 8-bit channels that differ at all (for the log).
///
/// With `phong` (the scene is Phong shaded, where the kernels run), fails
/// too if the two linear images are bit-identical: the kernels compute
/// powers differently, so that would mean the SIMD kernel never ran and
/// the comparison proved nothing.
pub fn compare_kernels(
    name: &str,
    world: &World,
    camera: &Camera,
    options: &RenderOptions,
    phong: bool,
    (width, height): (u32, u32),
) -> Result<usize, String> {
    let frame = |kernel| {
        let mut framebuffer = Framebuffer::new(width, height).expect("a small framebuffer");
        let options = RenderOptions { kernel, ..*options };
        render(world, camera, &mut framebuffer, &options);
        framebuffer
    };
    let (simd, scalar) = (frame(Kernel::Simd), frame(Kernel::Scalar));
    for (kernel, framebuffer) in [("simd", &simd), ("scalar", &scalar)] {
        if let Some(pixel) = framebuffer.color_rows().iter().find(|c| !c.is_finite()) {
            return Err(format!("{name}: the {kernel} kernel wrote {pixel}"));
        }
    }
    let (linear_simd, linear_scalar) = (simd.color_rows(), scalar.color_rows());
    if phong && linear_simd == linear_scalar {
        return Err(format!(
            "{name}: the kernels agree bit for bit: did the SIMD kernel run?"
        ));
    }
    let (a, b) = (
        encode_rgb8(&simd, Encoding::Srgb),
        encode_rgb8(&scalar, Encoding::Srgb),
    );
    let worst = a
        .iter()
        .zip(&b)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap_or(0);
    if worst > 1 {
        return Err(format!(
            "{name}: the SIMD and scalar kernels differ by {worst} levels"
        ));
    }
    Ok(a.iter().zip(&b).filter(|(a, b)| a != b).count())
}
