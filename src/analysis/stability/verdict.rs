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
pub struct Verdict {
    pub class: Class,
    /// The task's duration the time constants are held against, s.
    pub task_duration_s: f64,
    pub modes: Vec<ModeVerdict>,
    /// One line: the class and the modes that set it.
    pub summary: String,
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
pub fn overall(modes: Vec<ModeVerdict>, duration: f64) -> Verdict {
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
    Verdict {
        class,
        task_duration_s: duration,
        modes,
        summary,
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
}
