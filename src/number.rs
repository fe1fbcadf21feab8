//! Numbers as text, for messages and reports (docs/conventions.md, "Numbers").
//!
//! - [`Num`]: a value as given, shortest round-trip digits, in scientific notation outside
//!   1e-3 ≤ |x| < 1e6 (`1e-300`, not 300 zeros).
//! - [`Sig`]: a computed value to a few significant digits, so that rounding noise
//!   (0.009999999999999995) is not printed.
//! - [`tidy`]: a value already turned into text, re-printed as [`Num`] if it is a number.

use std::fmt;

/// `x` with the shortest digits that read back to the same `f64`; scientific notation outside
/// 1e-3 ≤ |x| < 1e6; `0` for ±0; `NaN`, `inf`, `-inf` as such.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 {
            return f.write_str("0");
        }
        if !x.is_finite() || (1e-3..1e6).contains(&x.abs()) {
            return write!(f, "{x}");
        }
        write!(f, "{x:e}")
    }
}

/// `x` to `digits` significant digits (trailing zeros dropped), scientific notation outside
/// 1e-3 ≤ |x| < 1e6; a value that rounds to zero is `0`, never `-0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sig(pub f64, pub usize);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, digits) = (self.0, self.1.clamp(1, 17));
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        // Round once in scientific form, then read back: the digits are then exactly those
        // printed, whichever notation is chosen below.
        let rounded: f64 = format!("{:.*e}", digits - 1, x)
            .parse()
            .expect("Rust's own scientific notation parses");
        if rounded == 0.0 {
            return f.write_str("0");
        }
        write!(f, "{}", Num(rounded))
    }
}

/// `x` with `decimals` decimals where that shows it (|x| ≥ 10^−decimals, or 0), else in
/// scientific notation with 2 decimals: 1e-10 m in µm is `1.00e-4`, never `0.000` or `-0.000`.
/// Width and alignment flags apply to the whole (`{:>10}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, d) = (self.0, self.1);
        let s = if x == 0.0 {
            format!("{:.*}", d, 0.0)
        } else if !x.is_finite() || x.abs() >= 10f64.powi(-(d as i32)) {
            format!("{x:.d$}")
        } else {
            format!("{x:.2e}")
        };
        f.pad(&s)
    }
}

/// `text` re-printed as [`Num`] if it is a finite or infinite number, else unchanged: a value
/// that reached an error message through `f64`'s `Display` (which never uses an exponent).
pub fn tidy(text: &str) -> String {
    match text.parse::<f64>() {
        Ok(x) if text.len() > 8 => Num(x).to_string(),
        _ => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_reads_back_and_uses_an_exponent_only_far_from_one() {
        for x in [
            1e-300, 1e-12, 0.000999, 0.001, 0.5e-3, 0.01, 2.5, 400.0, 999_999.0, 1e6, 1e308,
        ] {
            let s = Num(x).to_string();
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(s.len() <= 24, "{s}");
            assert_eq!(s.contains('e'), !(1e-3..1e6).contains(&x), "{s}");
        }
        assert_eq!(Num(-0.0).to_string(), "0");
        assert_eq!(Num(1e-300).to_string(), "1e-300");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn sig_drops_rounding_noise() {
        assert_eq!(Sig(0.1 / 10.0 - 1e-18, 6).to_string(), "0.01");
        assert_eq!(Sig((0.2 - 0.1) / 10.0, 6).to_string(), "0.01");
        assert_eq!(Sig(-1e-10, 3).to_string(), "-1e-10");
        assert_eq!(Sig(-0.0, 3).to_string(), "0");
        assert_eq!(Sig(123456.7, 3).to_string(), "123000");
        assert_eq!(Sig(2.0 / 3.0, 4).to_string(), "0.6667");
    }

    #[test]
    fn fixed_never_prints_a_small_number_as_zero() {
        assert_eq!(format!("{:>9}", Fixed(1e-4, 3)), "  1.00e-4");
        assert_eq!(Fixed(-1e-4, 3).to_string(), "-1.00e-4");
        assert_eq!(Fixed(-0.0, 3).to_string(), "0.000");
        assert_eq!(Fixed(12.3456, 3).to_string(), "12.346");
        assert_eq!(Fixed(0.001, 3).to_string(), "0.001");
        for x in [1e-10, -3e-7, 2.5e-4] {
            let s = Fixed(x, 3).to_string();
            assert!(
                (s.parse::<f64>().unwrap() - x).abs() <= 0.01 * x.abs(),
                "{s}"
            );
        }
    }

    #[test]
    fn tidy_reprints_long_numbers_only() {
        assert_eq!(tidy(&format!("{}", 1e-300)), "1e-300");
        assert_eq!(tidy("0.001"), "0.001");
        assert_eq!(tidy("sim5.toml"), "sim5.toml");
        assert_eq!(tidy("[400.0]"), "[400.0]");
    }
}
