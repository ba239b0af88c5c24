//! Whether a frame would draw the image already rendered: the one answer
//! to "is this frame current?", asked by the session before it renders and
//! by the window before it sleeps.
//!
//! A frame is current when it would be rendered from an equal
//! [`FrameInputs`] capture (what the renderer reads of the world, and the
//! camera) with the same size, options and encoding as the last rendered
//! frame. Rendering is deterministic, so an equal capture means an equal
//! image.

use hecs::World;
use umbra_scene::{Camera, Encoding};
use umbra_shade::{FrameInputs, RenderOptions};

/// What a frame is rendered with besides the world and the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RenderKey {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// The renderer's options.
    pub options: RenderOptions,
    /// The encoding of the presented words.
    pub encoding: Encoding,
    /// Whether the error view is shown (the renderer draws the lit frame
    /// either way).
    pub error_view: bool,
    /// Whether the error against the reference is wanted (the frame is
    /// then kept for it).
    pub accuracy: bool,
}

/// What the last rendered frame was rendered from, and what the frame
/// last asked about would be rendered from.
#[derive(Debug, Default)]
pub(crate) struct RenderCache {
    asked: FrameInputs,
    asked_with: Option<RenderKey>,
    rendered: FrameInputs,
    /// `None` before the first rendered frame.
    rendered_with: Option<RenderKey>,
}

impl RenderCache {
    /// Whether a frame of `world` seen by `camera` with `key` would draw
    /// exactly the image last rendered. Remembers the frame, for
    /// [`RenderCache::mark_rendered`].
    pub(crate) fn is_current(&mut self, world: &World, camera: &Camera, key: RenderKey) -> bool {
        self.asked.capture(world, camera);
        self.asked_with = Some(key);
        // An exhaustive run renders every frame: it is there to time or
        // check the renderer, which a skipped frame would not.
        !key.options.exhaustive && self.rendered_with == Some(key) && self.asked == self.rendered
    }

    /// The frame last asked about was rendered: it is what later frames
    /// are compared with.
    pub(crate) fn mark_rendered(&mut self) {
        // Swapping keeps both captures' memory for the next frames.
        std::mem::swap(&mut self.asked, &mut self.rendered);
        self.rendered_with = self.asked_with;
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use umbra_scene::{Material, Mesh, Transform, shapes};

    use super::*;
    use crate::test_camera::camera_at;

    fn key(width: u32) -> RenderKey {
        RenderKey {
            size: (width, 8),
            options: RenderOptions::default(),
            encoding: Encoding::Srgb,
            error_view: false,
            accuracy: false,
        }
    }

    #[test]
    fn a_frame_is_current_until_its_world_camera_or_key_changes() {
        let mut world = World::new();
        let cube = world.spawn((
            Transform::default(),
            Mesh::new(shapes::cube(1.0).unwrap()),
            Material::matte(Vec3::ONE),
        ));
        let camera = camera_at(Vec3::new(0.0, 1.0, 4.0));
        let mut cache = RenderCache::default();
        assert!(
            !cache.is_current(&world, &camera, key(8)),
            "nothing rendered"
        );
        cache.mark_rendered();
        assert!(cache.is_current(&world, &camera, key(8)));
        assert!(!cache.is_current(&world, &camera, key(9)), "a new size");
        let moved = camera_at(Vec3::new(0.0, 1.0, 5.0));
        assert!(!cache.is_current(&world, &moved, key(8)), "a new camera");
        world
            .insert_one(cube, Transform::from_translation(Vec3::X))
            .unwrap();
        assert!(!cache.is_current(&world, &camera, key(8)), "a moved object");
        cache.mark_rendered();
        assert!(cache.is_current(&world, &camera, key(8)));
        let exhaustive = RenderKey {
            options: RenderOptions {
                exhaustive: true,
                ..RenderOptions::default()
            },
            ..key(8)
        };
        cache.is_current(&world, &camera, exhaustive);
        cache.mark_rendered();
        assert!(!cache.is_current(&world, &camera, exhaustive), "never");
    }
}
