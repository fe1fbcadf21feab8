//! Stability reports: the readable summary, the pole map, passivity sweeps and robustness maps
//! (SVG) and the Markdown report of an [`Analysis`].

use super::chart::err;
use crate::analysis::stability::{Analysis, Passivity, RobustnessMap};

/// The readable summary.
pub fn stability_summary(a: &Analysis) -> String {
    let op = &a.operating_point;
    let v = &a.verdict;
    let mut s = format!("scenario {} — verdict: {}\n", a.scenario, v.summary);
    for m in &v.modes {
        s += &format!("  {:<28} {}: {}\n", m.mode, m.class.label(), m.reason);
    }
    s += "margins (narrowest over the stable modes):\n";
    for line in v.margins.lines() {
        s += &format!("  {line}\n");
    }
    s += &format!(
        "operating point: {}\n  d0 = {:.4} mm, v_n = {:.3e} m/s, v_t = {:.5} m/s, F_n = {:.3} N, F_t = {:.3} N\n",
        op.definition, op.depth * 1e3, op.v_n, op.v_t, op.f_n, op.f_t
    );
    for m in &a.modes {
        s += &format!(
            "\nmode {}: {}{} ({} states: {})\n",
            m.name,
            v.modes
                .iter()
                .find(|c| c.mode == m.name)
                .map_or(if m.stable { "stable" } else { "UNSTABLE" }, |c| c
                    .class
                    .label()),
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
                "  λ = {:>12.4e} {:+.4e} i 1/s  ζ = {:>7}  ω_n = {:.4e} rad/s  τ = {}\n",
                p.re,
                p.im,
                p.damping
                    .map(|z| format!("{z:.4}"))
                    .unwrap_or("— (λ = 0: marginal)".into()),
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
            s += &format!("  {}\n", gain_line(g));
        }
    }
    s += &format!("\ncommon Lyapunov function: {}\n", a.common_lyapunov_note);
    if let Some(f) = &a.adaptive {
        s += &format!("{}\n", f.note);
    }
    for p in &a.passivity {
        s += &format!(
            "passivity at the contact port: {}{}\n",
            p.note,
            match p.certified_nu {
                Some(v) => format!(
                    "; certificate verified exactly: Y(jω) + Y(jω)ᴴ ⪰ 2·({v:.3e}) I for all ω"
                ),
                None => "; no exact certificate".into(),
            }
        );
    }
    for e in &a.environment {
        s += &format!("grinding process as an environment: {}\n", e.note);
    }
    for m in &a.robustness {
        let total = m.x.len() * m.y.len();
        let contact = m.in_contact.iter().flatten().filter(|c| **c).count();
        let sat = m.saturated.iter().flatten().filter(|c| **c).count();
        for (k, mode) in m.modes.iter().enumerate() {
            let stable = m.abscissa[k].iter().flatten().filter(|v| **v < 0.0).count();
            let marginal = m.abscissa[k]
                .iter()
                .flatten()
                .filter(|v| **v == 0.0)
                .count();
            s += &format!(
                "robustness {} × {} ({mode}, gain mode {}): stable at {stable} of {total} grid \
                 points, marginal at {marginal}; in contact at {contact}, saturated at {sat}\n",
                m.x_label, m.y_label, a.robustness_gain_mode
            );
        }
    }
    s
}

/// One gain's margins: its value, the band of factors over which the mode stays stable, and the
/// narrower side in dB.
pub fn gain_line(g: &crate::analysis::stability::CriticalGain) -> String {
    use crate::number::Sig;
    let sc = &g.scale;
    let lower = match sc.lower {
        Some(l) => format!("{}× ({} {})", Sig(l, 4), Sig(l * g.value, 4), g.unit),
        None => format!("below {}×", Sig(sc.searched[0], 2)),
    };
    let upper = match sc.upper {
        Some(u) => format!("{}× ({} {})", Sig(u, 4), Sig(u * g.value, 4), g.unit),
        None => format!("beyond {}×", Sig(sc.searched[1], 2)),
    };
    let margin = match sc.margin_db() {
        Some(db) => format!("gain margin {} dB", Sig(db, 3)),
        None => "no boundary found".into(),
    };
    format!(
        "{} = {} {}: stable from {lower} to {upper}; {margin}",
        g.gain,
        Sig(g.value, 5),
        g.unit
    )
}

use plotters::style::RGBColor;

/// The robustness maps' colours.
const NO_POINT: RGBColor = RGBColor(170, 170, 170);
const MARGINAL: RGBColor = RGBColor(240, 180, 40);
const UNSTABLE: RGBColor = RGBColor(210, 60, 50);
const STABLE_CONTACT: RGBColor = RGBColor(60, 170, 80);
const STABLE_FREE: RGBColor = RGBColor(170, 225, 170);

/// A robustness map as SVG: one panel per cutting mode; green stable and in contact, pale green
/// stable out of contact, amber marginal (a zero eigenvalue), red unstable, grey no operating
/// point; a black dot where a torque
/// saturates; a cross at the scenario's own parameters.
pub fn robustness_svg(a: &Analysis, m: &RobustnessMap) -> Result<String, String> {
    use plotters::prelude::*;
    let tr = |v: f64, label: &str| {
        if label.starts_with("Λm") {
            v.log10()
        } else {
            v
        }
    };
    use super::chart::{legend, Swatch};
    super::chart::figure(
        (1200, 520),
        &format!(
            "{}: stability over {} × {} (gain mode {}), each point's operating point re-solved",
            a.scenario, m.x_label, m.y_label, a.robustness_gain_mode
        ),
        17,
        |data, strip| {
            legend(
                &strip,
                Some("colour key"),
                &[
                    ("stable, in contact".into(), Swatch::Box(STABLE_CONTACT)),
                    ("stable, out of contact".into(), Swatch::Box(STABLE_FREE)),
                    (
                        "marginal: an eigenvalue λ = 0".into(),
                        Swatch::Box(MARGINAL),
                    ),
                    ("unstable".into(), Swatch::Box(UNSTABLE)),
                    ("no operating point".into(), Swatch::Box(NO_POINT)),
                    ("a joint torque saturates".into(), Swatch::Dot(BLACK)),
                    ("the scenario's own parameters".into(), Swatch::Cross(BLACK)),
                ],
            )?;
            let panels = data.split_evenly((1, m.modes.len()));
            for (k, panel) in panels.iter().enumerate() {
                let xs: Vec<f64> = m.x.iter().map(|v| tr(*v, &m.x_label)).collect();
                let ys: Vec<f64> = m.y.iter().map(|v| tr(*v, &m.y_label)).collect();
                let dx = (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64;
                let dy = (ys[ys.len() - 1] - ys[0]) / (ys.len() - 1) as f64;
                // A Λm axis is drawn in log₁₀ Λm and labelled with Λm itself.
                let desc = |label: &str| {
                    if label.starts_with("Λm") {
                        format!("{label}, log scale")
                    } else {
                        label.to_string()
                    }
                };
                let (xl, yl) = (desc(&m.x_label), desc(&m.y_label));
                let (x_log, y_log) = (m.x_label.starts_with("Λm"), m.y_label.starts_with("Λm"));
                let tick = move |log: bool| {
                    move |v: &f64| {
                        let real = if log { 10f64.powf(*v) } else { *v };
                        crate::number::Sig(real, 2).to_string()
                    }
                };
                let (xt, yt) = (tick(x_log), tick(y_log));
                let mut c = ChartBuilder::on(panel)
                    .caption(format!("{} mode", m.modes[k]), ("sans-serif", 15))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(
                        (xs[0] - dx / 2.0)..(xs[xs.len() - 1] + dx / 2.0),
                        (ys[0] - dy / 2.0)..(ys[ys.len() - 1] + dy / 2.0),
                    )
                    .map_err(err)?;
                c.configure_mesh()
                    .x_desc(xl)
                    .y_desc(yl)
                    .x_labels(6)
                    .y_labels(8)
                    .x_label_formatter(&xt)
                    .y_label_formatter(&yt)
                    .draw()
                    .map_err(err)?;
                let mut cells = Vec::new();
                for (iy, y) in ys.iter().enumerate() {
                    for (ix, x) in xs.iter().enumerate() {
                        let v = m.abscissa[k][iy][ix];
                        let col = if v.is_nan() {
                            NO_POINT
                        } else if v == 0.0 {
                            MARGINAL
                        } else if v > 0.0 {
                            UNSTABLE
                        } else if m.in_contact[iy][ix] {
                            STABLE_CONTACT
                        } else {
                            STABLE_FREE
                        };
                        cells.push(Rectangle::new(
                            [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                            col.filled(),
                        ));
                    }
                }
                c.draw_series(cells).map_err(err)?;
                let mut dots = Vec::new();
                for (iy, y) in ys.iter().enumerate() {
                    for (ix, x) in xs.iter().enumerate() {
                        if m.saturated[iy][ix] {
                            dots.push(Circle::new((*x, *y), 2, BLACK.filled()));
                        }
                    }
                }
                c.draw_series(dots).map_err(err)?;
                let nominal = (tr(m.nominal.0, &m.x_label), tr(m.nominal.1, &m.y_label));
                c.draw_series(std::iter::once(Cross::new(
                    nominal,
                    8,
                    BLACK.stroke_width(3),
                )))
                .map_err(err)?;
            }
            Ok(())
        },
    )
}

/// The poles of every mode on symmetric-log axes (sign(x)·log₁₀(1 + |x|), ticks at the real
/// values 0, ±1, ±10, …), as SVG, the modes keyed beside the plane.
pub fn pole_map_svg(a: &Analysis) -> Result<String, String> {
    use super::chart::{legend, Swatch, SymLog};
    use plotters::prelude::*;
    let re = a.modes.iter().flat_map(|m| m.poles.iter().map(|p| p.re));
    let xmin = re.clone().fold(-1.0, f64::min);
    let xmax = re.fold(1.0, f64::max);
    let ymax = a
        .modes
        .iter()
        .flat_map(|m| m.poles.iter().map(|p| p.im.abs()))
        .fold(1.0, f64::max);
    // 10 % of room beyond the outermost pole, in the axis' own (log) measure
    let grow = |v: f64| v.signum() * (10f64.powf(1.1 * super::chart::symlog(v.abs())) - 1.0);
    super::chart::figure(
        (1000, 600),
        &format!("{}: poles of the linearised loop, every mode", a.scenario),
        20,
        |data, strip| {
            let mut c = ChartBuilder::on(&data)
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    SymLog(grow(xmin), grow(xmax)),
                    SymLog(-grow(ymax), grow(ymax)),
                )
                .map_err(err)?;
            c.configure_mesh()
                .x_desc("Re λ (1/s), symmetric log scale")
                .y_desc("Im λ (rad/s), symmetric log scale")
                .light_line_style(WHITE)
                .draw()
                .map_err(err)?;
            c.draw_series(LineSeries::new(
                [(0.0, -grow(ymax)), (0.0, grow(ymax))],
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            let colors = super::plots::MODE_COLORS;
            let mut entries = Vec::new();
            for (k, m) in a.modes.iter().enumerate() {
                let col = colors[k % colors.len()];
                let r = super::chart::ring_radius(k);
                c.draw_series(
                    m.poles
                        .iter()
                        .map(|p| Circle::new((p.re, p.im), r, col.stroke_width(2))),
                )
                .map_err(err)?;
                entries.push((m.name.clone(), Swatch::Ring(col, r)));
            }
            legend(&strip, Some("mode (stable left of the line)"), &entries)?;
            Ok(())
        },
    )
}

/// The passivity sweep of one gain mode as SVG: ½λ_min and ½λ_max of Y(jω) + Y(jω)ᴴ, normalised
/// by the peak gain, against ω on a log axis; passive where the lower curve stays on or above
/// zero. The axes reach a little beyond the sweep, so that the minimum's marker lies inside the
/// frame wherever it falls.
pub fn passivity_svg(a: &Analysis, p: &Passivity) -> Result<String, String> {
    use super::chart::{legend, Swatch};
    use plotters::prelude::*;
    let sw = &p.sweep;
    let peak = if sw.peak_gain > 0.0 {
        sw.peak_gain
    } else {
        1.0
    };
    let curve = |v: &[f64]| -> Vec<(f64, f64)> {
        sw.omega
            .iter()
            .zip(v)
            .map(|(w, f)| (*w, f / peak))
            .collect()
    };
    let (pts, top) = (curve(&sw.floor), curve(&sw.ceiling));
    let (w0, w1) = (sw.omega[0] / 1.5, sw.omega[sw.omega.len() - 1] * 1.5);
    let lo = pts.iter().chain(&top).map(|p| p.1).fold(0.0, f64::min);
    let hi = pts.iter().chain(&top).map(|p| p.1).fold(0.0, f64::max);
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let marker = (
        sw.omega_at_min
            .clamp(sw.omega[0], sw.omega[sw.omega.len() - 1]),
        sw.min / peak,
    );
    super::chart::figure(
        (1000, 520),
        &format!(
            "{}: contact port, {} gains — {}",
            a.scenario,
            p.gain_mode,
            if p.passive { "passive" } else { "NOT passive" }
        ),
        20,
        |data, strip| {
            let mut c = ChartBuilder::on(&data)
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(80)
                .build_cartesian_2d((w0..w1).log_scale(), (lo - pad)..(hi + pad))
                .map_err(err)?;
            c.configure_mesh()
                .x_desc("ω (rad/s)")
                .y_desc("½λ(Y + Yᴴ) / peak gain")
                .x_label_formatter(&|w| crate::number::Num(*w).to_string())
                .draw()
                .map_err(err)?;
            c.draw_series(LineSeries::new(
                [(w0, 0.0), (w1, 0.0)],
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            c.draw_series(LineSeries::new(top.iter().copied(), GREEN.stroke_width(2)))
                .map_err(err)?;
            c.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2)))
                .map_err(err)?;
            c.draw_series(std::iter::once(Circle::new(marker, 5, RED.stroke_width(2))))
                .map_err(err)?;
            let n = crate::number::Sig;
            legend(
                &strip,
                Some(&format!("peak gain {} (m/s)/N", n(peak, 4))),
                &[
                    (
                        "½λ_min(Y + Yᴴ): passive while ≥ 0".into(),
                        Swatch::Line(BLUE),
                    ),
                    ("½λ_max(Y + Yᴴ)".into(), Swatch::Line(GREEN)),
                    (
                        format!(
                            "minimum ν = {} (m/s)/N at ω = {} rad/s",
                            n(sw.min, 4),
                            n(sw.omega_at_min, 3)
                        ),
                        Swatch::Ring(RED, 5),
                    ),
                ],
            )?;
            Ok(())
        },
    )
}

/// The Markdown report: figures (file names beside the report), the summary, the certificates.
pub fn stability_report(a: &Analysis, figures: &[String], certificates: &[String]) -> String {
    let mut s = format!("# Stability of {}\n\n", a.scenario);
    s += "Generated by `deburr analyze`; every number below is recomputed by it. \
          See docs/stability.md for the method.\n\n";
    for f in figures {
        s += &format!("![{f}]({f})\n\n");
    }
    s += &format!("```\n{}```\n\n", stability_summary(a));
    s += &format!(
        "Certificates verified in exact rational arithmetic (proofs/certificates/): {}.\n",
        if certificates.is_empty() {
            "none".to_string()
        } else {
            certificates
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    s
}
