//! A common discrete Lyapunov function over several A_d matrices of one size, found by the SDP
//! (clarabel's PSD cone) and verified exactly at each (proofs/sampled_data.md): the robust box's
//! vertices, or the loops before and after an online gain change.

use nalgebra::DMatrix;
use num_rational::BigRational;

use super::noise::discrete_lyapunov;
use crate::analysis::exact::{decreases, rat, rat_rows, round_bits, DiscreteCertificate};
use crate::analysis::stability::{common_discrete_lyapunov, Common};

/// The common P as rationals, symmetrised, each entry rounded to `bits` significant bits (52:
/// as it is). Any P that verifies is a certificate; short entries keep the exact checks' integers
/// short.
fn rational(p: &DMatrix<f64>, bits: i32) -> Option<Vec<Vec<BigRational>>> {
    let n = p.nrows();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| rat(round_bits(0.5 * (p[(i, j)] + p[(j, i)]), bits)))
                .collect()
        })
        .collect()
}

/// Whether P (rationals) certifies A_d exactly: P ≻ 0 and P − A_dᵀ P A_d ≻ 0.
pub fn verifies(p: &[Vec<BigRational>], a: &DMatrix<f64>) -> bool {
    let Some(a_rat) = rat_rows(a) else {
        return false;
    };
    let c = DiscreteCertificate {
        a: a_rat,
        p: p.to_vec(),
        rho: BigRational::from_integer(1.into()),
    };
    p.len() == a.nrows() && decreases(&c).is_ok()
}

/// What the search for a common P over the matrices found.
#[derive(Debug, Clone, PartialEq)]
pub enum CommonOutcome {
    /// A P that verifies exactly at every matrix: every A_d in their convex hull, and any
    /// switching among them, is Schur-stable with V = xᵀPx.
    Verified(Vec<Vec<BigRational>>),
    /// The SDP's P, which does not verify exactly at the matrices marked false.
    NotVerified(Vec<Vec<BigRational>>, Vec<bool>),
    /// The SDP is infeasible: no common quadratic function exists.
    Infeasible,
    /// The SDP did not resolve.
    Unresolved(String),
    /// The nominal loop's Lyapunov equation has no positive definite solution.
    NoNominal,
    /// The nominal Lyapunov function is singular.
    SingularNominal,
    /// The SDP's P is not finite.
    NotFinite,
}

impl CommonOutcome {
    /// The outcome in words, for a report.
    pub fn describe(&self) -> String {
        match self {
            CommonOutcome::Verified(_) => "a common P verified exactly at every matrix".into(),
            CommonOutcome::NotVerified(..) => {
                "the SDP's P does not verify exactly at every matrix".into()
            }
            CommonOutcome::Infeasible => {
                "no common quadratic Lyapunov function (SDP infeasible)".into()
            }
            CommonOutcome::Unresolved(s) => format!("the SDP did not resolve ({s})"),
            CommonOutcome::NoNominal => {
                "the nominal loop's Lyapunov equation has no positive definite solution".into()
            }
            CommonOutcome::SingularNominal => "the nominal Lyapunov function is singular".into(),
            CommonOutcome::NotFinite => "the SDP's P is not finite: no common certificate".into(),
        }
    }
}

/// A common P for `mats` (each Schur-stable, one size), sought in coordinates in which the
/// nominal loop's own Lyapunov function is |v|²: v = Lᵀ w with P₀ = L Lᵀ solving
/// A₀ᵀP₀A₀ − P₀ = −I, A' = Lᵀ A L⁻ᵀ (the states' scales, m, m/s, N, N·m, differ by ten orders of
/// magnitude; in these the SDP is well conditioned). P is rounded to 30 bits first, and used as
/// found (52) if that does not verify at every matrix.
pub fn common_certificate(nominal: &DMatrix<f64>, mats: &[DMatrix<f64>]) -> CommonOutcome {
    let n = nominal.nrows();
    let Some(l) = discrete_lyapunov(&nominal.transpose(), &DMatrix::identity(n, n))
        .and_then(|p0| p0.cholesky())
        .map(|c| c.l())
    else {
        return CommonOutcome::NoNominal;
    };
    let Some(l_inv_t) = l.transpose().try_inverse() else {
        return CommonOutcome::SingularNominal;
    };
    let scaled: Vec<DMatrix<f64>> = mats.iter().map(|a| l.transpose() * a * &l_inv_t).collect();
    let p = match common_discrete_lyapunov(&scaled) {
        Common::Found(p) => &l * p * l.transpose(),
        Common::Infeasible => return CommonOutcome::Infeasible,
        Common::Unresolved(s) => return CommonOutcome::Unresolved(s),
    };
    let (Some(p30), Some(p52)) = (rational(&p, 30), rational(&p, 52)) else {
        return CommonOutcome::NotFinite;
    };
    let at: Vec<bool> = mats.iter().map(|a| verifies(&p30, a)).collect();
    if !at.contains(&false) {
        return CommonOutcome::Verified(p30);
    }
    let at: Vec<bool> = mats.iter().map(|a| verifies(&p52, a)).collect();
    if !at.contains(&false) {
        CommonOutcome::Verified(p52)
    } else {
        CommonOutcome::NotVerified(p52, at)
    }
}
