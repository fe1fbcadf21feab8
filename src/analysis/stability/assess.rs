//! The whole stability assessment of one closed loop: operating point, each mode's linearisation,
//! eigenvalues, certificates and critical gains, the common Lyapunov function over contact modes,
//! passivity at the contact port, gathered in [`Analysis`] (the robustness maps are sweeps,
//! docs/stability.md).

use nalgebra::DMatrix;
use serde::Serialize;

use super::{
    critical_scale, eigen_analysis, environment_passivity, linearise, lyapunov_certificate,
    operating_point, passivity, Certificate, EnvironmentPassivity, GainScale, OperatingPoint,
    OperatingPointSpec, Passivity, PassivityCertificate, Pole, RobustnessMap, STATE_NAMES,
};
use crate::analysis::AnalysisError;
use crate::control::{Controller, Gain};
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, SolverOptions, STATES};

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

/// A gain's stability boundaries in one mode (the gain scaled alone, the operating point
/// rebalanced: [`rebalanced`]).
#[derive(Debug, Clone, Serialize)]
pub struct CriticalGain {
    /// `kp_n`, `damping_t`: the gain matrix and the axis ([`Gain::name`]).
    pub gain: String,
    /// The gain's unit.
    pub unit: &'static str,
    /// The scenario's value, in `unit`.
    pub value: f64,
    /// The value above which the loop is unstable (None: stable up to `scale.searched[1]` ×).
    pub critical_value: Option<f64>,
    /// The value below which the loop is unstable (None: stable down to `scale.searched[0]` ×).
    pub lower_critical_value: Option<f64>,
    pub scale: GainScale,
}

/// The whole analysis.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    pub scenario: String,
    /// The answer first: per mode and overall, against the task's duration.
    pub verdict: super::Verdict,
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

/// The common-Lyapunov result over the contact modes of one gain mode.
#[derive(Debug, Clone, Serialize)]
pub struct CommonReport {
    pub gain_mode: String,
    pub states: Vec<&'static str>,
    /// P ⪰ I with AᵢᵀP + PAᵢ ⪯ −I for every contact mode, verified exactly; or null.
    pub p: Option<Vec<Vec<f64>>>,
    /// When there is no common P: a dwell time guaranteeing stability under switching, s.
    pub dwell_time_s: Option<f64>,
    pub note: String,
}

/// The SDP over the contact modes of gain mode `gm`, on the union of their kept states.
fn common_over_contact_modes(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    gm: usize,
    gname: &str,
) -> CommonReport {
    use super::{common_lyapunov, dwell_time, verify_common, Common};
    let lins: Vec<_> = CONTACT_MODES
        .iter()
        .filter_map(|(_, b)| linearise(flat, op, *b, gm).ok())
        .collect();
    let mut kept: Vec<usize> = lins.iter().flat_map(|l| l.kept.iter().copied()).collect();
    kept.sort();
    kept.dedup();
    let states: Vec<&'static str> = kept.iter().map(|&k| STATE_NAMES[k]).collect();
    let mats: Vec<DMatrix<f64>> = lins
        .iter()
        .map(|l| DMatrix::from_fn(kept.len(), kept.len(), |i, j| l.full[(kept[i], kept[j])]))
        .collect();
    let unstable: Vec<&str> = mats
        .iter()
        .zip(CONTACT_MODES.iter())
        .filter(|(a, _)| super::spectral_abscissa(a) >= 0.0)
        .map(|(_, (n, _))| *n)
        .collect();
    let mut report = CommonReport {
        gain_mode: gname.to_string(),
        states,
        p: None,
        dwell_time_s: None,
        note: String::new(),
    };
    if !unstable.is_empty() {
        report.note = format!(
            "{gname}: no common Lyapunov function and no dwell time: the contact mode(s) {} are not \
             asymptotically stable on their own",
            unstable.join(", ")
        );
        return report;
    }
    match common_lyapunov(&mats) {
        Common::Found(p) if verify_common(&p, &mats) => {
            report.p = Some(rows(&p));
            report.note = format!(
                "{gname}: a common quadratic Lyapunov function over plunging, retracting and out of \
                 contact exists (clarabel SDP, verified exactly for every mode): stable under \
                 arbitrary switching between contact modes"
            );
        }
        other => {
            let certs: Vec<(DMatrix<f64>, f64)> = mats
                .iter()
                .filter_map(|a| lyapunov_certificate(a))
                .map(|c| {
                    let n = c.p.len();
                    let p = DMatrix::from_fn(n, n, |i, j| {
                        num_traits::ToPrimitive::to_f64(&c.p[i][j]).unwrap_or(f64::NAN)
                    });
                    (p, num_traits::ToPrimitive::to_f64(&c.alpha).unwrap_or(0.0))
                })
                .collect();
            report.dwell_time_s = if certs.len() == mats.len() {
                dwell_time(&certs)
            } else {
                None
            };
            report.note = format!(
                "{gname}: the SDP for a common quadratic Lyapunov function is {}; {}",
                match other {
                    Common::Infeasible => "infeasible".to_string(),
                    Common::Found(_) => "solved but its P does not verify exactly".to_string(),
                    Common::Unresolved(s) => format!("unresolved ({s})"),
                },
                match report.dwell_time_s {
                    Some(t) => format!("switching between contact modes no faster than every {t:.4e} s is stable (dwell time from the modes' certificates)"),
                    None => "no dwell time could be computed".to_string(),
                }
            );
        }
    }
    report
}

fn rows(a: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)]).collect())
        .collect()
}

/// The loop with gain `gain` of mode `mode` scaled by `factor`.
fn scaled(cl: &ClosedLoop, mode: usize, gain: Gain, factor: f64) -> ClosedLoop {
    let mut c = cl.clone();
    c.controller = cl.controller.with_gain_scaled(mode, gain, factor);
    c
}

/// The operating point of the loop with changed gains: the same state, with the integrator
/// states shifted so that the command v at the operating point is unchanged (per direction, the
/// force integral ∫e_f absorbs the change if its gain is nonzero, else ∫e_p). With integral
/// action the steady cut (X, F) does not depend on the gains, only the integrators' values do;
/// without the shift a scaled gain times the old integrator value would drive the torques into
/// saturation and report the saturation as instability. Directions without an integrator keep
/// their state (their command changes).
pub fn rebalanced(
    original: &ClosedLoop,
    changed: &ClosedLoop,
    op: &OperatingPoint,
    branch: Branch,
    gain_mode: usize,
) -> OperatingPoint {
    let command = |cl: &ClosedLoop, state: &[f64]| {
        let mut c = cl.clone();
        c.forced_branch = Some(branch);
        let mut x = [0.0; STATES];
        x[..state.len()].copy_from_slice(state);
        c.rhs(op.t, &x, gain_mode).map(|(_, aux)| aux.v).ok()
    };
    let gains = match &changed.controller {
        Controller::Simultaneous(g) => *g,
        Controller::Scheduled(s) => *s.mode(gain_mode),
        _ => return op.clone(),
    };
    let (Some(v0), Some(v1)) = (command(original, &op.state), command(changed, &op.state)) else {
        return op.clone();
    };
    let mut out = op.clone();
    for i in 0..2 {
        let dv = v1[i] - v0[i];
        if gains.kfi[i] != 0.0 {
            out.state[4 + 2 + i] -= dv / gains.kfi[i];
        } else if gains.ki[i] != 0.0 {
            out.state[4 + i] -= dv / gains.ki[i];
        }
    }
    out
}

/// Assesses the stability of a closed loop started at `x0` and integrated with `opts` (no files
/// written), at the operating point `time` seconds into the flat-edge run (clamped to the run's
/// end; 5 s in `deburr analyze`). `name` labels the analysis. This is the continuous, ideal loop of the thesis: a
/// digital implementation the loop may carry is left out here (it is assessed by
/// [`crate::analysis::sampled::assess_sampled`]).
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
    let gain_modes = cl.controller.mode_names();
    let mut modes = Vec::new();
    let mut certs = Certificates::default();
    let mut commons = Vec::new();
    let mut ports = Vec::new();
    for (gm, gname) in gain_modes.iter().enumerate() {
        commons.push(common_over_contact_modes(&flat, &op, gm, gname));
        let (port, pcert) = passivity(&flat, &op, gm, gname)?;
        if let Some(c) = pcert {
            certs.passivity.push((format!("port-{gname}"), c));
        }
        ports.push(port);
        for (cname, branch) in CONTACT_MODES {
            let name = if gain_modes.len() > 1 {
                format!("{gname}/{cname}")
            } else {
                cname.to_string()
            };
            let lin = linearise(&flat, &op, branch, gm)
                .map_err(|_| AnalysisError::Singular { t: op.t })?;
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
            let lyapunov_p = cert.as_ref().map(|c| {
                c.p.iter()
                    .map(|r| {
                        r.iter()
                            .map(|v| num_traits::ToPrimitive::to_f64(v).unwrap_or(f64::NAN))
                            .collect()
                    })
                    .collect()
            });
            let certified_decay_rate = cert
                .as_ref()
                .and_then(|c| num_traits::ToPrimitive::to_f64(&c.alpha));
            let mut critical_gains = Vec::new();
            for (gain, value) in cl.controller.gains(gm) {
                if !stable {
                    continue;
                }
                let scale = critical_scale(
                    |f| {
                        let c = scaled(&flat, gm, gain, f);
                        let o = rebalanced(&flat, &c, &op, branch, gm);
                        linearise(&c, &o, branch, gm)
                            .map(|l| l.a)
                            .unwrap_or_else(|_| DMatrix::from_element(1, 1, 1.0))
                    },
                    1e6,
                );
                critical_gains.push(CriticalGain {
                    gain: gain.name(),
                    unit: gain.kind.unit(),
                    value,
                    critical_value: scale.upper.map(|g| g * value),
                    lower_critical_value: scale.lower.map(|g| g * value),
                    scale,
                });
            }
            if let Some(c) = cert {
                certs.lyapunov.push((name.replace('/', "-"), c));
            }
            let saturated = {
                let mut c = flat.clone();
                c.forced_branch = Some(branch);
                let mut x = [0.0; STATES];
                x[..op.state.len()].copy_from_slice(&op.state);
                c.rhs(op.t, &x, gm)
                    .map(|(_, aux)| aux.saturated())
                    .unwrap_or(false)
            };
            modes.push(ModeReport {
                saturated,
                name,
                states: lin.kept.iter().map(|&k| STATE_NAMES[k]).collect(),
                a_matrix: rows(&lin.a),
                eigenvalues: poles.iter().map(|p| [p.re, p.im]).collect(),
                poles,
                stable,
                stiffness_ratio,
                lyapunov_p,
                certified_decay_rate,
                critical_gains,
            });
        }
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
        .map(|(m, v)| (m.name.clone(), v.class, m.critical_gains.clone()))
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
