//! The exact linearisation of a closed loop at its operating point, its eigenvalues, and the
//! verdict with margins that `deburr analyze` leads with (docs/stability.md).
//!
//! `cargo run --release --example linearise [-- SCENARIO]` (default sim6)

use deburr::analysis::stability::{eigen_analysis, linearise, operating_point, OperatingPointSpec};
use deburr::model::grinding::Branch;
use deburr::scenario;
use deburr::study::analyze_scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sim6".into());
    let sc = scenario::load(&name)?;
    let (cl, opts) = (sc.closed_loop(), sc.options());

    // By hand: the state 5 s into the run on a flat edge, the loop linearised while plunging.
    let spec = OperatingPointSpec::of_run(cl, opts, sc.x0(), 5.0);
    let (flat, op) = operating_point(cl, opts, sc.x0(), spec.t, spec.s_range)?;
    let lin = linearise(&flat, &op, Branch::PLUNGING, 0).map_err(|e| e.to_string())?;
    println!(
        "{name} plunging at t = {} s: A is {}×{}",
        op.t,
        lin.a.nrows(),
        lin.a.ncols()
    );
    for p in eigen_analysis(&lin.a)? {
        println!("  λ = {:.4e} {:+.4e} i (1/s)", p.re, p.im);
    }

    // The whole assessment as `deburr analyze` makes it: every mode, the verdict and its margins
    // (the sample period's from the loop at 1 kHz with a one-sample delay), no maps.
    let a = analyze_scenario(&sc, &name, 5.0, 0, None, &|| {})?.analysis;
    println!("verdict: {}", a.verdict.summary);
    for line in a.verdict.margins.lines() {
        println!("  {line}");
    }
    Ok(())
}
