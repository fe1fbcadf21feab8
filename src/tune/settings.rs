//! What a tune is asked for, each setting validated at construction (docs/tuning.md): the
//! uncertainty box, the bounds of the decision variables, the margins, the objective, the
//! search's budget and seed.

use crate::error::Invalid;

/// The uncertainty the tuned gains must be stable over: the grinding wheel's removal parameter
/// Λm and the inner loop's model p̂, each a factor range on the scenario's value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct UncertaintyBox {
    /// Λm ∈ [lo Λm, hi Λm] (the wheel's sharpness over its life).
    pub removal_parameter: (f64, f64),
    /// p̂ = f p, f ∈ [lo, hi], uniform over p̂1…p̂3 (the arm model's error).
    pub p: (f64, f64),
}

impl Default for UncertaintyBox {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl UncertaintyBox {
    /// Λm ×/÷ 2, p̂ ± 10 %.
    pub const DEFAULT: UncertaintyBox = UncertaintyBox {
        removal_parameter: (0.5, 2.0),
        p: (0.9, 1.1),
    };
}

/// The parameters a `--box` may name.
pub const BOX_PARAMETERS: [&str; 2] = ["removal_parameter", "p"];

impl UncertaintyBox {
    /// The default box with each `name=lo..hi` of `items` replacing its range: both factors
    /// finite and > 0, lo ≤ hi, the range containing 1 (the scenario's own value); p's factors
    /// below 2 (p̂ = 0 is no model).
    pub fn parse(items: &[String]) -> Result<Self, Invalid> {
        let mut b = UncertaintyBox::default();
        for item in items {
            let bad = |rule: &str| Invalid::new("--box", item.clone(), rule.to_string());
            let (name, range) = item
                .split_once('=')
                .ok_or_else(|| bad("must be NAME=LO..HI, e.g. removal_parameter=0.5..2"))?;
            let (lo, hi) = parse_range(range)
                .ok_or_else(|| bad("the range must be LO..HI with two numbers, e.g. 0.9..1.1"))?;
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > 0.0) {
                return Err(bad("the box's factors must be finite and > 0"));
            }
            if lo > hi {
                return Err(bad("the range is reversed: LO must not exceed HI"));
            }
            if !(lo <= 1.0 && 1.0 <= hi) {
                return Err(bad(
                    "the range must contain 1 (the scenario's own value is in the box)",
                ));
            }
            match name {
                "removal_parameter" => b.removal_parameter = (lo, hi),
                "p" if hi >= 2.0 => {
                    return Err(bad(
                        "p's factors must be below 2 (a model error below 100 %)",
                    ));
                }
                "p" => b.p = (lo, hi),
                _ => {
                    return Err(Invalid::new(
                        "--box",
                        item.clone(),
                        format!(
                            "unknown parameter `{name}`; one of {}",
                            BOX_PARAMETERS.join(", ")
                        ),
                    ))
                }
            }
        }
        Ok(b)
    }

    /// Λm's factors the search and the certificate visit: the ends and 1.
    pub fn lambda_factors(&self) -> Vec<f64> {
        corners(self.removal_parameter)
    }

    /// p̂'s factors visited: the ends and 1.
    pub fn p_factors(&self) -> Vec<f64> {
        corners(self.p)
    }
}

/// Low end, nominal, high end: always three (an end at 1 repeats the nominal), so that the
/// grid is the 3 × 3 the robust box's verdict reads.
fn corners((lo, hi): (f64, f64)) -> Vec<f64> {
    vec![lo, 1.0, hi]
}

/// `LO..HI` as two numbers.
pub fn parse_range(s: &str) -> Option<(f64, f64)> {
    let (lo, hi) = s.split_once("..")?;
    Some((lo.trim().parse().ok()?, hi.trim().parse().ok()?))
}

/// What the tuned gains are chosen to make small.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Objective {
    /// RMS e_n after the transient (m).
    Contour,
    /// RMS (F_n − F_d) after the transient (N).
    Force,
    /// w × contour/contour₀ + (1 − w) × force/force₀, each relative to the scenario's own gains.
    Weighted { contour_weight: f64 },
}

/// The objectives `--objective` names.
pub const OBJECTIVES: [&str; 3] = ["contour", "force", "weighted"];

/// The contour's weight of `weighted` where none is given (`--weight`): the two measures alike.
pub const DEFAULT_WEIGHT: f64 = 0.5;

impl Objective {
    /// `contour`, `force`, or `weighted` with the contour's weight `w` ∈ [0, 1].
    pub fn parse(name: &str, weight: f64) -> Result<Self, Invalid> {
        match name {
            "contour" => Ok(Objective::Contour),
            "force" => Ok(Objective::Force),
            "weighted" if (0.0..=1.0).contains(&weight) => Ok(Objective::Weighted {
                contour_weight: weight,
            }),
            "weighted" => Err(Invalid::new(
                "--weight",
                weight.to_string(),
                "must be in [0, 1] (the contour's share)",
            )),
            _ => Err(Invalid::new(
                "--objective",
                name,
                format!("must be one of {}", OBJECTIVES.join(", ")),
            )),
        }
    }

    /// Its name.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::Contour => "contour",
            Objective::Force => "force",
            Objective::Weighted { .. } => "weighted",
        }
    }
}

/// A tune's settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TuneSettings {
    /// The gains to tune by name (`mass_n`; `force.kfi_n` with modes); `None`: every gain that
    /// acts and is nonzero.
    pub gains: Option<Vec<String>>,
    /// Each gain's bounds, ×/÷ this factor around the scenario's value unless `bounds` names it.
    pub bound_factor: f64,
    /// Explicit bounds, (name, lo, hi) in the gain's unit.
    pub bounds: Vec<(String, f64, f64)>,
    pub uncertainty: UncertaintyBox,
    /// ε: every mode's max |z| ≤ 1 − ε at every point of the family; `None`:
    /// 1 − e^(−T/(10 t_end)), every mode decaying by e within ten times the run's duration
    /// (about T/(10 t_end); the thesis' own loops have modes of 90 s to 1000 s, docs/tuning.md).
    pub radius_margin: Option<f64>,
    /// The gain margin each tuned gain must keep on both sides, dB.
    pub gain_margin_db: f64,
    pub objective: Objective,
    /// Burr and noise seeds the final candidates are simulated over.
    pub seeds: usize,
    /// The largest fraction of the time after the transient a torque may be at its limit in a
    /// simulated run (the burrs' impacts saturate even the ideal loop: sim1's, 12 ms of 10 s).
    pub saturated_fraction: f64,
    /// The search's seed.
    pub seed: u64,
    /// The swarm's size and its iterations.
    pub particles: usize,
    pub iterations: usize,
    /// Points of the path family during the search and at the certificate.
    pub search_points: usize,
    pub certify_points: usize,
    /// A wall-time budget for the search, s (the result then depends on the machine's speed).
    pub time_budget_s: Option<f64>,
    /// The force integrators' anti-windup bleed τ (s) the tuned controller gets
    /// (docs/controllers.md, "Anti-windup"); `None`: the scenario's law as it is.
    pub anti_windup_time: Option<f64>,
}

impl Default for TuneSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl TuneSettings {
    /// The defaults: every flag of `deburr tune` and keyword of the Python `tune()` that is not
    /// given is this (docs/tuning.md).
    pub const DEFAULT: TuneSettings = TuneSettings {
        gains: None,
        bound_factor: 100.0,
        bounds: Vec::new(),
        uncertainty: UncertaintyBox::DEFAULT,
        radius_margin: None,
        gain_margin_db: 6.0,
        objective: Objective::Contour,
        seeds: 3,
        saturated_fraction: 0.01,
        seed: 1,
        particles: 16,
        iterations: 12,
        search_points: 6,
        certify_points: 41,
        time_budget_s: None,
        anti_windup_time: None,
    };

    /// Checks every setting; an error names the flag, the value and the rule.
    pub fn validate(&self) -> Result<(), Invalid> {
        let rule = |ok: bool, field: &str, value: String, rule: &str| {
            if ok {
                Ok(())
            } else {
                Err(Invalid::new(field, value, rule.to_string()))
            }
        };
        rule(
            self.bound_factor.is_finite() && self.bound_factor > 1.0,
            "--bound-factor",
            self.bound_factor.to_string(),
            "must be finite and > 1",
        )?;
        for (name, lo, hi) in &self.bounds {
            let v = format!("{name}={lo}..{hi}");
            rule(
                lo.is_finite() && hi.is_finite() && *lo > 0.0,
                "--bound",
                v.clone(),
                "the bounds must be finite and > 0 (gains are searched in log coordinates)",
            )?;
            rule(
                lo < hi,
                "--bound",
                v,
                "the range is reversed or empty: LO must be below HI",
            )?;
        }
        if let Some(e) = self.radius_margin {
            rule(
                e.is_finite() && (0.0..1.0).contains(&e),
                "--margin",
                e.to_string(),
                "must be in [0, 1): every max |z| ≤ 1 − margin",
            )?;
        }
        rule(
            self.gain_margin_db.is_finite() && (0.0..=40.0).contains(&self.gain_margin_db),
            "--gain-margin",
            self.gain_margin_db.to_string(),
            "must be in [0, 40] dB",
        )?;
        rule(
            (1..=100).contains(&self.seeds),
            "--seeds",
            self.seeds.to_string(),
            "must be 1 … 100",
        )?;
        rule(
            self.saturated_fraction.is_finite() && (0.0..=1.0).contains(&self.saturated_fraction),
            "--saturation",
            self.saturated_fraction.to_string(),
            "must be a fraction in [0, 1]",
        )?;
        rule(
            (4..=1000).contains(&self.particles),
            "--particles",
            self.particles.to_string(),
            "must be 4 … 1000",
        )?;
        rule(
            (1..=10_000).contains(&self.iterations),
            "--iterations",
            self.iterations.to_string(),
            "must be 1 … 10000",
        )?;
        rule(
            (1..=1000).contains(&self.search_points),
            "--path-points",
            self.search_points.to_string(),
            "must be 1 … 1000",
        )?;
        rule(
            (1..=10_000).contains(&self.certify_points),
            "--certify-points",
            self.certify_points.to_string(),
            "must be 1 … 10000",
        )?;
        if let Some(t) = self.anti_windup_time {
            rule(
                t.is_finite() && t > 0.0,
                "--anti-windup",
                t.to_string(),
                "must be finite and > 0 s (the bleed's time constant)",
            )?;
        }
        if let Some(b) = self.time_budget_s {
            rule(
                b.is_finite() && b > 0.0,
                "--time-budget",
                b.to_string(),
                "must be finite and > 0 s",
            )?;
        }
        Ok(())
    }

    /// ε for a loop sampled at `period` (s) over a run of `t_end` s.
    pub fn margin_for(&self, period: f64, t_end: f64) -> f64 {
        self.radius_margin
            .unwrap_or_else(|| -(-period / (10.0 * t_end)).exp_m1())
    }

    /// The gain factor of the gain margin, 10^(dB/20).
    pub fn gain_margin_factor(&self) -> f64 {
        10f64.powf(self.gain_margin_db / 20.0)
    }
}
