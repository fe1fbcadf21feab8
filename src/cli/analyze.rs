//! `deburr analyze`: linearisation, eigenvalues, Lyapunov certificates and critical gains of a
//! scenario's closed loop, as a summary, JSON and a Markdown report with SVG pole maps.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use serde::Serialize;

use super::CliError;
use crate::analysis::stability::{
    critical_scale, eigen_analysis, linearise, lyapunov_certificate, operating_point, GainScale,
    OperatingPoint, Pole, STATE_NAMES,
};
use crate::control::{Controller, SimultaneousPF};
use crate::model::grinding::Branch;
use crate::record::write_atomic;
use crate::scenario::{self, Scenario};
use crate::sim::ClosedLoop;

/// Arguments of `deburr analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// A built-in scenario or a scenario file.
    scenario: String,
    /// Write the analysis as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write a Markdown report with SVG pole maps, and the certificates, into this directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the verified Lyapunov certificates (exact rationals, JSON) into this directory.
    #[arg(long)]
    certificates: Option<PathBuf>,
    /// Time of the operating point on the (flat-edge) run, s.
    #[arg(long, default_value_t = 5.0)]
    time: f64,
}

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

/// A gain's stability boundary in one mode.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalGain {
    pub gain: String,
    pub value: f64,
    pub critical_value: Option<f64>,
    pub scale: GainScale,
}

/// The whole analysis.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    pub scenario: String,
    pub operating_point: OperatingPoint,
    pub modes: Vec<ModeReport>,
    pub common_lyapunov_p: Option<Vec<Vec<f64>>>,
    pub dwell_time_s: Option<f64>,
    pub common_lyapunov_note: String,
    /// Per gain mode: the common quadratic Lyapunov function over the contact modes.
    pub common_by_gain_mode: Vec<CommonReport>,
    /// Stability maps of the first gain mode over Λm × μ and depth × Λm.
    pub robustness: Vec<crate::analysis::stability::RobustnessMap>,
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
    use crate::analysis::stability::{common_lyapunov, dwell_time, verify_common, Common};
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
        .filter(|(a, _)| crate::analysis::stability::spectral_abscissa(a) >= 0.0)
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

/// The gains of a P/F gain set that a critical-gain search scales, by name.
fn pf_gains(g: &SimultaneousPF) -> Vec<(&'static str, f64)> {
    vec![
        ("kp_n", g.kp[0]),
        ("kd_n", g.kd[0]),
        ("ki_n", g.ki[0]),
        ("kf_n", g.kf[0]),
        ("kfi_n", g.kfi[0]),
    ]
}

fn scaled(cl: &ClosedLoop, mode: usize, gain: &str, factor: f64) -> ClosedLoop {
    let mut c = cl.clone();
    let set = |g: &mut SimultaneousPF| match gain {
        "kp_n" => g.kp[0] *= factor,
        "kd_n" => g.kd[0] *= factor,
        "ki_n" => g.ki[0] *= factor,
        "kf_n" => g.kf[0] *= factor,
        "kfi_n" => g.kfi[0] *= factor,
        _ => {}
    };
    match &mut c.controller {
        Controller::Simultaneous(g) => set(g),
        Controller::Scheduled(s) => set(if mode == 1 {
            &mut s.force
        } else {
            &mut s.position
        }),
        _ => {}
    }
    c
}

/// Analyses a scenario (no files written).
pub fn analyze_scenario(
    sc: &Scenario,
    t: f64,
) -> Result<
    (
        Analysis,
        Vec<(String, crate::analysis::stability::Certificate)>,
    ),
    CliError,
> {
    let cl = &sc.closed_loop;
    let s0 = cl.physics_map_start();
    let s1 = s0 + 0.1;
    let sim_err = |e| CliError::Simulation {
        scenario: sc.name().to_string(),
        source: e,
    };
    let (flat, op) = operating_point(cl, &sc.options, sc.x0, t.min(sc.options.t_end), (s0, s1))
        .map_err(sim_err)?;
    let gain_modes = cl.controller.mode_names();
    let mut modes = Vec::new();
    let mut certs = Vec::new();
    let mut commons = Vec::new();
    for (gm, gname) in gain_modes.iter().enumerate() {
        commons.push(common_over_contact_modes(&flat, &op, gm, gname));
        for (cname, branch) in CONTACT_MODES {
            let name = if gain_modes.len() > 1 {
                format!("{gname}/{cname}")
            } else {
                cname.to_string()
            };
            let lin = linearise(&flat, &op, branch, gm).map_err(|_| CliError::Simulation {
                scenario: sc.name().to_string(),
                source: crate::sim::SimError::Singular { t: op.t },
            })?;
            let poles = eigen_analysis(&lin.a);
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
            let gains = match &cl.controller {
                Controller::Simultaneous(g) => pf_gains(g),
                Controller::Scheduled(s) => pf_gains(s.mode(gm)),
                _ => vec![],
            };
            for (gain, value) in gains {
                if value == 0.0 || !stable {
                    continue;
                }
                let scale = critical_scale(
                    |f| {
                        linearise(&scaled(&flat, gm, gain, f), &op, branch, gm)
                            .map(|l| l.a)
                            .unwrap_or_else(|_| DMatrix::from_element(1, 1, 1.0))
                    },
                    1e6,
                );
                critical_gains.push(CriticalGain {
                    gain: gain.to_string(),
                    value,
                    critical_value: scale.critical.map(|g| g * value),
                    scale,
                });
            }
            if let Some(c) = cert {
                certs.push((name.replace('/', "-"), c));
            }
            let saturated = {
                let mut c = flat.clone();
                c.forced_branch = Some(branch);
                let mut x = [0.0; crate::sim::STATES];
                x[..crate::sim::IMPULSE].copy_from_slice(&op.state);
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
    let robustness = vec![
        crate::analysis::stability::map_lambda_mu(&flat, &op, 0, 16),
        crate::analysis::stability::map_depth_lambda(&flat, &op, 0, 16),
    ];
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
    Ok((
        Analysis {
            scenario: sc.name().to_string(),
            operating_point: op,
            modes,
            common_lyapunov_p,
            dwell_time_s,
            common_lyapunov_note: note.join("; "),
            common_by_gain_mode: commons,
            robustness,
        },
        certs,
    ))
}

/// The readable summary.
pub fn summary_text(a: &Analysis) -> String {
    let op = &a.operating_point;
    let mut s = format!(
        "scenario {}\noperating point: {}\n  d0 = {:.4} mm, v_n = {:.3e} m/s, v_t = {:.5} m/s, F_n = {:.3} N, F_t = {:.3} N\n",
        a.scenario, op.definition, op.depth * 1e3, op.v_n, op.v_t, op.f_n, op.f_t
    );
    for m in &a.modes {
        s += &format!(
            "\nmode {}: {}{} ({} states: {})\n",
            m.name,
            if m.stable { "stable" } else { "UNSTABLE" },
            if m.saturated {
                ", a joint torque saturated at the operating point"
            } else {
                ""
            },
            m.states.len(),
            m.states.join(", ")
        );
        for p in &m.poles {
            s += &format!(
                "  λ = {:>12.4e} {:+.4e} i  ζ = {:>7.4}  ω_n = {:.4e} rad/s  τ = {}\n",
                p.re,
                p.im,
                p.damping,
                p.natural_frequency,
                p.time_constant
                    .map(|t| format!("{t:.4e} s"))
                    .unwrap_or("—".into())
            );
        }
        if let Some(r) = m.stiffness_ratio {
            s += &format!("  stiffness ratio {r:.3e}\n");
        }
        match m.certified_decay_rate {
            Some(al) => s += &format!("  Lyapunov certificate verified in exact arithmetic, decay rate α = {al:.4e} 1/s\n"),
            None if m.stable => s += "  no certificate verified\n",
            None => s += "  no certificate (unstable)\n",
        }
        for g in &m.critical_gains {
            s += &format!(
                "  critical {}: {} (scenario value {:.4e})\n",
                g.gain,
                g.critical_value
                    .map(|v| format!("{v:.4e} ({:.4}× the scenario's)", v / g.value))
                    .unwrap_or(format!("none up to {:.1e}×", g.scale.searched_to)),
                g.value
            );
        }
    }
    s += &format!("\ncommon Lyapunov function: {}\n", a.common_lyapunov_note);
    for m in &a.robustness {
        for (k, mode) in m.modes.iter().enumerate() {
            let total = m.x.len() * m.y.len();
            let stable = m.abscissa[k].iter().flatten().filter(|v| **v < 0.0).count();
            s += &format!(
                "robustness {} × {} ({mode}): stable at {stable} of {total} grid points\n",
                m.x_label, m.y_label
            );
        }
    }
    s
}

fn robustness_svg(
    a: &Analysis,
    m: &crate::analysis::stability::RobustnessMap,
) -> Result<String, String> {
    use plotters::prelude::*;
    let tr = |v: f64, label: &str| {
        if label.starts_with("Λm") {
            v.log10()
        } else {
            v
        }
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1, m.modes.len()));
        for (k, panel) in panels.iter().enumerate() {
            let xs: Vec<f64> = m.x.iter().map(|v| tr(*v, &m.x_label)).collect();
            let ys: Vec<f64> = m.y.iter().map(|v| tr(*v, &m.y_label)).collect();
            let dx = (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64;
            let dy = (ys[ys.len() - 1] - ys[0]) / (ys.len() - 1) as f64;
            let xl = if m.x_label.starts_with("Λm") {
                format!("log10 {}", m.x_label)
            } else {
                m.x_label.clone()
            };
            let yl = if m.y_label.starts_with("Λm") {
                format!("log10 {}", m.y_label)
            } else {
                m.y_label.clone()
            };
            let mut c = ChartBuilder::on(panel)
                .caption(
                    format!("{} {}: green stable, red unstable", a.scenario, m.modes[k]),
                    ("sans-serif", 16),
                )
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    (xs[0] - dx / 2.0)..(xs[xs.len() - 1] + dx / 2.0),
                    (ys[0] - dy / 2.0)..(ys[ys.len() - 1] + dy / 2.0),
                )
                .map_err(|e| e.to_string())?;
            c.configure_mesh()
                .x_desc(xl)
                .y_desc(yl)
                .draw()
                .map_err(|e| e.to_string())?;
            let mut cells = Vec::new();
            for (iy, y) in ys.iter().enumerate() {
                for (ix, x) in xs.iter().enumerate() {
                    let v = m.abscissa[k][iy][ix];
                    let col = if v < 0.0 {
                        RGBColor(60, 170, 80)
                    } else {
                        RGBColor(210, 60, 50)
                    };
                    cells.push(Rectangle::new(
                        [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                        col.filled(),
                    ));
                }
            }
            c.draw_series(cells).map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn pole_map(a: &Analysis) -> Result<String, String> {
    use plotters::prelude::*;
    let sl = |x: f64| x.signum() * (1.0 + x.abs()).log10();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let pts: Vec<(f64, f64)> = a
            .modes
            .iter()
            .flat_map(|m| m.poles.iter().map(|p| (sl(p.re), sl(p.im))))
            .collect();
        let xmax = pts.iter().map(|p| p.0.abs()).fold(1.0, f64::max) * 1.1;
        let ymax = pts.iter().map(|p| p.1.abs()).fold(1.0, f64::max) * 1.1;
        let mut c = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{}: poles (symmetric log axes, sign(x)·log10(1+|x|))",
                    a.scenario
                ),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(-xmax..xmax.max(0.5), -ymax..ymax)
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc("Re λ (1/s, symlog)")
            .y_desc("Im λ (1/s, symlog)")
            .draw()
            .map_err(|e| e.to_string())?;
        let colors = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
        for (k, m) in a.modes.iter().enumerate() {
            let col = colors[k % colors.len()];
            c.draw_series(
                m.poles
                    .iter()
                    .map(|p| Circle::new((sl(p.re), sl(p.im)), 4, col.filled())),
            )
            .map_err(|e| e.to_string())?
            .label(m.name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
        }
        c.draw_series(LineSeries::new(
            [(0.0, -ymax), (0.0, ymax)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic(path, bytes).map_err(|e| CliError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// `deburr analyze`.
pub fn run(args: &AnalyzeArgs) -> Result<String, CliError> {
    if !(args.time.is_finite() && args.time > 0.0) {
        return Err(CliError::Argument {
            field: "--time".into(),
            value: args.time.to_string(),
            rule: "must be > 0".into(),
        });
    }
    let sc = scenario::load(&args.scenario)?;
    let (analysis, certs) = analyze_scenario(&sc, args.time)?;
    let mut out = summary_text(&analysis);
    if let Some(path) = &args.json {
        write(
            path,
            (serde_json::to_string_pretty(&analysis).expect("serialisable") + "\n").as_bytes(),
        )?;
        out += &format!("wrote {}\n", path.display());
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Write {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        let svg = pole_map(&analysis).map_err(|e| CliError::Write {
            path: dir.display().to_string(),
            message: e,
        })?;
        let svg_name = format!("{}_poles.svg", sc.name());
        write(&dir.join(&svg_name), svg.as_bytes())?;
        let mut maps = String::new();
        for (k, m) in analysis.robustness.iter().enumerate() {
            let name = format!("{}_robustness_{}.svg", sc.name(), k + 1);
            let svg = robustness_svg(&analysis, m).map_err(|e| CliError::Write {
                path: name.clone(),
                message: e,
            })?;
            write(&dir.join(&name), svg.as_bytes())?;
            maps += &format!("![robustness map {}]({name})\n", k + 1);
        }
        let report = format!(
            "# Stability of {}\n\n![pole map]({svg_name})\n\n{maps}\n```\n{}```\n\nVerified certificates (proofs/certificates/): {}.\n",
            sc.name(),
            summary_text(&analysis),
            certs.iter().map(|(m, _)| format!("`{}__{m}.json`", sc.name())).collect::<Vec<_>>().join(", ")
        );
        write(
            &dir.join(format!("{}_stability.md", sc.name())),
            report.as_bytes(),
        )?;
        out += &format!("wrote the report and pole map into {}\n", dir.display());
    }
    if let Some(dir) = &args.certificates {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Write {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        for (mode, c) in &certs {
            let p = dir.join(format!("{}__{}.json", sc.name(), mode));
            let mut v = c.to_json();
            v["scenario"] = serde_json::json!(sc.name());
            v["mode"] = serde_json::json!(mode);
            write(
                &p,
                (serde_json::to_string_pretty(&v).expect("serialisable") + "\n").as_bytes(),
            )?;
        }
        out += &format!(
            "wrote {} certificates into {}\n",
            certs.len(),
            dir.display()
        );
    }
    Ok(out)
}

/// The facts the claims' `fact` checks need, by key, from analysing each scenario they name.
pub fn claim_facts(
    claims: &crate::analysis::ClaimSet,
) -> Result<std::collections::BTreeMap<String, f64>, CliError> {
    let mut facts = std::collections::BTreeMap::new();
    let mut done = std::collections::BTreeSet::new();
    for c in &claims.claim {
        let crate::analysis::Check::Fact { key, .. } = &c.check else {
            continue;
        };
        let name = key.split('/').next().unwrap_or("").to_string();
        if !done.insert(name.clone()) {
            continue;
        }
        let sc = scenario::load(&name)?;
        let (a, _) = analyze_scenario(&sc, 5.0)?;
        for m in &a.modes {
            let abscissa = m
                .poles
                .iter()
                .map(|p| p.re)
                .fold(f64::NEG_INFINITY, f64::max);
            facts.insert(format!("{name}/{}/abscissa", m.name), abscissa);
            for g in &m.critical_gains {
                if let Some(v) = g.critical_value {
                    facts.insert(format!("{name}/{}/critical:{}", m.name, g.gain), v);
                }
            }
        }
    }
    Ok(facts)
}
