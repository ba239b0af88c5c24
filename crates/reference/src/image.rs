//! The reference image: linear RGB in `f64` per pixel, and its 8-bit
//! encoding by docs/MODEL.md §10, evaluated exactly.

use umbra_scene::Encoding;

/// A reference image, row after row from the top left.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) linear: Vec<[f64; 3]>,
    pub(crate) shadow_mask: Vec<Option<f64>>,
}

impl ReferenceImage {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The linear colour of pixel (`x`, `y`), `None` outside the image.
    pub fn linear(&self, x: u32, y: u32) -> Option<[f64; 3]> {
        (x < self.width && y < self.height).then(|| self.linear[(y * self.width + x) as usize])
    }

    /// Per pixel, row after row, the visibility of the scene's shadowed
    /// lights as Umbra's shadow-mask view defines it: their mean, a light
    /// counting 0 where the surface's own (geometric) normal faces away
    /// from it and else 1 outside a spot's cone; 1 without shadowed lights or
    /// on a surface that receives no shadows; `None` where the pixel sees
    /// no surface.
    pub fn shadow_mask(&self) -> &[Option<f64>] {
        &self.shadow_mask
    }

    /// The image as 8-bit RGBA (alpha 255), each channel by `encoding`.
    pub fn encode_rgba8(&self, encoding: Encoding) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.linear.len() * 4);
        for rgb in &self.linear {
            out.extend(rgb.map(|c| encode(c, encoding)));
            out.push(255);
        }
        out
    }
}

/// One channel's byte (docs/MODEL.md §10): limited to [0, 1] (NaN → 0),
/// then the sRGB curve or none, `round(255 · s)`.
pub fn encode(c: f64, encoding: Encoding) -> u8 {
    let c = if c > 0.0 { c.min(1.0) } else { 0.0 };
    let s = match encoding {
        Encoding::Srgb if c <= 0.003_130_8 => 12.92 * c,
        Encoding::Srgb => 1.055 * c.powf(1.0 / 2.4) - 0.055,
        Encoding::Linear => c,
    };
    (255.0 * s).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curve's fixed points and its linear toe, NaN and overbright.
    #[test]
    fn channels_encode_as_the_model_says() {
        assert_eq!(encode(0.0, Encoding::Srgb), 0);
        assert_eq!(encode(1.0, Encoding::Srgb), 255);
        assert_eq!(encode(7.5, Encoding::Srgb), 255);
        assert_eq!(encode(f64::NAN, Encoding::Srgb), 0);
        assert_eq!(encode(-1.0, Encoding::Linear), 0);
        // 0.5 linear is 0.7354 encoded: byte 188.
        assert_eq!(encode(0.5, Encoding::Srgb), 188);
        assert_eq!(encode(0.5, Encoding::Linear), 128);
        // The toe: 12.92 · 0.003 · 255 = 9.88.
        assert_eq!(encode(0.003, Encoding::Srgb), 10);
    }
}
