//! The plant's friction is one model in both loops (docs/deployment.md, "Friction"), so the
//! digital loop tends to the continuous loop as its sample period T → 0: each thesis scenario,
//! sampled at T = 1e-4 and 1e-5 s with an ideal sensor, no delay, no noise and an exact model,
//! against the continuous run under the same `[robot] friction`.
//!
//! The runs are 2 s (the statistics over 1–2 s, after every scenario's start-up and, under
//! stick–slip, simulation 3's break-away at 1.57 s and simulation 6's at 0.56 s). Tolerances at
//! T = 1e-5 s: 1 µm in mean and max e_n, 0.5 % (and 0.005 kgf) in mean F_n. The zero-order hold's
//! error is first order in T: at 1e-5 s the tool travels 0.1 µm a sample at 0.01 m/s, and the
//! largest difference measured is 0.3 µm (max e_n, simulation 3 under stick–slip) and 0.13 % in
//! F_n (simulation 9). A friction model that differed between the loops fails by far: before the
//! two were one, simulation 6 sampled stuck and had a mean e_n of 672 µm against the continuous
//! loop's 388 µm.

use deburr::model::grinding::KGF;
use deburr::model::robot::FrictionModel;
use deburr::scenario;
use deburr::sim::{simulate, Implementation};

const NAMES: [&str; 10] = [
    "sim1", "sim2", "sim3", "sim4", "sim5", "sim6", "sim7", "sim8", "sim9", "sim10",
];
const DURATION: f64 = 2.0;
const FROM: f64 = 1.0;

/// Mean e_n and max |e_n| (m) and the time-average F_n from the impulse (N) over [FROM, DURATION].
pub(crate) fn stats(name: &str, friction: FrictionModel, period: Option<f64>) -> [f64; 3] {
    let mut sc = scenario::load(name).unwrap();
    sc = sc.with_friction(friction).unwrap();
    sc = sc
        .with_implementation(period.map(|t| Implementation::sampled(t).unwrap()))
        .unwrap();
    sc = sc.with_options(|o| o.t_end = DURATION).unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap_or_else(|e| panic!("{name} {friction:?} at T = {period:?}: {e}"));
    let after: Vec<_> = tr.samples.iter().filter(|s| s.t >= FROM).collect();
    let (a, b) = (after[0], after[after.len() - 1]);
    [
        after.iter().map(|s| s.e_n).sum::<f64>() / after.len() as f64,
        after.iter().map(|s| s.e_n.abs()).fold(0.0, f64::max),
        (b.impulse[0] - a.impulse[0]) / (b.t - a.t),
    ]
}

/// Each way scenario `name`'s digital run fails to converge: at T = 1e-5 s outside the
/// tolerances of its continuous run (1 µm in mean and max e_n, 0.5 % in mean F_n over 1–2 s),
/// or further from it than at 1e-4 s (plus the tolerance's tenth).
pub(crate) fn divergence(name: &str, friction: FrictionModel) -> Vec<String> {
    let mut failures = Vec::new();
    let c = stats(name, friction, None);
    let d4 = stats(name, friction, Some(1e-4));
    let d5 = stats(name, friction, Some(1e-5));
    let tol = [1e-6, 1e-6, (5e-3 * c[2].abs()).max(5e-3 * KGF)];
    for (k, what) in ["mean e_n", "max |e_n|", "mean F_n"].iter().enumerate() {
        let (e4, e5) = ((d4[k] - c[k]).abs(), (d5[k] - c[k]).abs());
        if e5 > tol[k] || e5 > e4 + 0.1 * tol[k] {
            failures.push(format!(
                "{name} {what}: continuous {:.6e}, T = 1e-4 {:.6e}, T = 1e-5 {:.6e}",
                c[k], d4[k], d5[k]
            ));
        }
    }
    failures
}

/// [`divergence`] over the thesis' scenarios.
fn divergences(friction: FrictionModel) -> Vec<String> {
    NAMES
        .iter()
        .flat_map(|name| divergence(name, friction))
        .collect()
}

#[test]
fn digital_loop_converges_to_the_continuous_loop_under_the_thesis_friction() {
    let failures = divergences(FrictionModel::Thesis);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn digital_loop_converges_to_the_continuous_loop_under_stick_slip() {
    let failures = divergences(FrictionModel::StickSlip);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Stiction is its own effect, apart from sampling: in the continuous loop, stick–slip holds
/// simulation 6's joint 1 from 5 ms to 0.56 s, and its mean e_n over 1–2 s is 863 µm against
/// 418 µm under the thesis' friction; simulation 5, whose joints never come to rest, is the
/// same under both to 0.01 µm.
#[test]
fn stiction_changes_simulation_6_and_not_simulation_5() {
    let thesis = stats("sim6", FrictionModel::Thesis, None);
    let stick = stats("sim6", FrictionModel::StickSlip, None);
    assert!(
        (thesis[0] - 418.2e-6).abs() < 1e-6 && (stick[0] - 863.3e-6).abs() < 1e-6,
        "sim6 mean e_n: thesis {:.4e} m, stick–slip {:.4e} m",
        thesis[0],
        stick[0]
    );
    let thesis = stats("sim5", FrictionModel::Thesis, None);
    let stick = stats("sim5", FrictionModel::StickSlip, None);
    assert!((thesis[1] - stick[1]).abs() < 1e-8, "{thesis:?} {stick:?}");
}

/// A slipping joint whose velocity changes sign inside the rest band |q̇| ≤ STILL is an event
/// (it reaches rest), not a discontinuity the step size must resolve. Franka's Cartesian
/// impedance under stick–slip at 1 kHz with one sample of delay and no effective torque-rate
/// limit (1e6 N·m per sample): its first held torque sets a joint slipping at vanishing speed,
/// where before the digital integrator gave up after 5 000 000 steps at t = 0.33 ms. The first
/// 50 ms now run to the end.
#[test]
fn a_velocity_sign_change_inside_the_rest_band_is_an_event() {
    let (text, _, dir) =
        scenario::source("cartesian_impedance5", std::path::Path::new("")).unwrap();
    let text = text
        .replace("torque_step_limit = 1.0", "torque_step_limit = 1e6")
        .replacen(
            "[controller]",
            "[robot]\nfriction = \"stick_slip\"\n\n[controller]",
            1,
        )
        + "\n[implementation]\nsample_period = 1e-3\ndelay_samples = 1\n";
    let sc = deburr::scenario::Scenario::from_toml(&text, "ci-stick-slip", &dir)
        .unwrap()
        .with_duration(0.05)
        .unwrap();
    let (trace, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(trace.samples.last().unwrap().t >= 0.05 - 1e-9);
}
