//! The process varying along a run (docs/adaptive.md): a wheel wearing in time, sections of
//! other material along the edge, and F_d planned from the wheel the controller assumes. Each
//! checked against an independent route: the closed loop's force against the thesis' law (2.17)
//! with the parameters scaled by hand, the ramps' derivative (dual numbers) against finite
//! differences, the plan against chapter IV's F_d.

use deburr::model::grinding::GrindingParams;
use deburr::model::grinding::KGF;
use deburr::model::grinding::{force_on_branch, Branch, MaterialSection, ProcessVariation, Wear};
use deburr::scenario::{self, Scenario};
use deburr::sim::{simulate, ClosedLoop, STATES};
use num_dual::Dual64;

fn state_at(sc: &Scenario, pick: impl Fn(&deburr::sim::Sample) -> bool) -> (f64, [f64; STATES]) {
    let (trace, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    let s = trace.samples.iter().find(|s| pick(s)).expect("a sample");
    let mut x = [0.0; STATES];
    x[0..2].copy_from_slice(&s.q);
    x[2..4].copy_from_slice(&s.qd);
    x[4..8].copy_from_slice(&s.z);
    x[8..10].copy_from_slice(&s.impulse);
    (s.t, x)
}

/// The closed loop's force at a state equals (2.17) on a constant process whose Λm and μ are
/// set by hand to the varied ones there.
fn force_matches(cl: &ClosedLoop, t: f64, x: &[f64; STATES], lambda_factor: f64, mu: f64) {
    let (_, aux) = cl.rhs(t, x, 0).unwrap();
    let by_hand = cl
        .clone()
        .with_process(ProcessVariation::default())
        .with_grinding(GrindingParams {
            removal_parameter: cl.grinding().removal_parameter * lambda_factor,
            mu,
            ..cl.grinding().clone()
        });
    let (_, want) = by_hand.rhs(t, x, 0).unwrap();
    assert!(aux.f[0] > 1.0, "in contact: F_n = {}", aux.f[0]);
    for k in 0..2 {
        assert!(
            (aux.f[k] - want.f[k]).abs() <= 1e-12 * want.f[k].abs(),
            "F[{k}] = {} vs {}",
            aux.f[k],
            want.f[k]
        );
    }
}

/// Wear: at t = 4 s of `sim2-worn-wheel` (τ = 4 s, floor ¼) the wheel has w = ¼ + ¾/e of its
/// fresh Λm, and the force is (2.17) with that Λm.
#[test]
fn worn_wheel_force_is_the_law_with_the_worn_removal_parameter() {
    let sc = scenario::load("sim2-worn-wheel").unwrap();
    let (t, x) = state_at(&sc, |s| s.t >= 4.0 && s.depth > 0.0);
    let w = 0.25 + 0.75 * (-t / 4.0f64).exp();
    force_matches(sc.closed_loop(), t, &x, w, sc.closed_loop().grinding().mu);
    let wear = Wear::Linear {
        rate: 0.1,
        floor: 0.3,
    };
    assert_eq!(wear.factor(2.0), 0.8);
    assert_eq!(wear.factor(9.0), 0.3, "held at the floor");
}

/// A section: inside its plateau (0.1525 … 0.1775 m) of `sim2-hard-section` the force is (2.17)
/// with Λm halved and μ = 0.8; outside the sections, the thesis' law unchanged.
#[test]
fn hard_section_force_is_the_law_with_the_section_material() {
    let sc = scenario::load("sim2-hard-section").unwrap();
    let (t, x) = state_at(&sc, |s| s.x > 0.16 && s.depth > 0.0);
    let (_, aux) = sc.closed_loop().rhs(t, &x, 0).unwrap();
    assert!(aux.s > 0.1525 && aux.s < 0.1775, "s = {}", aux.s);
    force_matches(sc.closed_loop(), t, &x, 0.5, 0.8);
    let (t, x) = state_at(&sc, |s| s.t > 2.0 && s.depth > 0.0);
    force_matches(sc.closed_loop(), t, &x, 1.0, sc.closed_loop().grinding().mu);
}

/// The ramps: continuous at both ends of each transition, and their derivative by dual numbers
/// equals a central difference (step 1e-7 m, tolerance 1e-6 relative) inside a ramp.
#[test]
fn section_ramps_are_continuous_and_differentiate() {
    let sec = MaterialSection {
        start: 0.15,
        end: 0.18,
        removal_factor: 0.5,
        mu: Some(0.8),
        transition: 5e-3,
    };
    let pv = ProcessVariation::new(None, vec![sec]).unwrap();
    let m = |s: f64| -> (f64, f64) { pv.material(s, 0.7) };
    for edge in [0.1475, 0.1525, 0.1775, 0.1825] {
        let (a, b) = (m(edge - 1e-12), m(edge + 1e-12));
        assert!(
            (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
            "{edge}"
        );
    }
    let near =
        |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
    assert!(
        near(m(0.15), (0.75, 0.75)),
        "half-way at the section's start: {:?}",
        m(0.15)
    );
    assert_eq!(m(0.165), (0.5, 0.8));
    assert_eq!(m(0.10), (1.0, 0.7));
    let h = 1e-7;
    for s in [0.149, 0.179] {
        let (dm, dmu) = pv.material(Dual64::new(s, 1.0), 0.7);
        let fd = |k: usize| {
            let (p, q) = (m(s + h), m(s - h));
            let (p, q) = if k == 0 { (p.0, q.0) } else { (p.1, q.1) };
            (p - q) / (2.0 * h)
        };
        assert!(
            (dm.eps - fd(0)).abs() <= 1e-6 * fd(0).abs(),
            "{} vs {}",
            dm.eps,
            fd(0)
        );
        assert!(
            (dmu.eps - fd(1)).abs() <= 1e-6 * fd(1).abs(),
            "{} vs {}",
            dmu.eps,
            fd(1)
        );
    }
    // (2.17) divided by m(s): at the plateau, twice the force of the edge's own material.
    let p = deburr::model::grinding::GrindingParams::thesis();
    let f0 = force_on_branch(&p, Branch::RETRACTING, 5e-4_f64, 0.0, 0.01);
    let f = pv.force(
        &p,
        0.0,
        0.165_f64,
        Branch::RETRACTING,
        5e-4,
        5e-4,
        0.0,
        0.01,
    );
    assert!(
        (f[0] - 2.0 * f0[0]).abs() < 1e-12 * f0[0],
        "{} vs 2 × {}",
        f[0],
        f0[0]
    );
    assert!((f[1] - 0.8 * f[0]).abs() < 1e-12 * f[0]);
}

/// The plan: for the fresh wheel at d = 0.55 mm and 0.01 m/s it is chapter IV's
/// F_d = [5.5, 5.5 μ] kgf (simulation 2); planned for a wheel 4 times sharper, a quarter of it.
#[test]
fn force_plan_gives_chapter_four_desired_force() {
    let fd = |name: &str| match &scenario::load(name).unwrap().closed_loop().controller() {
        deburr::control::Controller::Impedance(i) => i.desired_force,
        _ => panic!("impedance"),
    };
    let fresh = fd("sim2-worn-wheel");
    assert!((fresh[0] / KGF - 5.5).abs() < 1e-12 && (fresh[1] / KGF - 3.85).abs() < 1e-12);
    let thesis = fd("sim2");
    assert!((fresh - thesis).norm() < 1e-12 * thesis.norm());
    let unknown = fd("sim2-unknown-wheel");
    assert!((unknown[0] / KGF - 5.5 / 4.0).abs() < 1e-12);
}

/// Bad wear, sections and plans: field, value and rule.
#[test]
fn bad_process_fields_are_refused() {
    let sim2 = include_str!("../../scenarios/sim2.toml");
    let grinding = |extra: &str| {
        sim2.replace(
            "removal_parameter_kgf = 1.0e-8\n",
            &format!("removal_parameter_kgf = 1.0e-8\n{extra}"),
        )
    };
    let cases: Vec<(String, &[&str])> = vec![
        (
            grinding("\n[grinding.wear]\nkind = \"exponential\"\ntime_constant = 4.0\nfloor = 1.5\n"),
            &["grinding.wear.floor", "1.5", "≤ 1"],
        ),
        (
            grinding("\n[grinding.wear]\nkind = \"linear\"\nrate = -0.1\nfloor = 0.5\n"),
            &["grinding.wear.rate", "-0.1", "≥ 0"],
        ),
        (
            grinding("\n[[grinding.sections]]\nstart = 0.15\nend = 0.18\nremoval_factor = 0.0\n"),
            &["grinding.sections[0].removal_factor", "> 0"],
        ),
        (
            grinding(
                "\n[[grinding.sections]]\nstart = 0.15\nend = 0.18\nremoval_factor = 0.5\n\
                 [[grinding.sections]]\nstart = 0.17\nend = 0.19\nremoval_factor = 0.5\n",
            ),
            &["grinding.sections[1].start", "must not overlap"],
        ),
        (
            grinding("\n[[grinding.sections]]\nstart = 0.15\nend = 0.152\nremoval_factor = 0.5\n"),
            &["grinding.sections[0].transition", "≤ end − start"],
        ),
        (
            sim2.replace(
                "desired_force_kgf = [5.5, 3.85]",
                "desired_force_kgf = [5.5, 3.85]\ndesired_force_plan = { depth_of_cut = 5e-4, removal_parameter_kgf = 1e-8 }",
            ),
            &["controller.desired_force_plan", "give one of them"],
        ),
        (
            sim2.replace(
                "desired_force_kgf = [5.5, 3.85]",
                "desired_force_plan = { depth_of_cut = -5e-4, removal_parameter_kgf = 1e-8 }",
            ),
            &["controller.desired_force_plan.depth_of_cut", "> 0"],
        ),
    ];
    for (text, wants) in &cases {
        let e = Scenario::from_toml(text, "t.toml", std::path::Path::new("."))
            .unwrap_err()
            .to_string();
        for w in *wants {
            assert!(e.contains(w), "{e:?} lacks {w:?}");
        }
    }
}
