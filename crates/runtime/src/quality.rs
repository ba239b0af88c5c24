//! The quality settings a user switches live with the function keys, and
//! how they become the renderer's [`RenderOptions`].
//!
//! | key | setting |
//! |---|---|
//! | F1 | overlay on / off |
//! | F2 | shading: scene's own → flat → Gouraud → Phong |
//! | F3 | interpolation: perspective-correct ↔ affine |
//! | F4 | shadows: scene's own → off → hard → PCF → soft (PCSS) |
//! | F5 / F6 | shadow map size: halve / double (from the scene's, 1024 if unknown) |
//! | F7 / F8 | render threads − / + |
//! | F9 | view: color → depth → normals → overdraw → light count → shadow mask → error |
//! | F10 | accuracy panel: the error against the exact reference, and the frame time |
//! | \` (backquote) | Phong kernel: SIMD ↔ scalar reference |
//! | F11 | soft-shadow budget (PCSS taps per side): scene's own → 3 → 5 → 9 → 48 |
//! | F12 | screenshot |
//! | Tab | hold a frame rate (`--target-fps`, else 30): the session's budget picks the settings |
//! | Esc | quit |

use glam::Vec3;
use umbra_raster::Interpolation;
use umbra_scene::LightShadows;
use umbra_scene::{Encoding, Shading};
use umbra_shade::{DepthPrepass, Kernel, RenderOptions, ShadowOverrides, ShadowQuality, View};

use crate::input::KeyCode;

/// The encoding `view` is written in when the scene's is `scene`: the
/// scene's, except the overdraw view, whose grey levels are counts and so
/// are written linearly. `umbra render` (without `--encoding`) and the
/// window both follow it.
pub fn view_encoding(view: View, scene: Encoding) -> Encoding {
    match view {
        View::Overdraw => Encoding::Linear,
        _ => scene,
    }
}

/// Threads this machine runs at once (1 if it cannot tell): the default
/// render thread count, and the most F8 goes to.
pub fn available_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The live quality settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// Shading for every object; `None` keeps each object's own.
    pub shading: Option<Shading>,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// What the renderer draws.
    pub view: View,
    /// Whether the lit frame's error against the reference is shown in
    /// its place (the error view; `view` is then [`View::Color`]).
    pub error_view: bool,
    /// Whether the accuracy panel is open.
    pub accuracy_panel: bool,
    /// Shadow overrides: which shadows, and the map size.
    pub shadows: ShadowOverrides,
    /// Render threads, at least 1.
    pub threads: usize,
    /// The Phong shader's kernel: SIMD, or the scalar reference.
    pub kernel: Kernel,
    /// Whether the statistics overlay is drawn.
    pub overlay: bool,
    /// Nothing skipped: every object, light, term and frame is computed
    /// ([`RenderOptions::exhaustive`]), and every frame is rendered even
    /// when nothing changed.
    pub exhaustive: bool,
}

/// What a key asked the runtime to do beyond changing [`Quality`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyAction {
    /// Nothing (the key is the systems' business, or changed quality).
    None,
    /// Save a screenshot.
    Screenshot,
    /// Leave the loop.
    Quit,
}

impl Quality {
    /// The scene's own shading, perspective-correct, the lit image, one
    /// thread per core (at most `max_threads`), overlay on.
    pub fn new(max_threads: usize) -> Self {
        Self {
            shading: None,
            interpolation: Interpolation::Perspective,
            view: View::Color,
            error_view: false,
            accuracy_panel: false,
            shadows: ShadowOverrides::default(),
            threads: max_threads.max(1),
            kernel: Kernel::Simd,
            overlay: true,
            exhaustive: false,
        }
    }

    /// Applies a key press; `max_threads` bounds F8.
    pub fn press(&mut self, key: KeyCode, max_threads: usize) -> KeyAction {
        match key {
            KeyCode::F1 => self.overlay = !self.overlay,
            KeyCode::F2 => {
                self.shading = match self.shading {
                    None => Some(Shading::Flat),
                    Some(Shading::Flat) => Some(Shading::Gouraud),
                    Some(Shading::Gouraud) => Some(Shading::Phong),
                    Some(Shading::Phong) => None,
                }
            }
            KeyCode::F3 => {
                self.interpolation = match self.interpolation {
                    Interpolation::Perspective => Interpolation::Affine,
                    Interpolation::Affine => Interpolation::Perspective,
                }
            }
            KeyCode::F4 => {
                self.shadows.quality = match self.shadows.quality {
                    ShadowQuality::Scene => ShadowQuality::Off,
                    ShadowQuality::Off => ShadowQuality::Hard,
                    ShadowQuality::Hard => ShadowQuality::Pcf,
                    ShadowQuality::Pcf => ShadowQuality::Soft,
                    ShadowQuality::Soft => ShadowQuality::Scene,
                }
            }
            KeyCode::F5 => {
                let smaller = (self.map_size() / 2).max(LightShadows::MIN_MAP_SIZE);
                self.shadows.map_size = Some(smaller);
            }
            KeyCode::F6 => {
                let larger = (self.map_size() * 2).min(LightShadows::MAX_MAP_SIZE);
                self.shadows.map_size = Some(larger);
            }
            KeyCode::F7 => self.threads = self.threads.saturating_sub(1).max(1),
            KeyCode::F8 => self.threads = (self.threads + 1).min(max_threads.max(1)),
            KeyCode::F9 => {
                // The renderer's views in order, then the error view.
                let at = View::ALL.iter().position(|&v| v == self.view).unwrap_or(0);
                if self.error_view {
                    self.error_view = false;
                    self.view = View::Color;
                } else if at + 1 == View::ALL.len() {
                    self.error_view = true;
                    self.view = View::Color;
                } else {
                    self.view = View::ALL[at + 1];
                }
            }
            KeyCode::F10 => self.accuracy_panel = !self.accuracy_panel,
            KeyCode::Backquote => {
                self.kernel = match self.kernel {
                    Kernel::Simd => Kernel::Scalar,
                    Kernel::Scalar => Kernel::Simd,
                }
            }
            KeyCode::F11 => {
                self.shadows.pcss_taps = match self.shadows.pcss_taps {
                    None => Some(3),
                    Some(taps) => PCSS_BUDGETS.into_iter().find(|&b| b > taps),
                }
            }
            KeyCode::F12 => return KeyAction::Screenshot,
            KeyCode::Escape => return KeyAction::Quit,
            _ => {}
        }
        KeyAction::None
    }

    /// The shadow map size F5/F6 start from: the override, else the
    /// default map size (scenes that set their own keep it until F5/F6).
    pub fn map_size(&self) -> u32 {
        self.shadows
            .map_size
            .unwrap_or(LightShadows::DEFAULT_MAP_SIZE)
    }

    /// The renderer's options for these settings on `background`.
    pub fn render_options(&self, background: Vec3) -> RenderOptions {
        RenderOptions {
            kernel: self.kernel,
            shading: self.shading,
            interpolation: self.interpolation,
            view: self.view,
            background,
            threads: Some(self.threads),
            shadows: self.shadows,
            exhaustive: self.exhaustive,
            // The window decides from the frames it draws.
            depth_prepass: DepthPrepass::Auto,
            skip_levels: RenderOptions::DEFAULT_SKIP_LEVELS,
        }
    }

    /// The name of what is shown: the renderer's view, or `error`.
    pub fn view_name(&self) -> &'static str {
        if self.error_view {
            "error"
        } else {
            self.view.name()
        }
    }

    /// Whether anything shown needs the error against the reference: the
    /// accuracy panel or the error view.
    pub fn wants_accuracy(&self) -> bool {
        self.accuracy_panel || self.error_view
    }

    /// The encoding to present with: [`view_encoding`] of the view.
    pub fn encoding(&self, scene: Encoding) -> Encoding {
        view_encoding(self.view, scene)
    }

    /// The settings as overlay items, each with its key.
    pub fn describe(&self) -> Vec<String> {
        let mut items = Vec::new();
        self.describe_with(|item| items.push(item.to_string()));
        items
    }

    /// Calls `item` with each of [`Quality::describe`]'s items, as text
    /// to format (nothing allocated).
    pub fn describe_with(&self, mut item: impl FnMut(std::fmt::Arguments<'_>)) {
        let shading = match self.shading {
            None => "scene",
            Some(Shading::Flat) => "flat",
            Some(Shading::Gouraud) => "gouraud",
            Some(Shading::Phong) => "phong",
        };
        let interpolation = match self.interpolation {
            Interpolation::Perspective => "perspective",
            Interpolation::Affine => "affine",
        };
        let shadows = match self.shadows.quality {
            ShadowQuality::Scene => "scene",
            ShadowQuality::Off => "off",
            ShadowQuality::Hard => "hard",
            ShadowQuality::Pcf => "pcf",
            ShadowQuality::Soft => "soft",
        };
        item(format_args!("F2 shading {shading}"));
        item(format_args!("F3 {interpolation}"));
        item(format_args!("F4 shadows {shadows}"));
        match self.shadows.map_size {
            Some(size) => item(format_args!("F5/F6 map {size}")),
            None => item(format_args!("F5/F6 map scene")),
        }
        item(format_args!("F9 view {}", self.view_name()));
        item(format_args!("F7/F8 threads {}", self.threads));
        item(format_args!("` kernel {}", kernel_name(self.kernel)));
        match self.shadows.pcss_taps {
            Some(taps) => item(format_args!("F11 soft taps {taps}")),
            None => item(format_args!("F11 soft taps scene")),
        }
        item(format_args!("F10 accuracy"));
        item(format_args!("Tab fps budget"));
        item(format_args!("F1 overlay"));
        item(format_args!("F12 screenshot"));
        item(format_args!("Esc quit"));
    }
}

/// The soft-shadow budgets F11 steps through after the scene's own: from
/// the cheapest to one tap per texel of the widest penumbra.
const PCSS_BUDGETS: [u32; 4] = [
    3,
    5,
    LightShadows::DEFAULT_PCSS_TAPS,
    LightShadows::MAX_PCSS_TAPS,
];

/// The overlay's (and the command line's) name of a kernel.
pub fn kernel_name(kernel: Kernel) -> &'static str {
    match kernel {
        Kernel::Simd => "simd",
        Kernel::Scalar => "scalar",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_soft_shadow_budget_cycles_and_reaches_the_options() {
        let mut q = Quality::new(2);
        let mut seen = Vec::new();
        for _ in 0..5 {
            q.press(KeyCode::F11, 2);
            seen.push(q.render_options(Vec3::ZERO).shadows.pcss_taps);
        }
        assert_eq!(seen, [Some(3), Some(5), Some(9), Some(48), None]);
        q.press(KeyCode::F11, 2);
        assert!(q.describe().contains(&"F11 soft taps 3".to_owned()));
    }

    #[test]
    fn the_kernel_toggles_and_reaches_the_options() {
        let mut q = Quality::new(2);
        assert_eq!(q.render_options(Vec3::ZERO).kernel, Kernel::Simd);
        q.press(KeyCode::Backquote, 2);
        assert_eq!(q.render_options(Vec3::ZERO).kernel, Kernel::Scalar);
        assert!(q.describe().contains(&"` kernel scalar".to_owned()));
        q.press(KeyCode::Backquote, 2);
        assert_eq!(q.kernel, Kernel::Simd);
    }

    #[test]
    fn the_accuracy_panel_toggles() {
        let mut q = Quality::new(2);
        assert!(!q.wants_accuracy());
        q.press(KeyCode::F10, 2);
        assert!(q.accuracy_panel && q.wants_accuracy());
        q.press(KeyCode::F10, 2);
        assert!(!q.accuracy_panel);
    }

    #[test]
    fn shading_cycles_through_every_mode_and_back() {
        let mut q = Quality::new(2);
        let mut seen = vec![q.shading];
        for _ in 0..4 {
            assert_eq!(q.press(KeyCode::F2, 2), KeyAction::None);
            seen.push(q.shading);
        }
        use Shading::*;
        assert_eq!(seen, [None, Some(Flat), Some(Gouraud), Some(Phong), None]);
        assert_eq!(q.render_options(Vec3::ZERO).shading, None);
    }

    #[test]
    fn interpolation_toggles_and_reaches_the_options() {
        let mut q = Quality::new(2);
        q.press(KeyCode::F3, 2);
        assert_eq!(
            q.render_options(Vec3::ZERO).interpolation,
            Interpolation::Affine
        );
        q.press(KeyCode::F3, 2);
        assert_eq!(q.interpolation, Interpolation::Perspective);
    }

    #[test]
    fn shadows_cycle_and_map_sizes_halve_and_double_within_limits() {
        let mut q = Quality::new(1);
        let mut seen = vec![q.shadows.quality];
        for _ in 0..5 {
            q.press(KeyCode::F4, 1);
            seen.push(q.shadows.quality);
        }
        use ShadowQuality::*;
        assert_eq!(seen, [Scene, Off, Hard, Pcf, Soft, Scene]);
        assert_eq!(q.shadows.map_size, None);
        q.press(KeyCode::F6, 1);
        assert_eq!(q.shadows.map_size, Some(2 * LightShadows::DEFAULT_MAP_SIZE));
        for _ in 0..20 {
            q.press(KeyCode::F5, 1);
        }
        assert_eq!(q.shadows.map_size, Some(LightShadows::MIN_MAP_SIZE));
        for _ in 0..20 {
            q.press(KeyCode::F6, 1);
        }
        assert_eq!(q.shadows.map_size, Some(LightShadows::MAX_MAP_SIZE));
        assert_eq!(q.render_options(Vec3::ZERO).shadows, q.shadows);
    }

    #[test]
    fn threads_stay_between_one_and_the_core_count() {
        let mut q = Quality::new(3);
        assert_eq!(q.threads, 3);
        q.press(KeyCode::F8, 3);
        assert_eq!(q.threads, 3);
        for _ in 0..5 {
            q.press(KeyCode::F7, 3);
        }
        assert_eq!(q.threads, 1);
        assert_eq!(q.render_options(Vec3::ZERO).threads, Some(1));
        q.press(KeyCode::F8, 3);
        assert_eq!(q.threads, 2);
        assert_eq!(Quality::new(0).threads, 1);
    }

    #[test]
    fn views_cycle_and_overdraw_is_presented_linearly() {
        let mut q = Quality::new(1);
        let mut views = Vec::new();
        for _ in 0..View::ALL.len() {
            views.push(q.view);
            assert!(!q.error_view);
            q.press(KeyCode::F9, 1);
        }
        assert_eq!(views, View::ALL);
        // After the renderer's views, the error view: the lit frame drawn.
        assert!(q.error_view && q.wants_accuracy());
        assert_eq!(q.render_options(Vec3::ZERO).view, View::Color);
        assert!(q.describe().contains(&"F9 view error".to_owned()));
        q.press(KeyCode::F9, 1);
        assert!(!q.error_view);
        assert_eq!(q.view, View::Color);
        assert_eq!(q.encoding(Encoding::Srgb), Encoding::Srgb);
        q.view = View::Overdraw;
        assert_eq!(q.encoding(Encoding::Srgb), Encoding::Linear);
    }

    #[test]
    fn keys_ask_for_screenshots_quit_and_overlay() {
        let mut q = Quality::new(1);
        assert_eq!(q.press(KeyCode::F12, 1), KeyAction::Screenshot);
        assert_eq!(q.press(KeyCode::Escape, 1), KeyAction::Quit);
        assert_eq!(q.press(KeyCode::KeyW, 1), KeyAction::None);
        assert!(q.overlay);
        q.press(KeyCode::F1, 1);
        assert!(!q.overlay);
        assert_eq!(q, {
            let mut expected = Quality::new(1);
            expected.overlay = false;
            expected
        });
    }
}
