//! A Lyapunov certificate, found in floating point and verified in exact rational arithmetic:
//! P ≻ 0 and AᵀP + PA ≺ −2αP for the loop's A in one contact mode (docs/stability.md,
//! "Lyapunov certificates"); a tampered copy is rejected.
//!
//! `cargo run --release --example certify [-- SCENARIO]` (default sim1)

use deburr::analysis::stability::{linearise, operating_point, OperatingPointSpec};
use deburr::analysis::stability::{lyapunov_certificate, verify_certificate};
use deburr::model::grinding::Branch;
use deburr::scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sim1".into());
    let sc = scenario::load(&name)?;
    let (cl, opts) = (sc.closed_loop(), sc.options());
    let spec = OperatingPointSpec::of_run(cl, opts, sc.x0(), 5.0);
    let (flat, op) = operating_point(cl, opts, sc.x0(), spec.t, spec.s_range)?;
    let lin = linearise(&flat, &op, Branch::RETRACTING, 0).map_err(|e| e.to_string())?;
    let Some(cert) = lyapunov_certificate(&lin.a) else {
        println!("{name} retracting: no certificate (the mode is not asymptotically stable)");
        return Ok(());
    };
    verify_certificate(&cert)?;
    println!(
        "{name} retracting: certificate over {} states verified exactly, decay rate α = {} 1/s (= {:.6})",
        cert.p.len(),
        cert.alpha,
        num_traits::ToPrimitive::to_f64(&cert.alpha).unwrap_or(f64::NAN)
    );
    let mut tampered = cert.clone();
    tampered.p[0][0] = -tampered.p[0][0].clone();
    println!(
        "with P₀₀ negated: {}",
        match verify_certificate(&tampered) {
            Ok(()) => "verifies (it should not)".to_string(),
            Err(e) => format!("rejected: {e}"),
        }
    );
    Ok(())
}
