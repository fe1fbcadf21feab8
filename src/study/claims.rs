//! The facts the thesis' claims check (reference-data/thesis_claims.toml, `fact` checks): each
//! scenario a claim names analysed once, its modes' abscissae, critical gains, passivity indices
//! and, where asked, its sampled loop's limits at [`reference_implementation`].

use super::{analyze_scenario, StudyError};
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
    let mut facts = std::collections::BTreeMap::new();
    let mut done = std::collections::BTreeSet::new();
    for c in &claims.claim {
        let crate::analysis::Check::Fact { key, .. } = &c.check else {
            continue;
        };
        let name = key.split('/').next().unwrap_or("").to_string();
        if !done.insert(name.clone()) {
            continue;
        }
        let sc = scenario::load(&name)?.with_law(law);
        let wants_sampled = claims.claim.iter().any(|c| {
            matches!(&c.check, crate::analysis::Check::Fact { key, .. }
                if key.starts_with(&format!("{name}/sampled/")))
        });
        // With sampled facts, the assessment's own sampled loop at the reference implementation
        // (the one its sampling margin is computed from) gives them.
        let reference = reference_implementation();
        let r = analyze_scenario(
            &sc,
            &name,
            5.0,
            0,
            wants_sampled.then_some(&reference),
            &|| {},
        )?;
        if let Some(s) = &r.sampled {
            sampled_facts(sc.name(), &s.analysis, &mut facts);
        }
        let a = r.analysis;
        for m in &a.modes {
            let abscissa = m
                .poles
                .iter()
                .map(|p| p.re)
                .fold(f64::NEG_INFINITY, f64::max);
            facts.insert(format!("{name}/{}/abscissa", m.name), abscissa);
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
    Ok(facts)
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
