//! Fixed-function state of one draw: culling, depth, interpolation.

/// Which triangles back-face culling removes.
///
/// A triangle is front-facing when its vertices run counter-clockwise in
/// normalized device coordinates (y up), i.e. counter-clockwise as the viewer
/// sees them — the OpenGL and glTF convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CullMode {
    /// Draw both faces.
    None,
    /// Drop triangles that face away from the viewer.
    #[default]
    Back,
    /// Drop triangles that face the viewer.
    Front,
}

/// The depth comparison a fragment must pass against the stored depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DepthTest {
    /// Every fragment passes.
    Off,
    /// Passes when nearer in a standard projection (`new < stored`).
    Less,
    /// `new <= stored`.
    LessEqual,
    /// Passes when nearer in a reversed-Z projection (`new > stored`);
    /// Umbra's default.
    #[default]
    Greater,
    /// `new >= stored`.
    GreaterEqual,
}

/// How vertex attributes are interpolated across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Perspective-correct: `a/w` and `1/w` are interpolated linearly in
    /// screen space and divided per pixel. Exact for attributes that are
    /// linear over the triangle in 3D.
    #[default]
    Perspective,
    /// Screen-space (affine) weights, as the classic Gouraud formulas
    /// (docs/MODEL.md §7): cheaper, and wrong wherever depth varies across a
    /// triangle.
    Affine,
}

/// The fixed-function state of one draw call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawState {
    /// Back-face culling.
    pub cull: CullMode,
    /// Depth comparison.
    pub depth_test: DepthTest,
    /// Whether passing fragments write their depth.
    pub depth_write: bool,
    /// Attribute interpolation mode.
    pub interpolation: Interpolation,
}

impl Default for DrawState {
    /// Back-face culling, reversed-Z depth test with writes, perspective-correct
    /// interpolation.
    fn default() -> Self {
        Self {
            cull: CullMode::Back,
            depth_test: DepthTest::Greater,
            depth_write: true,
            interpolation: Interpolation::Perspective,
        }
    }
}
