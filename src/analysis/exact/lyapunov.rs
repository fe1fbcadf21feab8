//! Lyapunov certificates, continuous and discrete, found by one search ([`super::search`]) in
//! floating point and verified in exact rational arithmetic:
//! - continuous: P = Pᵀ ≻ 0 with AᵀP + PA ≺ −2αP (decay rate α, 1/s);
//! - discrete: P = Pᵀ ≻ 0 with A_dᵀ P A_d ≺ ρ² P (contraction ρ < 1 per period;
//!   proofs/sampled_data.md).

use nalgebra::DMatrix;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::rational::{
    common_denominator, first_nonpositive_minor, first_nonpositive_pivot, rat, rat_rows,
    rational_from_json, rationals_from_json, rationals_to_json, round_bits,
};
use super::search::{continuous_operator, discrete_operator, search};
use crate::analysis::stability::eigen_analysis;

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

/// Finds and verifies a certificate for a Hurwitz A, or `None` if A has an eigenvalue with
/// real part ≥ 0 or no certificate verifies. The certified decay rate is maximised over the
/// candidates α = 0.99, 0.95, 0.9, 0.75, ½, ¼, … (to 1/64) of the slowest decay rate min(−Re λ),
/// its supremum: the first whose rounded P verifies exactly is returned. P solves
/// (A + αI)ᵀP + P(A + αI) = −I.
pub fn lyapunov_certificate(a: &DMatrix<f64>) -> Option<Certificate> {
    let n = a.nrows();
    let poles = eigen_analysis(a).ok()?;
    let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
    if !(slowest > 0.0) {
        return None;
    }
    let a_rat = rat_rows(a)?;
    let fractions = [
        0.99, 0.95, 0.9, 0.75, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625,
    ];
    search(
        n,
        fractions.map(|f| f * slowest),
        |alpha| continuous_operator(&(a + DMatrix::identity(n, n) * alpha)),
        |p, alpha| {
            let cert = Certificate {
                a: a_rat.clone(),
                p,
                alpha: rat(round_bits(alpha, 30))?,
            };
            verify_certificate(&cert).is_ok().then_some(cert)
        },
    )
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

/// A discrete certificate: the (rational) matrix A_d it speaks of, P, and the certified
/// contraction ρ: ‖w_(k+1)‖_P ≤ ρ ‖w_k‖_P.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteCertificate {
    pub a: Vec<Vec<BigRational>>,
    pub p: Vec<Vec<BigRational>>,
    pub rho: BigRational,
}

/// Why a discrete certificate does not verify.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DiscreteCertificateError {
    #[error("the matrices are not square of one size")]
    Shape,
    #[error("P is not symmetric")]
    NotSymmetric,
    #[error("ρ = {0} is not in (0, 1)")]
    NotContracting(String),
    #[error("P is not positive definite (pivot {0} ≤ 0)")]
    PNotPositive(usize),
    #[error("ρ²P − A_dᵀ P A_d is not positive definite (pivot {0} ≤ 0)")]
    NotDecreasing(usize),
    #[error("a number is not a rational \"p/q\": {0}")]
    Parse(String),
}

/// Finds and verifies a certificate for a Schur-stable A_d (max |z| < 1), or `None`. The
/// certified contraction is the smallest of ρ = r + f (1 − r) for f = 0.01, 0.05, 0.1, 0.25, ½,
/// 0.9, 0.99 (r = max |z|, its infimum) whose rounded P verifies exactly; P solves
/// (A_d/ρ)ᵀ P (A_d/ρ) − P = −I.
pub fn discrete_certificate(a: &DMatrix<f64>) -> Option<DiscreteCertificate> {
    let n = a.nrows();
    let r = crate::analysis::sampled::spectral_radius(a);
    if !(r < 1.0) {
        return None;
    }
    let a_rat = rat_rows(a)?;
    let rhos = [0.01, 0.05, 0.1, 0.25, 0.5, 0.9, 0.99]
        .map(|f| round_bits(r + f * (1.0 - r), 30).min(1.0 - 1e-12));
    search(
        n,
        rhos,
        |rho| discrete_operator(&(a / rho)),
        |p, rho| {
            let cert = DiscreteCertificate {
                a: a_rat.clone(),
                p,
                rho: rat(rho)?,
            };
            verify_discrete(&cert).is_ok().then_some(cert)
        },
    )
}

/// Verifies P = Pᵀ ≻ 0, 0 < ρ < 1 and ρ²P − A_dᵀ P A_d ≻ 0 exactly.
pub fn verify_discrete(c: &DiscreteCertificate) -> Result<(), DiscreteCertificateError> {
    let n = c.p.len();
    if c.a.len() != n || c.a.iter().chain(c.p.iter()).any(|r| r.len() != n) {
        return Err(DiscreteCertificateError::Shape);
    }
    for i in 0..n {
        for j in 0..i {
            if c.p[i][j] != c.p[j][i] {
                return Err(DiscreteCertificateError::NotSymmetric);
            }
        }
    }
    if !(c.rho.is_positive() && c.rho < BigRational::one()) {
        return Err(DiscreteCertificateError::NotContracting(c.rho.to_string()));
    }
    decreases(c)
}

/// P = Pᵀ ≻ 0 and ρ²P − A_dᵀ P A_d ≻ 0 exactly, for any ρ > 0 (ρ = 1: the strict decrease that a
/// common Lyapunov function over several A_d proves). Shapes and symmetry are the caller's.
pub fn decreases(c: &DiscreteCertificate) -> Result<(), DiscreteCertificateError> {
    let n = c.p.len();
    // In integers: A = Ā/a, P = P̄/p, ρ = r̄/r, so that
    // (ρ²P − AᵀPA) · p a² r² = r̄² a² P̄ − r² Āᵀ P̄ Ā, a positive multiple.
    let (pn, _) = common_denominator(&c.p);
    if let Some(k) = first_nonpositive_minor(&pn) {
        return Err(DiscreteCertificateError::PNotPositive(k));
    }
    let (an, ad) = common_denominator(&c.a);
    let (rn, rd) = (c.rho.numer().clone(), c.rho.denom().clone());
    // P̄ Ā.
    let pa: Vec<Vec<BigInt>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut s = BigInt::zero();
                    for l in 0..n {
                        if !an[l][j].is_zero() {
                            s += &pn[i][l] * &an[l][j];
                        }
                    }
                    s
                })
                .collect()
        })
        .collect();
    let lead = &rn * &rn * &ad * &ad;
    let tail = &rd * &rd;
    let q: Vec<Vec<BigInt>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut s = BigInt::zero();
                    for l in 0..n {
                        if !an[l][i].is_zero() {
                            s += &an[l][i] * &pa[l][j];
                        }
                    }
                    &lead * &pn[i][j] - &tail * s
                })
                .collect()
        })
        .collect();
    if let Some(k) = first_nonpositive_minor(&q) {
        return Err(DiscreteCertificateError::NotDecreasing(k));
    }
    Ok(())
}

impl DiscreteCertificate {
    /// As JSON: rationals as "p/q" strings, rows of matrices.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "kind": "discrete_lyapunov",
            "a_d": rationals_to_json(&self.a),
            "p": rationals_to_json(&self.p),
            "rho": self.rho.to_string(),
        })
    }

    /// From the JSON of [`DiscreteCertificate::to_json`].
    pub fn from_json(v: &serde_json::Value) -> Result<Self, DiscreteCertificateError> {
        let parse = |e| match e {
            CertificateError::Parse(s) => DiscreteCertificateError::Parse(s),
            _ => DiscreteCertificateError::Shape,
        };
        Ok(DiscreteCertificate {
            a: rationals_from_json(&v["a_d"]).map_err(parse)?,
            p: rationals_from_json(&v["p"]).map_err(parse)?,
            rho: rational_from_json(&v["rho"]).map_err(parse)?,
        })
    }
}
