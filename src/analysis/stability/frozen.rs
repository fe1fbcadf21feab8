//! The adaptive loop at frozen estimates (proofs/adaptive_stability.md §2–§3): for each estimate
//! Λ̂m of a range, the loop with the F_d the plan makes of it held constant is run to its
//! operating point on the flat edge and linearised exactly while plunging and while retracting.
//! One quadratic Lyapunov function common to the whole family is sought (clarabel's SDP) and
//! verified in exact rationals.

use nalgebra::DMatrix;

use super::{
    common_lyapunov, linearise, operating_point, spectral_abscissa, verify_common_decay, Common,
    OperatingPoint, CONTACT_MODES,
};
use crate::sim::{ClosedLoop, RhsError, SimError, SolverOptions, STATES};

/// Why a frozen-estimate family could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrozenError {
    #[error(
        "the loop has no adaptive plan (controller.adaptation): there is no estimate to freeze"
    )]
    NotAdaptive,
    #[error("estimate Λ̂m = {value:e} m³/(s·N): must be finite and > 0")]
    BadEstimate { value: f64 },
    #[error("at the frozen estimate Λ̂m = {estimate:e} m³/(s·N): {source}")]
    Run { estimate: f64, source: SimError },
    #[error("at the frozen estimate Λ̂m = {estimate:e} m³/(s·N), {mode}: {source}")]
    Linearise {
        estimate: f64,
        mode: &'static str,
        source: RhsError,
    },
}

/// One frozen estimate: the plan's F_d, the operating point it leads to, and the spectral
/// abscissae (1/s) of the loop linearised there while plunging and while retracting.
#[derive(Debug, Clone, PartialEq)]
pub struct FrozenEstimate {
    /// Λ̂m, m³/(s·N).
    pub removal_parameter: f64,
    /// F_d = [F_n, F_t] planned from it, N (the normal part capped at the plan's limit).
    pub f_d: [f64; 2],
    pub op: OperatingPoint,
    /// [plunging, retracting], 1/s.
    pub abscissa: [f64; 2],
}

/// The family and its common Lyapunov function.
#[derive(Debug, Clone, PartialEq)]
pub struct FrozenFamily {
    pub points: Vec<FrozenEstimate>,
    /// The states the linear models keep (those that influence the others), by name.
    pub states: Vec<&'static str>,
    /// A on those states: per point, plunging then retracting.
    pub models: Vec<DMatrix<f64>>,
    /// P ≻ 0 with AᵢᵀP + PAᵢ + 2αP ≺ 0 for every model, verified exactly ([`common_decay`]);
    /// `None` where there is none.
    pub common: Option<DMatrix<f64>>,
    /// Its decay rate α, 1/s: V = ξᵀPξ decays at least as e^(−2αt) in every frozen model.
    pub decay_rate: Option<f64>,
}

/// The frozen-estimate family of `cases`, each an adaptive loop (its plant: a wheel frozen at
/// some wear, say) and a frozen estimate Λ̂m (m³/(s·N)) for its plan. Each operating point is
/// the flat-edge run with the frozen F_d to `operating_time` (s), with the options `opts` from
/// `x0`.
pub fn frozen_estimates(
    cases: &[(&ClosedLoop, f64)],
    opts: &SolverOptions,
    x0: [f64; STATES],
    operating_time: f64,
) -> Result<FrozenFamily, FrozenError> {
    let mut points = Vec::with_capacity(cases.len());
    let mut lins = Vec::with_capacity(2 * cases.len());
    for &(cl, l) in cases {
        let plan = cl.adaptation.ok_or(FrozenError::NotAdaptive)?;
        let s0 = cl.physics_map_start();
        if !(l.is_finite() && l > 0.0) {
            return Err(FrozenError::BadEstimate { value: l });
        }
        let f_d = plan.plan(cl.grinding.width, l, cl.grinding.mu);
        let mut frozen = cl.clone();
        frozen.adaptation = None;
        frozen.controller = cl.controller.with_desired_force(f_d);
        let (flat, op) = operating_point(&frozen, opts, x0, operating_time, (s0, s0 + 0.1))
            .map_err(|source| FrozenError::Run {
                estimate: l,
                source,
            })?;
        let mut abscissa = [0.0; 2];
        for (k, (mode, branch)) in CONTACT_MODES[..2].iter().enumerate() {
            let lin =
                linearise(&flat, &op, *branch, 0).map_err(|source| FrozenError::Linearise {
                    estimate: l,
                    mode,
                    source,
                })?;
            abscissa[k] = spectral_abscissa(&lin.a);
            lins.push(lin);
        }
        points.push(FrozenEstimate {
            removal_parameter: l,
            f_d: [f_d[0], f_d[1]],
            op,
            abscissa,
        });
    }
    let mut kept: Vec<usize> = lins.iter().flat_map(|l| l.kept.iter().copied()).collect();
    kept.sort();
    kept.dedup();
    let models: Vec<DMatrix<f64>> = lins
        .iter()
        .map(|l| DMatrix::from_fn(kept.len(), kept.len(), |i, j| l.full[(kept[i], kept[j])]))
        .collect();
    let (common, decay_rate) = match common_decay(&models) {
        Some((p, alpha)) => (Some(p), Some(alpha)),
        None => (None, None),
    };
    Ok(FrozenFamily {
        points,
        states: kept.iter().map(|&k| lins[0].names[k]).collect(),
        models,
        common,
        decay_rate,
    })
}

/// The largest decay rate α (1/s) that one quadratic Lyapunov function certifies for every
/// model, and that P: P ≻ 0 with AᵢᵀP + PAᵢ + 2αP ≺ 0 for all i, verified exactly in rationals
/// (proofs/adaptive_stability.md (3)). α is bisected (12 halvings) on [0, minᵢ(−abscissa(Aᵢ))),
/// each candidate the SDP of [`common_lyapunov`] on the shifted models Aᵢ + αI, its P then
/// verified against the models themselves. `None`: no P verifies even at α = 0 (the SDP is
/// infeasible, or a model is not Hurwitz).
pub fn common_decay(models: &[DMatrix<f64>]) -> Option<(DMatrix<f64>, f64)> {
    let slowest = models
        .iter()
        .map(|a| -spectral_abscissa(a))
        .fold(f64::INFINITY, f64::min);
    if models.is_empty() || !(slowest > 0.0) {
        return None;
    }
    let n = models[0].nrows();
    let d = balance(models);
    let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |i, _| 1.0 / d[i]));
    let dm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d));
    let balanced: Vec<DMatrix<f64>> = models.iter().map(|a| &dinv * a * &dm).collect();
    let found = |alpha: f64| -> Option<DMatrix<f64>> {
        let shifted: Vec<DMatrix<f64>> = balanced
            .iter()
            .map(|a| a + DMatrix::<f64>::identity(n, n) * alpha)
            .collect();
        match common_lyapunov(&shifted) {
            Common::Found(pb) => {
                let p = &dinv * pb * &dinv;
                verify_common_decay(&p, models, alpha).then_some(p)
            }
            _ => None,
        }
    };
    let mut best = (found(0.0)?, 0.0);
    let (mut lo, mut hi) = (0.0, slowest);
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        match found(mid) {
            Some(p) => {
                best = (p, mid);
                lo = mid;
            }
            None => hi = mid,
        }
    }
    Some(best)
}

/// A diagonal scaling D, powers of 2, that balances the models' rows against their columns
/// (Osborne's iteration on Σᵢ|Aᵢ|, as LAPACK's gebal): D⁻¹AᵢD has rows and columns of like size.
/// A P̃ for the scaled models is P = D⁻¹P̃D⁻¹ for the models themselves; powers of 2 keep the
/// scaling exact in floating point. The SDP needs it where the states' units differ by many
/// orders (∫e_f in N·s beside positions in m).
fn balance(models: &[DMatrix<f64>]) -> Vec<f64> {
    let n = models[0].nrows();
    let mut m = DMatrix::<f64>::zeros(n, n);
    for a in models {
        m += a.abs();
    }
    let mut d = vec![1.0f64; n];
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)]).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)]).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * (c + r) {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// The frozen-estimate check of an adaptive scenario as `deburr analyze` reports it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrozenReport {
    /// The frozen estimates as ratios Λ̂m/Λm to the plant's Λm at the operating time.
    pub ratios: Vec<f64>,
    /// The verified common decay rate, 1/s; `None`: no common quadratic Lyapunov function.
    pub decay_rate: Option<f64>,
    /// The slowest model's own decay rate min(−Re λ), 1/s.
    pub slowest_model: Option<f64>,
    pub note: String,
}

/// The ratios Λ̂m/Λm that `deburr analyze` freezes: ½ … 2, log-spaced.
pub const REPORT_RATIOS: [f64; 5] = [
    0.5,
    std::f64::consts::FRAC_1_SQRT_2,
    1.0,
    std::f64::consts::SQRT_2,
    2.0,
];

/// For a loop with an adaptive plan: the plant frozen as it is at `time` (s; its wear and
/// the material at the start of the edge), the estimates Λm × [`REPORT_RATIOS`], and their common
/// Lyapunov function (proofs/adaptive_stability.md). `None` for a loop without one.
pub fn frozen_report(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    time: f64,
) -> Option<FrozenReport> {
    cl.adaptation?;
    let mut plant = cl.clone();
    let s0 = cl.physics_map_start();
    let (m, mu) = cl.process.material(s0, cl.grinding.mu);
    plant.grinding.removal_parameter = cl.process.at(&cl.grinding, time).removal_parameter * m;
    plant.grinding.mu = mu;
    plant.process = crate::model::grinding::ProcessVariation::default();
    let l = plant.grinding.removal_parameter;
    let cases: Vec<_> = REPORT_RATIOS.iter().map(|r| (&plant, l * r)).collect();
    let head = format!(
        "adaptive plan at frozen estimates Λ̂m = ½ … 2 × the plant's Λm at t = {time:.1} s \
         ({} estimates, plunging and retracting)",
        REPORT_RATIOS.len()
    );
    Some(match frozen_estimates(&cases, opts, x0, time) {
        Ok(f) => {
            let slowest = f
                .points
                .iter()
                .flat_map(|p| p.abscissa)
                .map(|a| -a)
                .fold(f64::INFINITY, f64::min);
            FrozenReport {
                ratios: REPORT_RATIOS.to_vec(),
                decay_rate: f.decay_rate,
                slowest_model: Some(slowest),
                note: match f.decay_rate {
                    Some(a) => format!(
                        "{head}: one quadratic Lyapunov function for all {} models, decay rate \
                         α = {a:.4e} 1/s verified exactly (the slowest model's own rate is \
                         {slowest:.4e} 1/s; proofs/adaptive_stability.md)",
                        f.models.len()
                    ),
                    None if slowest > 0.0 => format!(
                        "{head}: each model is stable, but no common quadratic Lyapunov \
                         function exists (the SDP is infeasible; proofs/adaptive_stability.md)"
                    ),
                    None => format!("{head}: a frozen model is NOT stable ({slowest:.4e} 1/s)"),
                },
            }
        }
        Err(e) => FrozenReport {
            ratios: REPORT_RATIOS.to_vec(),
            decay_rate: None,
            slowest_model: None,
            note: format!("{head}: not checkable: {e}"),
        },
    })
}
