//! Image settings a scene carries: size, background and output encoding.

use glam::Vec3;

use crate::error::{FieldError, non_negative3};

/// How linear colour is written to 8-bit output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Encoding {
    /// The sRGB transfer curve (IEC 61966-2-1): what displays expect.
    #[default]
    Srgb,
    /// `round(clamp(C, 0, 1) · 255)`: the linear value itself.
    Linear,
}

impl Encoding {
    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Srgb => "srgb",
            Encoding::Linear => "linear",
        }
    }
}

/// The image a scene asks to be rendered into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB of pixels no surface covers.
    pub background: Vec3,
    /// Output encoding.
    pub encoding: Encoding,
}

impl Default for RenderSettings {
    /// 640×480, a dark blue-grey background, sRGB.
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            background: Vec3::new(0.02, 0.025, 0.035),
            encoding: Encoding::Srgb,
        }
    }
}

impl RenderSettings {
    /// Validated settings: sides from 1 to 8192 pixels, a finite,
    /// non-negative background.
    pub fn new(
        width: u32,
        height: u32,
        background: Vec3,
        encoding: Encoding,
    ) -> Result<Self, FieldError> {
        for (field, side) in [("width", width), ("height", height)] {
            if !(1..=8192).contains(&side) {
                return Err(FieldError::new(field, side, "must lie in [1, 8192] pixels"));
            }
        }
        Ok(Self {
            width,
            height,
            background: non_negative3("background", background)?,
            encoding,
        })
    }

    /// Width over height.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }
}
