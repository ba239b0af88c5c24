//! Light sources (docs/MODEL.md §4). Intensities are linear RGB.
//!
//! Positions, directions and intensities are plain fields, so systems can
//! animate them; the constrained parameters (attenuation, spot cone) are
//! their own validated types.

use glam::Vec3;

use crate::error::{FieldError, direction, finite, finite3, non_negative3};

/// Light that reaches every point equally: I_a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmbientLight {
    /// I_a.
    pub intensity: Vec3,
}

impl AmbientLight {
    /// An ambient light of intensity I_a (finite, non-negative).
    pub fn new(intensity: Vec3) -> Result<Self, FieldError> {
        Ok(Self {
            intensity: non_negative3("intensity", intensity)?,
        })
    }
}

/// Whether, and how finely, a light casts shadows (docs/MODEL.md §8; used by the
/// shadow system).
///
/// The filter is chosen by `soft` and `pcf_kernel`: with `soft` and a
/// `radius` above 0 the shadow is soft (PCSS: penumbra width from the
/// light's size); otherwise `pcf_kernel` = 1 gives a hard one-tap shadow
/// and k > 1 a k×k percentage-closer filter. A radius of 0 always gives
/// hard (or PCF) shadows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightShadows {
    /// Whether this light casts shadows at all.
    pub enabled: bool,
    /// The light's radius in world units: 0 gives hard shadows, larger
    /// values a wider penumbra. For a directional light, which has no
    /// distance, the radius is taken at unit distance: the tangent of the
    /// sun's angular radius.
    pub radius: f32,
    /// Texels per side of the shadow map (each of the six cube faces for a
    /// point light), in [`LightShadows::MIN_MAP_SIZE`,
    /// `LightShadows::MAX_MAP_SIZE`]. Default 1024.
    pub map_size: u32,
    /// Soft shadows from `radius` (PCSS). Default true.
    pub soft: bool,
    /// Side of the PCF kernel in texels, odd, in [1,
    /// `LightShadows::MAX_PCF_KERNEL`]; 1 = hard. Default 3.
    pub pcf_kernel: u32,
    /// The soft-shadow budget: most taps per side of the PCSS filter, in
    /// [`LightShadows::MIN_PCSS_TAPS`, `LightShadows::MAX_PCSS_TAPS`]
    /// (docs/MODEL.md §8.6); the blocker search takes about two thirds
    /// as many. Fewer cost less and sample wide penumbrae more coarsely;
    /// the largest takes one tap per texel of the widest penumbra.
    /// Default 9.
    pub pcss_taps: u32,
}

impl Default for LightShadows {
    /// No shadows, a point-sized light, a 1024² map, soft (PCSS) filtering
    /// (hard while the radius is 0), a 3×3 PCF kernel.
    fn default() -> Self {
        Self {
            enabled: false,
            radius: 0.0,
            map_size: Self::DEFAULT_MAP_SIZE,
            soft: true,
            pcf_kernel: 3,
            pcss_taps: Self::DEFAULT_PCSS_TAPS,
        }
    }
}

impl LightShadows {
    /// Smallest shadow map side, in texels.
    pub const MIN_MAP_SIZE: u32 = 16;
    /// Largest shadow map side, in texels.
    pub const MAX_MAP_SIZE: u32 = 4096;
    /// The default shadow map side, in texels.
    pub const DEFAULT_MAP_SIZE: u32 = 1024;
    /// Largest PCF kernel side, in texels.
    pub const MAX_PCF_KERNEL: u32 = 15;
    /// Fewest taps per side of the PCSS filter.
    pub const MIN_PCSS_TAPS: u32 = 2;
    /// Most taps per side of the PCSS filter: one per texel of the widest
    /// penumbra (±24 texels, docs/MODEL.md §8.6), the exhaustive setting.
    pub const MAX_PCSS_TAPS: u32 = 48;
    /// Taps per side of the PCSS filter unless a light says otherwise.
    pub const DEFAULT_PCSS_TAPS: u32 = 9;

    /// Shadows on or off, with a light radius (finite, ≥ 0), default map
    /// size and filter.
    pub fn new(enabled: bool, radius: f32) -> Result<Self, FieldError> {
        if finite("radius", radius)? < 0.0 {
            return Err(FieldError::new("radius", radius, "must be non-negative"));
        }
        Ok(Self {
            enabled,
            radius,
            ..Self::default()
        })
    }

    /// These settings with a map of `map_size`² texels (in
    /// [`Self::MIN_MAP_SIZE`, `Self::MAX_MAP_SIZE`]).
    pub fn with_map_size(self, map_size: u32) -> Result<Self, FieldError> {
        if !(Self::MIN_MAP_SIZE..=Self::MAX_MAP_SIZE).contains(&map_size) {
            return Err(FieldError::new(
                "shadow_map_size",
                map_size,
                "must lie in [16, 4096]",
            ));
        }
        Ok(Self { map_size, ..self })
    }

    /// These settings with soft (PCSS) filtering on or off and a PCF
    /// kernel of `pcf_kernel`² taps (odd, in [1, [`Self::MAX_PCF_KERNEL`]]).
    pub fn with_filter(self, soft: bool, pcf_kernel: u32) -> Result<Self, FieldError> {
        if pcf_kernel % 2 == 0 || pcf_kernel > Self::MAX_PCF_KERNEL {
            return Err(FieldError::new(
                "pcf_kernel",
                pcf_kernel,
                "must be odd and in [1, 15]",
            ));
        }
        Ok(Self {
            soft,
            pcf_kernel,
            ..self
        })
    }

    /// These settings with a soft-shadow budget of at most `pcss_taps`
    /// taps per side of the PCSS filter (in [`Self::MIN_PCSS_TAPS`,
    /// `Self::MAX_PCSS_TAPS`]).
    pub fn with_pcss_taps(self, pcss_taps: u32) -> Result<Self, FieldError> {
        if !(Self::MIN_PCSS_TAPS..=Self::MAX_PCSS_TAPS).contains(&pcss_taps) {
            return Err(FieldError::new(
                "pcss_taps",
                pcss_taps,
                "must lie in [2, 48]",
            ));
        }
        Ok(Self { pcss_taps, ..self })
    }
}

/// Light from infinitely far away, e.g. the sun: the same direction and
/// intensity everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// L_g, the unit direction the light travels in.
    pub direction: Vec3,
    /// I_g.
    pub intensity: Vec3,
    /// Shadow settings.
    pub shadows: LightShadows,
}

impl DirectionalLight {
    /// A directional light travelling along `direction` (normalized here).
    pub fn new(direction: Vec3, intensity: Vec3) -> Result<Self, FieldError> {
        Ok(Self {
            direction: self::direction("direction", direction)?,
            intensity: non_negative3("intensity", intensity)?,
            shadows: LightShadows::default(),
        })
    }
}

/// The distance fall-off `I(r) = w(r) · I_0 / (C_1 + C_2 · r)` (docs/MODEL.md
/// §4.2), where the window `w` is 1 without a range and, with a range `R`,
/// `w(r) = clamp(1 − (r / R)⁴, 0, 1)²`: 1 at the light, smoothly 0 at `R`
/// and beyond (the window glTF's `KHR_lights_punctual` suggests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    c1: f32,
    c2: f32,
    /// 1 / R; 0 without a range, where the window is 1 exactly.
    inverse_range: f32,
}

impl Attenuation {
    /// No fall-off: C_1 = 1, C_2 = 0, no range.
    pub const NONE: Self = Self {
        c1: 1.0,
        c2: 0.0,
        inverse_range: 0.0,
    };

    /// Attenuation with C_1 ≥ 1 (keeps the denominator away from zero) and
    /// C_2 ≥ 0, without a range.
    pub fn new(c1: f32, c2: f32) -> Result<Self, FieldError> {
        if finite("C_1", c1)? < 1.0 {
            return Err(FieldError::new("C_1", c1, "must be at least 1"));
        }
        if finite("C_2", c2)? < 0.0 {
            return Err(FieldError::new("C_2", c2, "must be non-negative"));
        }
        Ok(Self {
            c1,
            c2,
            inverse_range: 0.0,
        })
    }

    /// This fall-off, windowed to zero at the distance `range` (finite and
    /// above 0, with a reciprocal that is a normal number).
    pub fn with_range(self, range: f32) -> Result<Self, FieldError> {
        let inverse_range = 1.0 / finite("range", range)?;
        if !(range > 0.0 && inverse_range.is_normal()) {
            return Err(FieldError::new(
                "range",
                range,
                "must be above 0 (and below 10³⁸)",
            ));
        }
        Ok(Self {
            inverse_range,
            ..self
        })
    }

    /// C_1.
    pub fn c1(&self) -> f32 {
        self.c1
    }

    /// C_2.
    pub fn c2(&self) -> f32 {
        self.c2
    }

    /// The range R, if the light has one.
    pub fn range(&self) -> Option<f32> {
        (self.inverse_range > 0.0).then(|| 1.0 / self.inverse_range)
    }

    /// 1 / R, or 0 without a range (for kernels that evaluate the window
    /// on many points: [`Self::window`] with it).
    pub fn inverse_range(&self) -> f32 {
        self.inverse_range
    }

    /// The window `w(r)` at distance `r ≥ 0`: 1 without a range (not
    /// computed),
    /// `clamp(1 − (r / R)⁴, 0, 1)²` with one.
    #[inline]
    pub fn window(&self, r: f32) -> f32 {
        if self.inverse_range == 0.0 {
            return 1.0;
        }
        let t = r * self.inverse_range;
        let t2 = t * t;
        let w = (1.0 - (t2 * t2).min(1.0)).max(0.0);
        w * w
    }

    /// The factor `w(r) / (C_1 + C_2 · r)` at distance `r ≥ 0`.
    #[inline]
    pub fn factor(&self, r: f32) -> f32 {
        self.window(r) / (self.c1 + self.c2 * r)
    }
}

impl Default for Attenuation {
    fn default() -> Self {
        Self::NONE
    }
}

/// A light at a point, shining equally in all directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLight {
    /// P, in world space.
    pub position: Vec3,
    /// I_0.
    pub intensity: Vec3,
    /// C_1 and C_2.
    pub attenuation: Attenuation,
    /// Shadow settings.
    pub shadows: LightShadows,
}

impl PointLight {
    /// A point light at `position`.
    pub fn new(
        position: Vec3,
        intensity: Vec3,
        attenuation: Attenuation,
    ) -> Result<Self, FieldError> {
        Ok(Self {
            position: finite3("position", position)?,
            intensity: non_negative3("intensity", intensity)?,
            attenuation,
            shadows: LightShadows::default(),
        })
    }
}

/// A spot light's cone: half-angle α and concentration exponent c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotCone {
    cutoff_deg: f32,
    exponent: f32,
    cos_cutoff: f32,
}

impl SpotCone {
    /// A cone of half-angle `cutoff_deg` in (0°, 90°] and exponent ≥ 0.
    pub fn new(cutoff_deg: f32, exponent: f32) -> Result<Self, FieldError> {
        let cutoff = finite("cutoff_deg", cutoff_deg)?;
        if !(cutoff > 0.0 && cutoff <= 90.0) {
            return Err(FieldError::new(
                "cutoff_deg",
                cutoff_deg,
                "must lie in (0°, 90°]",
            ));
        }
        if finite("exponent", exponent)? < 0.0 {
            return Err(FieldError::new(
                "exponent",
                exponent,
                "must be non-negative",
            ));
        }
        Ok(Self {
            cutoff_deg,
            exponent,
            cos_cutoff: cutoff.to_radians().cos(),
        })
    }

    /// α in degrees.
    pub fn cutoff_deg(&self) -> f32 {
        self.cutoff_deg
    }

    /// c.
    pub fn exponent(&self) -> f32 {
        self.exponent
    }

    /// cos α, precomputed: a point is in the cone when cos θ ≥ cos α.
    pub fn cos_cutoff(&self) -> f32 {
        self.cos_cutoff
    }
}

/// A light at a point that shines into a cone around an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotLight {
    /// P, in world space.
    pub position: Vec3,
    /// L, the unit axis of the cone.
    pub direction: Vec3,
    /// I_0.
    pub intensity: Vec3,
    /// C_1 and C_2.
    pub attenuation: Attenuation,
    /// α and c.
    pub cone: SpotCone,
    /// Shadow settings.
    pub shadows: LightShadows,
}

impl SpotLight {
    /// A spot light at `position` shining along `direction` (normalized here).
    pub fn new(
        position: Vec3,
        direction: Vec3,
        intensity: Vec3,
        attenuation: Attenuation,
        cone: SpotCone,
    ) -> Result<Self, FieldError> {
        Ok(Self {
            position: finite3("position", position)?,
            direction: self::direction("direction", direction)?,
            intensity: non_negative3("intensity", intensity)?,
            attenuation,
            cone,
            shadows: LightShadows::default(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_parameters_name_their_field() {
        let ranged = |range: f32| Attenuation::NONE.with_range(range).map(drop);
        let cases: [(Result<(), FieldError>, &str); 18] = [
            (ranged(0.0), "range"),
            (ranged(-1.0), "range"),
            (ranged(f32::NAN), "range"),
            (ranged(f32::INFINITY), "range"),
            (
                LightShadows::default().with_pcss_taps(1).map(drop),
                "pcss_taps",
            ),
            (
                LightShadows::default().with_pcss_taps(49).map(drop),
                "pcss_taps",
            ),
            (Attenuation::new(0.5, 0.0).map(drop), "C_1"),
            (Attenuation::new(1.0, -0.1).map(drop), "C_2"),
            (Attenuation::new(f32::NAN, 0.0).map(drop), "C_1"),
            (SpotCone::new(0.0, 1.0).map(drop), "cutoff_deg"),
            (SpotCone::new(90.5, 1.0).map(drop), "cutoff_deg"),
            (SpotCone::new(30.0, -1.0).map(drop), "exponent"),
            (
                DirectionalLight::new(Vec3::ZERO, Vec3::ONE).map(drop),
                "direction",
            ),
            (
                AmbientLight::new(Vec3::new(-1.0, 0.0, 0.0)).map(drop),
                "intensity",
            ),
            (
                PointLight::new(Vec3::INFINITY, Vec3::ONE, Attenuation::NONE).map(drop),
                "position",
            ),
            (LightShadows::new(true, -2.0).map(drop), "radius"),
            (
                LightShadows::default().with_map_size(8).map(drop),
                "shadow_map_size",
            ),
            (
                LightShadows::default().with_filter(true, 4).map(drop),
                "pcf_kernel",
            ),
        ];
        for (result, field) in cases {
            assert_eq!(result.unwrap_err().field, field);
        }
    }

    /// docs/MODEL.md §4.2: without a range the factor is exactly
    /// 1 / (C_1 + C_2 · r); with one it is windowed by (1 − (r / R)⁴)²,
    /// which is 1 at the light and 0 from R on.
    #[test]
    fn a_range_windows_the_fall_off() {
        let plain = Attenuation::new(1.0, 0.5).unwrap();
        for r in [0.0f32, 0.1, 1.0, 3.7, 1e6] {
            assert_eq!(plain.factor(r), 1.0 / (1.0 + 0.5 * r));
        }
        assert_eq!(plain.range(), None);
        let ranged = plain.with_range(8.0).unwrap();
        assert_eq!(ranged.range(), Some(8.0));
        let cases = [
            (0.0f32, 1.0f32),
            (4.0, (15.0f32 / 16.0).powi(2)),
            (8.0, 0.0),
            (20.0, 0.0),
        ];
        for (r, window) in cases {
            assert!((ranged.window(r) - window).abs() < 1e-6, "w({r})");
            assert!((ranged.factor(r) - window / (1.0 + 0.5 * r)).abs() < 1e-6);
        }
        // Smooth at the range: the window's slope there is 0.
        let h = 1e-2;
        assert!(ranged.window(8.0 - h) < 1e-3);
    }

    #[test]
    fn the_edges_of_the_allowed_ranges_are_allowed() {
        assert!(Attenuation::new(1.0, 0.0).is_ok());
        assert!(SpotCone::new(90.0, 0.0).is_ok());
        assert!(SpotCone::new(1e-3, 1e4).is_ok());
        assert_eq!(
            SpotCone::new(90.0, 0.0).unwrap().cos_cutoff(),
            90f32.to_radians().cos()
        );
    }
}
