//! A number as an error message shows it: the one rule every layer's messages use.

use core::fmt;

/// `f64` for a message: as Rust prints it (the shortest digits that read back to the same
/// number, so a user finds the value they gave), but in exponent form where that would run
/// to dozens of digits: below $10^{-4}$ or from $10^{15}$ on in magnitude (`1e-300`, not
/// three hundred zeros; `1.5e20`, not twenty-one digits). Zero, infinities and NaN print
/// as Rust prints them.
///
/// The bounds: from $10^{-4}$ the fixed form has at most three zeros after the point
/// before its digits, and below $10^{15}$ at most fifteen digits before it (Rust pads a
/// large number's shortest digits with zeros up to the point).
///
/// ```
/// use rational_motion_poly::Shown;
/// assert_eq!(Shown(0.25).to_string(), "0.25");
/// assert_eq!(Shown(1700000000.05477).to_string(), "1700000000.05477");
/// assert_eq!(Shown(1e-300).to_string(), "1e-300");
/// assert_eq!(Shown(-2.5e20).to_string(), "-2.5e20");
/// assert_eq!(Shown(0.0).to_string(), "0");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Shown;

    #[test]
    fn numbers_read_back_and_never_run_to_dozens_of_digits() {
        for x in [
            0.0,
            -0.0,
            1e-4,
            9.99e-5,
            0.1 + 0.2,
            1.0 / 3.0,
            123_456.789,
            1e15 - 1.0,
            1e15,
            -1e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
        ] {
            let s = Shown(x).to_string();
            assert!(s.len() <= 24, "{x:e}: {s}");
            let back: f64 = s.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(Shown(9.99e-5).to_string(), "9.99e-5");
        assert_eq!(Shown(1e15 - 1.0).to_string(), "999999999999999");
        assert_eq!(Shown(1e15).to_string(), "1e15");
        assert_eq!(Shown(f64::INFINITY).to_string(), "inf");
        assert_eq!(Shown(f64::NAN).to_string(), "NaN");
    }
}
