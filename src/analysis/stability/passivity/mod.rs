//! Passivity of the controlled manipulator at the contact port (Colgate and Hogan, cited in
//! chapter I): is the port admittance Y(s), from the force F_env the environment exerts on the
//! tool to the tool's velocity, positive real?
//!
//! Y(s) = C (sI − A)⁻¹ B + D comes from the exact linearisation out of contact (the grinding
//! force removed, the environment replaced by the port input). Its passivity index
//! ν = ½ min_ω λ_min(Y(jω) + Y(jω)ᴴ) ((m/s)/N) is found twice: by a frequency sweep, and by the
//! KYP lemma as an SDP (clarabel's PSD cone),
//!   maximise ν subject to [AᵀP + PA, PB − Cᵀ; BᵀP − C, 2νI − (D + Dᵀ)] ⪯ 0,  P ⪰ 0.
//! The port is passive iff ν ≥ 0 (with A stable). A certificate fixes a rational ν_c just below ν
//! and a rational P for which the matrix above is negative definite, verified exactly: it proves
//! Y(jω) + Y(jω)ᴴ ⪰ 2ν_c I at every frequency.

mod environment;
mod kyp;
mod port;
mod sweep;

pub use crate::analysis::exact::{verify_passivity, PassivityCertificate};
pub use environment::{environment_passivity, impedance_floor, EnvironmentPassivity};
pub use kyp::kyp;
pub use port::{port_force_at, port_model, PortModel};
pub use sweep::{sweep, FrequencySweep};

use serde::Serialize;

use super::{eigen_analysis, OperatingPoint};
use crate::analysis::AnalysisError;
use crate::sim::ClosedLoop;

/// The passivity assessment of one gain mode's port.
#[derive(Debug, Clone, Serialize)]
pub struct Passivity {
    pub gain_mode: String,
    /// States of the minimal realisation (a linear combination of these task-space states).
    pub full_states: Vec<&'static str>,
    pub minimal_order: usize,
    /// Eigenvalues of the minimal realisation, [re, im] (1/s).
    pub poles: Vec<[f64; 2]>,
    /// The sweep: ν(ω) and its minimum.
    pub sweep: FrequencySweep,
    /// ν from the KYP SDP, (m/s)/N; None if the SDP did not solve.
    pub nu_sdp: Option<f64>,
    /// The exactly verified bound: Y(jω) + Y(jω)ᴴ ⪰ 2ν_c I, (m/s)/N.
    pub certified_nu: Option<f64>,
    /// |ν_sdp − ν_sweep| ≤ 1e-3 · peak gain.
    pub sdp_agrees_with_sweep: bool,
    pub passive: bool,
    pub note: String,
}

/// Relative tolerance of the verdict: ν ≥ −TOL · peak gain counts as passive (round-off).
pub const TOL: f64 = 1e-9;

/// Assesses the port of gain mode `mode` (named `name`) at the operating point.
pub fn passivity(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    mode: usize,
    name: &str,
) -> Result<(Passivity, Option<PassivityCertificate>), AnalysisError> {
    let full = port_model(flat, op, mode).map_err(|_| AnalysisError::Singular { t: op.t })?;
    let m = full.minimal();
    let poles = eigen_analysis(&m.a)?;
    let stable = poles.iter().all(|p| p.re < 0.0);
    let sw = sweep(&m, 100);
    let (nu_sdp, cert) = if stable { kyp(&m, &sw) } else { (None, None) };
    let tol = TOL * sw.peak_gain;
    let passive = stable && sw.min >= -tol && nu_sdp.is_none_or(|v| v >= -1e-6 * sw.peak_gain);
    let agrees = nu_sdp.is_some_and(|v| (v - sw.min.min(0.0)).abs() <= 1e-3 * sw.peak_gain);
    let note = if m.order() == 0 && m.d.iter().all(|v| *v == 0.0) {
        format!(
            "{name}: the port admittance is identically zero: with ideal force compensation in the \
             inner loop and no force feedback, a contact force does not move the tool (an \
             infinitely stiff, lossless port): passive, trivially"
        )
    } else if !stable {
        format!(
            "{name}: the port model (out of contact) is not asymptotically stable \
             (largest Re λ = {:.4e} 1/s): not passive in the strict sense the KYP certificate needs",
            poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
        )
    } else if passive {
        format!(
            "{name}: the port admittance is positive real: min_ω ½λ_min(Y + Yᴴ) = {:.3e} (m/s)/N \
             (sweep), {} (KYP SDP); the manipulator is stable in contact with any passive \
             environment (Colgate and Hogan)",
            sw.min,
            nu_sdp
                .map(|v| format!("{v:.3e} (m/s)/N"))
                .unwrap_or("—".into())
        )
    } else {
        format!(
            "{name}: NOT passive: ½λ_min(Y(jω) + Y(jω)ᴴ) = {:.3e} (m/s)/N at ω = {:.4e} rad/s \
             (sweep; KYP SDP: {}): at that frequency the port returns energy, so some passive \
             environment destabilises the loop",
            sw.min,
            sw.omega_at_min,
            nu_sdp
                .map(|v| format!("{v:.3e} (m/s)/N"))
                .unwrap_or("—".into())
        )
    };
    Ok((
        Passivity {
            gain_mode: name.to_string(),
            full_states: super::state_names(flat).to_vec(),
            minimal_order: m.order(),
            poles: poles.iter().map(|p| [p.re, p.im]).collect(),
            nu_sdp,
            certified_nu: cert.as_ref().map(|c| c.nu_physical()),
            sdp_agrees_with_sweep: agrees,
            passive,
            note,
            sweep: sw,
        },
        cert,
    ))
}
