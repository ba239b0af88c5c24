//! Depth bias against shadow acne, in shadow-map texels.

/// How far a receiver's depth is pushed towards the light before it is
/// compared with the map, and how far the receiver is moved along its
/// normal first. All three are multiples of `t`, the world size of one
/// shadow-map texel at the receiver (the map's extent over its size for a
/// directional light; `2 · d · tan(fov/2) / size` at distance d for spot
/// and point lights), so the same defaults hold for any scene scale and
/// map size.
///
/// - constant: `depth_texels · t`;
/// - slope-scaled: `slope_texels · t · tan θ`, θ the angle between the
///   normal and the direction to the light (tan clamped at
///   [`ShadowBias::MAX_SLOPE`]): a surface tilted by θ changes depth by
///   `t · tan θ` across one texel;
/// - normal offset: the receiver moves `normal_offset_texels · t · sin θ`
///   along its normal before the lookup.
///
/// In addition, every filter tap compares against the receiver's own
/// tangent plane extended to the tap (receiver-plane depth), so wide PCF
/// kernels need no more bias than one tap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowBias {
    /// Constant bias, in texels of depth.
    pub depth_texels: f32,
    /// Slope-scaled bias, in texels of depth per unit of tan θ.
    pub slope_texels: f32,
    /// Normal offset, in texels.
    pub normal_offset_texels: f32,
}

impl ShadowBias {
    /// Largest tan θ the slope terms use (θ ≈ 87°).
    pub const MAX_SLOPE: f32 = 20.0;
}

impl Default for ShadowBias {
    /// 1 texel constant, 1 texel per unit slope, 0.5 texel normal offset:
    /// no acne down to a light 5° above a plane, and shadows that touch
    /// their casters (tested in the root `tests/shadow_*.rs`).
    fn default() -> Self {
        Self {
            depth_texels: 1.0,
            slope_texels: 1.0,
            normal_offset_texels: 0.5,
        }
    }
}
