//! A saturated joint at rest (docs/deployment.md, "Friction"): where the torque on a joint is at
//! its limit, the inner loop's friction compensation is cut off, q̈ can point back at q̇ = 0 from
//! both sides, and the motion slides along q̇ = 0 (a Filippov sliding mode): the joint is held.
//! Before this was handled, the solver chased the sliding motion with vanishing steps and gave
//! up after 5 M of them (simulation 5 on a sharp wheel, Λm = 3.6998e-9 m³/(s·kgf), burr seed 4,
//! at t = 0.085 s; and an LSPB path into a 1 mm rectangle at t = 0.744 s).

use deburr::model::robot::FrictionModel;
use deburr::scenario::Scenario;
use deburr::sim::{simulate, Implementation, Trace, STATES};

fn sim5(removal_kgf: f64, seed: u32) -> Scenario {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(dir.join("sim5.toml"))
        .unwrap()
        .replace(
            "removal_parameter_kgf = 1.0e-8",
            &format!("removal_parameter_kgf = {removal_kgf:e}"),
        )
        .replace("seed = 1", &format!("seed = {seed}"));
    Scenario::from_toml(&text, "sim5", &dir).unwrap()
}

fn run(sc: &Scenario) -> (Trace, deburr::sim::SolverStats) {
    simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap_or_else(|e| panic!("{}: {e}", sc.name()))
}

/// Simulation 5 on the sharp wheel with burr seed 4: joint 2's torque is at its limit
/// (−39.2 N·m) from about 0.07 s, and its velocity comes to rest at 0.082 s and stays exactly 0
/// until 0.12 s. Every sample with q̇2 = 0 meets the sliding condition, checked on the closed
/// loop's right-hand side independently of the event code: q̈2 at q̇2 = +1e-9 rad/s is negative
/// and at −1e-9 positive, with τ2 saturated. The whole 10 s run takes under 200 000 steps
/// (102 056 measured), against the 5 M at which it used to stop at 0.085 s.
#[test]
fn a_saturated_joint_slides_at_rest_instead_of_stalling_the_solver() {
    let sc = sim5(3.6998e-9, 4);
    let (tr, stats) = run(&sc);
    assert!(stats.steps < 200_000, "{} steps", stats.steps);
    assert_eq!(tr.samples.last().unwrap().t, 10.0);
    let held: Vec<_> = tr
        .samples
        .iter()
        .filter(|s| s.t > 0.05 && s.qd[1] == 0.0)
        .collect();
    assert!(held.len() >= 30, "{} samples held", held.len());
    for s in held {
        let mut x = [0.0; STATES];
        x[..2].copy_from_slice(&s.q);
        x[2] = s.qd[0];
        x[4..8].copy_from_slice(&s.z);
        let qdd2 = |v: f64| {
            let mut y = x;
            y[3] = v;
            let (dx, aux) = sc.closed_loop().rhs(s.t, &y, 0).unwrap();
            (dx[3], aux.saturated())
        };
        let ((up, sat_up), (down, sat_down)) = (qdd2(1e-9), qdd2(-1e-9));
        assert!(
            up < 0.0 && down > 0.0,
            "t = {}: q̈2(0+) = {up}, q̈2(0−) = {down}",
            s.t
        );
        // The compensation th2·sign(q̇2) pushes τ2 onto its limit on one side.
        assert!(sat_up || sat_down, "t = {}: not saturated", s.t);
    }
}

/// No point of a grid over the wheel (Λm from 3.5e-9 to 2.8e-8 m³/(s·kgf), Hahn and Lindsay's
/// range as `examples/sweeps/sim5-wheels.toml` spans it) × burr seeds 1–8 stalls, under either
/// friction model: each 10 s run of simulation 5 completes within 1 M steps (the sharp wheels
/// saturate joint 2 for most of the run).
#[test]
fn no_wheel_and_edge_of_the_sweep_stalls() {
    for removal in [3.5e-9, 3.6998e-9, 5e-9, 1e-8, 2.8e-8] {
        for seed in 1..=8 {
            for friction in [FrictionModel::Thesis, FrictionModel::StickSlip] {
                let mut sc = sim5(removal, seed);
                sc = sc.with_friction(friction).unwrap();
                sc = sc.with_options(|o| o.max_steps = 1_000_000).unwrap();
                let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
                    .unwrap_or_else(|e| panic!("Λm {removal}, seed {seed}, {friction:?}: {e}"));
                assert_eq!(
                    tr.samples.last().unwrap().t,
                    10.0,
                    "Λm {removal}, seed {seed}, {friction:?}"
                );
            }
        }
    }
}

/// The second case: simulation 5's gains on a 2 s LSPB path from 0.1 to 0.12 m at 0.015 m/s,
/// starting 1 mm clear of the edge, random burrs with a 1 mm rectangle at 0.105–0.11 m and
/// 0.25 mm scallops of 5 mm period. Cutting into the rectangle saturates joint 2, which comes to
/// rest at 0.742 s and is held (it used to stop the solver at 0.744 s). It runs to its end, and
/// sampled at 0.1 ms it agrees with the continuous run in mean F_n to 1 % (114.6 and 115.5 N).
#[test]
fn an_lspb_path_into_a_rectangle_runs_to_its_end() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(dir.join("sim5.toml"))
        .unwrap()
        .replace("duration = 10.0", "duration = 2.0")
        .replace(
            "kind = \"constant\"\nstart = 0.1\nspeed = 0.01",
            "kind = \"lspb\"\nstart = 0.1\nend = 0.12\nspeed = 0.015\nfinal_time = 2.0\n\n\
             [initial]\nclearance_from_edge = 1.0e-3",
        )
        .replace(
            "seed = 1\n",
            "seed = 1\n\n[[edge.burrs]]\nkind = \"rectangle\"\nstart = 0.105\nend = 0.11\n\
             height = 1.0e-3\n\n[[edge.burrs]]\nkind = \"scallops\"\nperiod = 5.0e-3\n\
             cusp_height = 0.25e-3\n",
        )
        + "\n[outputs]\ntransient = 0.0\n";
    let mut sc = Scenario::from_toml(&text, "lspb-rectangle", &dir).unwrap();
    let (tr, stats) = run(&sc);
    assert_eq!(tr.samples.last().unwrap().t, 2.0);
    assert!(stats.steps < 100_000, "{} steps", stats.steps);
    let rest: Vec<f64> = tr
        .samples
        .iter()
        .filter(|s| s.qd[1] == 0.0 && s.t > 0.5)
        .map(|s| s.t)
        .collect();
    assert!(
        rest.first().is_some_and(|t| (0.74..0.75).contains(t)),
        "joint 2 at rest from {:?} s",
        rest.first()
    );
    let mean_f = |tr: &Trace| {
        let (a, b) = (&tr.samples[0], tr.samples.last().unwrap());
        (b.impulse[0] - a.impulse[0]) / (b.t - a.t)
    };
    let continuous = mean_f(&tr);
    sc = sc
        .with_implementation(Some(Implementation::sampled(1e-4).unwrap()))
        .unwrap();
    let sampled = mean_f(&run(&sc).0);
    assert!(
        (sampled / continuous - 1.0).abs() < 0.01,
        "{continuous} N vs {sampled} N"
    );
}
