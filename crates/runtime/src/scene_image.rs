//! Rendering the scene: the renderer, its framebuffer, and the last
//! rendered image as `0RGB` words (without the overlay), with what the
//! frame cost.

use std::time::Instant;

use hecs::World;
use umbra_raster::Framebuffer;
use umbra_scene::Camera;
use umbra_shade::{FramePlan, FrameStats, Renderer, encode_xrgb8888_into};

use crate::error::RuntimeError;
use crate::render_cache::RenderKey;

/// The renderer and the last image it rendered.
#[derive(Default)]
pub(crate) struct SceneImage {
    renderer: Renderer,
    /// Kept between frames of one size, remade for a new one.
    framebuffer: Option<Framebuffer>,
    /// The last rendered image, row-major `0x00RRGGBB`, until the
    /// presented image takes its buffer.
    pixels: Vec<u32>,
    stats: FrameStats,
    encode_ms: f64,
    /// Frames rendered so far.
    rendered: u64,
}

impl SceneImage {
    /// Renders `world` seen by `camera` with `key` and encodes the image.
    /// A size the framebuffer cannot hold is an error, and leaves the last
    /// image as it was.
    pub(crate) fn render(
        &mut self,
        world: &World,
        camera: &Camera,
        key: &RenderKey,
    ) -> Result<(), RuntimeError> {
        let (width, height) = key.size;
        let framebuffer = match &mut self.framebuffer {
            Some(framebuffer) if (framebuffer.width(), framebuffer.height()) == key.size => {
                framebuffer
            }
            slot => slot.insert(Framebuffer::new(width, height).map_err(|source| {
                RuntimeError::Framebuffer {
                    width,
                    height,
                    source,
                }
            })?),
        };
        self.renderer
            .render_into(world, camera, framebuffer, &key.options, &mut self.stats);
        let encode_start = Instant::now();
        encode_xrgb8888_into(framebuffer, key.encoding, &mut self.pixels);
        self.encode_ms = encode_start.elapsed().as_secs_f64() * 1e3;
        self.rendered += 1;
        Ok(())
    }

    /// The buffer of the last rendered image (row-major `0x00RRGGBB`),
    /// to take it over: the next render writes every word of whatever
    /// buffer is left in its place.
    pub(crate) fn pixels_mut(&mut self) -> &mut Vec<u32> {
        &mut self.pixels
    }

    /// The statistics of the last rendered frame.
    pub(crate) fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// The plan the last frame was rendered with.
    pub(crate) fn plan(&self) -> &FramePlan {
        self.renderer.plan()
    }

    /// Milliseconds the last rendered frame took to encode.
    pub(crate) fn encode_ms(&self) -> f64 {
        self.encode_ms
    }

    /// Frames rendered so far.
    pub(crate) fn rendered(&self) -> u64 {
        self.rendered
    }
}
