//! One stability answer per mode and overall, before the details (docs/stability.md, "Verdict").
//!
//! A mode is
//! - **unstable** if an eigenvalue has Re λ > 0 beyond round-off: it grows as e^(Re λ · t);
//! - **marginal** if the largest Re λ is 0 to round-off (within [`super::MARGINAL`] × the
//!   spectral radius): an integrator nothing feeds back, whose offset stays;
//! - **slow** if every eigenvalue decays but the slowest time constant τ = −1/max Re λ exceeds the
//!   task's duration T: stable only in name, for over the run the mode decays by e^(−T/τ) only;
//! - **stable** otherwise.
//!
//! The overall verdict is the worst over the modes, naming the modes that set it.

use serde::Serialize;

use super::Pole;

/// A mode's class, from best to worst.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    Stable,
    Slow,
    Marginal,
    Unstable,
}

impl Class {
    /// The word a report leads with.
    pub fn label(&self) -> &'static str {
        match self {
            Class::Stable => "stable",
            Class::Slow => "stable only in name",
            Class::Marginal => "MARGINAL",
            Class::Unstable => "UNSTABLE",
        }
    }
}

/// One mode's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeVerdict {
    pub mode: String,
    pub class: Class,
    /// The spectral abscissa max Re λ, 1/s (0 when marginal).
    pub abscissa_per_s: f64,
    /// The slowest decaying mode's time constant −1/max Re λ, s (stable and slow modes).
    pub slowest_time_constant_s: Option<f64>,
    /// What the class means here, with numbers and units.
    pub reason: String,
}

/// The verdict over all modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityVerdict {
    pub class: Class,
    /// The task's duration the time constants are held against, s.
    pub task_duration_s: f64,
    pub modes: Vec<ModeVerdict>,
    /// One line: the class and the modes that set it.
    pub summary: String,
    /// The margins a control engineer reads, narrowest first.
    pub margins: Margins,
}

/// The narrowest margins over the modes whose loop is stable (stable or slow).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Margins {
    /// The narrowest gain margin: the gain and mode whose boundary lies closest to the
    /// scenario's value, in dB (each gain scaled alone); None if no gain has a boundary in the
    /// search, or no mode is stable.
    pub gain: Option<GainMargin>,
    /// Per gain mode: the port's passivity index ν, (m/s)/N (≥ 0: passive).
    pub passivity: Vec<PortMargin>,
    /// The largest sample period that keeps every stable mode stable, from the sampled-data
    /// assessment (added there: [`Margins::sampling`] is None from the continuous assessment).
    pub sampling: Option<SamplingMargin>,
}

/// A gain's narrowest margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainMargin {
    pub mode: String,
    pub gain: String,
    /// 20 log₁₀ of the factor to the nearer boundary, dB.
    pub margin_db: f64,
    /// The factor on the gain at that boundary (> 1: raised, < 1: lowered).
    pub factor: f64,
}

/// A port's passivity margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PortMargin {
    pub gain_mode: String,
    /// ν = ½ min_ω λ_min(Y + Yᴴ), (m/s)/N, from the frequency sweep.
    pub nu: f64,
    /// The exactly verified lower bound on ν, (m/s)/N.
    pub certified_nu: Option<f64>,
    pub passive: bool,
}

/// The largest stable sample period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplingMargin {
    /// With the implementation's delay: every shorter period is stable too, s.
    pub period_s: f64,
    /// Whether the scan ended before the boundary (the period is a lower bound).
    pub beyond_scan: bool,
    /// The delay, samples.
    pub delay_samples: usize,
    /// The mode that sets it.
    pub mode: String,
    /// The implementation assessed (its sensor, wrist and noise).
    pub implementation: String,
}

impl Margins {
    /// The narrowest gain margin over `gains` (mode name, its class, and its gains' margins),
    /// and the ports' passivity margins.
    pub fn of(
        gains: &[(&str, Class, &[super::CriticalGain])],
        ports: &[super::Passivity],
    ) -> Margins {
        let mut gain: Option<GainMargin> = None;
        for (mode, class, gs) in gains {
            if *class > Class::Slow {
                continue;
            }
            for g in gs.iter() {
                let (Some(factor), Some(db)) = (g.scale.nearest(), g.scale.margin_db()) else {
                    continue;
                };
                if gain.as_ref().is_none_or(|m| db < m.margin_db) {
                    gain = Some(GainMargin {
                        mode: mode.to_string(),
                        gain: g.gain.clone(),
                        margin_db: db,
                        factor,
                    });
                }
            }
        }
        Margins {
            gain,
            passivity: ports
                .iter()
                .map(|p| PortMargin {
                    gain_mode: p.gain_mode.clone(),
                    nu: p.sweep.min,
                    certified_nu: p.certified_nu,
                    passive: p.passive,
                })
                .collect(),
            sampling: None,
        }
    }

    /// The margins as one line each, for a summary.
    pub fn lines(&self) -> Vec<String> {
        use crate::number::Sig;
        let mut out = Vec::new();
        out.push(match &self.gain {
            Some(g) => format!(
                "gain margin {} dB: {} {} to {}× in {}",
                Sig(g.margin_db, 3),
                g.gain,
                if g.factor > 1.0 { "raised" } else { "lowered" },
                Sig(g.factor, 4),
                g.mode
            ),
            None => "gain margin: no boundary within ×/÷ 10⁶ of any gain in a stable mode".into(),
        });
        for p in &self.passivity {
            out.push(format!(
                "passivity at the port ({}): ν = {} (m/s)/N, {}{}",
                p.gain_mode,
                Sig(p.nu, 4),
                if p.passive { "passive" } else { "NOT passive" },
                match p.certified_nu {
                    Some(c) => format!(", certified ν ≥ {}", Sig(c, 4)),
                    None => String::new(),
                }
            ));
        }
        out.push(match &self.sampling {
            Some(s) if s.period_s == 0.0 => format!(
                "largest sample period: none — {} is unstable at every period scanned, with {} \
                 sample(s) of delay ({})",
                s.mode, s.delay_samples, s.implementation
            ),
            Some(s) => format!(
                "largest sample period {}{} ms with {} sample(s) of delay (set by {}; {})",
                if s.beyond_scan { "≥ " } else { "" },
                Sig(s.period_s * 1e3, 4),
                s.delay_samples,
                s.mode,
                s.implementation
            ),
            None => "largest sample period: not assessed".into(),
        });
        out
    }
}

/// The class of a mode with eigenvalues `poles`, against a task of `duration` s.
pub fn classify(mode: &str, poles: &[Pole], duration: f64) -> ModeVerdict {
    let abscissa = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    let radius = poles.iter().map(|p| p.re.hypot(p.im)).fold(1.0, f64::max);
    let (class, abscissa, tau, reason) = if abscissa.abs() <= super::MARGINAL * radius {
        (
            Class::Marginal,
            0.0,
            None,
            "an eigenvalue λ = 0 (to round-off): a state nothing feeds back, whose offset stays"
                .to_string(),
        )
    } else if abscissa > 0.0 {
        (
            Class::Unstable,
            abscissa,
            None,
            format!(
                "λ = {abscissa:.4e} 1/s: an error grows as e^(t/{:.4e} s)",
                1.0 / abscissa
            ),
        )
    } else {
        let tau = -1.0 / abscissa;
        if tau > duration {
            (
                Class::Slow,
                abscissa,
                Some(tau),
                format!(
                    "the slowest mode's τ = {tau:.4e} s exceeds the {duration} s task: over the \
                     run it decays only to {:.1} % of its start",
                    100.0 * (-duration / tau).exp()
                ),
            )
        } else {
            (
                Class::Stable,
                abscissa,
                Some(tau),
                format!("the slowest mode's τ = {tau:.4e} s, within the {duration} s task"),
            )
        }
    };
    ModeVerdict {
        mode: mode.to_string(),
        class,
        abscissa_per_s: abscissa,
        slowest_time_constant_s: tau,
        reason,
    }
}

/// The worst of the modes' verdicts.
pub fn overall(modes: Vec<ModeVerdict>, duration: f64) -> StabilityVerdict {
    let class = modes.iter().map(|m| m.class).max().unwrap_or(Class::Stable);
    let setting: Vec<&str> = modes
        .iter()
        .filter(|m| m.class == class)
        .map(|m| m.mode.as_str())
        .collect();
    let summary = if modes.is_empty() {
        "no mode analysed".to_string()
    } else if setting.len() == modes.len() {
        format!("{} in every mode", class.label())
    } else {
        format!("{} in {}", class.label(), setting.join(", "))
    };
    StabilityVerdict {
        class,
        task_duration_s: duration,
        modes,
        summary,
        margins: Margins::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pole(re: f64, im: f64) -> Pole {
        Pole {
            re,
            im,
            damping: None,
            natural_frequency: re.hypot(im),
            time_constant: (re < 0.0).then(|| -1.0 / re),
        }
    }

    #[test]
    fn each_class_is_told_apart() {
        let c = |p: &[Pole]| classify("m", p, 10.0).class;
        assert_eq!(c(&[pole(-2.0, 0.0), pole(-1.0, 3.0)]), Class::Stable);
        assert_eq!(c(&[pole(-7.7e3, 0.0), pole(-1.18e-3, 0.0)]), Class::Slow);
        assert_eq!(c(&[pole(-6.9, 0.0), pole(1e-13, 0.0)]), Class::Marginal);
        assert_eq!(c(&[pole(-6.9, 0.0), pole(0.0, 0.0)]), Class::Marginal);
        assert_eq!(c(&[pole(-6.9, 0.0), pole(0.02, 5.0)]), Class::Unstable);
        let slow = classify("plunging", &[pole(-1.1792e-3, 0.0)], 10.0);
        assert!(slow.reason.contains("98.8 %"), "{}", slow.reason);
        let v = overall(
            vec![
                classify("a", &[pole(-1.0, 0.0)], 10.0),
                classify("b", &[pole(0.0, 0.0)], 10.0),
            ],
            10.0,
        );
        assert_eq!(v.class, Class::Marginal);
        assert_eq!(v.summary, "MARGINAL in b");
    }

    /// The narrowest margin is the boundary nearest in log scale on either side, taken over the
    /// stable and slow modes only (a marginal mode has crossed already).
    #[test]
    fn margins_pick_the_nearest_boundary_of_the_stable_modes() {
        use super::super::{CriticalGain, GainScale};
        let gain = |name: &str, lower: Option<f64>, upper: Option<f64>| CriticalGain {
            gain: name.into(),
            unit: "1/s",
            value: 1.0,
            critical_value: upper,
            lower_critical_value: lower,
            scale: GainScale {
                upper,
                lower,
                searched: [1e-6, 1e6],
            },
        };
        let (a, b, c) = (
            [
                gain("kp_n", None, Some(100.0)),
                gain("kd_n", Some(0.05), None),
            ],
            [gain("ki_t", Some(0.2), Some(1e3))],
            [gain("kf_n", None, Some(1.01))],
        );
        let modes: [(&str, Class, &[CriticalGain]); 3] = [
            ("a", Class::Stable, &a),
            ("b", Class::Slow, &b),
            ("c", Class::Marginal, &c),
        ];
        let m = Margins::of(&modes, &[]).gain.unwrap();
        assert_eq!(
            (m.mode.as_str(), m.gain.as_str(), m.factor),
            ("b", "ki_t", 0.2)
        );
        assert!((m.margin_db - 20.0 * 5f64.log10()).abs() < 1e-12);
        let lines = Margins::of(&modes[..1], &[]).lines();
        assert_eq!(lines[0], "gain margin 26 dB: kd_n lowered to 0.05× in a");
        assert!(Margins::of(&modes[2..], &[]).gain.is_none());
    }
}
