//! The sweep file (docs/sweeps.md): a base scenario, axes over its fields by dotted path, and a
//! design that turns the axes into points. Validated when read, before anything runs.

use serde::Deserialize;

/// The most points one sweep file may make (each is built and validated as a scenario before
/// anything runs, about 10 kB each).
pub const MAX_POINTS: usize = 1_000_000;

/// A sweep file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// A built-in scenario's name, or a scenario file's path (relative to the sweep file).
    pub base: String,
    /// How the axes become points.
    pub design: Design,
    /// Number of points of a `latin_hypercube` or `monte_carlo` design.
    pub points: Option<usize>,
    /// Seed of the random draws (default 1).
    #[serde(default = "one")]
    pub seed: u64,
    /// What each point computes: its run (the default) or the stability of its operating point.
    #[serde(default)]
    pub evaluate: Evaluate,
    /// With `evaluate = "stability"`: the operating point's time on the flat-edge run, s
    /// (default 5, clamped to the run's end).
    pub operating_time: Option<f64>,
    /// The metrics kept per point. For a run: names of `analysis::metric`, over the scenario's
    /// statistics window; default rms_e_n, max_abs_e_n, mean_f_n, max_f_n,
    /// fraction_out_of_contact. For stability: any of `STABILITY_METRICS`, default all four.
    /// Omitted or empty: the default.
    #[serde(default)]
    pub metrics: Vec<String>,
    /// Claims of reference-data/thesis_claims.toml decided on every point's run, as if it were
    /// the claim's scenario (by id; those decided on one run: a range, or a comparison within
    /// the run).
    #[serde(default)]
    pub claims: Vec<String>,
    /// The axes, at least one.
    #[serde(rename = "axis")]
    pub axes: Vec<Axis>,
    /// Each point's wall-time budget, s (finite, > 0): a run that spends it stops with the
    /// status `budget`, its simulated time in the message. Absent: no budget.
    pub point_budget_s: Option<f64>,
}

fn one() -> u64 {
    1
}

/// What a sweep's point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Evaluate {
    /// The point's scenario simulated: its metrics and claims.
    #[default]
    Run,
    /// The stability of the point's operating point, as a robustness map's point
    /// ([`crate::analysis::stability::stability_point`]): spectral abscissae per contact mode,
    /// in contact, saturated.
    Stability,
}

/// The operating point's default time for `evaluate = "stability"`, s (`deburr analyze`'s).
pub const DEFAULT_OPERATING_TIME: f64 = 5.0;

fn default_metrics(evaluate: Evaluate) -> Vec<String> {
    match evaluate {
        Evaluate::Run => vec![
            "rms_e_n",
            "max_abs_e_n",
            "mean_f_n",
            "max_f_n",
            "fraction_out_of_contact",
        ],
        Evaluate::Stability => crate::analysis::stability::STABILITY_METRICS.to_vec(),
    }
    .into_iter()
    .map(String::from)
    .collect()
}

/// How the axes' values are combined into points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Every combination of the listed values (Cartesian product).
    Grid,
    /// The k-th value of every axis together: all axes list the same number of values.
    Zip,
    /// `points` points; each axis is cut into `points` equally likely strata and each stratum
    /// is used once (McKay, Beckman & Conover 1979), in a random order per axis.
    LatinHypercube,
    /// `points` independent draws.
    MonteCarlo,
}

/// One axis: a scenario field and the values it takes. Exactly one of the value fields.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The field's dotted path, e.g. `grinding.removal_parameter_kgf` or `edge.burrs[0].seed`.
    pub path: String,
    /// Listed values (any TOML type the field takes).
    pub values: Option<Vec<toml::Value>>,
    /// n values evenly spaced from `from` to `to`, both included.
    pub lin: Option<Range>,
    /// n values evenly spaced in log from `from` to `to` (both > 0), both included (exactly).
    pub log: Option<Range>,
    /// Uniform on [low, high).
    pub uniform: Option<Interval>,
    /// log-uniform on [low, high), 0 < low.
    pub log_uniform: Option<Interval>,
    /// Normal with mean and standard deviation.
    pub normal: Option<Normal>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normal {
    pub mean: f64,
    pub std: f64,
}

/// An axis' values, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// A finite list (listed, lin or log).
    List(Vec<toml::Value>),
    Uniform {
        low: f64,
        high: f64,
    },
    LogUniform {
        low: f64,
        high: f64,
    },
    Normal {
        mean: f64,
        std: f64,
    },
}

impl Values {
    /// The list's length, or `None` for a random draw.
    pub fn len(&self) -> Option<usize> {
        match self {
            Values::List(v) => Some(v.len()),
            _ => None,
        }
    }
}

/// A sweep file that cannot be used: not TOML or of the wrong shape (`Parse`), or a value that
/// breaks a rule (`Invalid`: the field, the value and the rule), as for a scenario file.
pub type SweepError = crate::scenario::ScenarioError;

impl SweepFile {
    /// Parses a sweep file's text (`origin` names it in errors).
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SweepError> {
        let mut file: SweepFile = toml::from_str(text).map_err(|e| SweepError::Parse {
            origin: origin.to_string(),
            message: crate::error::located::describe(text, &e),
        })?;
        if file.metrics.is_empty() {
            file.metrics = default_metrics(file.evaluate);
        }
        file.check_evaluation(origin)?;
        Ok(file)
    }

    /// The operating point's time of a stability sweep, s.
    pub fn operating_time(&self) -> f64 {
        self.operating_time.unwrap_or(DEFAULT_OPERATING_TIME)
    }

    /// A stability sweep's metrics, operating time and (absent) claims; a run sweep without an
    /// operating time.
    fn check_evaluation(&self, origin: &str) -> Result<(), SweepError> {
        let invalid = |field: String, value: String, rule: &str| {
            SweepError::invalid(origin.to_string(), field, value, rule.to_string())
        };
        if let Some(b) = self.point_budget_s {
            if !(b.is_finite() && b > 0.0) {
                return Err(invalid(
                    "point_budget_s".into(),
                    b.to_string(),
                    "must be finite and > 0 (s of wall time per point)",
                ));
            }
        }
        match self.evaluate {
            Evaluate::Run => {
                if let Some(t) = self.operating_time {
                    return Err(invalid(
                        "operating_time".into(),
                        t.to_string(),
                        "only a sweep with evaluate = \"stability\" has an operating point",
                    ));
                }
            }
            Evaluate::Stability => {
                let t = self.operating_time();
                if !(t.is_finite() && t > 0.0) {
                    return Err(invalid(
                        "operating_time".into(),
                        t.to_string(),
                        "must be finite and > 0 (s)",
                    ));
                }
                let known = crate::analysis::stability::STABILITY_METRICS;
                if let Some((k, m)) = self
                    .metrics
                    .iter()
                    .enumerate()
                    .find(|(_, m)| !known.contains(&m.as_str()))
                {
                    return Err(invalid(
                        format!("metrics[{k}]"),
                        format!("{m:?}"),
                        &format!("a stability sweep keeps some of {}", known.join(", ")),
                    ));
                }
                if !self.claims.is_empty() {
                    return Err(invalid(
                        "claims".into(),
                        format!("{:?}", self.claims),
                        "claims are decided on runs: a stability sweep has none",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Each axis' values, checked against its rules and the design's.
    pub fn values(&self, origin: &str) -> Result<Vec<Values>, SweepError> {
        let invalid = |field: String, value: String, rule: &str| {
            SweepError::invalid(origin.to_string(), field, value, rule.to_string())
        };
        if self.axes.is_empty() {
            return Err(invalid(
                "axis".into(),
                "[]".into(),
                "a sweep needs at least one [[axis]]",
            ));
        }
        let mut out = Vec::with_capacity(self.axes.len());
        for (k, a) in self.axes.iter().enumerate() {
            let field = |name: &str| format!("axis[{k}].{name} (path {})", a.path);
            super::path::parse(&a.path)
                .map_err(|e| invalid(format!("axis[{k}].path"), a.path.clone(), &e.to_string()))?;
            let given = [
                a.values.is_some(),
                a.lin.is_some(),
                a.log.is_some(),
                a.uniform.is_some(),
                a.log_uniform.is_some(),
                a.normal.is_some(),
            ]
            .iter()
            .filter(|&&g| g)
            .count();
            if given != 1 {
                return Err(invalid(
                    format!("axis[{k}] (path {})", a.path),
                    format!("{given} value fields"),
                    "give exactly one of values, lin, log, uniform, log_uniform, normal",
                ));
            }
            let v = if let Some(list) = &a.values {
                if list.is_empty() {
                    return Err(invalid(
                        field("values"),
                        "[]".into(),
                        "list at least one value",
                    ));
                }
                Values::List(list.clone())
            } else if let Some(r) = a.lin.or(a.log) {
                let name = if a.lin.is_some() { "lin" } else { "log" };
                let shown = format!("{{ from = {}, to = {}, n = {} }}", r.from, r.to, r.n);
                if !(r.from.is_finite() && r.to.is_finite()) || r.n == 0 || r.n > MAX_POINTS {
                    return Err(invalid(
                        field(name),
                        shown,
                        &format!("from and to finite, 1 ≤ n ≤ {MAX_POINTS}"),
                    ));
                }
                if name == "log" && !(r.from > 0.0 && r.to > 0.0) {
                    return Err(invalid(
                        field(name),
                        shown,
                        "a log range needs from > 0 and to > 0",
                    ));
                }
                Values::List(
                    (0..r.n)
                        .map(|i| {
                            let f = if r.n == 1 {
                                0.0
                            } else {
                                i as f64 / (r.n - 1) as f64
                            };
                            // ((n − 1 − i) from + i to)/(n − 1): exact at the ends, and
                            // wherever the value is an integer of integer ends.
                            let m = (r.n.max(2) - 1) as f64;
                            toml::Value::Float(if name == "lin" {
                                if r.n == 1 {
                                    r.from
                                } else {
                                    ((m - i as f64) * r.from + i as f64 * r.to) / m
                                }
                            } else if i == 0 || i + 1 == r.n {
                                // exact at the ends, as a lin range
                                if i == 0 {
                                    r.from
                                } else {
                                    r.to
                                }
                            } else {
                                (r.from.ln() + f * (r.to.ln() - r.from.ln())).exp()
                            })
                        })
                        .collect(),
                )
            } else if let Some((i, log)) = a
                .uniform
                .map(|i| (i, false))
                .or(a.log_uniform.map(|i| (i, true)))
            {
                let floor = if log { 0.0 } else { f64::NEG_INFINITY };
                if !(i.low > floor && i.high.is_finite() && i.low < i.high) {
                    return Err(invalid(
                        field(if log { "log_uniform" } else { "uniform" }),
                        format!("{{ low = {}, high = {} }}", i.low, i.high),
                        if log {
                            "0 < low < high, finite"
                        } else {
                            "finite, low < high"
                        },
                    ));
                }
                let (low, high) = (i.low, i.high);
                if log {
                    Values::LogUniform { low, high }
                } else {
                    Values::Uniform { low, high }
                }
            } else {
                let n = a.normal.expect("one field is given");
                if !(n.mean.is_finite() && n.std.is_finite() && n.std > 0.0) {
                    return Err(invalid(
                        field("normal"),
                        format!("{{ mean = {}, std = {} }}", n.mean, n.std),
                        "finite, std > 0",
                    ));
                }
                Values::Normal {
                    mean: n.mean,
                    std: n.std,
                }
            };
            out.push(v);
        }
        self.check_design(&out, origin)?;
        Ok(out)
    }

    fn check_design(&self, values: &[Values], origin: &str) -> Result<(), SweepError> {
        let invalid = |field: &str, value: String, rule: String| {
            SweepError::invalid(origin.to_string(), field.to_string(), value, rule)
        };
        match self.design {
            Design::Grid | Design::Zip => {
                if let Some(k) = values.iter().position(|v| v.len().is_none()) {
                    return Err(invalid(
                        &format!("axis[{k}] (path {})", self.axes[k].path),
                        "a random draw".into(),
                        "grid and zip designs need listed values (values, lin, log); random \
                         draws need design = \"monte_carlo\" or \"latin_hypercube\""
                            .into(),
                    ));
                }
                if self.points.is_some() {
                    return Err(invalid(
                        "points",
                        format!("{}", self.points.unwrap_or(0)),
                        "grid and zip designs take their points from the axes".into(),
                    ));
                }
                if self.design == Design::Zip {
                    let n0 = values[0].len();
                    if let Some(k) = values.iter().position(|v| v.len() != n0) {
                        return Err(invalid(
                            &format!("axis[{k}] (path {})", self.axes[k].path),
                            format!("{} values", values[k].len().unwrap_or(0)),
                            format!(
                                "a zip design needs every axis to list {} values, as axis[0]",
                                n0.unwrap_or(0)
                            ),
                        ));
                    }
                }
            }
            Design::LatinHypercube | Design::MonteCarlo => match self.points {
                Some(n) if n >= 1 => {}
                other => {
                    return Err(invalid(
                        "points",
                        other.map_or("missing".into(), |n| n.to_string()),
                        "latin_hypercube and monte_carlo designs need points ≥ 1".into(),
                    ))
                }
            },
        }
        // Every point is built and validated before anything runs: bound their number first.
        let total = match self.design {
            Design::Grid => values
                .iter()
                .try_fold(1usize, |acc, v| acc.checked_mul(v.len().unwrap_or(1))),
            Design::Zip => values[0].len(),
            _ => self.points,
        };
        if total.is_none_or(|n| n > MAX_POINTS) {
            return Err(invalid(
                "design",
                total.map_or("more than 2^64".into(), |n| format!("{n} points")),
                format!("at most {MAX_POINTS} points in one sweep file: split it into several"),
            ));
        }
        Ok(())
    }
}
