//! Deterministic jitter for the light samples: a hash of where a sample
//! is taken, never a generator's state, so that every pixel gets the same
//! samples whichever thread takes it and in whatever order.

/// The SplitMix64 finalizer (Steele, Lea and Flood, "Fast splittable
/// pseudorandom number generators", 2014): a bijection on `u64` whose
/// output bits each depend on every input bit.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Two numbers in [0, 1) for the sample `key` of a pixel: the seed, the
/// pixel's index, the light's index and the stratum, hashed together.
#[inline]
pub(crate) fn unit_pair(seed: u64, pixel: u64, light: u64, stratum: u64) -> (f64, f64) {
    let h = mix(mix(mix(mix(seed) ^ pixel) ^ light) ^ stratum);
    let g = mix(h);
    // The top 53 bits: every value a multiple of 2⁻⁵³, below 1.
    let unit = |v: u64| (v >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    (unit(h), unit(g))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pairs lie in [0, 1), differ from key to key and are spread
    /// evenly: the mean of many is near ½.
    #[test]
    fn pairs_are_in_the_unit_square_and_spread_evenly() {
        let mut sum = (0.0, 0.0);
        let n = 100_000;
        for k in 0..n {
            let (a, b) = unit_pair(7, k, 1, 3);
            assert!((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
            sum = (sum.0 + a, sum.1 + b);
        }
        let mean = (sum.0 / n as f64, sum.1 / n as f64);
        assert!(
            (mean.0 - 0.5).abs() < 0.005 && (mean.1 - 0.5).abs() < 0.005,
            "{mean:?}"
        );
        assert_ne!(unit_pair(7, 1, 1, 3), unit_pair(7, 1, 1, 4));
        assert_ne!(unit_pair(7, 1, 1, 3), unit_pair(8, 1, 1, 3));
    }
}
