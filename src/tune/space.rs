//! The decision variables of a tune: the controller's named gains ([`crate::control::Gain`]) and
//! the force sensor's cut-off where the implementation filters, each searched in log₁₀
//! coordinates within bounds (docs/tuning.md, "Decision variables").

use crate::control::{Controller, Gain};
use crate::error::Invalid;
use crate::model::sensor::SensorFilter;
use crate::sim::Implementation;

use super::settings::TuneSettings;

/// What a decision variable sets.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Target {
    /// A gain of gain mode `mode`, written under `[controller]` at `key`.
    Gain {
        mode: usize,
        #[serde(skip)]
        gain: Gain,
        key: String,
    },
    /// The force sensor's cut-off (natural frequency of a second-order filter), Hz.
    SensorCutoff,
}

/// One decision variable, in its own unit; searched as log₁₀ of it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Variable {
    /// `mass_n`, `force.kfi_n`, `sensor_cutoff`.
    pub name: String,
    pub unit: &'static str,
    pub target: Target,
    /// The scenario's value, and the bounds.
    pub start: f64,
    pub lo: f64,
    pub hi: f64,
}

/// The decision variables.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Space {
    pub variables: Vec<Variable>,
    /// Gains left out, and why (a zero gain, one the table gives for both axes).
    pub left_out: Vec<(String, String)>,
}

/// The name a tune gives gain `gain` of mode `mode` of `controller`: `mass_n`, or
/// `force.kfi_n` for a controller with several gain modes.
pub fn gain_name(controller: &Controller, mode: usize, gain: Gain) -> String {
    let modes = controller.mode_names();
    if modes.len() > 1 {
        format!("{}.{}", modes[mode], gain.name())
    } else {
        gain.name()
    }
}

impl Space {
    /// The variables of `controller` under `imp`: every gain that acts, is nonzero and has a key
    /// in the scenario's table (or those `settings.gains` names), and the sensor's cut-off if
    /// `imp` filters and no gain list leaves it out. Each bounded ×/÷ `settings.bound_factor`
    /// around its value, or as `settings.bounds` says (which must contain the value).
    pub fn of(
        controller: &Controller,
        imp: &Implementation,
        settings: &TuneSettings,
    ) -> Result<Space, Invalid> {
        let mut all = Vec::new();
        let mut left_out = Vec::new();
        let mut known = Vec::new();
        for mode in 0..controller.mode_names().len() {
            for &kind in controller.gain_kinds() {
                for axis in 0..2 {
                    let gain = Gain { kind, axis };
                    let name = gain_name(controller, mode, gain);
                    let Some(value) = controller
                        .gains(mode)
                        .iter()
                        .find(|g| g.0 == gain)
                        .map(|g| g.1)
                    else {
                        known.push(name.clone());
                        left_out.push((name, "zero, or does not act on this axis".into()));
                        continue;
                    };
                    known.push(name.clone());
                    let Some(key) = controller.gain_key(mode, gain) else {
                        left_out.push((name, "the table gives it once for both axes".into()));
                        continue;
                    };
                    all.push(Variable {
                        name,
                        unit: kind.unit(),
                        target: Target::Gain { mode, gain, key },
                        start: value,
                        lo: value,
                        hi: value,
                    });
                }
            }
        }
        if let Some(cutoff) = sensor_cutoff(imp) {
            known.push("sensor_cutoff".into());
            all.push(Variable {
                name: "sensor_cutoff".into(),
                unit: "Hz",
                target: Target::SensorCutoff,
                start: cutoff,
                lo: cutoff,
                hi: cutoff,
            });
        }
        let mut variables = match &settings.gains {
            None => all,
            Some(names) => {
                let mut chosen = Vec::new();
                for n in names {
                    match all.iter().find(|v| &v.name == n) {
                        Some(v) if !chosen.iter().any(|c: &Variable| &c.name == n) => {
                            chosen.push(v.clone())
                        }
                        Some(_) => {}
                        None => {
                            let why = left_out
                                .iter()
                                .find(|(l, _)| l == n)
                                .map(|(_, why)| format!("cannot be tuned: it is {why}"));
                            return Err(Invalid::new(
                                "--gains",
                                n.clone(),
                                why.unwrap_or_else(|| {
                                    format!(
                                        "unknown gain; the tunable ones are {}",
                                        all.iter()
                                            .map(|v| v.name.as_str())
                                            .collect::<Vec<_>>()
                                            .join(", ")
                                    )
                                }),
                            ));
                        }
                    }
                }
                chosen
            }
        };
        if variables.is_empty() {
            return Err(Invalid::new(
                "controller",
                controller.kind(),
                "has no tunable gain (every gain is zero or derived)",
            ));
        }
        // A sensor's filter is the loop's anti-aliasing filter: above the Nyquist frequency
        // 1/(2T) it filters nothing the sampling would alias, and its fast poles make every
        // digital run stiff. Its default upper bound is the lower of ×bound_factor and Nyquist
        // (or the scenario's own cut-off, if that is above it); `--bound` may say otherwise.
        let nyquist = 0.5 / imp.sample_period;
        for v in &mut variables {
            v.lo = v.start / settings.bound_factor;
            v.hi = v.start * settings.bound_factor;
            if v.target == Target::SensorCutoff {
                v.hi = v.hi.min(nyquist.max(v.start));
            }
        }
        for (name, lo, hi) in &settings.bounds {
            let Some(v) = variables.iter_mut().find(|v| &v.name == name) else {
                return Err(Invalid::new(
                    "--bound",
                    format!("{name}={lo}..{hi}"),
                    if known.contains(name) {
                        "names a gain that is not tuned (see --gains)".to_string()
                    } else {
                        "unknown gain".to_string()
                    },
                ));
            };
            if !(*lo <= v.start && v.start <= *hi) {
                return Err(Invalid::new(
                    "--bound",
                    format!("{name}={lo}..{hi}"),
                    format!(
                        "must contain the scenario's value, {} {} (the search starts there)",
                        v.start, v.unit
                    ),
                ));
            }
            v.lo = *lo;
            v.hi = *hi;
        }
        Ok(Space {
            variables,
            left_out,
        })
    }

    /// The number of variables.
    pub fn len(&self) -> usize {
        self.variables.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.variables.is_empty()
    }

    /// The search's bounds, log₁₀.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.variables.iter().map(|v| v.lo.log10()).collect(),
            self.variables.iter().map(|v| v.hi.log10()).collect(),
        )
    }

    /// The scenario's values, log₁₀.
    pub fn start(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.start.log10()).collect()
    }

    /// The values (in their units) of the search's coordinates `x`, each clamped to its bounds
    /// and rounded to [`SIGNIFICANT`] significant digits, so that the tuned file states exactly
    /// the gains that were evaluated and certified. The start is the scenario's own values.
    pub fn values(&self, x: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(x)
            .map(|(v, &xi)| {
                if xi == v.start.log10() {
                    v.start
                } else {
                    significant(10f64.powf(xi)).clamp(v.lo, v.hi)
                }
            })
            .collect()
    }

    /// The controller and implementation with the variables at `values`.
    pub fn apply(
        &self,
        controller: &Controller,
        imp: &Implementation,
        values: &[f64],
    ) -> (Controller, Implementation) {
        let mut c = controller.clone();
        let mut i = imp.clone();
        for (v, &x) in self.variables.iter().zip(values) {
            match &v.target {
                Target::Gain { mode, gain, .. } => c = c.with_gain(*mode, *gain, x),
                Target::SensorCutoff => i.sensor = with_cutoff(imp.sensor, x),
            }
        }
        (c, i)
    }
}

/// The significant digits of a tuned value.
pub const SIGNIFICANT: i32 = 4;

/// `x` rounded to [`SIGNIFICANT`] significant digits, through its decimal text (so that the
/// number written is the number used).
fn significant(x: f64) -> f64 {
    format!("{:.*e}", (SIGNIFICANT - 1) as usize, x)
        .parse()
        .unwrap_or(x)
}

/// The implementation's sensor cut-off, Hz, if it filters.
pub fn sensor_cutoff(imp: &Implementation) -> Option<f64> {
    match imp.sensor? {
        SensorFilter::FirstOrder { cutoff_hz } | SensorFilter::SecondOrder { cutoff_hz, .. } => {
            Some(cutoff_hz)
        }
    }
}

fn with_cutoff(sensor: Option<SensorFilter>, hz: f64) -> Option<SensorFilter> {
    match sensor? {
        SensorFilter::FirstOrder { .. } => Some(SensorFilter::FirstOrder { cutoff_hz: hz }),
        SensorFilter::SecondOrder { damping, .. } => Some(SensorFilter::SecondOrder {
            cutoff_hz: hz,
            damping,
        }),
    }
}
