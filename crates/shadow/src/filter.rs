//! Which filter a light's shadow uses.

use umbra_scene::LightShadows;

/// The filter of one light's shadow lookups.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShadowFilter {
    /// One tap: in shadow or not.
    Hard,
    /// Percentage-closer filtering over `kernel`×`kernel` texels.
    Pcf {
        /// Odd side of the kernel, in texels.
        kernel: u32,
    },
    /// Percentage-closer soft shadows: a blocker search, a penumbra width
    /// `2 · radius · (d_receiver − d_blocker) / d_blocker` (directional:
    /// `2 · radius · (d_receiver − d_blocker)`), then PCF of that width
    /// (docs/MODEL.md §8.6).
    Pcss {
        /// The light's radius (world units; directional: at unit distance).
        radius: f32,
        /// The budget: most filter taps per side (`LightShadows::pcss_taps`).
        taps: u32,
    },
}

impl ShadowFilter {
    /// The filter `settings` ask for: PCSS when soft with a radius above 0,
    /// else PCF with the kernel, or hard for a kernel of 1 (or less).
    pub fn from_settings(settings: &LightShadows) -> Self {
        if settings.soft && settings.radius > 0.0 && settings.radius.is_finite() {
            ShadowFilter::Pcss {
                radius: settings.radius,
                taps: settings
                    .pcss_taps
                    .clamp(LightShadows::MIN_PCSS_TAPS, LightShadows::MAX_PCSS_TAPS),
            }
        } else if settings.pcf_kernel > 1 {
            // Even kernels are rounded up, so there is a centre tap.
            ShadowFilter::Pcf {
                kernel: (settings.pcf_kernel | 1).min(LightShadows::MAX_PCF_KERNEL),
            }
        } else {
            ShadowFilter::Hard
        }
    }

    /// The name used in scene files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            ShadowFilter::Hard => "hard",
            ShadowFilter::Pcf { .. } => "pcf",
            ShadowFilter::Pcss { .. } => "pcss",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_pick_the_filter() {
        let base = LightShadows::new(true, 0.0).unwrap();
        let soft = LightShadows::new(true, 0.2).unwrap();
        let cases = [
            (base, ShadowFilter::Pcf { kernel: 3 }),
            (base.with_filter(true, 1).unwrap(), ShadowFilter::Hard),
            (
                soft,
                ShadowFilter::Pcss {
                    radius: 0.2,
                    taps: LightShadows::DEFAULT_PCSS_TAPS,
                },
            ),
            (
                soft.with_pcss_taps(48).unwrap(),
                ShadowFilter::Pcss {
                    radius: 0.2,
                    taps: 48,
                },
            ),
            (
                soft.with_filter(false, 5).unwrap(),
                ShadowFilter::Pcf { kernel: 5 },
            ),
            (soft.with_filter(false, 1).unwrap(), ShadowFilter::Hard),
        ];
        for (settings, expected) in cases {
            assert_eq!(ShadowFilter::from_settings(&settings), expected);
        }
    }
}
