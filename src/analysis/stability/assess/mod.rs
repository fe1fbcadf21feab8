//! The whole stability assessment of one closed loop: operating point, each mode's linearisation,
//! eigenvalues, certificates and critical gains, the common Lyapunov function over contact modes,
//! passivity at the contact port, gathered in [`Analysis`] (the robustness maps are sweeps,
//! docs/stability.md).

use nalgebra::DMatrix;
use serde::Serialize;

mod gains;
mod modes;
mod resets;
mod switching;
mod table;

pub use gains::{rebalanced, CriticalGain};
pub use switching::CommonReport;

use super::{
    environment_passivity, operating_point, passivity, Certificate, EnvironmentPassivity,
    OperatingPoint, OperatingPointSpec, Passivity, PassivityCertificate, Pole, RobustnessMap,
};
use crate::analysis::AnalysisError;
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, SolverOptions, STATES};
use modes::mode_report;
use switching::common_over_contact_modes;
use table::linearisations;

/// The contact modes of (2.17) that a linearisation holds.
pub const CONTACT_MODES: [(&str, Branch); 3] = [
    ("plunging", Branch::PLUNGING),
    ("retracting", Branch::RETRACTING),
    ("out_of_contact", Branch::OUT_OF_CONTACT),
];

/// One mode's analysis.
#[derive(Debug, Clone, Serialize)]
pub struct ModeReport {
    pub name: String,
    pub states: Vec<&'static str>,
    pub a_matrix: Vec<Vec<f64>>,
    pub eigenvalues: Vec<[f64; 2]>,
    pub poles: Vec<Pole>,
    pub stable: bool,
    /// max |Re λ| / min |Re λ| over the eigenvalues with Re λ < 0.
    pub stiffness_ratio: Option<f64>,
    pub lyapunov_p: Option<Vec<Vec<f64>>>,
    /// The certified decay rate α (1/s): AᵀP + PA ≺ −2αP, verified exactly.
    pub certified_decay_rate: Option<f64>,
    pub critical_gains: Vec<CriticalGain>,
    /// Whether a joint torque is at its limit at the operating point in this mode (the inner
    /// loop's cancellation, and with it (3.5), is then lost).
    pub saturated: bool,
}

/// The whole analysis.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    pub scenario: String,
    /// The answer first: per mode and overall, against the task's duration.
    pub verdict: super::StabilityVerdict,
    pub operating_point: OperatingPoint,
    pub modes: Vec<ModeReport>,
    pub common_lyapunov_p: Option<Vec<Vec<f64>>>,
    pub dwell_time_s: Option<f64>,
    pub common_lyapunov_note: String,
    /// Per gain mode: the common quadratic Lyapunov function over the contact modes.
    pub common_by_gain_mode: Vec<CommonReport>,
    /// Passivity at the contact port, per gain mode.
    pub passivity: Vec<Passivity>,
    /// Passivity of the linearised grinding process, per cutting mode.
    pub environment: Vec<EnvironmentPassivity>,
    /// Stability maps over Λm × μ, depth × Λm and traverse speed × Λm, each point's operating
    /// point re-solved, linearised in gain mode `robustness_gain_mode`. Empty from [`assess`]:
    /// the maps are sweeps over the scenario, added above (docs/stability.md).
    pub robustness: Vec<RobustnessMap>,
    pub robustness_gain_mode: String,
    /// With an adaptive plan: the loop at frozen estimates (proofs/adaptive_stability.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<super::FrozenReport>,
}

/// The certificates an assessment found, each verified exactly, by mode name.
#[derive(Debug, Clone, Default)]
pub struct Certificates {
    pub lyapunov: Vec<(String, Certificate)>,
    pub passivity: Vec<(String, PassivityCertificate)>,
}

pub(super) fn rows(a: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)]).collect())
        .collect()
}

/// Assesses the stability of a closed loop started at `x0` and integrated with `opts` (no files
/// written), at the operating point `time` seconds into the flat-edge run (clamped to the run's
/// end; 5 s in `deburr analyze`). `name` labels the analysis. This is the continuous, ideal loop
/// of the thesis: a digital implementation the loop may carry is left out here (it is assessed
/// by [`crate::analysis::sampled::assess_sampled`]).
///
/// A pipeline of stages over one table: the operating point; every (gain mode, contact mode)
/// linearised once (`table.rs`); per row its eigenvalues, certificate and gains' boundaries
/// (`modes.rs`, `gains.rs`); per gain mode the common Lyapunov function over its rows
/// (`switching.rs`) and the port's passivity; the process as an environment; the verdict and
/// margins; the adaptive plan at frozen estimates.
pub fn assess(
    name: &str,
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    time: f64,
) -> Result<(Analysis, Certificates), AnalysisError> {
    let mut ideal = cl.clone();
    ideal.implementation = None;
    let cl = &ideal;
    let spec = OperatingPointSpec::of_run(cl, opts, x0, time);
    let (flat, op) = operating_point(cl, opts, x0, spec.t, spec.s_range)?;
    let table = linearisations(&flat, &op)?;
    let gain_modes = cl.controller.mode_names();
    let mut certs = Certificates::default();
    let mut modes = Vec::new();
    for entry in &table {
        let (report, cert) = mode_report(&flat, &op, entry)?;
        if let Some(c) = cert {
            certs.lyapunov.push((entry.name.replace('/', "-"), c));
        }
        modes.push(report);
    }
    let mut commons = Vec::new();
    let mut ports = Vec::new();
    for (gm, gname) in gain_modes.iter().enumerate() {
        let rows: Vec<&table::Entry> = table.iter().filter(|e| e.gain_mode == gm).collect();
        commons.push(common_over_contact_modes(&rows, gname));
        let (port, pcert) = passivity(&flat, &op, gm, gname)?;
        if let Some(c) = pcert {
            certs.passivity.push((format!("port-{gname}"), c));
        }
        ports.push(port);
    }
    let single = commons.len() == 1;
    let common_lyapunov_p = if single { commons[0].p.clone() } else { None };
    let dwell_time_s = if single {
        commons[0].dwell_time_s
    } else {
        None
    };
    let mut note: Vec<String> = commons.iter().map(|c| c.note.clone()).collect();
    if !single {
        note.push(
            "across gain modes the schedule resets the integrators at every switch, so the \
             gain modes have different state spaces: no common function is sought across them"
                .to_string(),
        );
        if let Some(s) = cl.controller.schedule() {
            note.extend(resets::across_gain_modes(&table, &certs.lyapunov, s));
        }
    }
    let environment: Vec<EnvironmentPassivity> = [
        ("plunging", Branch::PLUNGING),
        ("retracting", Branch::RETRACTING),
    ]
    .iter()
    .map(|(n, b)| environment_passivity(&flat, &op, *b, n))
    .collect();
    let mut verdict = super::overall(
        modes
            .iter()
            .map(|m| super::classify(&m.name, &m.poles, opts.t_end))
            .collect(),
        opts.t_end,
    );
    let gains: Vec<_> = modes
        .iter()
        .zip(&verdict.modes)
        .map(|(m, v)| (m.name.as_str(), v.class, &m.critical_gains[..]))
        .collect();
    verdict.margins = super::Margins::of(&gains, &ports);
    Ok((
        Analysis {
            verdict,
            scenario: name.to_string(),
            operating_point: op,
            modes,
            common_lyapunov_p,
            dwell_time_s,
            common_lyapunov_note: note.join("; "),
            common_by_gain_mode: commons,
            passivity: ports,
            environment,
            robustness_gain_mode: gain_modes[0].to_string(),
            robustness: Vec::new(),
            adaptive: super::frozen_report(cl, opts, x0, spec.t),
        },
        certs,
    ))
}
