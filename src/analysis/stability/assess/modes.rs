//! Stage: one mode's own analysis from its row of the table: eigenvalues, stiffness ratio, a
//! Lyapunov certificate verified exactly, its gains' boundaries, and whether a torque saturates
//! at the operating point (docs/stability.md, "Eigenvalues", "Lyapunov certificates").

use super::gains::critical_gains;
use super::table::Entry;
use super::{rows, ModeReport};
use crate::analysis::stability::{
    eigen_analysis, lyapunov_certificate, Certificate, OperatingPoint,
};
use crate::analysis::AnalysisError;
use crate::sim::{ClosedLoop, STATES};

/// A rational as f64 (NaN if it has none).
fn float(v: &num_rational::BigRational) -> f64 {
    num_traits::ToPrimitive::to_f64(v).unwrap_or(f64::NAN)
}

/// The mode `entry` of the loop `flat` at `op`, and its certificate if one verifies.
pub(super) fn mode_report(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    entry: &Entry,
) -> Result<(ModeReport, Option<Certificate>), AnalysisError> {
    let lin = &entry.lin;
    let poles = eigen_analysis(&lin.a)?;
    let stable = poles.iter().all(|p| p.re < 0.0);
    let decays: Vec<f64> = poles.iter().filter(|p| p.re < 0.0).map(|p| -p.re).collect();
    let stiffness_ratio = (!decays.is_empty()).then(|| {
        decays.iter().cloned().fold(0.0, f64::max)
            / decays.iter().cloned().fold(f64::INFINITY, f64::min)
    });
    let cert = if stable {
        lyapunov_certificate(&lin.a)
    } else {
        None
    };
    let saturated = {
        let mut x = [0.0; STATES];
        x[..op.state.len()].copy_from_slice(&op.state);
        flat.rhs_at(
            op.t,
            &x,
            &crate::sim::Eval::on_branch(entry.gain_mode, entry.branch),
        )
        .map(|(_, aux)| aux.saturated())
        .unwrap_or(false)
    };
    let report = ModeReport {
        saturated,
        name: entry.name.clone(),
        states: lin.kept.iter().map(|&k| lin.names[k]).collect(),
        a_matrix: rows(&lin.a),
        eigenvalues: poles.iter().map(|p| [p.re, p.im]).collect(),
        stable,
        stiffness_ratio,
        lyapunov_p: cert
            .as_ref()
            .map(|c| c.p.iter().map(|r| r.iter().map(float).collect()).collect()),
        certified_decay_rate: cert.as_ref().map(|c| float(&c.alpha)),
        critical_gains: critical_gains(flat, op, entry, stable),
        poles,
    };
    Ok((report, cert))
}
