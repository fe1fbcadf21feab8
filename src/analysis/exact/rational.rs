//! Exact rational arithmetic: f64 values as rationals, short roundings, Sylvester's criterion
//! by rational LDLᵀ and by Bareiss' fraction-free elimination, and rationals as JSON text.

use nalgebra::DMatrix;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{FromPrimitive, Signed, Zero};

use super::CertificateError;

/// x as an exact rational; None for NaN or an infinity (which no certificate may hold).
pub fn rat(x: f64) -> Option<BigRational> {
    BigRational::from_f64(x)
}

/// Rounds to `bits` significant bits, so the certificate's numbers stay short.
pub fn round_bits(x: f64, bits: i32) -> f64 {
    if x == 0.0 || bits >= 52 {
        return x;
    }
    let e = x.abs().log2().floor() as i32 - bits;
    let s = 2f64.powi(e);
    (x / s).round() * s
}

/// A matrix's f64 entries as exact rationals, by rows; None if one is not finite.
pub fn rat_rows(m: &DMatrix<f64>) -> Option<Vec<Vec<BigRational>>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| rat(m[(i, j)])).collect())
        .collect()
}

/// LDLᵀ by exact Gaussian elimination: the index of the first pivot ≤ 0, or `None` if the
/// symmetric matrix is positive definite.
pub fn first_nonpositive_pivot(m: &[Vec<BigRational>]) -> Option<usize> {
    let n = m.len();
    let mut w: Vec<Vec<BigRational>> = m.to_vec();
    for k in 0..n {
        if !w[k][k].is_positive() {
            return Some(k);
        }
        for i in k + 1..n {
            if w[i][k].is_zero() {
                continue;
            }
            let f = &w[i][k] / &w[k][k];
            for j in k..n {
                let d = &f * &w[k][j];
                w[i][j] -= d;
            }
        }
    }
    None
}

/// The first leading principal minor ≤ 0 of a symmetric integer matrix (so `None` if it is
/// positive definite, by Sylvester's criterion), by Bareiss' fraction-free elimination: the k-th
/// pivot is the k-th leading principal minor, every division is exact, and no gcd is taken.
pub fn first_nonpositive_minor(m: &[Vec<BigInt>]) -> Option<usize> {
    let n = m.len();
    let mut w: Vec<Vec<BigInt>> = m.to_vec();
    let mut prev = BigInt::from(1);
    for k in 0..n {
        if !w[k][k].is_positive() {
            return Some(k);
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let v = (&w[k][k] * &w[i][j] - &w[i][k] * &w[k][j]) / &prev;
                w[i][j] = v;
            }
        }
        prev = w[k][k].clone();
    }
    None
}

/// A rational matrix as integers over one common denominator (the least common multiple of its
/// entries' denominators): (N, d) with m = N / d, d > 0.
pub fn common_denominator(m: &[Vec<BigRational>]) -> (Vec<Vec<BigInt>>, BigInt) {
    use num_integer::Integer;
    let mut d = BigInt::from(1);
    for v in m.iter().flatten() {
        d = d.lcm(v.denom());
    }
    let n = m
        .iter()
        .map(|r| r.iter().map(|v| v.numer() * (&d / v.denom())).collect())
        .collect();
    (n, d)
}

/// A rational matrix as JSON rows of "p/q" strings.
pub fn rationals_to_json(x: &[Vec<BigRational>]) -> serde_json::Value {
    serde_json::json!(x
        .iter()
        .map(|r| r.iter().map(|v| v.to_string()).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// A rational from a JSON "p/q" string.
pub fn rational_from_json(s: &serde_json::Value) -> Result<BigRational, CertificateError> {
    let t = s
        .as_str()
        .ok_or_else(|| CertificateError::Parse(s.to_string()))?;
    t.parse::<BigRational>()
        .map_err(|_| CertificateError::Parse(t.to_string()))
}

/// A rational matrix from JSON rows of "p/q" strings.
pub fn rationals_from_json(
    x: &serde_json::Value,
) -> Result<Vec<Vec<BigRational>>, CertificateError> {
    x.as_array()
        .ok_or(CertificateError::Shape)?
        .iter()
        .map(|r| {
            r.as_array()
                .ok_or(CertificateError::Shape)?
                .iter()
                .map(rational_from_json)
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bareiss' leading minors and the rational LDLᵀ pivots find the same first non-positive
    /// index (both are Sylvester's criterion), on definite, semidefinite and indefinite matrices.
    #[test]
    fn bareiss_minors_agree_with_ldlt_pivots() {
        let cases: [[f64; 9]; 5] = [
            [4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0],
            [1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
            [2.0, -1.0, 0.0, -1.0, 2.0, -1.0, 0.0, -1.0, 1e-9],
            [-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        ];
        for c in cases {
            let m: Vec<Vec<BigRational>> = (0..3)
                .map(|i| (0..3).map(|j| rat(c[3 * i + j] * 0.3).unwrap()).collect())
                .collect();
            let (ints, _) = common_denominator(&m);
            assert_eq!(
                first_nonpositive_minor(&ints),
                first_nonpositive_pivot(&m),
                "{c:?}"
            );
        }
    }
}
