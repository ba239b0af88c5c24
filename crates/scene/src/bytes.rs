//! Byte counts as people read them, for the messages of every memory and
//! size limit.

use std::fmt;

/// A byte count for messages: exact below a kibibyte, else in KiB, MiB or
/// GiB with one decimal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Bytes(pub u64);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const UNITS: [&str; 3] = ["KiB", "MiB", "GiB"];
        if self.0 < 1024 {
            return write!(f, "{} bytes", self.0);
        }
        let mut value = self.0 as f64 / 1024.0;
        let mut unit = 0;
        while value >= 1024.0 && unit + 1 < UNITS.len() {
            value /= 1024.0;
            unit += 1;
        }
        write!(f, "{value:.1} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_print_in_binary_units() {
        let cases = [
            (0, "0 bytes"),
            (1023, "1023 bytes"),
            (1024, "1.0 KiB"),
            (16 << 20, "16.0 MiB"),
            ((1 << 30) + (1 << 29), "1.5 GiB"),
            (5 << 40, "5120.0 GiB"),
        ];
        for (n, text) in cases {
            assert_eq!(Bytes(n).to_string(), text);
        }
    }
}
