//! Per-entity choices of how a surface is shaded and how it takes part in
//! shadowing.

/// The shading algorithm of docs/MODEL.md §7.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Shading {
    /// The mean of the three lit vertices fills the triangle.
    Flat,
    /// Lit vertices, colours interpolated.
    Gouraud,
    /// Normals and world positions interpolated, lit per pixel.
    #[default]
    Phong,
}

impl Shading {
    /// All modes, cheapest first.
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// How an entity takes part in shadowing (docs/MODEL.md §8). Both default to true.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShadowFlags {
    /// It blocks light for other surfaces.
    pub casts: bool,
    /// Its surface darkens where other casters block a light.
    pub receives: bool,
}

impl Default for ShadowFlags {
    fn default() -> Self {
        Self {
            casts: true,
            receives: true,
        }
    }
}

/// Marks an entity whose surface has two sides: both faces are drawn (no
/// back-face culling), and a face seen from behind is lit as if its normal
/// pointed towards the eye. Without it, faces turned away from the viewer
/// are culled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DoubleSided;
