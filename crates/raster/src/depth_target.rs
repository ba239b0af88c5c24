//! A depth-only render target: one `f32` per pixel, row-major, in storage
//! the caller owns — no colour plane, so a shadow map is rendered straight
//! into its own texels.

use crate::framebuffer::{FramebufferError, MAX_FRAMEBUFFER_SIZE};

/// `width × height` depths, row-major, over borrowed storage.
///
/// Same depth convention as [`Framebuffer`](crate::Framebuffer): the
/// stored value is `z_clip / w_clip`.
/// [`Rasterizer::draw_depth`](crate::Rasterizer::draw_depth) depth-tests
/// and writes it and nothing else.
#[derive(Debug)]
pub struct DepthTarget<'a> {
    width: u32,
    height: u32,
    depth: &'a mut [f32],
}

impl<'a> DepthTarget<'a> {
    /// A target of `width × height` pixels over `depth` (row-major, its
    /// length exactly `width · height`); the contents are kept.
    pub fn new(width: u32, height: u32, depth: &'a mut [f32]) -> Result<Self, FramebufferError> {
        if width == 0 || height == 0 {
            return Err(FramebufferError::ZeroSize { width, height });
        }
        if width > MAX_FRAMEBUFFER_SIZE || height > MAX_FRAMEBUFFER_SIZE {
            return Err(FramebufferError::TooLarge { width, height });
        }
        let expected = width as usize * height as usize;
        if depth.len() != expected {
            return Err(FramebufferError::StorageLength {
                expected,
                actual: depth.len(),
            });
        }
        Ok(Self {
            width,
            height,
            depth,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Sets every depth to `value` (0 is the reversed-Z far plane): a
    /// plain fill of the storage.
    pub fn clear(&mut self, value: f32) {
        self.depth.fill(value);
    }

    /// The depths, row-major.
    pub fn depth(&self) -> &[f32] {
        self.depth
    }

    /// The depths, row-major, to change in place.
    pub fn depth_mut(&mut self) -> &mut [f32] {
        self.depth
    }
}
