//! ros2_controllers' users' question (#1178, #1169; docs/controllers/gain_change.md): what does
//! an online change of the admittance's parameters do? On `admittance5`'s task (ros2_control's
//! test mass 5.5 kg and damping ratio 2.828427, its default force filter α = 0.05) with a
//! stiffness of 2141 N/m along n (stable at 1 kHz with one sample of delay, docs/controllers.md,
//! "What the admittance parameters do"), each change at t = 5 s of the digital loop at 1 kHz
//! with one sample of delay, as a step and as a 1 s ramp:
//!
//! - the certificate across it: a common discrete Lyapunov function of the sampled loops before
//!   and after (at their own operating points, plunging and retracting), verified exactly
//!   (analysis::sampled::common_certificate); it makes any sequence of changes between the two
//!   stable;
//! - the transient against the same run without the change, sample by sample, both on the flat
//!   edge the operating points come from (so the burrs' own response does not count):
//!   the largest |ΔF_n| and |Δe_t| after 5 s, and their means over 9–10 s (the new equilibrium's
//!   shift, what is left when the transient has passed).
//!
//! `cargo run --release --example gain_change` prints the Markdown table committed in
//! docs/controllers/gain_change.md.

use deburr::analysis::sampled::{common_certificate, kept_discrete, CommonOutcome, ModeAt};
use deburr::analysis::stability::operating_point;
use deburr::control::{Admittance, Controller, Gain};
use deburr::model::grinding::Branch;
use deburr::sim::{simulate, GainChange, Implementation, Noise};

fn with(c: &Controller, kind: deburr::control::GainKind, v: [f64; 2]) -> Controller {
    let c = c.with_gain(0, Gain { kind, axis: 0 }, v[0]);
    c.with_gain(0, Gain { kind, axis: 1 }, v[1])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sc = deburr::scenario::load("admittance5")?;
    let base = with(
        sc.closed_loop().controller(),
        Admittance::STIFFNESS,
        [2141.0, 214.1],
    );
    let imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None)?;
    let s0 = sc.closed_loop().physics_map_start();
    // Along n, the selected axis; t is not an admittance axis.
    let changes: [(&str, Controller); 5] = [
        (
            "K_n 2141 → 21410 N/m",
            with(&base, Admittance::STIFFNESS, [21410.0, 214.1]),
        ),
        (
            "K_n 2141 → 214.1 N/m",
            with(&base, Admittance::STIFFNESS, [214.1, 214.1]),
        ),
        (
            "K_n 2141 → 0 N/m",
            with(&base, Admittance::STIFFNESS, [0.0, 214.1]),
        ),
        (
            "M_n 5.5 → 30 kg",
            with(&base, Admittance::MASS, [30.0, 5.5]),
        ),
        (
            "ζ_n 2.83 → 0.5",
            with(&base, Admittance::DAMPING_RATIO, [0.5, 2.828427]),
        ),
    ];
    // The runs on the flat edge the operating points come from (h_c plus the burrs' mean
    // height), so that the burrs' own response does not count as the change's.
    let (flat, _) = operating_point(
        &sc.closed_loop().clone().with_controller(base.clone()),
        sc.options(),
        sc.x0(),
        5.0,
        (s0, s0 + 0.1),
    )?;
    let unchanged = simulate(
        &flat.clone().with_implementation(Some(imp.clone()))?,
        sc.options(),
        sc.x0(),
        &mut |_| {},
    )?
    .0;
    println!("| change at t = 5 s | common P, plunging | common P, retracting | ramp (s) | peak \\|ΔF_n\\| (N) | ΔF_n at 9–10 s (N) | peak \\|Δe_t\\| (µm) | Δe_t at 9–10 s (µm) |");
    println!("|---|---|---|---:|---:|---:|---:|---:|");
    for (what, to) in changes {
        let before = sc.closed_loop().clone().with_controller(base.clone());
        let after = sc.closed_loop().clone().with_controller(to.clone());
        let certificate = |branch| -> Result<String, Box<dyn std::error::Error>> {
            let at = ModeAt {
                gain_mode: 0,
                branch,
            };
            let mut mats = Vec::new();
            for cl in [&before, &after] {
                let (flat, op) = operating_point(cl, sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1))?;
                mats.push(kept_discrete(&flat, &imp, &op, at)?);
            }
            if mats[0].nrows() != mats[1].nrows() {
                return Ok("the loops keep different states".into());
            }
            let radius = |a: &nalgebra::DMatrix<f64>| deburr::analysis::sampled::spectral_radius(a);
            let (r0, r1) = (radius(&mats[0]), radius(&mats[1]));
            if r0 >= 1.0 || r1 >= 1.0 {
                return Ok(format!("none: max \\|z\\| {r0:.6} → {r1:.6}"));
            }
            Ok(match common_certificate(&mats[0], &mats) {
                CommonOutcome::Verified(_) => format!("verified ({r0:.6} → {r1:.6})"),
                other => format!("{} ({r0:.6} → {r1:.6})", other.describe()),
            })
        };
        let (cp, cr) = (
            certificate(Branch::PLUNGING)?,
            certificate(Branch::RETRACTING)?,
        );
        for ramp in [0.0, 1.0] {
            let change = GainChange {
                at: 5.0,
                ramp,
                to: to.clone(),
            };
            let digital = flat
                .clone()
                .with_implementation(Some(imp.clone().with_gain_change(change)?))?;
            let row = match simulate(&digital, sc.options(), sc.x0(), &mut |_| {}) {
                Ok((tr, _)) => {
                    // Against the unchanged run on the same edge, sample by sample.
                    let d = |f: &dyn Fn(&deburr::sim::Sample) -> f64, t0: f64, t1: f64| {
                        tr.samples
                            .iter()
                            .zip(&unchanged.samples)
                            .filter(|(s, _)| s.t >= t0 && s.t < t1)
                            .map(|(s, u)| f(s) - f(u))
                            .collect::<Vec<f64>>()
                    };
                    let peak = |v: Vec<f64>| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let last = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
                    format!(
                        "{:.2} | {:.2} | {:.1} | {:.1}",
                        peak(d(&|s| s.f_n, 5.0, 10.0)),
                        last(d(&|s| s.f_n, 9.0, 10.0)),
                        peak(d(&|s| s.e_t, 5.0, 10.0)) * 1e6,
                        last(d(&|s| s.e_t, 9.0, 10.0)) * 1e6
                    )
                }
                Err(e) => format!("fails: {e} | | | "),
            };
            println!("| {what} | {cp} | {cr} | {ramp} | {row} |");
        }
    }
    Ok(())
}
