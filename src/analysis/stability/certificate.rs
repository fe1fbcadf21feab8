//! Lyapunov certificates: P = Pᵀ ≻ 0 with AᵀP + PA ≺ −2αP (decay rate α), found in floating
//! point and verified in exact rational arithmetic.

use nalgebra::{DMatrix, DVector};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{FromPrimitive, Signed, Zero};

use super::eigen_analysis;

/// A certificate: the (rational) matrix A it speaks of, P, and the certified decay rate α (1/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    pub a: Vec<Vec<BigRational>>,
    pub p: Vec<Vec<BigRational>>,
    pub alpha: BigRational,
}

/// Why a certificate does not verify.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CertificateError {
    #[error("the matrices are not square of one size")]
    Shape,
    #[error("P is not symmetric")]
    NotSymmetric,
    #[error("P is not positive definite (pivot {0} ≤ 0)")]
    PNotPositive(usize),
    #[error("−(AᵀP + PA + 2αP) is not positive definite (pivot {0} ≤ 0)")]
    NotDecreasing(usize),
    #[error("a number is not a rational \"p/q\": {0}")]
    Parse(String),
}

/// x as an exact rational; None for NaN or an infinity (which no certificate may hold).
pub(crate) fn rat(x: f64) -> Option<BigRational> {
    BigRational::from_f64(x)
}

/// Rounds to `bits` significant bits, so the certificate's numbers stay short.
pub(crate) fn round_bits(x: f64, bits: i32) -> f64 {
    if x == 0.0 || bits >= 52 {
        return x;
    }
    let e = x.abs().log2().floor() as i32 - bits;
    let s = 2f64.powi(e);
    (x / s).round() * s
}

/// Finds and verifies a certificate for a Hurwitz A, or `None` if A has an eigenvalue with
/// real part ≥ 0 or no certificate verifies. The certified decay rate is maximised over the
/// candidates α = 0.99, 0.95, 0.9, 0.75, ½, ¼, … (to 1/64) of the slowest decay rate min(−Re λ),
/// its supremum: the first whose rounded P verifies exactly is returned.
pub fn lyapunov_certificate(a: &DMatrix<f64>) -> Option<Certificate> {
    let n = a.nrows();
    let poles = eigen_analysis(a).ok()?;
    let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
    if !(slowest > 0.0) {
        return None;
    }
    let a_rat = super::passivity::rat_rows(a)?;
    let fractions = [
        0.99, 0.95, 0.9, 0.75, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625,
    ];
    for alpha in fractions.map(|f| f * slowest) {
        let shifted = a + DMatrix::identity(n, n) * alpha;
        // (I ⊗ Sᵀ + Sᵀ ⊗ I) vec(P) = −vec(I), column-major vec.
        let st = shifted.transpose();
        let mut k = DMatrix::zeros(n * n, n * n);
        for i in 0..n {
            for j in 0..n {
                for l in 0..n {
                    // (Sᵀ P)_{ij} = Σ_l Sᵀ_{il} P_{lj};  (P S)_{ij} = Σ_l P_{il} S_{lj}
                    k[(i + j * n, l + j * n)] += st[(i, l)];
                    k[(i + j * n, i + l * n)] += shifted[(l, j)];
                }
            }
        }
        let rhs = DVector::from_fn(n * n, |idx, _| if idx % n == idx / n { -1.0 } else { 0.0 });
        if let Some(v) = k.lu().solve(&rhs) {
            for bits in [30, 40, 52] {
                let p = DMatrix::from_fn(n, n, |i, j| {
                    round_bits(0.5 * (v[i + j * n] + v[j + i * n]), bits)
                });
                let (Some(p), Some(alpha)) =
                    (super::passivity::rat_rows(&p), rat(round_bits(alpha, 30)))
                else {
                    continue;
                };
                let cert = Certificate {
                    a: a_rat.clone(),
                    p,
                    alpha,
                };
                if verify_certificate(&cert).is_ok() {
                    return Some(cert);
                }
            }
        }
    }
    None
}

/// LDLᵀ by exact Gaussian elimination: the index of the first pivot ≤ 0, or `None` if the
/// symmetric matrix is positive definite.
pub(crate) fn first_nonpositive_pivot(m: &[Vec<BigRational>]) -> Option<usize> {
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
pub(crate) fn first_nonpositive_minor(m: &[Vec<BigInt>]) -> Option<usize> {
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
pub(crate) fn common_denominator(m: &[Vec<BigRational>]) -> (Vec<Vec<BigInt>>, BigInt) {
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

/// Verifies P = Pᵀ ≻ 0 and −(AᵀP + PA + 2αP) ≻ 0 exactly.
pub fn verify_certificate(c: &Certificate) -> Result<(), CertificateError> {
    let n = c.p.len();
    if c.a.len() != n || c.a.iter().chain(c.p.iter()).any(|r| r.len() != n) {
        return Err(CertificateError::Shape);
    }
    for i in 0..n {
        for j in 0..i {
            if c.p[i][j] != c.p[j][i] {
                return Err(CertificateError::NotSymmetric);
            }
        }
    }
    if let Some(k) = first_nonpositive_pivot(&c.p) {
        return Err(CertificateError::PNotPositive(k));
    }
    let two_alpha = &c.alpha * BigRational::from_integer(BigInt::from(2));
    let q: Vec<Vec<BigRational>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut s = BigRational::zero();
                    for l in 0..n {
                        s += &c.a[l][i] * &c.p[l][j] + &c.p[i][l] * &c.a[l][j];
                    }
                    s += &two_alpha * &c.p[i][j];
                    -s
                })
                .collect()
        })
        .collect();
    if let Some(k) = first_nonpositive_pivot(&q) {
        return Err(CertificateError::NotDecreasing(k));
    }
    Ok(())
}

/// A rational matrix as JSON rows of "p/q" strings.
pub(crate) fn rationals_to_json(x: &[Vec<BigRational>]) -> serde_json::Value {
    serde_json::json!(x
        .iter()
        .map(|r| r.iter().map(|v| v.to_string()).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// A rational from a JSON "p/q" string.
pub(crate) fn rational_from_json(s: &serde_json::Value) -> Result<BigRational, CertificateError> {
    let t = s
        .as_str()
        .ok_or_else(|| CertificateError::Parse(s.to_string()))?;
    t.parse::<BigRational>()
        .map_err(|_| CertificateError::Parse(t.to_string()))
}

/// A rational matrix from JSON rows of "p/q" strings.
pub(crate) fn rationals_from_json(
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

impl Certificate {
    /// As JSON: rationals as "p/q" strings, rows of matrices.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "a": rationals_to_json(&self.a),
            "p": rationals_to_json(&self.p),
            "alpha": self.alpha.to_string(),
        })
    }

    /// From the JSON of [`Certificate::to_json`].
    pub fn from_json(v: &serde_json::Value) -> Result<Self, CertificateError> {
        Ok(Certificate {
            a: rationals_from_json(&v["a"])?,
            p: rationals_from_json(&v["p"])?,
            alpha: rational_from_json(&v["alpha"])?,
        })
    }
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
