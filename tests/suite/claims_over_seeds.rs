//! The claims over random edges (`deburr reproduce --seeds 100`, committed in
//! docs/claims/claims_over_seeds.{md,csv}): three of the hundred seeds recomputed match the
//! committed verdicts; seed 1 gives the verdicts we stand behind; the seed really changes the
//! edge.

use deburr::analysis::{metric, ClaimSet, ClaimVerdict};
use deburr::scenario::{self, Scenario, THESIS_SCENARIOS};
use deburr::sim::simulate;
use deburr::study::claim_facts;
use deburr::sweep::seeds::{claims_over_seeds, with_burr_seed};
use deburr::sweep::tables::claims_over_seeds_csv;

fn label(v: ClaimVerdict) -> &'static str {
    match v {
        ClaimVerdict::Confirmed => "confirmed",
        ClaimVerdict::Contradicted => "contradicted",
        ClaimVerdict::NotCheckable => "not_checkable",
    }
}

#[test]
fn committed_claims_over_seeds_are_recomputed() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed =
        std::fs::read_to_string(root.join("docs/claims/claims_over_seeds.csv")).unwrap();
    let md = std::fs::read_to_string(root.join("docs/claims/claims_over_seeds.md")).unwrap();
    assert!(md.starts_with("# The thesis' claims over 100 random edges"));
    let header: Vec<&str> = committed.lines().next().unwrap().split(',').collect();
    assert_eq!(header.len(), 2 + 100, "100 seeds");

    let claims = ClaimSet::thesis();
    let names = claims.scenarios(&THESIS_SCENARIOS);
    let facts = claim_facts(&claims).unwrap();
    let seeds = [1u64, 37, 100];
    let t = claims_over_seeds(&claims, &names, &facts, &seeds, &|| {}).unwrap();
    for (k, line) in committed.lines().skip(1).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0], t.claims[k]);
        for (i, s) in seeds.iter().enumerate() {
            let col = header
                .iter()
                .position(|h| *h == format!("seed_{s}"))
                .unwrap();
            assert_eq!(
                cells[col],
                label(t.verdicts[k][i]),
                "{} on seed {s}",
                t.claims[k]
            );
        }
    }
    // Seed 1 is the scenarios' own edge: the verdicts we stand behind.
    for (k, c) in claims.claim.iter().enumerate() {
        assert_eq!(t.verdicts[k][0], c.expected, "{}", c.id);
    }
    // The table's own rows and columns.
    let csv = claims_over_seeds_csv(&t);
    assert_eq!(csv.lines().count(), claims.claim.len() + 1);
    assert!(csv.starts_with("claim,scenario,seed_1,seed_37,seed_100\n"));
}

#[test]
fn the_burr_seed_changes_the_edge() {
    let sc = scenario::load("sim1").unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let rms = |text: &str| {
        let s = Scenario::from_toml(text, "sim1", &dir).unwrap();
        let (trace, _) = simulate(s.closed_loop(), s.options(), s.x0(), &mut |_| {}).unwrap();
        metric(&trace, "rms_e_n", (1.0, 10.0), None).unwrap()
    };
    let own = rms(&sc.source_text());
    let one = rms(&with_burr_seed(&sc.source_text(), 1).unwrap());
    let two = rms(&with_burr_seed(&sc.source_text(), 2).unwrap());
    assert_eq!(own, one, "seed 1 is sim1's own edge");
    assert!((one - two).abs() > 1e-3 * one, "{one} vs {two}");
    // Scenarios without random burrs are not seeded.
    let sim9 = scenario::load("sim9").unwrap();
    assert_eq!(with_burr_seed(&sim9.source_text(), 2), None);
}
