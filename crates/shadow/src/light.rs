//! The part of a light that shadowing needs.

use glam::Vec3;
use umbra_scene::{DirectionalLight, LightShadows, PointLight, SpotLight};

/// Where a light is and where it shines, for the shadow pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightShape {
    /// Parallel light travelling along the unit `direction`.
    Directional {
        /// L_g, unit.
        direction: Vec3,
    },
    /// A cone from `position` around the unit `direction`.
    Spot {
        /// P.
        position: Vec3,
        /// The unit cone axis.
        direction: Vec3,
        /// α, the half-angle, in degrees.
        cutoff_deg: f32,
    },
    /// Light in every direction from `position`.
    Point {
        /// P.
        position: Vec3,
    },
}

/// A light as the shadow system sees it: its shape and shadow settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowLight {
    /// Position and direction.
    pub shape: LightShape,
    /// Map size, filter, radius.
    pub settings: LightShadows,
}

impl ShadowLight {
    /// The shadow view of a directional light; `None` for a zero direction.
    pub fn directional(light: &DirectionalLight) -> Option<Self> {
        Some(Self {
            shape: LightShape::Directional {
                direction: light.direction.try_normalize()?,
            },
            settings: light.shadows,
        })
    }

    /// The shadow view of a point light; `None` at a non-finite position.
    pub fn point(light: &PointLight) -> Option<Self> {
        light.position.is_finite().then_some(Self {
            shape: LightShape::Point {
                position: light.position,
            },
            settings: light.shadows,
        })
    }

    /// The shadow view of a spot light; `None` at a non-finite position or
    /// with a zero axis.
    pub fn spot(light: &SpotLight) -> Option<Self> {
        let direction = light.direction.try_normalize()?;
        light.position.is_finite().then_some(Self {
            shape: LightShape::Spot {
                position: light.position,
                direction,
                cutoff_deg: light.cone.cutoff_deg(),
            },
            settings: light.shadows,
        })
    }
}
