//! Arithmetic on [`LANES`] values at once: the vocabulary of Umbra's SIMD
//! code (the Phong shader's lighting, the shadow lookups), one value per
//! fragment of a [`FragmentBatch`](crate::FragmentBatch).
//!
//! The vectors are `fearless_simd`'s `f32x8`, generic over the SIMD level
//! `S`; [`dispatch_lanes!`](crate::dispatch_lanes) picks the level at run time (AVX2 + FMA where
//! the CPU has them, else the portable baseline: SSE2 on x86-64, NEON on
//! AArch64, scalar elsewhere) and compiles the kernel for it. Everything
//! between the dispatch and the vector operations is `#[inline(always)]`,
//! so that it is compiled with the level's target features. A big kernel
//! that many callers use (the shadow lookups) dispatches its own level
//! behind a plain call taking a [`Vec3Batch`] instead: inlined into every
//! caller, it would be compiled once per caller and level.
//!
//! Every operation is the scalar code's operation lane by lane, with one
//! exception: [`pow`]. libm's `powf` has no vector form, so [`pow`]
//! squares its way to a whole power up to [`MAX_SQUARED_EXPONENT`] and
//! computes any other as `2^(e · log2 x)` with polynomials, both to a few
//! units in the last place per multiply (tested against `powf` below). There is no fused multiply-add
//! anywhere: it rounds differently from a multiply and an add, so every
//! level gives the same bits.

pub use fearless_simd::{
    Bytes, Select, Simd, SimdBase, SimdCvtTruncate, SimdFloat, SimdFrom, SimdInt, SimdMask, f32x8,
    i32x8, mask32x8, u32x8,
};
use glam::Vec3;

use crate::shader::FragmentBatch;
pub use crate::shader::LANES;

/// One `f32` per lane.
pub type Lanes<S> = f32x8<S>;

/// One flag per lane.
pub type Mask<S> = mask32x8<S>;

/// Runs `$body` with `$simd` bound to the best SIMD level of this CPU
/// (detected once per process): AVX2 + FMA, else SSE2 on x86; NEON on
/// AArch64. Where there is none (an x86 CPU without SSE2, another
/// architecture), runs `$scalar` instead: the caller's scalar code.
///
/// `$body` is compiled once per level, with its target features; what it
/// calls must be `#[inline(always)]` to be compiled with them too. Only
/// these levels are compiled (not every level `fearless_simd` knows), which
/// keeps the build time of the kernels down.
#[macro_export]
macro_rules! dispatch_lanes {
    ($simd:ident => $body:expr, else => $scalar:expr) => {{
        let level = $crate::lanes::fearless_simd::Level::new();
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        {
            if let Some($simd) = level.as_avx2() {
                $crate::dispatch_lanes!(@vectorize $simd => $body)
            } else if let Some($simd) = level.as_sse2() {
                $crate::dispatch_lanes!(@vectorize $simd => $body)
            } else {
                $scalar
            }
        }
        #[cfg(target_arch = "aarch64")]
        {
            if let Some($simd) = level.as_neon() {
                $crate::dispatch_lanes!(@vectorize $simd => $body)
            } else {
                $scalar
            }
        }
        #[cfg(not(any(target_arch = "x86", target_arch = "x86_64", target_arch = "aarch64")))]
        {
            let _ = level;
            $scalar
        }
    }};
    // `$body` inside a function with the target features of `$simd`.
    (@vectorize $simd:ident => $body:expr) => {
        $crate::lanes::fearless_simd::Simd::vectorize(
            $simd,
            #[inline(always)]
            || $body,
        )
    };
}

#[doc(hidden)]
pub use fearless_simd;

/// `value` in every lane.
#[inline(always)]
pub fn splat<S: Simd>(simd: S, value: f32) -> Lanes<S> {
    f32x8::splat(simd, value)
}

/// The lanes of `values`.
#[inline(always)]
pub fn load<S: Simd>(simd: S, values: [f32; LANES]) -> Lanes<S> {
    f32x8::simd_from(simd, values)
}

/// The lanes whose `index` equals `key` among the first `len`.
#[inline(always)]
pub fn lanes_equal<S: Simd>(simd: S, index: [u32; LANES], key: u32, len: usize) -> Mask<S> {
    let lane: u32x8<S> = u32x8::simd_from(simd, [0, 1, 2, 3, 4, 5, 6, 7]);
    let index: u32x8<S> = u32x8::simd_from(simd, index);
    index.simd_eq(key) & lane.simd_lt(len as u32)
}

/// The flags of `mask`, one `bool` per lane.
#[inline(always)]
pub fn flags<S: Simd>(simd: S, mask: Mask<S>) -> [bool; LANES] {
    let ones: [i32; LANES] = mask
        .select(i32x8::splat(simd, 1), i32x8::splat(simd, 0))
        .into();
    let mut flags = [false; LANES];
    for (flag, one) in flags.iter_mut().zip(ones) {
        *flag = one != 0;
    }
    flags
}

/// `if c > 0 { min(c, 1) } else { 0 }` per lane (NaN gives 0): a cosine
/// clamped into [0, 1] as the illumination model clamps its cosines
/// (docs/MODEL.md §6).
#[inline(always)]
pub fn clamp_cos<S: Simd>(c: Lanes<S>) -> Lanes<S> {
    c.simd_gt(0.0).select(c.min(1.0), splat(c.simd, 0.0))
}

/// A channel made finite and non-negative per lane, as
/// the shaders' last line of defence does (docs/MODEL.md §6): NaN and
/// negatives give 0, +∞ gives `f32::MAX`.
#[inline(always)]
pub fn finite_channel<S: Simd>(c: Lanes<S>) -> Lanes<S> {
    c.simd_ge(0.0).select(c.min(f32::MAX), splat(c.simd, 0.0))
}

/// Whether each lane is finite (NaN is not).
#[inline(always)]
pub fn is_finite<S: Simd>(x: Lanes<S>) -> Mask<S> {
    x.abs().simd_lt(f32::INFINITY)
}

/// Three coordinates per lane: a point or a vector of each fragment.
#[derive(Debug, Clone, Copy)]
pub struct Vec3Lanes<S: Simd> {
    /// The x coordinates.
    pub x: Lanes<S>,
    /// The y coordinates.
    pub y: Lanes<S>,
    /// The z coordinates.
    pub z: Lanes<S>,
}

impl<S: Simd> Vec3Lanes<S> {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(simd: S, v: Vec3) -> Self {
        Self {
            x: splat(simd, v.x),
            y: splat(simd, v.y),
            z: splat(simd, v.z),
        }
    }

    /// Lane `i` as a [`Vec3`].
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// `x·x' + y·y' + z·z'` per lane, summed in that order (as `glam`
    /// does).
    #[inline(always)]
    pub fn dot(&self, other: &Self) -> Lanes<S> {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// `self · v` per lane, for the same `v` in every lane.
    #[inline(always)]
    pub fn dot_splat(&self, v: Vec3) -> Lanes<S> {
        self.x * v.x + self.y * v.y + self.z * v.z
    }

    /// `self − v` per lane: the vectors from `v` to these points.
    #[inline(always)]
    pub fn offset_from(&self, v: Vec3) -> Self {
        Self {
            x: self.x - v.x,
            y: self.y - v.y,
            z: self.z - v.z,
        }
    }

    /// `self + other` per lane.
    #[inline(always)]
    pub fn add(&self, other: &Self) -> Self {
        Self {
            x: self.x + other.x,
            y: self.y + other.y,
            z: self.z + other.z,
        }
    }

    /// `−self` per lane.
    #[inline(always)]
    pub fn neg(&self) -> Self {
        Self {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }

    /// Each coordinate multiplied by the same coordinate of `v` (a colour
    /// times a colour).
    #[inline(always)]
    pub fn times(&self, v: Vec3) -> Self {
        Self {
            x: self.x * v.x,
            y: self.y * v.y,
            z: self.z * v.z,
        }
    }

    /// `v − self` per lane: the vectors from these points to `v`.
    #[inline(always)]
    pub fn towards_point(&self, v: Vec3) -> Self {
        Self {
            x: v.x - self.x,
            y: v.y - self.y,
            z: v.z - self.z,
        }
    }

    /// Each coordinate multiplied by the lane's `s`.
    #[inline(always)]
    pub fn scale(&self, s: Lanes<S>) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// Each coordinate divided by the lane's `d`.
    #[inline(always)]
    pub fn divide(&self, d: Lanes<S>) -> Self {
        Self {
            x: self.x / d,
            y: self.y / d,
            z: self.z / d,
        }
    }

    /// `if mask { a } else { b }` per lane.
    #[inline(always)]
    pub fn select(mask: Mask<S>, a: &Self, b: &Self) -> Self {
        Self {
            x: mask.select(a.x, b.x),
            y: mask.select(a.y, b.y),
            z: mask.select(a.z, b.z),
        }
    }

    /// The lanes as plain arrays.
    #[inline(always)]
    pub fn to_batch(&self) -> Vec3Batch {
        Vec3Batch {
            x: self.x.into(),
            y: self.y.into(),
            z: self.z.into(),
        }
    }

    /// The lanes of `batch`.
    #[inline(always)]
    pub fn from_batch(simd: S, batch: &Vec3Batch) -> Self {
        Self {
            x: load(simd, batch.x),
            y: load(simd, batch.y),
            z: load(simd, batch.z),
        }
    }
}

/// A [`Vec3Lanes`] as plain arrays, one per coordinate: how lane values
/// cross into a kernel that dispatches its own SIMD level. Such a call is
/// a boundary the caller's kernel does not inline, so that a big kernel
/// (a shadow lookup with every filter) is compiled once per SIMD level
/// where it is defined, not once per caller, light kind and level.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Vec3Batch {
    /// The x coordinates.
    pub x: [f32; LANES],
    /// The y coordinates.
    pub y: [f32; LANES],
    /// The z coordinates.
    pub z: [f32; LANES],
}

impl Vec3Batch {
    /// Lane `i` as a [`Vec3`].
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// The batch of `vectors`, lane `i` from `vectors[i]`.
    pub fn from_vectors(vectors: [Vec3; LANES]) -> Self {
        Self {
            x: vectors.map(|v| v.x),
            y: vectors.map(|v| v.y),
            z: vectors.map(|v| v.z),
        }
    }
}

/// The attributes of every lane of `batch`, one [`Lanes`] per attribute:
/// loaded as stored, or, where the batch carries
/// [`AttrPlanes`](crate::AttrPlanes), computed from them in `f32`
/// (docs/MODEL.md §3.6) — operation for operation
/// [`AttrPlanes::attrs_at`](crate::AttrPlanes::attrs_at), so each lane is
/// the scalar value bit for bit.
#[inline(always)]
pub fn interpolate_lanes<S: Simd, const N: usize>(
    simd: S,
    batch: &FragmentBatch<N>,
) -> [Lanes<S>; N] {
    // No closures here: a closure is not inlined into the caller's
    // target features, so its vector operations would be calls.
    let mut out = [splat(simd, 0.0); N];
    let Some(planes) = &batch.planes else {
        for (out, attr) in out.iter_mut().zip(&batch.attrs) {
            *out = load(simd, *attr);
        }
        return out;
    };
    let offset = load(simd, batch.span_offset);
    let mut mu = [splat(simd, 0.0); 3];
    for (k, mu) in mu.iter_mut().enumerate() {
        *mu = (load(simd, batch.span_weights[k]) + offset * planes.per_x[k]).max(0.0);
    }
    if let Some(inv_w) = planes.inv_w {
        for (mu, inv_w) in mu.iter_mut().zip(inv_w) {
            *mu *= inv_w;
        }
        let inverse_sum = splat(simd, 1.0) / (mu[0] + mu[1] + mu[2]);
        for mu in &mut mu {
            *mu *= inverse_sum;
        }
    }
    let a = &planes.vertex_attrs;
    for (c, out) in out.iter_mut().enumerate() {
        *out = mu[0] * a[0][c] + mu[1] * a[1][c] + mu[2] * a[2][c];
    }
    out
}

/// `x^e` per lane (docs/MODEL.md §6.4) for `x` in [0, 1] (a clamped cosine)
/// and one exponent
/// `e ≥ 0`, with `0^0 = 1` and `0^e = 0` for `e > 0`, as `powf` gives.
///
/// A whole exponent up to [`MAX_SQUARED_EXPONENT`] is taken by repeated
/// squaring ([`pow_whole`]): a handful of multiplies in a short chain,
/// where the general path is about fifty operations in two long ones (and
/// the specular and spot powers were half the Phong kernel's time).
///
/// Any other exponent: `2^(e · log2 x)`, log2 from the exponent bits and
/// an odd series in `t = (m − 1)/(m + 1)` for the mantissa `m ∈ [√½,
/// √2)`; exp2 of the fraction by a Taylor polynomial on [−½, ½], scaled by
/// the integer part in two steps so that results down to the subnormals
/// stay right. Both series are truncated below 10⁻⁸ relative; the
/// rounding of the f32 arithmetic dominates (a few ulp, times `|e · log2
/// x|`).
#[inline(always)]
pub fn pow<S: Simd>(x: Lanes<S>, e: f32) -> Lanes<S> {
    let simd = x.simd;
    if e == 0.0 {
        return splat(simd, 1.0);
    }
    if e.fract() == 0.0 && (1.0..=MAX_SQUARED_EXPONENT).contains(&e) {
        return pow_whole(x, e as u32);
    }
    let powered = exp2(log2(x) * e);
    x.simd_gt(0.0).select(powered, splat(simd, 0.0))
}

/// The largest exponent [`pow`] takes by repeated squaring: its relative
/// error, below `(n − 1) · 2⁻²⁴` for `x^n`, stays under 1.6 · 10⁻⁵ (a
/// few thousandths of an 8-bit level on a highlight).
pub const MAX_SQUARED_EXPONENT: f32 = 256.0;

/// `x^n` for `n ≥ 1` by binary powering, lowest bit first: each rounding
/// of a product of the chain enters the result's relative error at most
/// as often as its bits are used, `n − 1` times in all.
#[inline(always)]
fn pow_whole<S: Simd>(x: Lanes<S>, mut n: u32) -> Lanes<S> {
    // Multiplying by the first 1.0 is exact.
    let mut result = splat(x.simd, 1.0);
    let mut power = x;
    loop {
        if n & 1 == 1 {
            result *= power;
        }
        n >>= 1;
        if n == 0 {
            return result;
        }
        power = power * power;
    }
}

/// log2 of positive finite values (0 gives about −151).
#[inline(always)]
fn log2<S: Simd>(x: Lanes<S>) -> Lanes<S> {
    let simd = x.simd;
    // Subnormals: scale up by 2^24 first so the exponent bits hold.
    let small = x.simd_lt(f32::MIN_POSITIVE);
    let scaled = small.select(x * 16_777_216.0, x);
    let bits: u32x8<S> = scaled.bitcast();
    let biased: i32x8<S> = (bits >> 23).bitcast();
    let bias = small.select(i32x8::splat(simd, 127 + 24), i32x8::splat(simd, 127));
    let mantissa: Lanes<S> = ((bits & 0x007f_ffff) | 0x3f80_0000).bitcast();
    let big = mantissa.simd_gt(std::f32::consts::SQRT_2);
    let m = big.select(mantissa * 0.5, mantissa);
    let carry = big.select(i32x8::splat(simd, 1), i32x8::splat(simd, 0));
    let k: Lanes<S> = (biased - bias + carry).to_float();
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let series = (((t2 * (1.0 / 9.0) + 1.0 / 7.0) * t2 + 1.0 / 5.0) * t2 + 1.0 / 3.0) * t2 + 1.0;
    k + (t * 2.0 * series) * std::f32::consts::LOG2_E
}

/// 2^y for y ≤ 0 (larger values are taken as 0; below −252 the result
/// is 0 anyway).
#[inline(always)]
fn exp2<S: Simd>(y: Lanes<S>) -> Lanes<S> {
    let y = y.max(-252.0).min(0.0);
    // The nearest integer k, by adding 1.5 · 2^23 (whose ulp is 1).
    let shifted = y + ROUND_MAGIC;
    let k_float = shifted - ROUND_MAGIC;
    let k: i32x8<S> = shifted.bitcast::<i32x8<S>>() - ROUND_MAGIC.to_bits() as i32;
    let x = (y - k_float) * std::f32::consts::LN_2;
    let p = ((((((x * (1.0 / 5040.0) + 1.0 / 720.0) * x + 1.0 / 120.0) * x + 1.0 / 24.0) * x
        + 1.0 / 6.0)
        * x
        + 0.5)
        * x
        + 1.0)
        * x
        + 1.0;
    // 2^k = 2^k1 · 2^k2 with both halves normal (k ≥ −252).
    let k1 = k >> 1;
    let k2 = k - k1;
    let scale1: Lanes<S> = ((k1 + 127) << 23).bitcast();
    let scale2: Lanes<S> = ((k2 + 127) << 23).bitcast();
    p * scale1 * scale2
}

/// 1.5 · 2^23: adding it to a value of magnitude below 2^22 rounds the
/// value to an integer, held in the low mantissa bits.
const ROUND_MAGIC: f32 = 12_582_912.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader::AttrPlanes;

    /// The weight planes on lanes are [`AttrPlanes::attrs_at`] bit for
    /// bit, perspective-correct and affine, at offsets either side of the
    /// origin; and a batch without planes loads its attributes as stored.
    #[test]
    fn lane_interpolation_is_the_scalar_formula_bit_for_bit() {
        let mut batch = FragmentBatch::<4>::new(7);
        let spans = [
            ([0.3, 0.45, 0.25], 0.0),
            ([0.3, 0.45, 0.25], 1.0),
            ([0.3, 0.45, 0.25], 7.0),
            ([0.0, 1.0, 0.0], 0.0),
            ([0.9, 0.05, 0.05], 30.0),
            ([0.1, 0.2, 0.7], 63.0),
            ([1e-7, 0.5, 0.5], 2.0),
            ([0.3, 0.3, 0.4], 12.0),
        ];
        for (l, (weights, offset)) in spans.iter().enumerate() {
            batch.push_on_span((l as u32, 3, 0.5), *weights, *offset);
        }
        let vertex_attrs = [
            [0.25, -3.5, 1e4, 0.0],
            [1.0, 2.0, -7.25, 1e-3],
            [-0.5, 0.125, 3.0, 9.0],
        ];
        for inv_w in [Some([1.0, 0.031, 0.47]), None] {
            batch.planes = Some(AttrPlanes {
                per_x: [-0.011, 0.0073, 0.0037],
                inv_w,
                vertex_attrs,
            });
            let lanes = dispatch_lanes!(
                simd => Some(interpolate_lanes(simd, &batch).map(<[f32; LANES]>::from)),
                else => None
            )
            .expect("a SIMD level on the machines Umbra is tested on");
            let planes = batch.planes.unwrap();
            for (l, &(weights, offset)) in spans.iter().enumerate() {
                let want = planes.attrs_at(weights, offset);
                assert_eq!(batch.attrs_of(l), want);
                for c in 0..4 {
                    assert_eq!(lanes[c][l].to_bits(), want[c].to_bits(), "lane {l}");
                }
            }
        }
        batch.planes = None;
        batch.attrs[2][5] = 42.0;
        let lanes = dispatch_lanes!(
            simd => Some(interpolate_lanes(simd, &batch).map(<[f32; LANES]>::from)),
            else => None
        )
        .expect("a SIMD level");
        assert_eq!(lanes[2][5], 42.0);
        assert_eq!(batch.attrs_of(5)[2], 42.0);
    }

    /// Relative error of `pow` against libm's `powf`, over bases across
    /// [0, 1] (subnormals, tiny, near 1, exactly 0 and 1) and the
    /// exponents shaders use (specular powers up to 10 000, spot
    /// exponents, fractional ones), on this CPU's best level.
    #[test]
    fn pow_matches_powf_to_a_few_ulp() {
        let mut bases: Vec<f32> = vec![0.0, 1.0, f32::MIN_POSITIVE, 1e-40, 1e-30, 0.5];
        bases.extend((0..=4000).map(|i| i as f32 / 4000.0));
        bases.extend((1..200).map(|i| 1.0 - i as f32 * 1e-7));
        bases.extend((0..300).map(|i| 10f32.powf(-(i as f32) / 10.0)));
        // The exponents of the general path (whole ones up to
        // MAX_SQUARED_EXPONENT are squared: `whole_powers_are_within_their_bound`).
        let exponents = [0.0, 0.01, 0.5, 3.7, 12.5, 90.25, 300.0, 10_000.0];
        let run = |pow_of: &dyn Fn([f32; LANES], f32) -> [f32; LANES]| {
            let mut worst: f32 = 0.0;
            for &e in &exponents {
                for chunk in bases.chunks(LANES) {
                    let mut x = [chunk[0]; LANES];
                    x[..chunk.len()].copy_from_slice(chunk);
                    let got = pow_of(x, e);
                    for (&x, &got) in x.iter().zip(&got) {
                        let want = x.powf(e);
                        assert!(got.is_finite() && got >= 0.0, "{x}^{e} = {got}");
                        if want < 1e-30 {
                            // Below anything a pixel can show: absolute.
                            assert!(got < 1e-29, "{x}^{e} = {got}, want {want}");
                            continue;
                        }
                        // |e · log2 x| scales the error of the logarithm.
                        let scale = 1.0 + (e * x.log2()).abs();
                        worst = worst.max(((got - want) / want).abs() / scale);
                    }
                }
            }
            worst
        };
        let worst =
            run(&|x, e| dispatch_lanes!(simd => pow(load(simd, x), e).into(), else => no_simd()));
        assert!(worst < 1e-6, "worst relative error {worst}");
        let pow_of = |x: f32, e: f32| -> [f32; LANES] {
            dispatch_lanes!(simd => pow(splat(simd, x), e).into(), else => no_simd())
        };
        assert_eq!(pow_of(0.0, 0.0), [1.0; LANES]);
        assert_eq!(pow_of(1.0, 10_000.0), [1.0; LANES]);
        assert_eq!(pow_of(0.0, 0.5), [0.0; LANES]);
    }

    /// Whole exponents up to [`MAX_SQUARED_EXPONENT`] (squared) stay
    /// within `(n − 1) · 2⁻²⁴` of `powf` relative, over the bases of
    /// [`pow_matches_powf_to_a_few_ulp`]; the measured worst is at least a
    /// tenth of that bound (so the bound is the error's, not a loose one).
    #[test]
    fn whole_powers_are_within_their_bound() {
        let mut bases: Vec<f32> = vec![0.0, 1.0, f32::MIN_POSITIVE, 1e-40, 0.5];
        bases.extend((0..=4000).map(|i| i as f32 / 4000.0));
        bases.extend((1..200).map(|i| 1.0 - i as f32 * 1e-7));
        for n in [1u32, 2, 3, 8, 12, 16, 24, 40, 90, 128, 255, 256] {
            let bound = (n - 1) as f64 * 2f64.powi(-24);
            let mut worst = 0.0f64;
            for chunk in bases.chunks(LANES) {
                let mut x = [chunk[0]; LANES];
                x[..chunk.len()].copy_from_slice(chunk);
                let got: [f32; LANES] = dispatch_lanes!(
                    simd => pow(load(simd, x), n as f32).into(),
                    else => no_simd()
                );
                for (&x, &got) in x.iter().zip(&got) {
                    let want = f64::from(x).powi(n as i32);
                    assert!(got.is_finite() && got >= 0.0, "{x}^{n} = {got}");
                    if want < 1e-30 {
                        assert!(got < 1e-29, "{x}^{n} = {got}, want {want}");
                        continue;
                    }
                    worst = worst.max((f64::from(got) - want).abs() / want);
                }
            }
            // f32 rounding of the result itself is half an ulp more.
            assert!(
                worst <= bound + 2f64.powi(-24),
                "x^{n}: worst relative error {worst:e}, bound {bound:e}"
            );
            if n >= 8 {
                assert!(worst >= bound / 10.0, "x^{n}: {worst:e} against {bound:e}");
            }
        }
    }

    /// These tests run where the machine has a SIMD level.
    fn no_simd() -> ! {
        panic!("no SIMD level on this machine")
    }

    /// The baseline level (SSE2) and this CPU's best give the same bits.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn every_level_gives_the_same_bits() {
        let x: [f32; LANES] = [0.0, 1e-40, 0.1, 0.25, 0.5, 0.75, 0.999, 1.0];
        let baseline = fearless_simd::Level::new()
            .as_sse2()
            .expect("x86-64 has SSE2");
        for e in [0.5, 8.0, 90.0] {
            let sse2: [f32; LANES] = pow(load(baseline, x), e).into();
            let best: [f32; LANES] =
                dispatch_lanes!(simd => pow(load(simd, x), e).into(), else => no_simd());
            assert_eq!(sse2.map(f32::to_bits), best.map(f32::to_bits), "x^{e}");
        }
    }

    #[test]
    fn vector_helpers_are_the_scalar_operations_lane_by_lane() {
        dispatch_lanes!(simd => helpers_on(simd), else => no_simd());
    }

    #[inline(always)]
    fn helpers_on<S: Simd>(simd: S) {
        let a = Vec3Lanes {
            x: load(simd, std::array::from_fn(|i| i as f32)),
            y: load(simd, std::array::from_fn(|i| 1.0 - i as f32)),
            z: splat(simd, 2.0),
        };
        let v = Vec3::new(0.5, -1.5, 3.0);
        let b = a.towards_point(v);
        for i in 0..LANES {
            let (ai, bi) = (a.lane(i), b.lane(i));
            assert_eq!(bi, v - ai);
            assert_eq!(a.offset_from(v).lane(i), ai - v);
            assert_eq!(a.add(&b).lane(i), ai + bi);
            assert_eq!(a.neg().lane(i), -ai);
            assert_eq!(a.times(v).lane(i), ai * v);
            assert_eq!(a.dot(&b)[i], ai.dot(bi));
            assert_eq!(a.dot_splat(v)[i], ai.dot(v));
            assert_eq!(a.scale(splat(simd, 2.0)).lane(i), ai * 2.0);
            assert_eq!(a.divide(splat(simd, 4.0)).lane(i), ai / 4.0);
        }
        let mask = lanes_equal(simd, [0, 1, 0, 1, 0, 1, 0, 1], 0, 6);
        assert_eq!(
            flags(simd, mask),
            [true, false, true, false, true, false, false, false]
        );
        let picked = Vec3Lanes::select(mask, &a, &b);
        assert_eq!(picked.lane(2), a.lane(2));
        assert_eq!(picked.lane(3), b.lane(3));
        assert_eq!(Vec3Lanes::splat(simd, v).lane(5), v);
        let edge = load(
            simd,
            [-1.0, 0.0, 0.5, 1.5, f32::NAN, f32::INFINITY, -0.0, 2.0],
        );
        let clamped: [f32; LANES] = clamp_cos(edge).into();
        assert_eq!(clamped, [0.0, 0.0, 0.5, 1.0, 0.0, 1.0, 0.0, 1.0]);
        let finite: [f32; LANES] = finite_channel(edge).into();
        assert_eq!(finite, [0.0, 0.0, 0.5, 1.5, 0.0, f32::MAX, -0.0, 2.0]);
        assert_eq!(
            flags(simd, is_finite(edge)),
            [true, true, true, true, false, false, true, true]
        );
    }
}
