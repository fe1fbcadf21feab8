//! The thesis' claims about simulations 1–10 as data (reference-data/thesis_claims.toml), each
//! with the machine check that decides it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::metric;
use crate::sim::{SolverStats, Trace};

/// The claims file shipped with the crate.
pub const CLAIMS_TOML: &str = include_str!("../../reference-data/thesis_claims.toml");

/// The claims of the outside controllers' sources and of the thesis' recommendations 3 and 4.
pub const CONTROLLER_CLAIMS_TOML: &str =
    include_str!("../../reference-data/controller_claims.toml");

/// All claims.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSet {
    pub claim: Vec<Claim>,
}

impl ClaimSet {
    /// The shipped claims.
    pub fn thesis() -> Self {
        toml::from_str(CLAIMS_TOML).expect("reference-data/thesis_claims.toml parses")
    }

    /// The claims of the controllers from outside the thesis (their sources' and the thesis'
    /// recommendations 3 and 4), docs/controllers.md.
    pub fn controllers() -> Self {
        toml::from_str(CONTROLLER_CLAIMS_TOML)
            .expect("reference-data/controller_claims.toml parses")
    }

    /// The scenarios the claims need, after `first` (in order, each once): each claim's own
    /// and the one a comparison names.
    pub fn scenarios(&self, first: &[&str]) -> Vec<String> {
        let mut names: Vec<String> = first.iter().map(|s| s.to_string()).collect();
        for c in &self.claim {
            let other = match &c.check {
                Check::Compare {
                    other_scenario: Some(o),
                    ..
                } => Some(o),
                _ => None,
            };
            for n in std::iter::once(&c.scenario).chain(other) {
                if !names.contains(n) {
                    names.push(n.clone());
                }
            }
        }
        names
    }
}

/// One claim of chapter IV.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    pub id: String,
    /// The scenario it is about.
    pub scenario: String,
    /// Where the thesis says it.
    pub source: String,
    /// What the thesis says.
    pub text: String,
    /// The verdict we stand behind (tests assert it).
    pub expected: ClaimVerdict,
    pub check: Check,
}

/// How a claim is decided.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum Check {
    /// A metric of the scenario over a window lies in [min, max].
    Range {
        metric: String,
        window: [f64; 2],
        min: Option<f64>,
        max: Option<f64>,
    },
    /// metric(scenario, window) relation factor × other_metric(other_scenario, other_window).
    Compare {
        metric: String,
        window: [f64; 2],
        other_scenario: Option<String>,
        other_metric: Option<String>,
        other_window: [f64; 2],
        relation: Relation,
        #[serde(default = "one")]
        factor: f64,
    },
    /// The thesis reports that the scenario produced no result: contradicted if it completes.
    NoResult,
    /// A fact of the stability analysis lies in [min, max]: `key` is "SCENARIO/MODE/abscissa"
    /// (largest real part of the eigenvalues, 1/s) or "SCENARIO/MODE/critical:GAIN" (the gain's
    /// critical value; absent when none was found).
    Fact {
        key: String,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// Not decidable by simulation (yet).
    NotCheckable { reason: String },
}

fn one() -> f64 {
    1.0
}

/// A comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    Less,
    Greater,
}

/// A claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimVerdict {
    Confirmed,
    Contradicted,
    NotCheckable,
}

impl ClaimVerdict {
    /// As printed in the claims table.
    pub fn label(&self) -> &'static str {
        match self {
            ClaimVerdict::Confirmed => "confirmed",
            ClaimVerdict::Contradicted => "contradicted",
            ClaimVerdict::NotCheckable => "not checkable",
        }
    }
}

/// A run as the claims see it: its trace and force limit, or why it failed.
pub type RunResult = Result<(Trace, SolverStats, Option<f64>), String>;

/// The verdict on one claim, with the numbers that decided it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    pub id: String,
    pub scenario: String,
    pub text: String,
    pub verdict: ClaimVerdict,
    pub expected: ClaimVerdict,
    pub measured: String,
}

/// The verdicts over a set of outcomes, and how many differ from the verdicts we stand behind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Tally {
    pub claims: usize,
    pub confirmed: usize,
    pub contradicted: usize,
    pub not_checkable: usize,
    /// Outcomes whose verdict is not the expected one (reference-data/thesis_claims.toml).
    pub unexpected: usize,
}

impl Tally {
    /// Counts `outcomes`.
    pub fn of(outcomes: &[Outcome]) -> Self {
        let mut t = Tally {
            claims: outcomes.len(),
            ..Tally::default()
        };
        for o in outcomes {
            match o.verdict {
                ClaimVerdict::Confirmed => t.confirmed += 1,
                ClaimVerdict::Contradicted => t.contradicted += 1,
                ClaimVerdict::NotCheckable => t.not_checkable += 1,
            }
            if o.verdict != o.expected {
                t.unexpected += 1;
            }
        }
        t
    }
}

/// Decides every claim from the runs by scenario name (facts of the stability analysis: none).
pub fn evaluate_claims(set: &ClaimSet, runs: &BTreeMap<String, RunResult>) -> Vec<Outcome> {
    evaluate_claims_with_facts(set, runs, &BTreeMap::new())
}

/// Decides every claim from the runs and the stability analysis' facts.
pub fn evaluate_claims_with_facts(
    set: &ClaimSet,
    runs: &BTreeMap<String, RunResult>,
    facts: &BTreeMap<String, f64>,
) -> Vec<Outcome> {
    set.claim
        .iter()
        .map(|c| {
            let (verdict, measured) = decide(c, runs, facts);
            Outcome {
                id: c.id.clone(),
                scenario: c.scenario.clone(),
                text: c.text.clone(),
                verdict,
                expected: c.expected,
                measured,
            }
        })
        .collect()
}

/// A range check as printed: `in [a, b]`, `≥ a`, `≤ b` or `any`.
fn bounds(min: Option<f64>, max: Option<f64>) -> String {
    match (min, max) {
        (Some(lo), Some(hi)) => format!("in [{lo:.4e}, {hi:.4e}]"),
        (Some(lo), None) => format!("≥ {lo:.4e}"),
        (None, Some(hi)) => format!("≤ {hi:.4e}"),
        (None, None) => "any".to_string(),
    }
}

fn decide(
    c: &Claim,
    runs: &BTreeMap<String, RunResult>,
    facts: &BTreeMap<String, f64>,
) -> (ClaimVerdict, String) {
    let get = |name: &str| -> Result<&(Trace, SolverStats, Option<f64>), String> {
        match runs.get(name) {
            Some(Ok(r)) => Ok(r),
            Some(Err(e)) => Err(format!("{name} failed: {e}")),
            None => Err(format!("{name} was not run")),
        }
    };
    let value = |name: &str, m: &str, w: [f64; 2]| -> Result<f64, String> {
        let (trace, _, limit) = get(name)?;
        metric(trace, m, (w[0], w[1]), *limit).map_err(|e| e.to_string())
    };
    let yes = |b: bool| {
        if b {
            ClaimVerdict::Confirmed
        } else {
            ClaimVerdict::Contradicted
        }
    };
    match &c.check {
        Check::NotCheckable { reason } => (ClaimVerdict::NotCheckable, reason.clone()),
        Check::Fact { key, min, max } => match facts.get(key) {
            Some(v) => {
                let ok = min.is_none_or(|lo| *v >= lo) && max.is_none_or(|hi| *v <= hi);
                (
                    yes(ok),
                    format!("{key} = {v:.4e} (check: {})", bounds(*min, *max)),
                )
            }
            None if key.contains("/critical:") => (
                ClaimVerdict::Contradicted,
                format!("{key}: no critical value (stable however large the gain, up to 1e6×)"),
            ),
            None => (
                ClaimVerdict::NotCheckable,
                format!("{key} was not analysed"),
            ),
        },
        Check::NoResult => match get(&c.scenario) {
            Ok((_, stats, _)) => (
                ClaimVerdict::Contradicted,
                format!(
                    "completes: {} steps in {:.3} s wall time",
                    stats.steps, stats.wall_time_s
                ),
            ),
            Err(e) => (ClaimVerdict::Confirmed, e),
        },
        Check::Range {
            metric: m,
            window,
            min,
            max,
        } => match value(&c.scenario, m, *window) {
            Ok(v) => {
                let ok = min.is_none_or(|lo| v >= lo) && max.is_none_or(|hi| v <= hi);
                (
                    yes(ok),
                    format!(
                        "{m} over [{}, {}] s = {v:.4e} (check: {})",
                        window[0],
                        window[1],
                        bounds(*min, *max)
                    ),
                )
            }
            Err(e) => (ClaimVerdict::NotCheckable, e),
        },
        Check::Compare {
            metric: m,
            window,
            other_scenario,
            other_metric,
            other_window,
            relation,
            factor,
        } => {
            let other = other_scenario.as_deref().unwrap_or(&c.scenario);
            let om = other_metric.as_deref().unwrap_or(m);
            match (
                value(&c.scenario, m, *window),
                value(other, om, *other_window),
            ) {
                (Ok(a), Ok(b)) => {
                    let ok = match relation {
                        Relation::Less => a < factor * b,
                        Relation::Greater => a > factor * b,
                    };
                    let rel = match relation {
                        Relation::Less => "<",
                        Relation::Greater => ">",
                    };
                    (
                        yes(ok),
                        format!(
                            "{} {m}[{}, {}] = {a:.4e} vs {} {om}[{}, {}] = {b:.4e} (check: {rel} {factor} ×)",
                            c.scenario, window[0], window[1], other, other_window[0], other_window[1]
                        ),
                    )
                }
                (Err(e), _) | (_, Err(e)) => (ClaimVerdict::NotCheckable, e),
            }
        }
    }
}
