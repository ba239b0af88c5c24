//! What a frame is rendered with: shading override, interpolation, view,
//! background and threads.

use glam::Vec3;
use umbra_raster::Interpolation;
use umbra_scene::{LightShadows, Shading};

/// What the renderer shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum View {
    /// The lit image (docs/MODEL.md §6, §7), on [`RenderOptions::background`].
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
    /// Visibility of the shadowed lights (docs/MODEL.md §8): grey = the mean over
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

/// How the Phong fragment shader runs (flat and Gouraud shading light
/// vertices, not fragments, so they have one kernel).
///
/// Both compute docs/MODEL.md §6 with the same operations in the same
/// order; they differ only in `x^e` (the specular power and the spot
/// exponent): the scalar kernel calls the C library's `powf`, the SIMD
/// kernel a polynomial on lanes accurate to a few ulp. Images agree to
/// within one 8-bit level (a test renders every golden scene both ways).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// Eight fragments at a time on SIMD lanes, compiled for AVX2 + FMA
    /// and for the portable baseline, chosen at run time by what the CPU
    /// has.
    #[default]
    Simd,
    /// One fragment at a time: the reference the SIMD kernel is tested
    /// against.
    Scalar,
}

/// Whether a frame draws the depth of every triangle first (a depth
/// pre-pass), so that its full draws shade each pixel once instead of
/// every fragment that was nearest when it was drawn. The image is the
/// same bit for bit either way (a test); only the time differs: the
/// pre-pass costs a second vertex stage, setup and depth-only
/// rasterization, and saves the shading of every fragment a nearer one
/// later covers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum DepthPrepass {
    /// Where the last frame of this renderer drew at least
    /// [`DepthPrepass::AUTO_OVERDRAW`] fragments per pixel it drew and the
    /// frame's Phong draws look up filtered shadows (PCF or PCSS): the
    /// shading a pre-pass saves must cost more than the pre-pass, and
    /// hard-shadowed or unshadowed shading does not (measured).
    #[default]
    Auto,
    /// Every frame (that has a depth test).
    On,
    /// Never.
    Off,
}

impl DepthPrepass {
    /// The overdraw (fragments shaded per pixel drawn, without a
    /// pre-pass) from which [`DepthPrepass::Auto`] draws one: below it the
    /// second geometry pass costs about what it saves.
    pub const AUTO_OVERDRAW: f64 = 1.1;

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            DepthPrepass::Auto => "auto",
            DepthPrepass::On => "on",
            DepthPrepass::Off => "off",
        }
    }
}

/// How one frame is rendered.
///
/// The debug views (every [`View`] but `Color`) do no lighting (the light
/// count only counts) and start from black rather than the background.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// How fragment shaders run: on SIMD lanes (the default) or one
    /// fragment at a time (the scalar reference).
    pub kernel: Kernel,
    /// Shading for every entity; `None` uses each entity's [`Shading`]
    /// component, Phong where it has none.
    pub shading: Option<Shading>,
    /// How attributes are interpolated: perspective-correct, or docs/MODEL.md §7's
    /// screen-space (affine) weights.
    pub interpolation: Interpolation,
    /// What to show.
    pub view: View,
    /// Linear RGB of pixels no surface covers, in the `Color` view.
    pub background: Vec3,
    /// Threads to rasterize on: `None` uses rayon's global pool,
    /// `Some(0)` one thread per core. The image is the same for any count.
    pub threads: Option<usize>,
    /// Overrides of every light's shadow settings (off, a forced filter, a
    /// map size); the default keeps the scene's.
    pub shadows: ShadowOverrides,
    /// Disables every skip of the frame planner: every entity is drawn
    /// (no frustum culling), every light evaluated at every pixel, every
    /// term of docs/MODEL.md §6 computed. The image differs from the planned one by
    /// at most one 8-bit level per channel; this is the reference the
    /// planner is tested against. Back faces are still culled (except on
    /// double-sided entities): that is what the image shows, not a skip.
    pub exhaustive: bool,
    /// Whether the frame draws a depth pre-pass first.
    pub depth_prepass: DepthPrepass,
    /// The planner's error budget: the most 8-bit levels (before
    /// rounding) the light it leaves out of a pixel may move its output;
    /// [`RenderOptions::DEFAULT_SKIP_LEVELS`] by default, so that the
    /// rounded output moves by at most one level. 0 skips no light (but
    /// still culls, unlike [`RenderOptions::exhaustive`]); NaN or a
    /// negative budget counts as 0.
    pub skip_levels: f32,
}

impl Default for RenderOptions {
    /// Each entity's own shading, perspective-correct, the lit image on a
    /// dark blue-grey background (that of `RenderSettings::default()`),
    /// rayon's global pool, the scene's own shadows, the planner on.
    fn default() -> Self {
        Self {
            kernel: Kernel::Simd,
            shading: None,
            interpolation: Interpolation::Perspective,
            view: View::Color,
            background: Vec3::new(0.02, 0.025, 0.035),
            threads: None,
            shadows: ShadowOverrides::default(),
            exhaustive: false,
            depth_prepass: DepthPrepass::Auto,
            skip_levels: Self::DEFAULT_SKIP_LEVELS,
        }
    }
}

impl RenderOptions {
    /// The planner's default error budget: half a level before rounding,
    /// at most one level after (`SKIP_BUDGET`'s derivation).
    pub const DEFAULT_SKIP_LEVELS: f32 = 0.5;
}

/// Which shadows a frame draws, whatever the scene asks for: the live
/// runtime's quality keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ShadowQuality {
    /// Each light's own [`LightShadows`].
    #[default]
    Scene,
    /// No shadows at all: no shadow pass, no lookup; the image is that of
    /// the scene with every light's `shadows.enabled = false`.
    Off,
    /// One tap per lookup (docs/MODEL.md §8's two-pass test, no filtering), on
    /// every light whose shadows are enabled.
    Hard,
    /// PCF with each light's `pcf_kernel`, or 3×3 where it is 1.
    Pcf,
    /// PCSS umbra and penumbra (docs/MODEL.md §8) with each light's radius, or
    /// [`ShadowOverrides::DEFAULT_RADIUS`] (directional:
    /// [`ShadowOverrides::DEFAULT_DIRECTIONAL_RADIUS`]) where it is 0.
    Soft,
}

impl ShadowQuality {
    /// All qualities, the scene's own first.
    pub const ALL: [ShadowQuality; 5] = [
        ShadowQuality::Scene,
        ShadowQuality::Off,
        ShadowQuality::Hard,
        ShadowQuality::Pcf,
        ShadowQuality::Soft,
    ];

    /// The name used in the overlay and logs.
    pub fn name(self) -> &'static str {
        match self {
            ShadowQuality::Scene => "scene",
            ShadowQuality::Off => "off",
            ShadowQuality::Hard => "hard",
            ShadowQuality::Pcf => "pcf",
            ShadowQuality::Soft => "soft",
        }
    }
}

/// Overrides of every light's shadow settings, applied when the lights
/// are gathered (so the shadow pass, its map cache and the lookups all
/// see the overridden settings). The default changes nothing.
///
/// The shadow map cache follows: a map whose size changes is re-rendered;
/// a filter change needs no new map (texels do not depend on the filter)
/// and takes effect on the next lookup; unchanged overrides keep the maps
/// cached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct ShadowOverrides {
    /// Which shadows to draw.
    pub quality: ShadowQuality,
    /// Texels per side of every shadow map (each cube face), clamped into
    /// [`LightShadows::MIN_MAP_SIZE`, `LightShadows::MAX_MAP_SIZE`];
    /// `None` keeps each light's `map_size`.
    pub map_size: Option<u32>,
    /// Side of every PCF kernel under [`ShadowQuality::Pcf`] (odd, in
    /// [3, `LightShadows::MAX_PCF_KERNEL`]; an even side takes the next
    /// odd one); `None` keeps each light's own, 3 where it is 1.
    pub pcf_kernel: Option<u32>,
    /// Most taps per side of every PCSS filter (the soft-shadow budget,
    /// `LightShadows::pcss_taps`), clamped into
    /// [`LightShadows::MIN_PCSS_TAPS`, `LightShadows::MAX_PCSS_TAPS`];
    /// `None` keeps each light's own.
    pub pcss_taps: Option<u32>,
}

impl ShadowOverrides {
    /// Radius of a point or spot light that [`ShadowQuality::Soft`] makes
    /// soft although its scene gives it none, in world units: a 10 cm
    /// lamp in a scene measured in metres with objects about a metre in
    /// size (the showcase's lamps are 0.1 and 0.15).
    pub const DEFAULT_RADIUS: f32 = 0.1;

    /// Radius at unit distance (the tangent of the angular radius) of a
    /// directional light that [`ShadowQuality::Soft`] makes soft although
    /// its scene gives it none: 0.02, a sun about 1.1° in radius, soft
    /// enough to see (the real sun's 0.27° is 0.0047).
    pub const DEFAULT_DIRECTIONAL_RADIUS: f32 = 0.02;

    /// The shadow settings a light authored with `authored` gets:
    /// disabled under [`ShadowQuality::Off`], else the forced filter and
    /// map size; `directional` picks the default soft radius.
    pub fn apply(&self, authored: LightShadows, directional: bool) -> LightShadows {
        let mut settings = authored;
        if let Some(size) = self.map_size {
            settings.map_size = size.clamp(LightShadows::MIN_MAP_SIZE, LightShadows::MAX_MAP_SIZE);
        }
        if let Some(taps) = self.pcss_taps {
            settings.pcss_taps =
                taps.clamp(LightShadows::MIN_PCSS_TAPS, LightShadows::MAX_PCSS_TAPS);
        }
        match self.quality {
            ShadowQuality::Scene => {}
            ShadowQuality::Off => settings.enabled = false,
            ShadowQuality::Hard => {
                settings.soft = false;
                settings.pcf_kernel = 1;
            }
            ShadowQuality::Pcf => {
                settings.soft = false;
                if let Some(kernel) = self.pcf_kernel {
                    settings.pcf_kernel = (kernel | 1).clamp(3, LightShadows::MAX_PCF_KERNEL);
                } else if settings.pcf_kernel <= 1 {
                    settings.pcf_kernel = 3;
                }
            }
            ShadowQuality::Soft => {
                settings.soft = true;
                if !(settings.radius > 0.0 && settings.radius.is_finite()) {
                    settings.radius = if directional {
                        Self::DEFAULT_DIRECTIONAL_RADIUS
                    } else {
                        Self::DEFAULT_RADIUS
                    };
                }
            }
        }
        settings
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_force_filter_and_size() {
        let authored = LightShadows::new(true, 0.0)
            .unwrap()
            .with_filter(true, 1)
            .unwrap()
            .with_map_size(2048)
            .unwrap();
        let soft = LightShadows::new(true, 0.3)
            .unwrap()
            .with_filter(false, 5)
            .unwrap();
        let with = |quality, map_size| ShadowOverrides {
            quality,
            map_size,
            pcf_kernel: None,
            pcss_taps: None,
        };
        // (overrides, authored, directional, expected (enabled, soft, kernel, radius, size))
        let cases = [
            (
                with(ShadowQuality::Scene, None),
                authored,
                false,
                (true, true, 1, 0.0, 2048),
            ),
            (
                with(ShadowQuality::Off, None),
                authored,
                false,
                (false, true, 1, 0.0, 2048),
            ),
            (
                with(ShadowQuality::Hard, None),
                soft,
                false,
                (true, false, 1, 0.3, 1024),
            ),
            (
                with(ShadowQuality::Pcf, None),
                authored,
                false,
                (true, false, 3, 0.0, 2048),
            ),
            (
                with(ShadowQuality::Pcf, None),
                soft,
                false,
                (true, false, 5, 0.3, 1024),
            ),
            (
                with(ShadowQuality::Soft, None),
                authored,
                false,
                (true, true, 1, 0.1, 2048),
            ),
            (
                with(ShadowQuality::Soft, None),
                authored,
                true,
                (true, true, 1, 0.02, 2048),
            ),
            (
                with(ShadowQuality::Soft, None),
                soft,
                true,
                (true, true, 5, 0.3, 1024),
            ),
            (
                with(ShadowQuality::Scene, Some(1)),
                soft,
                false,
                (true, false, 5, 0.3, 16),
            ),
            (
                with(ShadowQuality::Scene, Some(1 << 20)),
                soft,
                false,
                (true, false, 5, 0.3, 4096),
            ),
        ];
        for (overrides, authored, directional, expected) in cases {
            let s = overrides.apply(authored, directional);
            assert_eq!(
                (s.enabled, s.soft, s.pcf_kernel, s.radius, s.map_size),
                expected,
                "{overrides:?}"
            );
        }
    }

    #[test]
    fn the_soft_shadow_budget_is_overridden_within_its_range() {
        let authored = LightShadows::new(true, 0.3).unwrap();
        let budget = |pcss_taps| {
            ShadowOverrides {
                pcss_taps,
                ..ShadowOverrides::default()
            }
            .apply(authored, false)
            .pcss_taps
        };
        assert_eq!(budget(None), LightShadows::DEFAULT_PCSS_TAPS);
        assert_eq!(budget(Some(5)), 5);
        assert_eq!(budget(Some(0)), LightShadows::MIN_PCSS_TAPS);
        assert_eq!(budget(Some(1000)), LightShadows::MAX_PCSS_TAPS);
    }
}
