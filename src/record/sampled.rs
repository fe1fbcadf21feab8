//! Reports of the sampled-data assessment ([`SampledAnalysis`]): the readable summary with its
//! verdict first, the Markdown report, and the deployment table over several scenarios.

use crate::analysis::sampled::{
    sampled_class, Band, Limit, SampledAnalysis, SampledModeReport, SimulatedNoise, ZPole,
    CUTOFF_RANGE, PERIOD_RANGE,
};
use crate::number::Fixed;

/// Bands in words, `scale` converting into `unit`: "≤ 1 – 251 Hz, 1318 – ≥ 10000 Hz", or
/// "none in RANGE".
fn bands(b: &[Band], range: (f64, f64), scale: f64, unit: &str, digits: usize) -> String {
    if b.is_empty() {
        return format!(
            "none in {:.*} … {:.*} {unit}",
            digits,
            range.0 * scale,
            digits,
            range.1 * scale
        );
    }
    b.iter()
        .map(|b| {
            format!(
                "{}{:.*} – {}{:.*} {unit}",
                if b.lo_open { "≤ " } else { "" },
                digits,
                b.lo * scale,
                if b.hi_open { "≥ " } else { "" },
                digits,
                b.hi * scale
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A time constant in s, or "—" for none.
fn seconds(t: Option<f64>) -> String {
    t.map(|v| format!("{v:.4e} s")).unwrap_or("—".into())
}

/// Spectral radii in a list: "0.999098, 0.999036".
fn radii(r: &[f64]) -> String {
    r.iter()
        .map(|r| format!("{r:.6}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn cutoffs(b: &[Band]) -> String {
    bands(b, CUTOFF_RANGE, 1.0, "Hz", 0)
}

fn periods(b: &[Band]) -> String {
    bands(b, PERIOD_RANGE, 1e3, "ms", 3)
}

/// The values stable in every cutting mode: the intersection of their bands.
fn common_bands(a: &SampledAnalysis, get: fn(&SampledModeReport) -> &Vec<Band>) -> Vec<Band> {
    let mut acc: Option<Vec<Band>> = None;
    for m in a.modes.iter().filter(|m| cutting(m)) {
        acc = Some(match acc {
            None => get(m).clone(),
            Some(prev) => {
                let mut out = Vec::new();
                for x in &prev {
                    for y in get(m) {
                        let (lo, lo_open) = if x.lo >= y.lo {
                            (x.lo, x.lo_open)
                        } else {
                            (y.lo, y.lo_open)
                        };
                        let (hi, hi_open) = if x.hi <= y.hi {
                            (x.hi, x.hi_open)
                        } else {
                            (y.hi, y.hi_open)
                        };
                        if lo <= hi {
                            out.push(Band {
                                lo,
                                hi,
                                lo_open,
                                hi_open,
                            });
                        }
                    }
                }
                out
            }
        });
    }
    acc.unwrap_or_default()
}

/// A limit in words with its unit, `scale` converting the value into it.
fn limit(l: &Limit, scale: f64, unit: &str, digits: usize) -> String {
    match *l {
        Limit::Found(v) => format!("{:.*} {unit}", digits, v * scale),
        Limit::BeyondRange(v) => format!("beyond {:.*} {unit}", digits, v * scale),
        Limit::Never(v) => format!("none (unstable at {:.*} {unit})", digits, v * scale),
    }
}

/// What the largest pole does, in words.
fn mode_words(p: &ZPole, period: f64) -> String {
    if p.im == 0.0 && p.re < 0.0 {
        format!(
            "z = {:.4} (real, negative: the torque alternates from sample to sample, {:.0} Hz)",
            p.re,
            0.5 / period
        )
    } else if p.im == 0.0 {
        format!("z = {:.6} (real: a monotone drift)", p.re)
    } else {
        format!(
            "z = {:.4} ± {:.4}i (an oscillation at {:.1} Hz)",
            p.re,
            p.im.abs(),
            p.s_im.abs() / (2.0 * std::f64::consts::PI)
        )
    }
}

/// The implementation in one line.
fn implementation_line(a: &SampledAnalysis) -> String {
    let i = &a.implementation;
    format!(
        "{:.0} Hz (T = {} ms), delay {} sample{}, sensor {}, wrist {}, noise σ_F = {} N, σ_q = {} rad, σ_q̇ = {} rad/s{}",
        1.0 / i.sample_period_s,
        i.sample_period_s * 1e3,
        i.delay_samples,
        if i.delay_samples == 1 { "" } else { "s" },
        i.sensor,
        i.wrist,
        i.force_std_n,
        i.q_std_rad,
        i.qd_std_rad_s,
        if i.model_error {
            ", the inner loop on its own (erroneous) model"
        } else {
            ""
        }
    )
}

/// The verdict: stable in every mode, or the worst class over the modes (UNSTABLE, else
/// MARGINAL: the words of the continuous verdict) and each mode that is not stable with its
/// pole (and its class where it is not the verdict's).
pub fn sampled_verdict(a: &SampledAnalysis) -> String {
    let class = |m: &SampledModeReport| sampled_class(m.spectral_radius);
    let worst = a.modes.iter().map(class).max();
    let bad: Vec<&SampledModeReport> = a.modes.iter().filter(|m| !m.stable).collect();
    if bad.is_empty() {
        let worst = a
            .modes
            .iter()
            .map(|m| m.spectral_radius)
            .fold(0.0, f64::max);
        return format!(
            "STABLE in all {} modes (largest |z| = {worst:.9})",
            a.modes.len()
        );
    }
    let t = a.implementation.sample_period_s;
    let parts: Vec<String> = bad
        .iter()
        .map(|m| {
            // A mode of a lesser class than the verdict's says its own.
            let own = match Some(class(m)) == worst {
                true => String::new(),
                false => format!(" ({})", class(m).label()),
            };
            format!("{}{own}: {}", m.name, mode_words(&m.poles[0], t))
        })
        .collect();
    format!(
        "{} in {} of {} modes; {}",
        worst.map_or("", |c| c.label()),
        bad.len(),
        a.modes.len(),
        parts.join("; ")
    )
}

/// The verdict along the path: the worst class over the instants, and each mode's worst instant.
pub fn along_path_line(a: &SampledAnalysis) -> String {
    let Some(p) = &a.along_path else {
        return "  along the path: not assessed (the flat-edge run to its instants failed)\n"
            .into();
    };
    let mut s = format!(
        "  along the path ({}): {} while cutting, {} over every mode\n",
        p.definition,
        p.cutting.label(),
        p.overall.label()
    );
    for m in &p.modes {
        s += &format!(
            "    {}: worst max |z| = {:.6} at t = {:.3} s ({})\n",
            m.name,
            m.worst_radius,
            m.worst_t_s,
            m.class.label()
        );
    }
    s
}

/// The readable summary, verdict first.
pub fn sampled_summary(a: &SampledAnalysis, simulated: Option<&SimulatedNoise>) -> String {
    let mut s = format!(
        "sampled-data loop of {}: {}\n  implementation: {}\n  linearised at the continuous loop's operating point (t = {:.3} s)\n",
        a.scenario,
        sampled_verdict(a),
        implementation_line(a),
        a.operating_point.t
    );
    s += &along_path_line(a);
    let t = a.implementation.sample_period_s;
    for m in &a.modes {
        s += &format!(
            "\nmode {}: {} (max |z| = {:.6}; {} without delay, {} with one; {} states: {})\n",
            m.name,
            sampled_class(m.spectral_radius).label(),
            m.spectral_radius,
            stability_word(m.radius_no_delay),
            stability_word(m.radius_delayed),
            m.states.len(),
            m.states.join(", ")
        );
        for p in m.poles.iter().take(4) {
            s += &format!(
                "  z = {:>10.6} {:+.6}i  |z| = {:.6}  s = {:.4e} {:+.4e}i 1/s  ζ = {:.4}  τ = {}\n",
                p.re,
                p.im,
                p.modulus,
                p.s_re,
                p.s_im,
                p.damping,
                seconds(p.time_constant)
            );
        }
        if m.poles.len() > 4 {
            s += &format!("  … {} more poles of smaller |z|\n", m.poles.len() - 4);
        }
        match m.certified_contraction {
            Some(r) => {
                s += &format!(
                "  discrete Lyapunov certificate verified in exact arithmetic: ‖w_(k+1)‖_P ≤ {r:.6} ‖w_k‖_P\n"
            )
            }
            None if m.stable => s += "  no certificate verified\n",
            None => s += "  no certificate (unstable)\n",
        }
        s += &format!(
            "  largest T stable with every shorter one: {} without delay, {} with one sample\n",
            limit(&m.largest_period_s, 1e3, "ms", 4),
            limit(&m.largest_period_delayed_s, 1e3, "ms", 4)
        );
        s += &format!(
            "  stable sample periods: {} without delay; {} with one sample\n",
            periods(&m.period_bands),
            periods(&m.period_bands_delayed)
        );
        s += &format!(
            "  stable sensor cut-offs at T = {} ms: {}\n",
            t * 1e3,
            cutoffs(&m.cutoff_bands)
        );
        s += &format!(
            "  model error on p̂ tolerated: +{} / −{}\n",
            limit(&m.model_error_over, 100.0, "%", 1),
            limit(&m.model_error_under, 100.0, "%", 1)
        );
        if let Some(n) = &m.noise {
            s += &format!(
                "  noise at the samples: e_n RMS {} µm, F_n RMS {} N (per N of force noise: {} µm, {} N)\n",
                Fixed(n.e_n_rms_m * 1e6, 4),
                Fixed(n.f_n_rms_n, 4),
                Fixed(n.e_n_per_force_m_per_n * 1e6, 4),
                Fixed(n.f_n_per_force, 4)
            );
        }
    }
    for b in &a.robust {
        s += &format!(
            "\nrobust box {} (p̂ ± {:.0} %, Λm ×/÷ {}): vertices max |z| = [{}]; {}\n",
            b.mode,
            b.model_error * 100.0,
            b.lambda_factor,
            radii(&b.vertex_radii),
            b.note
        );
    }
    if let Some(sim) = simulated {
        s += &format!(
            "\nnoise measured in simulation (noisy − noise-free, t ≥ {} s, seed {}): e_n RMS {} µm, F_n RMS {} N\n",
            sim.from_s,
            sim.seed,
            Fixed(sim.e_n_rms_m * 1e6, 4),
            Fixed(sim.f_n_rms_n, 4)
        );
    }
    s
}

fn stability_word(r: f64) -> &'static str {
    sampled_class(r).label()
}

/// The Markdown report of one sampled assessment.
pub fn sampled_report(
    a: &SampledAnalysis,
    simulated: Option<&SimulatedNoise>,
    certificates: &[String],
    figure: Option<&str>,
) -> String {
    let mut s = format!(
        "# Sampled-data stability of {}\n\n**{}**\n\nImplementation: {}.\n\nLinearised at the continuous loop's operating point: {} (proofs/sampled_data.md).\n\n",
        a.scenario,
        sampled_verdict(a),
        implementation_line(a),
        a.operating_point.definition
    );
    s += "| mode | max \\|z\\| | no delay | one-sample delay | certified ρ | largest T, no delay | largest T, delay | stable sensor cut-offs | p̂ error tolerated (+/−) | e_n RMS | F_n RMS |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for m in &a.modes {
        s += &format!(
            "| {} | {:.6} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} |\n",
            m.name,
            m.spectral_radius,
            stability_word(m.radius_no_delay),
            stability_word(m.radius_delayed),
            m.certified_contraction
                .map(|r| format!("{r:.6}"))
                .unwrap_or("—".into()),
            limit(&m.largest_period_s, 1e3, "ms", 4),
            limit(&m.largest_period_delayed_s, 1e3, "ms", 4),
            cutoffs(&m.cutoff_bands),
            limit(&m.model_error_over, 100.0, "%", 1),
            limit(&m.model_error_under, 100.0, "%", 1),
            m.noise
                .map(|n| format!("{} µm", Fixed(n.e_n_rms_m * 1e6, 3)))
                .unwrap_or("—".into()),
            m.noise
                .map(|n| format!("{} N", Fixed(n.f_n_rms_n, 3)))
                .unwrap_or("—".into()),
        );
    }
    if !a.robust.is_empty() {
        s += "\n## Robust stability over a box\n\n| mode | p̂ error | Λm factor | vertices' max \\|z\\| | common P verified | grid points verified | |\n|---|---|---|---|---|---|---|\n";
        for b in &a.robust {
            s += &format!(
                "| {} | ± {:.0} % | ×/÷ {} | {} | {} | {} of {} | {} |\n",
                b.mode,
                b.model_error * 100.0,
                b.lambda_factor,
                radii(&b.vertex_radii),
                if b.common_verified { "yes" } else { "no" },
                b.grid_verified,
                b.grid_points,
                b.note
            );
        }
    }
    if let Some(f) = figure {
        s += &format!("\n![z-plane poles]({f})\n");
    }
    if let Some(sim) = simulated {
        s += &format!(
            "\nNoise measured in simulation (noisy − noise-free run, t ≥ {} s, seed {}): e_n RMS {} µm, F_n RMS {} N.\n",
            sim.from_s,
            sim.seed,
            Fixed(sim.e_n_rms_m * 1e6, 3),
            Fixed(sim.f_n_rms_n, 3)
        );
    }
    for m in &a.modes {
        s += &format!(
            "\n## {}\n\nStates: {}.\n\n| z | \\|z\\| | s (1/s) | ζ | τ |\n|---|---|---|---|---|\n",
            m.name,
            m.states.join(", ")
        );
        for p in &m.poles {
            s += &format!(
                "| {:.6} {:+.6}i | {:.6} | {:.4e} {:+.4e}i | {:.4} | {} |\n",
                p.re,
                p.im,
                p.modulus,
                p.s_re,
                p.s_im,
                p.damping,
                seconds(p.time_constant)
            );
        }
    }
    if !certificates.is_empty() {
        s += "\n## Certificates\n\nVerified in exact rational arithmetic: ";
        s += &certificates
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ");
        s += ".\n";
    }
    s
}

/// Whether a mode is a cutting one (the wheel in the material).
fn cutting(m: &SampledModeReport) -> bool {
    m.name.ends_with("plunging") || m.name.ends_with("retracting")
}

/// The smallest over the cutting modes of a limit that must be large (model error), with the
/// mode that sets it.
fn worst(a: &SampledAnalysis, get: impl Fn(&SampledModeReport) -> &Limit) -> Limit {
    let key = |l: &Limit| match l {
        Limit::Never(_) => f64::NEG_INFINITY,
        l => l.value(),
    };
    a.modes
        .iter()
        .filter(|m| cutting(m))
        .map(|m| *get(m))
        .min_by(|x, y| key(x).total_cmp(&key(y)))
        .unwrap_or(Limit::Never(0.0))
}

/// One row of the deployment table for a scenario's sampled assessment (at the implementation
/// it was run with), with the simulated noise RMS if measured.
pub fn deployment_row(
    a: &SampledAnalysis,
    controller: &str,
    simulated: Option<&SimulatedNoise>,
) -> String {
    let stable = |get: fn(&SampledModeReport) -> f64| {
        // Each class worse than stable, worst first, in the verdict's words, with its modes.
        use crate::analysis::stability::Class;
        let parts: Vec<String> = [Class::Unstable, Class::Marginal]
            .into_iter()
            .filter_map(|c| {
                let modes: Vec<&str> = a
                    .modes
                    .iter()
                    .filter(|m| sampled_class(get(m)) == c)
                    .map(|m| m.name.as_str())
                    .collect();
                (!modes.is_empty()).then(|| format!("**{}** ({})", c.label(), modes.join(", ")))
            })
            .collect();
        if parts.is_empty() {
            "stable".to_string()
        } else {
            parts.join(", ")
        }
    };
    let eo = worst(a, |m| &m.model_error_over);
    let eu = worst(a, |m| &m.model_error_under);
    let noise = |f: fn(&crate::analysis::sampled::NoiseGain) -> f64, scale: f64| {
        let pred: Vec<String> = ["plunging", "retracting"]
            .iter()
            .filter_map(|n| a.modes.iter().find(|m| m.name.ends_with(n)))
            .map(|m| {
                m.noise
                    .as_ref()
                    .map(|g| format!("{:.3}", f(g) * scale))
                    .unwrap_or("—".into())
            })
            .collect();
        pred.join(" / ")
    };
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | +{} / −{} | {} | {} | {} |\n",
        a.scenario,
        controller,
        stable(|m| m.radius_no_delay),
        stable(|m| m.radius_delayed),
        periods(&common_bands(a, |m| &m.period_bands)),
        periods(&common_bands(a, |m| &m.period_bands_delayed)),
        cutoffs(&common_bands(a, |m| &m.cutoff_bands)),
        limit(&eo, 100.0, "%", 0),
        limit(&eu, 100.0, "%", 0),
        noise(|g| g.e_n_rms_m, 1e6),
        simulated
            .map(|s| format!("{:.3}", s.e_n_rms_m * 1e6))
            .unwrap_or("—".into()),
        match simulated {
            Some(s) => format!("{} vs {:.3}", noise(|g| g.f_n_rms_n, 1.0), s.f_n_rms_n),
            None => noise(|g| g.f_n_rms_n, 1.0),
        }
    )
}

/// The deployment table's header.
pub const DEPLOYMENT_HEADER: &str = "| scenario | controller | at 1/T, no delay | at 1/T, one-sample delay | stable T, no delay (cutting modes) | stable T, one-sample delay (cutting modes) | stable sensor cut-offs at T (cutting modes) | p̂ error tolerated (cutting modes) | e_n RMS predicted, µm (plunging / retracting) | e_n RMS simulated, µm | F_n RMS predicted vs simulated, N |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
