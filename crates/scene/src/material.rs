//! Surface materials (docs/MODEL.md §5).

use glam::Vec3;

use crate::error::{FieldError, finite, non_negative3};

/// How a surface reflects light: the reflection coefficients and colours of
/// docs/MODEL.md §5. Always valid: `0 ≤ k_a, k_d, k_s ≤ 1`, `k_a + k_d + k_s ≤ 1`,
/// colours in `[0, 1]`, shininess `≥ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    ka: f32,
    kd: f32,
    ks: f32,
    diffuse: Vec3,
    specular: Vec3,
    shininess: f32,
}

/// The fields of a [`Material`] before validation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialParams {
    /// Ambient reflection coefficient k_a.
    pub ka: f32,
    /// Diffuse reflection coefficient k_d.
    pub kd: f32,
    /// Specular reflection coefficient k_s.
    pub ks: f32,
    /// Diffuse object colour O_d (linear RGB).
    pub diffuse: Vec3,
    /// Specular object colour O_s (linear RGB).
    pub specular: Vec3,
    /// Specular exponent O_e.
    pub shininess: f32,
}

/// Slack allowed on `k_a + k_d + k_s ≤ 1` for decimal inputs such as
/// 0.1 + 0.6 + 0.3, whose `f32` sum rounds a hair above 1.
const SUM_TOLERANCE: f32 = 1e-6;

impl Material {
    /// A validated material.
    pub fn new(p: MaterialParams) -> Result<Self, FieldError> {
        for (field, k) in [("k_a", p.ka), ("k_d", p.kd), ("k_s", p.ks)] {
            if !(0.0..=1.0).contains(&finite(field, k)?) {
                return Err(FieldError::new(field, k, "must lie in [0, 1]"));
            }
        }
        let sum = p.ka + p.kd + p.ks;
        if sum > 1.0 + SUM_TOLERANCE {
            return Err(FieldError::new(
                "k_a + k_d + k_s",
                sum,
                "must not exceed 1: a surface never reflects more than it receives",
            ));
        }
        for (field, colour) in [("O_d", p.diffuse), ("O_s", p.specular)] {
            let colour = non_negative3(field, colour)?;
            if colour.max_element() > 1.0 {
                return Err(FieldError::new(
                    field,
                    colour,
                    "components must lie in [0, 1]",
                ));
            }
        }
        if finite("O_e", p.shininess)? < 0.0 {
            return Err(FieldError::new("O_e", p.shininess, "must be non-negative"));
        }
        Ok(Self {
            ka: p.ka,
            kd: p.kd,
            ks: p.ks,
            diffuse: p.diffuse,
            specular: p.specular,
            shininess: p.shininess,
        })
    }

    /// A matte surface (k_d ≫ k_s) of colour `diffuse`.
    pub fn matte(diffuse: Vec3) -> Self {
        Self::preset(0.1, 0.85, 0.05, diffuse, 8.0)
    }

    /// A glossy surface (k_s > k_d) of colour `diffuse` with a white highlight.
    pub fn glossy(diffuse: Vec3) -> Self {
        Self::preset(0.05, 0.4, 0.55, diffuse, 64.0)
    }

    /// A low-contrast surface (k_a ≫ k_d, k_s).
    pub fn low_contrast(diffuse: Vec3) -> Self {
        Self::preset(0.7, 0.25, 0.05, diffuse, 4.0)
    }

    /// A preset, with `diffuse` clamped into `[0, 1]` so presets never fail.
    fn preset(ka: f32, kd: f32, ks: f32, diffuse: Vec3, shininess: f32) -> Self {
        let diffuse = if diffuse.is_finite() {
            diffuse.clamp(Vec3::ZERO, Vec3::ONE)
        } else {
            Vec3::ONE
        };
        Self {
            ka,
            kd,
            ks,
            diffuse,
            specular: Vec3::ONE,
            shininess,
        }
    }

    /// The fields, e.g. to change one and validate again.
    pub fn params(&self) -> MaterialParams {
        MaterialParams {
            ka: self.ka,
            kd: self.kd,
            ks: self.ks,
            diffuse: self.diffuse,
            specular: self.specular,
            shininess: self.shininess,
        }
    }

    /// Ambient reflection coefficient k_a.
    pub fn ka(&self) -> f32 {
        self.ka
    }

    /// Diffuse reflection coefficient k_d.
    pub fn kd(&self) -> f32 {
        self.kd
    }

    /// Specular reflection coefficient k_s.
    pub fn ks(&self) -> f32 {
        self.ks
    }

    /// Diffuse object colour O_d.
    pub fn diffuse(&self) -> Vec3 {
        self.diffuse
    }

    /// Specular object colour O_s.
    pub fn specular(&self) -> Vec3 {
        self.specular
    }

    /// Specular exponent O_e.
    pub fn shininess(&self) -> f32 {
        self.shininess
    }
}

impl Default for Material {
    /// A white matte surface.
    fn default() -> Self {
        Self::matte(Vec3::ONE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(ka: f32, kd: f32, ks: f32) -> MaterialParams {
        MaterialParams {
            ka,
            kd,
            ks,
            diffuse: Vec3::splat(0.5),
            specular: Vec3::ONE,
            shininess: 10.0,
        }
    }

    #[test]
    fn the_rules_of_spec_5_are_enforced_field_by_field() {
        let cases: [(MaterialParams, Option<&str>); 9] = [
            (params(0.1, 0.6, 0.3), None),
            (params(0.0, 0.0, 0.0), None),
            (params(1.0, 0.0, 0.0), None),
            (params(-0.1, 0.5, 0.1), Some("k_a")),
            (params(0.1, 1.5, 0.1), Some("k_d")),
            (params(0.1, 0.5, f32::NAN), Some("k_s")),
            (params(0.4, 0.4, 0.4), Some("k_a + k_d + k_s")),
            (
                MaterialParams {
                    diffuse: Vec3::new(0.2, 1.2, 0.0),
                    ..params(0.1, 0.5, 0.1)
                },
                Some("O_d"),
            ),
            (
                MaterialParams {
                    shininess: -1.0,
                    ..params(0.1, 0.5, 0.1)
                },
                Some("O_e"),
            ),
        ];
        for (p, bad_field) in cases {
            match (Material::new(p), bad_field) {
                (Ok(_), None) => {}
                (Err(e), Some(field)) => assert_eq!(e.field, field, "{p:?}"),
                (result, _) => panic!("{p:?}: unexpected {result:?}"),
            }
        }
    }

    #[test]
    fn presets_are_valid() {
        for m in [
            Material::matte(Vec3::ONE),
            Material::glossy(Vec3::X),
            Material::low_contrast(Vec3::Y),
        ] {
            assert_eq!(Material::new(m.params()), Ok(m));
        }
    }
}
