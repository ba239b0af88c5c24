//! The lights in `f64`: what arrives at a point (docs/MODEL.md §4), and
//! the light's shape as its shadow rays see it.

use glam::DVec3;

/// Where a light is and how it spreads (docs/MODEL.md §4.1).
#[derive(Debug, Clone, Copy)]
pub(crate) enum LightKind {
    /// A light from the unit direction `to_light` (towards the light).
    Directional { to_light: DVec3 },
    /// A point light at `position`.
    Point { position: DVec3 },
    /// A spot light at `position` along the unit `axis`.
    Spot {
        position: DVec3,
        axis: DVec3,
        cos_cutoff: f64,
        exponent: f64,
    },
}

/// One non-ambient light of the scene.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Light {
    pub kind: LightKind,
    /// Linear RGB, finite and non-negative.
    pub intensity: DVec3,
    pub c1: f64,
    pub c2: f64,
    /// 1 / range, 0 without one (docs/MODEL.md §4.2).
    pub inverse_range: f64,
    /// Whether the light casts shadows.
    pub shadowed: bool,
    /// The radius of its sphere (for a directional light the tangent of
    /// its angular radius); 0 is a point, whose shadows are hard.
    pub radius: f64,
}

/// The light arriving at a point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Arriving {
    /// Unit, from the point towards the light.
    pub to_light: DVec3,
    /// I_e of docs/MODEL.md §4.1.
    pub intensity: DVec3,
    /// Distance to the light's centre, +∞ for a directional light.
    pub distance: f64,
}

/// Closer than this a point or spot light sends nothing (docs/MODEL.md
/// §4.5).
const MIN_LIGHT_DISTANCE: f64 = 1e-12;

/// `clamp(c, 0, 1)`, 0 for NaN.
#[inline]
pub(crate) fn clamp_cos(c: f64) -> f64 {
    if c > 0.0 { c.min(1.0) } else { 0.0 }
}

impl Light {
    /// The unit direction from `x` towards the light, whether or not any
    /// of it arrives there; `None` at the light itself.
    pub fn direction_from(&self, x: DVec3) -> Option<DVec3> {
        match self.kind {
            LightKind::Directional { to_light } => Some(to_light),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                toward(position, x).map(|(to_light, _)| to_light)
            }
        }
    }

    /// What arrives at `x` (docs/MODEL.md §4.1–4.3), `None` where nothing
    /// does (at the light itself, outside a spot's cone).
    pub fn arriving(&self, x: DVec3) -> Option<Arriving> {
        // docs/MODEL.md §4.2: the window w(r) (1 without a range).
        let attenuated = |r: f64| {
            let t = r * self.inverse_range;
            let w = (1.0 - (t * t * t * t).min(1.0)).max(0.0);
            w * w * self.intensity / (self.c1 + self.c2 * r)
        };
        match self.kind {
            LightKind::Directional { to_light } => Some(Arriving {
                to_light,
                intensity: self.intensity,
                distance: f64::INFINITY,
            }),
            LightKind::Point { position } => {
                let (to_light, r) = toward(position, x)?;
                Some(Arriving {
                    to_light,
                    intensity: attenuated(r),
                    distance: r,
                })
            }
            LightKind::Spot {
                position,
                axis,
                cos_cutoff,
                exponent,
            } => {
                let (to_light, r) = toward(position, x)?;
                let cos = -axis.dot(to_light);
                // The boundary is inside; a NaN cosine is outside.
                if cos.is_nan() || cos < cos_cutoff {
                    return None;
                }
                let factor = clamp_cos(cos).powf(exponent);
                (factor > 0.0).then(|| Arriving {
                    to_light,
                    intensity: attenuated(r) * factor,
                    distance: r,
                })
            }
        }
    }
}

/// The unit direction from `x` to `position` and the distance, `None`
/// where the distance is below [`MIN_LIGHT_DISTANCE`] or not finite.
fn toward(position: DVec3, x: DVec3) -> Option<(DVec3, f64)> {
    let v = position - x;
    let r = v.length();
    (r.is_finite() && r >= MIN_LIGHT_DISTANCE).then(|| (v / r, r))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §4: attenuation, the spot's cone (its boundary inside) and
    /// exponent, and nothing at the light itself.
    #[test]
    fn light_arrives_as_the_model_says() {
        let point = Light {
            kind: LightKind::Point {
                position: DVec3::new(0.0, 4.0, 0.0),
            },
            intensity: DVec3::ONE,
            c1: 1.0,
            c2: 0.5,
            inverse_range: 0.0,
            shadowed: false,
            radius: 0.0,
        };
        let a = point.arriving(DVec3::ZERO).unwrap();
        assert_eq!(a.to_light, DVec3::Y);
        assert!((a.intensity.x - 1.0 / 3.0).abs() < 1e-15 && a.distance == 4.0);
        assert!(point.arriving(DVec3::new(0.0, 4.0, 0.0)).is_none());

        // A range windows the fall-off: (1 − (r / R)⁴)², zero at R.
        let ranged = Light {
            inverse_range: 1.0 / 8.0,
            ..point
        };
        let a = ranged.arriving(DVec3::ZERO).unwrap();
        assert!((a.intensity.x - (15.0f64 / 16.0).powi(2) / 3.0).abs() < 1e-15);
        let at_range = Light {
            inverse_range: 1.0 / 4.0,
            ..point
        };
        assert_eq!(at_range.arriving(DVec3::ZERO).unwrap().intensity.x, 0.0);

        let spot = Light {
            kind: LightKind::Spot {
                position: DVec3::new(0.0, 1.0, 0.0),
                axis: -DVec3::Y,
                cos_cutoff: (45f64).to_radians().cos(),
                exponent: 2.0,
            },
            ..point
        };
        // On the axis: full; at 30°: cos²; beyond 45°: nothing.
        let on_axis = spot.arriving(DVec3::ZERO).unwrap();
        assert!((on_axis.intensity.x - 1.0 / 1.5).abs() < 1e-15);
        let x = DVec3::new((30f64).to_radians().tan(), 0.0, 0.0);
        let at_30 = spot.arriving(x).unwrap();
        let r = (x - DVec3::Y).length();
        let expected = 0.75 / (1.0 + 0.5 * r);
        assert!((at_30.intensity.x - expected).abs() < 1e-14);
        assert!(spot.arriving(DVec3::new(1.01, 0.0, 0.0)).is_none());
    }
}
