//! What a frame is rendered with: shading override, interpolation, view,
//! background and threads.

use glam::Vec3;
use umbra_raster::Interpolation;
use umbra_scene::Shading;

/// What the renderer shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum View {
    /// The lit image (SPEC §6, §7), on [`RenderOptions::background`].
    #[default]
    Color,
    /// Grey = stored depth, reversed-Z: near surfaces bright, far ones dark,
    /// nothing black.
    Depth,
    /// The world normal `n` as the colour `0.5 + 0.5 n` (interpolated and
    /// renormalized per pixel whatever the shading mode); nothing black.
    Normals,
    /// Per pixel, the number of fragments the rasterizer produced there,
    /// as grey `count / 255`, saturating at 255 fragments. Drawn with the
    /// depth test off and back-face culling on; encode it linearly to read
    /// the count as the byte.
    Overdraw,
    /// Grey = `n / total`: n the number of non-ambient lights that add
    /// light at the pixel (a non-zero diffuse or specular term), total the
    /// frame's number of non-ambient lights; black without any.
    LightCount,
    /// Visibility of the shadowed lights (SPEC §8): grey = the mean over
    /// the shadowed lights of how much of each reaches the pixel, white =
    /// lit by all (also without shadowed lights, and on entities that do
    /// not receive shadows), black = in the shadow of all; a surface
    /// facing away from a light is in its (own) shadow.
    ShadowMask,
}

impl View {
    /// All views, the lit image first.
    pub const ALL: [View; 6] = [
        View::Color,
        View::Depth,
        View::Normals,
        View::Overdraw,
        View::LightCount,
        View::ShadowMask,
    ];

    /// The name used on the command line and in the overlay.
    pub fn name(self) -> &'static str {
        match self {
            View::Color => "color",
            View::Depth => "depth",
            View::Normals => "normals",
            View::Overdraw => "overdraw",
            View::LightCount => "light-count",
            View::ShadowMask => "shadow-mask",
        }
    }
}

/// How one frame is rendered.
///
/// The debug views (every [`View`] but `Color`) do no lighting (the light
/// count only counts) and start from black rather than the background.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Shading for every entity; `None` uses each entity's [`Shading`]
    /// component, Phong where it has none.
    pub shading: Option<Shading>,
    /// How attributes are interpolated: perspective-correct, or SPEC §7's
    /// screen-space (affine) weights.
    pub interpolation: Interpolation,
    /// What to show.
    pub view: View,
    /// Linear RGB of pixels no surface covers, in the `Color` view.
    pub background: Vec3,
    /// Threads to rasterize on: `None` uses rayon's global pool,
    /// `Some(0)` one thread per core. The image is the same for any count.
    pub threads: Option<usize>,
}

impl Default for RenderOptions {
    /// Each entity's own shading, perspective-correct, the lit image on a
    /// dark blue-grey background (that of `RenderSettings::default()`),
    /// rayon's global pool.
    fn default() -> Self {
        Self {
            shading: None,
            interpolation: Interpolation::Perspective,
            view: View::Color,
            background: Vec3::new(0.02, 0.025, 0.035),
            threads: None,
        }
    }
}
