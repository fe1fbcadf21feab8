//! Sweeps (docs/sweeps.md): a base scenario, axes over any of its fields by dotted path, and a
//! design (grid, zip, Latin hypercube, Monte Carlo) that makes points; every point is a scenario
//! file, validated like one before anything runs.

pub mod aggregate;
pub mod design;
pub mod directory;
pub mod identity;
pub mod maps;
pub mod path;
pub mod run;
pub mod seeds;
pub mod spec;
pub mod tables;

use std::path::Path;

use crate::analysis::{Check, ClaimSet};
use crate::scenario::{source, Scenario, ScenarioError};
pub use spec::{Design, Evaluate, SweepError, SweepFile, Values};

/// A validated sweep: the base scenario's text and every point's values and scenario.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub origin: String,
    pub file: SweepFile,
    /// The points' values, in axis order.
    pub points: Vec<Vec<toml::Value>>,
    /// The points' identities ([`identity::identities`]), in point order.
    pub ids: Vec<String>,
    /// The points' scenarios, validated.
    pub scenarios: Vec<Scenario>,
    /// The claims decided on each point, in the sweep file's order.
    pub claims: ClaimSet,
}

/// The sweep file's claims, each known and decidable on one run.
fn selected_claims(file: &SweepFile, origin: &str) -> Result<ClaimSet, SweepError> {
    let all = ClaimSet::thesis();
    let mut claim = Vec::new();
    for (k, id) in file.claims.iter().enumerate() {
        let invalid = |rule: String| {
            SweepError::invalid(
                origin.to_string(),
                format!("claims[{k}]"),
                format!("{id:?}"),
                rule,
            )
        };
        let c =
            all.claim.iter().find(|c| &c.id == id).ok_or_else(|| {
                invalid("no such claim in reference-data/thesis_claims.toml".into())
            })?;
        match &c.check {
            Check::Range { .. }
            | Check::Compare {
                other_scenario: None,
                ..
            } => claim.push(c.clone()),
            _ => {
                return Err(invalid(
                    "decided by other scenarios' runs or by the stability analysis, not on one \
                     run: use `deburr reproduce`"
                        .into(),
                ))
            }
        }
    }
    Ok(ClaimSet { claim })
}

/// A point whose scenario breaks a rule: the point, its values, and the scenario's own error
/// (field, value, rule).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointError {
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error("{origin}: the base scenario: {source}")]
    Base {
        origin: String,
        #[source]
        source: ScenarioError,
    },
    #[error("{origin}: point {index} ({values}): {message}")]
    Point {
        origin: String,
        index: usize,
        values: String,
        message: String,
    },
}

/// `path = value, …` of a point, as its errors and tables show it (floats in Rust's shortest
/// round-trip form, 1e-8 rather than 0.00000001).
pub fn describe(file: &SweepFile, values: &[toml::Value]) -> String {
    file.axes
        .iter()
        .zip(values)
        .map(|(a, v)| match v {
            toml::Value::Float(x) => format!("{} = {x:?}", a.path),
            other => format!("{} = {other}", a.path),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl Sweep {
    /// The indices of the points in `shard`, in order.
    pub fn points_in(&self, shard: identity::Shard) -> Vec<usize> {
        (0..self.ids.len())
            .filter(|&i| shard.holds(&self.ids[i]))
            .collect()
    }

    /// Reads and validates the sweep file at `path`: its axes, its design, the base scenario and
    /// every point's scenario.
    pub fn load(path: &Path) -> Result<Self, PointError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::Parse {
            origin: origin.clone(),
            message: format!("cannot read the sweep file: {e}"),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml(&text, &origin, dir)
    }

    /// [`Sweep::load`] from text; a base given as a path is resolved against `dir`.
    pub fn from_toml(text: &str, origin: &str, dir: &Path) -> Result<Self, PointError> {
        let file = SweepFile::from_toml(text, origin)?;
        let (base_text, base_origin, base_dir) =
            source(&file.base, dir).map_err(|e| PointError::Base {
                origin: origin.to_string(),
                source: e,
            })?;
        Self::over(file, origin, &base_text, &base_origin, &base_dir)
    }

    /// The sweep `file` (parsed by [`SweepFile::from_toml`], or built in code as a robustness
    /// map is) over the base scenario's text, whose own relative paths start from `base_dir`.
    pub fn over(
        file: SweepFile,
        origin: &str,
        base_text: &str,
        base_origin: &str,
        base_dir: &Path,
    ) -> Result<Self, PointError> {
        let axes = file.values(origin)?;
        let points = design::points(file.design, &axes, file.points, file.seed);
        let base_table: toml::Table = toml::from_str(base_text).map_err(|e| PointError::Base {
            origin: origin.to_string(),
            source: ScenarioError::Parse {
                origin: base_origin.to_string(),
                message: crate::error::located::describe(base_text, &e),
            },
        })?;
        let claims = selected_claims(&file, origin)?;
        let mut scenarios = Vec::with_capacity(points.len());
        for (index, values) in points.iter().enumerate() {
            let point_err = |message: String| PointError::Point {
                origin: origin.to_string(),
                index,
                values: describe(&file, values),
                message,
            };
            let mut table = base_table.clone();
            for (a, v) in file.axes.iter().zip(values) {
                path::set(&mut table, &a.path, v.clone()).map_err(|e| point_err(e.to_string()))?;
            }
            let text = toml::to_string(&table).map_err(|e| point_err(e.to_string()))?;
            let sc = Scenario::from_toml(&text, base_origin, base_dir)
                .and_then(|sc| {
                    let o = crate::sim::SolverOptions {
                        max_wall_time_s: file.point_budget_s,
                        ..*sc.options()
                    };
                    sc.with_solver(o)
                })
                .map_err(|e| point_err(e.to_string()))?;
            if file.evaluate == Evaluate::Run {
                for (k, m) in file.metrics.iter().enumerate() {
                    crate::analysis::check_name(m, sc.force_limit())
                        .map_err(|e| point_err(format!("invalid metrics[{k}] = {m:?}: {e}")))?;
                }
            }
            scenarios.push(sc);
        }
        let ids = identity::identities(&file, &points);
        Ok(Sweep {
            origin: origin.to_string(),
            file,
            ids,
            points,
            scenarios,
            claims,
        })
    }
}
