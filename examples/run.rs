//! A scenario run through the library: load a built-in scenario (or a file), simulate it, and
//! summarise the run after its transient, as `deburr run` does.
//!
//! `cargo run --release --example run [-- SCENARIO]` (default sim5)

use deburr::analysis::Summary;
use deburr::model::grinding::KGF;
use deburr::number::Sig;
use deburr::scenario;
use deburr::study::run_scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sim5".into());
    let sc = scenario::load(&name)?;
    let (trace, stats) = run_scenario(&sc, &mut |_t| {})?;
    let s = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
    println!(
        "{}: {} samples over {} s",
        sc.name(),
        trace.samples.len(),
        sc.options().t_end
    );
    println!(
        "after {} s: mean e_n = {} µm, RMS e_n = {} µm, mean F_n = {} kgf, peak F_n = {} kgf",
        sc.transient(),
        Sig(s.e_n.mean * 1e6, 4),
        Sig(s.e_n.rms * 1e6, 4),
        Sig(s.f_n.mean / KGF, 4),
        Sig(s.f_n.max / KGF, 4)
    );
    println!(
        "solver: {} steps, {} rejected",
        stats.steps, stats.rejected_steps
    );
    Ok(())
}
