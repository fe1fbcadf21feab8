//! The fuzzy supervisor above (3.21) (control/fuzzy_supervisor.rs, docs/controllers.md "Fuzzy
//! supervisor"): its inference against bilinear interpolation (an independent implementation of
//! a zero-order Takagi–Sugeno base on a partition of unity), its dual-number derivative against
//! a central difference, a one-rule base against (3.21) itself, `fuzzy8` against simulation 8's
//! gain schedule, and the digital loop's convergence as T → 0.

use crate::friction_models::divergence;
use deburr::control::{
    Consequent, FuzzySupervisor, Law, Measurement, Reference, SimultaneousPF, Trapezoid,
};
use deburr::model::grinding::KGF;
use deburr::model::robot::FrictionModel;
use deburr::scenario;
use deburr::sim::simulate;
use nalgebra::Vector2;
use num_dual::Dual64;
use proptest::prelude::*;

const NAME: &str = "fuzzy8";

fn pf() -> SimultaneousPF {
    SimultaneousPF {
        kp: Vector2::new(400.0, 400.0),
        kd: Vector2::new(40.0, 40.0),
        ki: Vector2::new(1.0, 0.0),
        kf: Vector2::new(0.005, 0.0),
        kfi: Vector2::new(6e-5, 0.0),
        desired_force: Vector2::zeros(),
        anti_windup_time: None,
    }
}

/// Triangles on the knots, shoulders at both ends: a partition of unity (the grades sum to 1).
fn partition(knots: &[f64]) -> Vec<Trapezoid> {
    let n = knots.len();
    (0..n)
        .map(|k| {
            let a = if k == 0 {
                f64::NEG_INFINITY
            } else {
                knots[k - 1]
            };
            let d = if k + 1 == n {
                f64::INFINITY
            } else {
                knots[k + 1]
            };
            let (b, c) = match k {
                0 => (f64::NEG_INFINITY, knots[0]),
                _ if k + 1 == n => (knots[k], f64::INFINITY),
                _ => (knots[k], knots[k]),
            };
            Trapezoid::new("set", [a, b, c, d]).unwrap()
        })
        .collect()
}

/// Piecewise-linear interpolation weights on the knots (clamped beyond the ends).
fn hat(knots: &[f64], x: f64) -> Vec<f64> {
    let mut w = vec![0.0; knots.len()];
    if x <= knots[0] {
        w[0] = 1.0;
    } else if x >= knots[knots.len() - 1] {
        w[knots.len() - 1] = 1.0;
    } else {
        let k = knots.windows(2).position(|p| x < p[1]).unwrap();
        let s = (x - knots[k]) / (knots[k + 1] - knots[k]);
        w[k] = 1.0 - s;
        w[k + 1] = s;
    }
    w
}

const FORCE_KNOTS: [f64; 3] = [30.0, 60.0, 90.0];
const ERROR_KNOTS: [f64; 3] = [-2e-4, 0.0, 5e-4];

fn supervisor(table: &[[f64; 2]]) -> FuzzySupervisor {
    FuzzySupervisor {
        pf: pf(),
        force_sets: partition(&FORCE_KNOTS),
        error_sets: partition(&ERROR_KNOTS),
        rules: table
            .iter()
            .map(|r| Consequent {
                back_off: r[0],
                force: r[1],
            })
            .collect(),
        mu: 0.7,
    }
}

proptest! {
    /// On a partition of unity with product AND, the zero-order Takagi–Sugeno output is the
    /// bilinear interpolation of the rule table on the knots: computed here from the knots
    /// alone (clamped beyond the ends), to round-off.
    #[test]
    fn takagi_sugeno_on_a_partition_is_bilinear_interpolation(
        f in 0.0..120.0f64,
        e in -4e-4..8e-4f64,
        table in prop::collection::vec(prop::array::uniform2(-1e-3..1e-3f64), 9),
    ) {
        let s = supervisor(&table);
        let (back, force) = s.plan(f, e);
        let (wf, we) = (hat(&FORCE_KNOTS, f), hat(&ERROR_KNOTS, e));
        let mut want = [0.0; 2];
        for i in 0..3 {
            for j in 0..3 {
                for (k, w) in want.iter_mut().enumerate() {
                    *w += wf[i] * we[j] * table[i * 3 + j][k];
                }
            }
        }
        prop_assert!((back - want[0]).abs() <= 1e-15, "δ {back} vs {}", want[0]);
        prop_assert!((force - want[1]).abs() <= 1e-15, "F_dn {force} vs {}", want[1]);
    }

    /// ∂δ/∂F_n and ∂δ/∂e_n by dual numbers (what the linearisation uses) against central
    /// differences, h = 1e-6 N and 1e-9 m, inside the ramps (away from a corner by more than
    /// h): the plan is bilinear there, so the difference is exact to rounding,
    /// ε |δ|/h ≈ 1e-3 · 2e-16/1e-9 ≈ 2e-10 relative to the slope's scale.
    #[test]
    fn plan_derivatives_are_the_finite_differences(
        f in 31.0..89.0f64,
        e in -1.9e-4..4.9e-4f64,
        table in prop::collection::vec(prop::array::uniform2(-1e-3..1e-3f64), 9),
    ) {
        prop_assume!((f - 60.0).abs() > 1e-3 && e.abs() > 1e-8);
        let s = supervisor(&table);
        let df = s.plan(Dual64::new(f, 1.0), Dual64::from(e)).0.eps;
        let de = s.plan(Dual64::from(f), Dual64::new(e, 1.0)).0.eps;
        let (hf, he) = (1e-6, 1e-9);
        let fd_f = (s.plan(f + hf, e).0 - s.plan(f - hf, e).0) / (2.0 * hf);
        let fd_e = (s.plan(f, e + he).0 - s.plan(f, e - he).0) / (2.0 * he);
        prop_assert!((df - fd_f).abs() <= 1e-6 * (1e-3 / 30.0), "∂δ/∂F {df} vs {fd_f}");
        prop_assert!((de - fd_e).abs() <= 1e-6 * (1e-3 / 2e-4), "∂δ/∂e {de} vs {fd_e}");
    }
}

/// One rule (whatever the force and error: back off δ, ask for F_dn) is (3.21) with the
/// desired normal position x_dn − δ and F_d = [F_dn, μ F_dn].
#[test]
fn one_rule_is_3_21_at_its_set_point() {
    let any = Trapezoid::new(
        "any",
        [
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::INFINITY,
        ],
    )
    .unwrap();
    let s = FuzzySupervisor {
        pf: pf(),
        force_sets: vec![any],
        error_sets: vec![any],
        rules: vec![Consequent {
            back_off: 3e-4,
            force: 50.0,
        }],
        mu: 0.7,
    };
    let r = Reference {
        x: Vector2::new(0.4, 0.15),
        xd: Vector2::new(0.0, 0.01),
        xdd: Vector2::zeros(),
        f_d: None,
    };
    let m = Measurement::in_task(
        Vector2::new(0.4002, 0.1499),
        Vector2::new(1e-4, 0.0099),
        Vector2::new(61.0, 40.0),
    );
    let z = [1e-5, -2e-6, 0.3, 0.1];
    let plain = SimultaneousPF {
        desired_force: Vector2::new(50.0, 35.0),
        ..pf()
    };
    let shifted = Reference {
        x: Vector2::new(0.4 - 3e-4, 0.15),
        ..r
    };
    let (v1, z1) = s.command::<f64>(0, &r, &m, &z);
    let (v2, z2) = plain.command::<f64>(0, &shifted, &m, &z);
    for i in 0..2 {
        assert!(
            (v1[i] - v2[i]).abs() <= 1e-12 * v2[i].abs().max(1.0),
            "v[{i}]"
        );
    }
    for i in 0..4 {
        assert!((z1[i] - z2[i]).abs() <= 1e-15, "ż[{i}]");
    }
}

fn run(name: &str) -> deburr::sim::Trace {
    let sc = scenario::load(name).unwrap();
    simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .0
}

/// On simulation 8's edge (a 1 mm trapezoidal burr on 0.13–0.19 m, a 10 kgf limit), the
/// supervisor holds the plateau (t = 4–8 s) inside its rules' ramp, 7–9 kgf, and backs the
/// contour off by what its rule asks at that force: mean e_n = δ(mean F_n) = (F_n − 7 kgf)/(2
/// kgf) mm within 2 % (δ is linear on the ramp and the position loop's own error is below a µm).
/// It peaks lower than the schedule of simulation 8, which switches at 9 kgf and overshoots to
/// 9.99 kgf, and it never switches.
#[test]
fn fuzzy8_backs_off_by_its_rule_and_peaks_below_the_schedule() {
    let fz = run(NAME);
    let plateau: Vec<_> = fz
        .samples
        .iter()
        .filter(|s| (4.0..8.0).contains(&s.t))
        .collect();
    let f_mean = plateau.iter().map(|s| s.f_n).sum::<f64>() / plateau.len() as f64 / KGF;
    let e_mean = plateau.iter().map(|s| s.e_n).sum::<f64>() / plateau.len() as f64;
    assert!(
        (7.0..9.0).contains(&f_mean),
        "plateau mean F_n {f_mean} kgf"
    );
    let planned = (f_mean - 7.0) / 2.0 * 1e-3;
    assert!(
        (e_mean - planned).abs() <= 0.02 * planned,
        "plateau mean e_n {e_mean:e} m, δ(F_n) = {planned:e} m"
    );
    let peak = |t: &deburr::sim::Trace| t.samples.iter().map(|s| s.f_n).fold(0.0, f64::max) / KGF;
    let sched = run("sim8");
    assert!(peak(&fz) < 9.0, "fuzzy8 peaks at {} kgf", peak(&fz));
    assert!(peak(&sched) > peak(&fz), "sim8 {} kgf", peak(&sched));
    assert!(fz.samples.iter().all(|s| s.mode == 0));
}

/// The digital loop tends to the continuous loop as T → 0 (the tolerances of
/// tests/suite/friction_models.rs).
#[test]
fn fuzzy_digital_loop_converges_to_the_continuous_loop() {
    let failures = divergence(NAME, FrictionModel::Thesis);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
