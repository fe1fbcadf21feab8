//! The force plan adapted online (docs/adaptive.md): the loop's estimator is the one analysed
//! offline (the same samples, to rounding), it finds the plant's wheel when the plan assumed the
//! wrong one, and adaptation reduces the contour error that a worn wheel or a wrong plan costs.

use deburr::analysis::estimation::estimate_over_trace;
use deburr::analysis::metric;
use deburr::scenario::{self, Scenario};
use deburr::sim::{simulate, SolverStats, Trace};

fn run(name: &str) -> (Scenario, Trace, SolverStats) {
    let sc = scenario::load(name).unwrap();
    let (tr, st) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    (sc, tr, st)
}

fn mean_e_n(sc: &Scenario, tr: &Trace) -> f64 {
    metric(tr, "mean_e_n", (sc.transient(), 10.0), sc.force_limit()).unwrap()
}

/// The mean e_n (m) of the adaptive run, the run with the right plan and the fixed run; asserts
/// that the adaptive one cuts as the right plan does, within 10 %.
fn cut_as_planned(
    adaptive: (&Scenario, &Trace),
    right: (&Scenario, &Trace),
    fixed: (&Scenario, &Trace),
) -> (f64, f64, f64) {
    let m = |(sc, tr): (&Scenario, &Trace)| mean_e_n(sc, tr);
    let (a, r, f) = (m(adaptive), m(right), m(fixed));
    println!("mean e_n: adaptive {a}, right plan {r}, fixed plan {f}");
    assert!((a - r).abs() < 0.1 * r.abs(), "{a} vs {r}");
    (a, r, f)
}

/// The loop integrates the estimator's window (4) of proofs/adaptive_estimation.md as ODE
/// states; the offline estimator sums the same integrals over the trace by the rectangle rule.
/// The two agree, and their gap is the rule's: first order in the output interval, so a
/// 10× finer trace brings the offline sums at least 5× closer to the loop's estimates. The runs
/// are solved at rtol = 1e-9, so the solver's own error is below the rule's (at the scenario's
/// 1e-6 it is ~1e-5, and the 0.1 ms gap stops there). Measured after 1 s: 8.0e-5 and 1.7e-4 at
/// 1 ms, 8.1e-6 and 1.6e-5 at 0.1 ms.
#[test]
fn the_loops_estimator_is_the_analysed_one() {
    for name in ["sim2-unknown-wheel-adaptive", "sim2-worn-wheel-adaptive"] {
        let mut gaps = Vec::new();
        for dt in [1e-3, 1e-4] {
            let mut sc = scenario::load(name).unwrap();
            sc = sc.with_options(|o| o.output_interval = dt).unwrap();
            sc = sc.with_options(|o| o.rtol = 1e-9).unwrap();
            let (tr, st) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
            let a = sc.closed_loop().adaptation().unwrap();
            let off = estimate_over_trace(sc.closed_loop(), &tr, a.stock, a.forgetting).unwrap();
            let mut gap: f64 = 0.0;
            for (s, e) in tr.samples.iter().zip(&off).filter(|(s, _)| s.t >= 1.0) {
                let [l, mu] = s.estimates.expect("the loop's estimate after 1 s");
                gap = gap.max((l / e.removal_parameter.unwrap() - 1.0).abs());
                gap = gap.max((mu / e.mu.unwrap() - 1.0).abs());
            }
            let last = tr.samples.last().unwrap().estimates.unwrap();
            assert_eq!(st.estimates, Some((last[0], last[1])));
            gaps.push(gap);
        }
        println!(
            "{name}: largest relative gap after 1 s, 1 ms trace {:.2e}, 0.1 ms {:.2e}",
            gaps[0], gaps[1]
        );
        assert!(gaps[0] < 1e-3, "{name}: {gaps:?}");
        assert!(gaps[1] < gaps[0] / 5.0, "{name}: {gaps:?}");
    }
}

/// The adaptive loop's solution is the solver's to its tolerance, not an artefact of the
/// block-triangular Jacobian the implicit methods are given (docs/adaptive.md): BDF, with that
/// Jacobian, and Dopri5, with none, end with the same estimate and the same contour error.
/// Measured gaps 1.6e-4 and 2e-5 in mean e_n, against 5.6e-5 for simulation 2 without
/// adaptation: all at the tolerance rtol = 1e-6 reaches over 10 s.
#[test]
fn the_adaptive_loop_is_solved_alike_by_bdf_and_dopri5() {
    for name in ["sim2-unknown-wheel-adaptive", "sim2-worn-wheel-adaptive"] {
        let (sc, tr, st) = run(name);
        let mut explicit = sc.clone();
        explicit = explicit
            .with_options(|o| o.method = deburr::sim::Method::Dopri5)
            .unwrap();
        let (tr5, st5) = simulate(
            explicit.closed_loop(),
            explicit.options(),
            sc.x0(),
            &mut |_| {},
        )
        .unwrap();
        let (l, l5) = (st.estimates.unwrap().0, st5.estimates.unwrap().0);
        let (e, e5) = (mean_e_n(&sc, &tr), mean_e_n(&sc, &tr5));
        println!("{name}: Λ̂m {l:e} / {l5:e}, mean e_n {e:e} / {e5:e}");
        assert!((l / l5 - 1.0).abs() < 1e-4, "{name}: Λ̂m {l} vs {l5}");
        assert!((e / e5 - 1.0).abs() < 5e-4, "{name}: mean e_n {e} vs {e5}");
    }
}

/// Planned for a wheel 4× sharper than the plant's, the adaptive plan ends within 1.5 % of the
/// plant's Λm (the burrs' error on a 0.55 mm cut, proofs/adaptive_estimation.md §4) and cuts the
/// contour as simulation 2 does with the right plan: mean e_n 18 µm against 419 µm fixed.
#[test]
fn adaptation_finds_the_unknown_wheel() {
    let (sc, tr, st) = run("sim2-unknown-wheel-adaptive");
    let (l, mu) = st.estimates.unwrap();
    let truth = sc.closed_loop().grinding().removal_parameter;
    println!("Λ̂m/Λm = {}, μ̂ = {mu}", l / truth);
    assert!((l / truth - 1.0).abs() < 0.015);
    assert!((mu - sc.closed_loop().grinding().mu).abs() < 1e-12);
    let (sc2, tr2, _) = run("sim2");
    let (scf, trf, _) = run("sim2-unknown-wheel");
    let (adaptive, _, fixed) = cut_as_planned((&sc, &tr), (&sc2, &tr2), (&scf, &trf));
    assert!(fixed > 10.0 * adaptive);
}

/// A glazing wheel: adapting the plan (capped at 12 kgf) cuts the mean contour error by more
/// than 2× against the plan for the fresh wheel (measured: 92 against 277 µm).
#[test]
fn adaptation_follows_the_worn_wheel() {
    let (sc, tr, _) = run("sim2-worn-wheel-adaptive");
    let (scf, trf, _) = run("sim2-worn-wheel");
    let (adaptive, fixed) = (mean_e_n(&sc, &tr), mean_e_n(&scf, &trf));
    println!("mean e_n: adaptive {adaptive}, fixed {fixed}");
    assert!(adaptive > 0.0 && fixed > 2.0 * adaptive);
}

/// The P/F set-point adapted (sim6-sharp-wheel-adaptive): simulation 6 holds its 12 kgf set-point
/// on a wheel twice as sharp as the table's and gouges the part, 0.75 mm past the contour. Planned
/// from the estimates, the set-point falls to 7.75 kgf, Λ̂m ends within 1.5 % of the plant's, and
/// the contour is cut as the same controller cuts it with the set-point planned for the right
/// wheel (mean e_n within 10 %). The force limit holds throughout.
#[test]
fn adaptation_plans_the_pf_set_point() {
    let (sc, tr, st) = run("sim6-sharp-wheel-adaptive");
    let (l, _) = st.estimates.unwrap();
    let truth = sc.closed_loop().grinding().removal_parameter;
    assert!((l / truth - 1.0).abs() < 0.015, "Λ̂m/Λm = {}", l / truth);
    let text = include_str!("../../scenarios/sim6-sharp-wheel-adaptive.toml");
    let right = text.replace(
        "removal_parameter_kgf = 1.0e-8 }",
        "removal_parameter_kgf = 2.0e-8 }",
    );
    let right = right.replace(
        "adaptation = { stock = 1.532e-3, force_limit_kgf = 12.0 }",
        "",
    );
    let scr = Scenario::from_toml(&right, "right.toml", std::path::Path::new("scenarios")).unwrap();
    assert!(scr.closed_loop().adaptation().is_none());
    let (trr, _) = simulate(scr.closed_loop(), scr.options(), scr.x0(), &mut |_| {}).unwrap();
    let (scf, trf, _) = run("sim6-sharp-wheel");
    let (adaptive, _, fixed) = cut_as_planned((&sc, &tr), (&scr, &trr), (&scf, &trf));
    assert!(
        fixed < -10.0 * adaptive.abs(),
        "the fixed set-point gouges: {fixed}"
    );
    let limit = sc.force_limit().unwrap();
    let above = metric(&tr, "time_above_limit", (0.0, 10.0), sc.force_limit()).unwrap();
    println!("limit {limit} N, time above it {above} s");
    assert_eq!(above, 0.0);
}

/// An adaptive loop given a digital implementation afterwards (as `--sample-rate` does) is
/// refused, not run with the adaptation silently dropped: by the scenario's override and by the
/// closed loop's, which revalidate (the simulator refuses such a loop too).
#[test]
fn adaptation_with_a_digital_implementation_is_refused() {
    let sc = scenario::load("sim2-unknown-wheel-adaptive").unwrap();
    let imp = deburr::sim::Implementation::sampled(1e-3).unwrap();
    let e = sc
        .clone()
        .with_implementation(Some(imp.clone()))
        .unwrap_err();
    assert!(e.to_string().contains("continuous loop only"), "{e}");
    let e = sc
        .closed_loop()
        .clone()
        .with_implementation(Some(imp))
        .unwrap_err();
    assert!(e.to_string().contains("continuous loop only"), "{e}");
}

/// An adaptation needs a plan, and runs in the continuous loop only.
#[test]
fn bad_adaptations_are_refused() {
    let text = include_str!("../../scenarios/sim2-unknown-wheel-adaptive.toml");
    let no_plan = text.replace(
        "desired_force_plan = { depth_of_cut = 0.55e-3, removal_parameter_kgf = 4.0e-8 }",
        "desired_force_kgf = [5.5, 3.85]",
    );
    let digital = format!("{text}\n[implementation]\nsample_period = 1e-3\n");
    let zero = text.replace("stock = 5.32e-4", "stock = 0.0");
    let period = text.replace("stock = 5.32e-4", "stock = 5.32e-4, period = 1e-3");
    let sim7 = include_str!("../../scenarios/sim7.toml");
    let plan = "desired_force_plan = { depth_of_cut = 0.55e-3, removal_parameter_kgf = 1e-8 }\n";
    let in_mode = sim7.replace(
        "[controller.schedule]",
        &format!("{plan}[controller.schedule]"),
    );
    let adapt_mode = sim7.replace(
        "[controller.schedule]",
        "adaptation = { stock = 5.32e-4 }\n[controller.schedule]",
    );
    for (t, wants) in [
        (no_plan, ["controller.adaptation", "desired_force_plan"]),
        (digital, ["controller.adaptation", "continuous loop only"]),
        (zero, ["controller.adaptation.stock", "> 0"]),
        (period, ["unknown field `period`", "`forgetting`"]),
        (
            in_mode,
            [
                "controller.force.desired_force_plan",
                "schedule's gain mode",
            ],
        ),
        (
            adapt_mode,
            ["controller.force.adaptation", "schedule's gain mode"],
        ),
    ] {
        let e = Scenario::from_toml(&t, "t.toml", std::path::Path::new("scenarios"))
            .unwrap_err()
            .to_string();
        for w in wants {
            assert!(e.contains(w), "{e} lacks {w}");
        }
    }
}

/// `deburr run --figures DIR` on an adaptive scenario writes the errors, forces and estimate
/// figures, each a well-formed SVG, and prints the final estimates with units.
#[test]
fn run_writes_the_estimate_figure() {
    let dir = std::env::temp_dir().join(format!("deburr-adaptive-fig-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args([
            "run",
            "sim2-unknown-wheel-adaptive",
            "--figures",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("Λ̂m = ") && out.contains("m³/(s·kgf)"), "{out}");
    for f in ["errors", "forces", "estimates"] {
        let p = dir.join(format!("sim2-unknown-wheel-adaptive_{f}.svg"));
        roxmltree::Document::parse(&std::fs::read_to_string(&p).unwrap()).unwrap();
    }
    let _ = std::fs::remove_dir_all(&dir);
}
