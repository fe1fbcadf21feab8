//! The fuzz target, on stable (cargo-fuzz needs nightly): mutated built-in scenario files through
//! parse + validate + a short run. Whatever the text, the library must return a value or an
//! error, never panic; an error must name a field or a line; a scenario that builds must run
//! its first 20 ms or fail with a solver error, never panic or hang.
//!
//! `DEBURR_FUZZ_CASES` sets the number of executions (default 3000, about a second; the measured
//! run of 10⁶ is in benches/README.md, "Fuzzing").

use crate::common;

use std::sync::atomic::{AtomicU64, Ordering};

use common::strategies::{apply_edits, text_edits};
use deburr::scenario::{Scenario, BUILTIN};
use proptest::prelude::*;

/// Simulated time of a run of a mutated scenario that builds, s.
const SHORT_RUN: f64 = 0.02;

/// The short run's step limit (a 10 s thesis run takes 2 000 – 60 000 steps).
const MAX_STEPS: usize = 20_000;

static EXECUTIONS: AtomicU64 = AtomicU64::new(0);
static BUILT: AtomicU64 = AtomicU64::new(0);
static RAN: AtomicU64 = AtomicU64::new(0);

fn cases() -> u32 {
    std::env::var("DEBURR_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

/// Longest one execution may take, s: parse, validation and a 20 ms run are milliseconds.
const SLOWEST: f64 = 5.0;

fn execute(text: &str) -> Result<(), TestCaseError> {
    let start = std::time::Instant::now();
    let r = execute_unclocked(text);
    let took = start.elapsed().as_secs_f64();
    prop_assert!(took < SLOWEST, "took {took:.1} s:\n{text}");
    r
}

fn execute_unclocked(text: &str) -> Result<(), TestCaseError> {
    EXECUTIONS.fetch_add(1, Ordering::Relaxed);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    match Scenario::from_toml(text, "fuzz.toml", &dir) {
        Err(e) => {
            let m = e.to_string();
            prop_assert!(m.starts_with("fuzz.toml") || m.contains("fuzz.toml"), "{m}");
            prop_assert!(m.len() < 2_000, "a {} byte message", m.len());
        }
        Ok(sc) => {
            BUILT.fetch_add(1, Ordering::Relaxed);
            // A short run (its output interval no longer than it). A mutant made stiff (a gain
            // of 1e6 under an explicit method) is refused by the step limit as it would be on a
            // long run, not left to take minutes.
            let short = sc.with_options(|o| {
                o.t_end = o.t_end.min(SHORT_RUN);
                o.output_interval = o.output_interval.min(o.t_end);
                o.max_steps = MAX_STEPS;
                o.max_events = MAX_STEPS / 10;
            });
            prop_assert!(short.is_ok(), "{:?}", short.err());
            let sc = short.unwrap();
            if deburr::sim::simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).is_ok() {
                RAN.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
    Ok(())
}

/// The target over `DEBURR_FUZZ_CASES` mutants; prints the tally (with `--nocapture`).
#[test]
fn mutated_scenarios_never_panic() {
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::new(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let result = runner.run(&(0..BUILTIN.len(), text_edits(4)), |(which, edits)| {
        execute(&apply_edits(BUILTIN[which].1, &edits))
    });
    let (n, built, ran) = (
        EXECUTIONS.load(Ordering::Relaxed),
        BUILT.load(Ordering::Relaxed),
        RAN.load(Ordering::Relaxed),
    );
    println!("fuzz: {n} executions, {built} built, {ran} ran");
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(
        n >= u64::from(cases()),
        "{n} executions for {} cases",
        cases()
    );
}

/// Replays one input (a file named by `DEBURR_FUZZ_REPLAY`) through the fuzz target, e.g. a
/// failing case printed by `mutated_scenarios_never_panic`.
#[test]
#[ignore = "a tool: DEBURR_FUZZ_REPLAY=FILE cargo test --release --test suite fuzz_scenarios::replay -- --ignored"]
fn replay() {
    let path = std::env::var("DEBURR_FUZZ_REPLAY").expect("DEBURR_FUZZ_REPLAY names a file");
    let text = std::fs::read_to_string(&path).expect("a readable file");
    let start = std::time::Instant::now();
    let r = execute(&text);
    println!(
        "replay {path}: {r:?} in {:.3} s",
        start.elapsed().as_secs_f64()
    );
    assert!(r.is_ok(), "{r:?}");
}

/// The edits do reach the library's every stage: some mutants build and run, most do not.
#[test]
fn the_mutations_reach_parse_build_and_run() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strat = (0..BUILTIN.len(), text_edits(4));
    let (mut refused, mut built) = (0, 0);
    for _ in 0..400 {
        let (which, edits) = strat.new_tree(&mut runner).unwrap().current();
        let text = apply_edits(BUILTIN[which].1, &edits);
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        match Scenario::from_toml(&text, "fuzz.toml", &dir) {
            Ok(_) => built += 1,
            Err(_) => refused += 1,
        }
    }
    assert!(
        refused > 100 && built > 20,
        "refused {refused}, built {built}"
    );
}
