//! The thesis' claims over many random edges: every scenario a claim needs, run with its random
//! burrs' seed set to 1, 2, …, N (scenarios without random burrs run once), the claims decided
//! per seed, and per claim the fraction of edges that confirm it (docs/claims-over-seeds.md).

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;

use crate::analysis::claims::RunResult;
use crate::analysis::{evaluate_claims_with_facts, ClaimSet, ClaimVerdict};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::simulate;

/// A scenario's text with the seed of every `kind = "random"` burr set to `seed`, or `None`
/// when it has no random burrs (its runs do not depend on the seed).
pub fn with_burr_seed(text: &str, seed: u64) -> Option<String> {
    let mut t: toml::Table = toml::from_str(text).ok()?;
    let burrs = t
        .get_mut("edge")
        .and_then(|e| e.get_mut("burrs"))
        .and_then(|b| b.as_array_mut())?;
    let mut any = false;
    for b in burrs.iter_mut() {
        if b.get("kind").and_then(|k| k.as_str()) == Some("random") {
            if let Some(tb) = b.as_table_mut() {
                tb.insert("seed".into(), toml::Value::Integer(seed as i64));
                any = true;
            }
        }
    }
    any.then(|| toml::to_string(&t).expect("a table serialises"))
}

/// Every claim's verdict on every seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimsOverSeeds {
    pub seeds: Vec<u64>,
    /// Claim ids, in the claims file's order.
    pub claims: Vec<String>,
    /// The scenario each claim is about.
    pub scenarios: Vec<String>,
    /// verdicts[claim][seed index].
    pub verdicts: Vec<Vec<ClaimVerdict>>,
    /// The claims decided on runs of scenarios with random burrs: the others (no random burrs,
    /// or a fact of the stability analysis, which works on a flat edge) do not depend on the
    /// edge.
    pub edge_dependent: Vec<bool>,
}

impl ClaimsOverSeeds {
    /// (confirmed, contradicted, not checkable) of claim k over the seeds.
    pub fn counts(&self, k: usize) -> (usize, usize, usize) {
        let v = &self.verdicts[k];
        let n = |w: ClaimVerdict| v.iter().filter(|&&x| x == w).count();
        (
            n(ClaimVerdict::Confirmed),
            n(ClaimVerdict::Contradicted),
            n(ClaimVerdict::NotCheckable),
        )
    }
}

/// Decides `claims` for each of `seeds` (`facts`: the stability analysis' facts, which are
/// computed on flat edges and do not depend on the seed). Runs on all cores; `progress()` once
/// per run.
pub fn claims_over_seeds(
    claims: &ClaimSet,
    names: &[String],
    facts: &BTreeMap<String, f64>,
    seeds: &[u64],
    progress: &(dyn Fn() + Sync),
) -> Result<ClaimsOverSeeds, ScenarioError> {
    let here = Path::new("");
    // Each scenario's text and directory, and whether the seed changes it.
    let mut bases = Vec::new();
    for n in names {
        let (text, origin, dir) = crate::scenario::source(n, here)?;
        let seeded = with_burr_seed(&text, 1).is_some();
        bases.push((n.clone(), text, origin, dir, seeded));
    }
    // The runs: (seed index or None for seed-independent scenarios, scenario index).
    let mut jobs: Vec<(Option<usize>, usize)> = Vec::new();
    for (j, b) in bases.iter().enumerate() {
        if b.4 {
            jobs.extend((0..seeds.len()).map(|i| (Some(i), j)));
        } else {
            jobs.push((None, j));
        }
    }
    let build = |seed: Option<u64>, j: usize| -> Result<Scenario, ScenarioError> {
        let (_, text, origin, dir, _) = &bases[j];
        let text = match seed {
            Some(s) => with_burr_seed(text, s).expect("seeded"),
            None => text.clone(),
        };
        Scenario::from_toml(&text, origin, dir)
    };
    let runs: Vec<RunResult> = jobs
        .par_iter()
        .map(|&(i, j)| {
            let sc = build(i.map(|i| seeds[i]), j)?;
            let r = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
                .map(|(t, st)| (t, st, sc.force_limit()))
                .map_err(|e| e.to_string());
            progress();
            Ok(r)
        })
        .collect::<Result<_, ScenarioError>>()?;
    let mut verdicts = vec![Vec::with_capacity(seeds.len()); claims.claim.len()];
    for i in 0..seeds.len() {
        let mut by_name = BTreeMap::new();
        for (k, &(si, j)) in jobs.iter().enumerate() {
            if si.is_none() || si == Some(i) {
                by_name.insert(bases[j].0.clone(), runs[k].clone());
            }
        }
        for (c, o) in evaluate_claims_with_facts(claims, &by_name, facts)
            .into_iter()
            .enumerate()
        {
            verdicts[c].push(o.verdict);
        }
    }
    let seeded = |n: &str| bases.iter().any(|b| b.0 == n && b.4);
    let edge_dependent = claims
        .claim
        .iter()
        .map(|c| {
            if matches!(c.check, crate::analysis::Check::Fact { .. }) {
                // Decided by the stability analysis on a flat edge.
                return false;
            }
            let other = match &c.check {
                crate::analysis::Check::Compare {
                    other_scenario: Some(o),
                    ..
                } => seeded(o),
                _ => false,
            };
            seeded(&c.scenario) || other
        })
        .collect();
    Ok(ClaimsOverSeeds {
        seeds: seeds.to_vec(),
        claims: claims.claim.iter().map(|c| c.id.clone()).collect(),
        scenarios: claims.claim.iter().map(|c| c.scenario.clone()).collect(),
        verdicts,
        edge_dependent,
    })
}
