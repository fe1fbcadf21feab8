//! Stability reports: the readable summary, the pole map, passivity sweeps and robustness maps
//! (SVG) and the Markdown report of an [`Analysis`].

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
                "  λ = {:>12.4e} {:+.4e} i  ζ = {:>7}  ω_n = {:.4e} rad/s  τ = {}\n",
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
                    format!(
                        "{} {}: green stable (pale: no contact), amber marginal, red unstable, \
                         grey none",
                        a.scenario, m.modes[k]
                    ),
                    ("sans-serif", 12),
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
                    let col = if v.is_nan() {
                        RGBColor(170, 170, 170)
                    } else if v == 0.0 {
                        RGBColor(240, 180, 40)
                    } else if v > 0.0 {
                        RGBColor(210, 60, 50)
                    } else if m.in_contact[iy][ix] {
                        RGBColor(60, 170, 80)
                    } else {
                        RGBColor(170, 225, 170)
                    };
                    cells.push(Rectangle::new(
                        [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                        col.filled(),
                    ));
                }
            }
            c.draw_series(cells).map_err(|e| e.to_string())?;
            let mut dots = Vec::new();
            for (iy, y) in ys.iter().enumerate() {
                for (ix, x) in xs.iter().enumerate() {
                    if m.saturated[iy][ix] {
                        dots.push(Circle::new((*x, *y), 2, BLACK.filled()));
                    }
                }
            }
            c.draw_series(dots).map_err(|e| e.to_string())?;
            let nominal = (tr(m.nominal.0, &m.x_label), tr(m.nominal.1, &m.y_label));
            c.draw_series(std::iter::once(Cross::new(
                nominal,
                8,
                BLACK.stroke_width(3),
            )))
            .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// The poles of every mode on symmetric-log axes, as SVG.
pub fn pole_map_svg(a: &Analysis) -> Result<String, String> {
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
        let colors = super::plots::MODE_COLORS;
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

/// The passivity sweep of one gain mode as SVG: ½λ_min(Y(jω) + Y(jω)ᴴ), normalised by the peak
/// gain, against log10 ω; passive where the curve stays on or above zero.
pub fn passivity_svg(a: &Analysis, p: &Passivity) -> Result<String, String> {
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
            .map(|(w, f)| (w.log10(), f / peak))
            .collect()
    };
    let (pts, top) = (curve(&sw.floor), curve(&sw.ceiling));
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    let lo = pts.iter().chain(&top).map(|p| p.1).fold(0.0, f64::min);
    let hi = pts.iter().chain(&top).map(|p| p.1).fold(0.0, f64::max);
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut c = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{} port ({}): {}",
                    a.scenario,
                    p.gain_mode,
                    if p.passive { "passive" } else { "NOT passive" }
                ),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc("log10 ω (rad/s)")
            .y_desc(format!("½λ_min(Y+Yᴴ) / {peak:.3e} (m/s)/N"))
            .draw()
            .map_err(|e| e.to_string())?;
        c.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label("½λ_min(Y(jω)+Y(jω)ᴴ): passive while ≥ 0")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c.draw_series(LineSeries::new(top.iter().copied(), GREEN.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label("½λ_max(Y(jω)+Y(jω)ᴴ)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN));
        c.draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        c.draw_series(std::iter::once(Circle::new(
            (sw.omega_at_min.log10(), sw.min / peak),
            5,
            RED.filled(),
        )))
        .map_err(|e| e.to_string())?
        .label("minimum")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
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
