//! The adaptive loop at frozen estimates (proofs/adaptive_stability.md §2–§3): for each estimate
//! Λ̂m of a range, the loop with the F_d the plan makes of it held constant is run to its
//! operating point on the flat edge and linearised exactly while plunging and while retracting.
//! One quadratic Lyapunov function common to the whole family is sought (clarabel's SDP) and
//! verified in exact rationals.

use nalgebra::DMatrix;

use super::{
    common_lyapunov, linearise, operating_point, spectral_abscissa, verify_common, Common,
    OperatingPoint, CONTACT_MODES, STATE_NAMES,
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
    /// P ⪰ I with AᵢᵀP + PAᵢ ⪯ −I for every model, as the SDP returned it.
    pub common: Option<DMatrix<f64>>,
    /// Whether P ≻ 0 and AᵢᵀP + PAᵢ ≺ 0 hold exactly, in rationals, for every model.
    pub verified: bool,
    /// With a verified P: the decay rate of V = ξᵀPξ it guarantees for every frozen model,
    /// α = minᵢ λ_min(−(AᵢᵀP + PAᵢ))/λ_max(P), 1/s (floating point).
    pub decay_rate: Option<f64>,
}

/// The frozen-estimate family of the adaptive loop `cl` at the estimates `estimates`
/// (m³/(s·N)), each operating point the flat-edge run with the frozen F_d to `operating_time`
/// (s) with the options `opts` from `x0`.
pub fn frozen_estimates(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    operating_time: f64,
    estimates: &[f64],
) -> Result<FrozenFamily, FrozenError> {
    let plan = cl.adaptation.ok_or(FrozenError::NotAdaptive)?;
    let s0 = cl.physics_map_start();
    let mut points = Vec::with_capacity(estimates.len());
    let mut lins = Vec::with_capacity(2 * estimates.len());
    for &l in estimates {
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
    let stable = models.iter().all(|a| spectral_abscissa(a) < 0.0);
    let common = match stable.then(|| common_lyapunov(&models)) {
        Some(Common::Found(p)) => Some(p),
        _ => None,
    };
    let verified = common.as_ref().is_some_and(|p| verify_common(p, &models));
    let decay_rate = common
        .as_ref()
        .filter(|_| verified)
        .map(|p| lyapunov_decay_rate(p, &models));
    Ok(FrozenFamily {
        points,
        states: kept.iter().map(|&k| STATE_NAMES[k]).collect(),
        models,
        common,
        verified,
        decay_rate,
    })
}

/// α = minᵢ λ_min(Qᵢ)/λ_max(P) with Qᵢ = −(AᵢᵀP + PAᵢ): V̇ = −ξᵀQᵢξ ≤ −α V for V = ξᵀPξ
/// (proofs/adaptive_stability.md (3)), 1/s.
pub fn lyapunov_decay_rate(p: &DMatrix<f64>, models: &[DMatrix<f64>]) -> f64 {
    let sym = |m: DMatrix<f64>| 0.5 * (&m + m.transpose());
    let p_max = sym(p.clone()).symmetric_eigenvalues().max();
    models
        .iter()
        .map(|a| {
            let q = -(a.transpose() * p + p * a);
            sym(q).symmetric_eigenvalues().min() / p_max
        })
        .fold(f64::INFINITY, f64::min)
}
