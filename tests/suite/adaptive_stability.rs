//! The adaptive loop at frozen estimates (proofs/adaptive_stability.md): one quadratic Lyapunov
//! function for every frozen estimate of a range and both contact modes, its decay rate verified
//! exactly in rationals; where none exists the SDP says so; and the adaptive runs keep their
//! estimates inside the certified range.

use deburr::analysis::stability::{frozen_estimates, verify_common_decay, FrozenFamily};
use deburr::model::grinding::GrindingParams;
use deburr::model::grinding::ProcessVariation;
use deburr::scenario::{self, Scenario};
use deburr::sim::{simulate, ClosedLoop};

/// The family of `cl` at the estimates Λm × `ratios`, operating points 5 s into the flat-edge
/// run (as `deburr analyze`).
fn family(sc: &Scenario, cl: &ClosedLoop, ratios: &[f64]) -> FrozenFamily {
    let l = cl.grinding().removal_parameter;
    let cases: Vec<_> = ratios.iter().map(|r| (cl, l * r)).collect();
    frozen_estimates(&cases, sc.options(), sc.x0(), 5.0).unwrap()
}

/// The slowest decay rate among the family's models, min(−Re λ), 1/s.
fn slowest(f: &FrozenFamily) -> f64 {
    f.points
        .iter()
        .flat_map(|p| p.abscissa)
        .map(|a| -a)
        .fold(f64::INFINITY, f64::min)
}

/// The unknown wheel: every frozen estimate from Λm/2 to 2Λm (five, log-spaced), plunging and
/// retracting, shares one P, verified exactly with decay rate α ≈ 0.101 1/s (the slowest model
/// decays at 0.358 1/s: one P for ten models costs margin). No P can certify a rate faster than
/// the slowest model's. From Λm/4 to 4Λm the SDP is infeasible: no common quadratic Lyapunov
/// function exists there, and the check says so instead of passing.
#[test]
fn frozen_estimates_of_the_unknown_wheel_share_a_lyapunov_function() {
    let sc = scenario::load("sim2-unknown-wheel-adaptive").unwrap();
    let r = std::f64::consts::SQRT_2;
    let f = family(&sc, sc.closed_loop(), &[0.5, 1.0 / r, 1.0, r, 2.0]);
    assert_eq!(f.states, ["n", "t", "n_dot", "t_dot"]);
    assert_eq!(f.models.len(), 10);
    let (p, alpha) = (f.common.as_ref().unwrap(), f.decay_rate.unwrap());
    println!("α = {alpha} 1/s, slowest model {} 1/s", slowest(&f));
    assert!(alpha > 0.05 && alpha < slowest(&f));
    assert!(verify_common_decay(p, &f.models, alpha));
    assert!(!verify_common_decay(p, &f.models, 1.01 * slowest(&f)));
    let wide = family(&sc, sc.closed_loop(), &[0.25, 1.0, 4.0]);
    assert!(wide.common.is_none() && wide.decay_rate.is_none());
    assert!(slowest(&wide) > 0.0, "each model is stable on its own");
}

/// Simulation 6's P/F controller with its set-point adapted (sim6-sharp-wheel-adaptive): its
/// force integral makes the loop all but independent of the set-point, so one P covers every
/// frozen estimate from Λm/4 to 4Λm, where the impedance loop has none. Its rate is that of
/// the force integral's mode, 1.17e-3 1/s (a time constant of 14 minutes): the guarantee is
/// real but slow. The SDP needs the models balanced first (∫e_f in N·s beside positions in m):
/// unbalanced, clarabel stops with a numerical error even for one model.
#[test]
fn frozen_set_points_of_the_pf_controller_share_a_lyapunov_function() {
    let sc = scenario::load("sim6-sharp-wheel-adaptive").unwrap();
    let f = family(&sc, sc.closed_loop(), &[0.25, 0.5, 1.0, 2.0, 4.0]);
    assert_eq!(
        f.states,
        ["n", "t", "n_dot", "t_dot", "int_e_pt", "int_e_fn"]
    );
    let alpha = f.decay_rate.unwrap();
    println!("α = {alpha} 1/s, slowest model {} 1/s", slowest(&f));
    assert!(alpha > 0.99 * slowest(&f) && alpha < slowest(&f));
    assert!(verify_common_decay(
        f.common.as_ref().unwrap(),
        &f.models,
        alpha
    ));
}

/// The worn wheel, frozen at Λm/Λm₀ = 1, ½ and ¼: at each, the estimates 0.8 … 1.25 × Λm share
/// one P whose verified rate is within 1 % of the slowest model's. Across the wear levels
/// themselves there is none (the plant's own fourfold change; proofs/adaptive_stability.md §5).
#[test]
fn frozen_estimates_of_the_worn_wheel_share_a_lyapunov_function_at_each_wear() {
    let sc = scenario::load("sim2-worn-wheel-adaptive").unwrap();
    let l0 = sc.closed_loop().grinding().removal_parameter;
    let mut plants = Vec::new();
    for w in [1.0, 0.5, 0.25] {
        let cl = sc
            .closed_loop()
            .clone()
            .with_process(ProcessVariation::new(None, vec![]).unwrap())
            .with_grinding(GrindingParams {
                removal_parameter: l0 * w,
                ..sc.closed_loop().grinding().clone()
            });
        let f = family(&sc, &cl, &[0.8, 1.0, 1.25]);
        let alpha = f.decay_rate.unwrap();
        println!(
            "wear {w}: α = {alpha} 1/s, slowest model {} 1/s",
            slowest(&f)
        );
        assert!(
            alpha > 0.99 * slowest(&f) && alpha < slowest(&f),
            "wear {w}"
        );
        plants.push(cl);
    }
    let cases: Vec<_> = plants
        .iter()
        .map(|cl| (cl, cl.grinding().removal_parameter))
        .collect();
    let across = frozen_estimates(&cases, sc.options(), sc.x0(), 5.0).unwrap();
    assert!(across.common.is_none());
}

/// The adaptive runs keep their estimates inside the certified ranges once they exist: the
/// unknown wheel's within Λm × [0.5, 2] of the plant's, the worn wheel's within [0.8, 1.25] of
/// the plant's Λm at that time (measured: 0.990 … 1.040 and 1.004 … 1.140).
#[test]
fn the_adaptive_runs_stay_in_the_certified_range() {
    for (name, lo, hi) in [
        ("sim2-unknown-wheel-adaptive", 0.5, 2.0),
        ("sim2-worn-wheel-adaptive", 0.8, 1.25),
    ] {
        let sc = scenario::load(name).unwrap();
        let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
        let est = deburr::analysis::estimation::loop_estimates(sc.closed_loop(), &tr).unwrap();
        let ratios: Vec<f64> = est
            .iter()
            .filter_map(|e| e.removal_parameter.map(|l| l / e.true_removal_parameter))
            .collect();
        let (min, max) = ratios
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
        println!(
            "{name}: Λ̂m/Λm in [{min:.4}, {max:.4}] over {} samples",
            ratios.len()
        );
        assert!(
            ratios.len() > 9000,
            "{name}: the estimate exists from the first contact on"
        );
        assert!(min > lo && max < hi, "{name}: [{min}, {max}]");
    }
}

/// `deburr analyze` of an adaptive scenario reports the frozen-estimate check: for the unknown
/// wheel (no wear, so the plant frozen at 5 s is the plant) the same α as the family built
/// directly, to the bit; a scenario without an adaptive plan has no such line.
#[test]
fn analyze_reports_the_frozen_estimates() {
    use deburr::analysis::stability::{assess, REPORT_RATIOS};
    let sc = scenario::load("sim2-unknown-wheel-adaptive").unwrap();
    let (a, _) = assess("u", sc.closed_loop(), sc.options(), sc.x0(), 5.0).unwrap();
    let r = a.adaptive.clone().expect("an adaptive report");
    let direct = family(&sc, sc.closed_loop(), &REPORT_RATIOS);
    assert_eq!(r.decay_rate, direct.decay_rate);
    assert!(r.note.contains("verified exactly"), "{}", r.note);
    let text = deburr::record::stability_summary(&a);
    assert!(text.contains("adaptive plan at frozen estimates"));
    let sc2 = scenario::load("sim2").unwrap();
    let (a2, _) = assess("s", sc2.closed_loop(), sc2.options(), sc2.x0(), 5.0).unwrap();
    assert!(a2.adaptive.is_none());
}
