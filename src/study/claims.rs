//! The facts the thesis' claims check (reference-data/thesis_claims.toml, `fact` checks): each
//! scenario a claim names analysed once, its modes' abscissae, critical gains, passivity indices
//! and its sampled loop's limits at [`reference_implementation`].

use super::{assess_for_facts, ScenarioAnalysis, StudyError};
use crate::analysis::sampled::{reference_implementation, SampledAnalysis};
use crate::scenario;

/// The facts the claims' `fact` checks need, by key, from analysing each scenario they name
/// (no robustness maps).
pub fn claim_facts(
    claims: &crate::analysis::ClaimSet,
) -> Result<std::collections::BTreeMap<String, f64>, StudyError> {
    claim_facts_with_law(claims, crate::model::grinding::ForceLaw::Thesis)
}

/// [`claim_facts`] with every scenario's force law replaced by `law`.
pub fn claim_facts_with_law(
    claims: &crate::analysis::ClaimSet,
    law: crate::model::grinding::ForceLaw,
) -> Result<std::collections::BTreeMap<String, f64>, StudyError> {
    Ok(facts_of(&claim_assessments(claims, law)?))
}

/// Each scenario a claim's `fact` check names, with its force law replaced by `law`, assessed
/// once at t = 5 s, by name ([`assess_for_facts`]). Each includes its sampled loop's modes at
/// [`reference_implementation`]: the verdict's sampling margin is computed from them in any
/// case, so keeping them costs nothing, and the sampled facts and the sensitivity study read
/// them from here. What neither reads (robust boxes, the path, simulated noise) is left out.
pub fn claim_assessments(
    claims: &crate::analysis::ClaimSet,
    law: crate::model::grinding::ForceLaw,
) -> Result<std::collections::BTreeMap<String, ScenarioAnalysis>, StudyError> {
    use rayon::prelude::*;
    let reference = reference_implementation();
    let mut names: Vec<String> = Vec::new();
    for c in &claims.claim {
        let crate::analysis::Check::Fact { key, .. } = &c.check else {
            continue;
        };
        let name = key.split('/').next().unwrap_or("").to_string();
        if !names.contains(&name) {
            names.push(name);
        }
    }
    // Each assessment is deterministic and independent of the others: they run side by side,
    // and the first error in the claims' order is the one reported.
    let results: Vec<Result<ScenarioAnalysis, StudyError>> = names
        .par_iter()
        .map(|name| {
            let sc = scenario::load(name)?.with_law(law);
            assess_for_facts(&sc, 5.0, &reference)
        })
        .collect();
    names
        .into_iter()
        .zip(results)
        .map(|(n, r)| Ok((n, r?)))
        .collect()
}

/// The facts of [`claim_facts`] read from the scenarios' assessments, keyed
/// `NAME/MODE/abscissa` (1/s), `NAME/MODE/least_damping` (the least damping ratio of its
/// oscillatory poles, where it has one), `NAME/MODE/critical:GAIN` (the gain's unit),
/// `NAME/environment/BRANCH/floor_10`, `NAME/port-GAINMODE/passivity_index` ((m/s)/N) and the
/// sampled facts of [`sampled_facts`].
pub(super) fn facts_of(
    assessments: &std::collections::BTreeMap<String, ScenarioAnalysis>,
) -> std::collections::BTreeMap<String, f64> {
    let mut facts = std::collections::BTreeMap::new();
    for (name, r) in assessments {
        if let Some(s) = &r.sampled {
            sampled_facts(name, &s.analysis, &mut facts);
        }
        let a = &r.analysis;
        for m in &a.modes {
            let abscissa = m
                .poles
                .iter()
                .map(|p| p.re)
                .fold(f64::NEG_INFINITY, f64::max);
            facts.insert(format!("{name}/{}/abscissa", m.name), abscissa);
            let least_damping = m
                .poles
                .iter()
                .filter(|p| p.im != 0.0)
                .filter_map(|p| p.damping)
                .fold(f64::INFINITY, f64::min);
            if least_damping.is_finite() {
                facts.insert(format!("{name}/{}/least_damping", m.name), least_damping);
            }
            for g in &m.critical_gains {
                if let Some(v) = g.critical_value {
                    facts.insert(format!("{name}/{}/critical:{}", m.name, g.gain), v);
                }
            }
        }
        for e in &a.environment {
            facts.insert(
                format!("{name}/environment/{}/floor_10", e.branch),
                e.floor[1][1],
            );
        }
        for p in &a.passivity {
            facts.insert(
                format!("{name}/port-{}/passivity_index", p.gain_mode),
                p.sweep.min,
            );
        }
    }
    facts
}

/// The sampled facts of a scenario at [`reference_implementation`], per mode: `radius` (max |z|),
/// `period_max` and `period_max_delayed` (s; the largest T with every shorter one stable, 0 if
/// none), `lowest_cutoff` (Hz; the lowest stable sensor cut-off, 1 Hz if stable to the scan's
/// end, infinite if none).
fn sampled_facts(
    name: &str,
    a: &SampledAnalysis,
    facts: &mut std::collections::BTreeMap<String, f64>,
) {
    use crate::analysis::sampled::Limit;
    let value = |l: &Limit| match *l {
        Limit::Never(_) => 0.0,
        Limit::Found(v) | Limit::BeyondRange(v) => v,
    };
    for m in &a.modes {
        let key = |what: &str| format!("{name}/sampled/{}/{what}", m.name);
        facts.insert(key("radius"), m.spectral_radius);
        facts.insert(key("period_max"), value(&m.largest_period_s));
        facts.insert(
            key("period_max_delayed"),
            value(&m.largest_period_delayed_s),
        );
        facts.insert(
            key("lowest_cutoff"),
            m.cutoff_bands.first().map_or(f64::INFINITY, |b| b.lo),
        );
    }
}

/// The claims about scenario `sc` that its run alone decides (reference-data/thesis_claims.toml;
/// a claim that needs another run or the stability analysis is left out).
pub fn own_outcomes(
    sc: &crate::scenario::Scenario,
    trace: &crate::sim::Trace,
    stats: crate::sim::SolverStats,
) -> Vec<crate::analysis::Outcome> {
    let mut runs = std::collections::BTreeMap::new();
    runs.insert(
        sc.name().to_string(),
        Ok((trace.clone(), stats, sc.force_limit())),
    );
    crate::analysis::evaluate_claims(&crate::analysis::ClaimSet::thesis(), &runs)
        .into_iter()
        .filter(|o| {
            o.scenario == sc.name() && o.verdict != crate::analysis::ClaimVerdict::NotCheckable
        })
        .collect()
}
