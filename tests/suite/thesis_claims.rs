//! The claims of the thesis (reference-data/thesis_claims.toml): every verdict we stand behind,
//! re-decided from fresh runs, so a regression fails CI.

use std::collections::BTreeMap;

use deburr::analysis::{evaluate_claims_with_facts, Check, ClaimSet, ClaimVerdict};
use deburr::scenario;
use deburr::sim::simulate;

/// Every claim of `claims` decided on fresh runs of the scenarios it names.
fn decided(claims: &ClaimSet) -> Vec<deburr::analysis::Outcome> {
    let mut names: Vec<String> = claims.claim.iter().map(|c| c.scenario.clone()).collect();
    for c in &claims.claim {
        if let Check::Compare {
            other_scenario: Some(o),
            ..
        } = &c.check
        {
            names.push(o.clone());
        }
    }
    names.sort();
    names.dedup();
    let mut runs = BTreeMap::new();
    for n in &names {
        let sc = scenario::load(n).unwrap();
        let r = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
            .map(|(t, s)| (t, s, sc.force_limit()))
            .map_err(|e| e.to_string());
        runs.insert(n.clone(), r);
    }
    let facts = deburr::study::claim_facts(claims).unwrap();
    evaluate_claims_with_facts(claims, &runs, &facts)
}

/// The verdict of every claim of the controllers' sources and the thesis' recommendations 3
/// and 4 (reference-data/controller_claims.toml) is the one the file stands behind.
#[test]
fn controller_claims_verdicts_hold() {
    let outcomes = decided(&ClaimSet::controllers());
    assert_eq!(outcomes.len(), 8);
    for o in &outcomes {
        eprintln!("{}: {:?} — {}", o.id, o.verdict, o.measured);
        assert_eq!(
            o.verdict, o.expected,
            "{}: {} — {}",
            o.id, o.text, o.measured
        );
    }
}

#[test]
fn claims_verdicts_hold() {
    let claims = ClaimSet::thesis();
    let outcomes = decided(&claims);
    assert!(outcomes.len() >= 20);
    for o in &outcomes {
        assert_eq!(
            o.verdict, o.expected,
            "{}: {} — {}",
            o.id, o.text, o.measured
        );
    }
    assert!(outcomes
        .iter()
        .any(|o| o.verdict == ClaimVerdict::Contradicted));
    // The tally `deburr reproduce` prints counts the same outcomes.
    let tally = deburr::analysis::Tally::of(&outcomes);
    let count = |v: ClaimVerdict| outcomes.iter().filter(|o| o.verdict == v).count();
    assert_eq!(
        (
            tally.claims,
            tally.confirmed,
            tally.contradicted,
            tally.not_checkable,
            tally.unexpected
        ),
        (
            outcomes.len(),
            count(ClaimVerdict::Confirmed),
            count(ClaimVerdict::Contradicted),
            count(ClaimVerdict::NotCheckable),
            0
        )
    );
    let mut flipped = outcomes.clone();
    flipped[0].verdict = match flipped[0].expected {
        ClaimVerdict::Confirmed => ClaimVerdict::Contradicted,
        _ => ClaimVerdict::Confirmed,
    };
    assert_eq!(deburr::analysis::Tally::of(&flipped).unexpected, 1);
    // every thesis simulation has at least one claim
    for s in scenario::THESIS_SCENARIOS {
        assert!(
            outcomes.iter().any(|o| o.scenario == s),
            "no claim about {s}"
        );
    }
}
