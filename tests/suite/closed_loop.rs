//! The closed loop: the inner loop's Ẍ = v (3.5), the impedance target (3.7)/(3.14) along a run,
//! the hybrid-impedance approach (4.3)–(4.4), simulation 5's accuracy, integrators agreeing,
//! determinism, zero-order hold.

use deburr::control::{Controller, Impedance};
use deburr::model::contour::task_state;
use deburr::model::robot::Manipulator;
use deburr::scenario;
use deburr::sim::{simulate, Method, Trace, STATES};
use nalgebra::Vector2;

fn run(name: &str) -> (scenario::Scenario, Trace) {
    let sc = scenario::load(name).unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    (sc, tr)
}

fn state_of(s: &deburr::sim::Sample) -> [f64; STATES] {
    let mut x = [0.0; STATES];
    x[..2].copy_from_slice(&s.q);
    x[2..4].copy_from_slice(&s.qd);
    x
}

/// (3.5): with the exact model and τ unsaturated, the inner loop (3.4) makes Ẍ = J q̈ + J̇ q̇
/// equal to the outer loop's v, at every sample of simulation 5's run (1e-9 relative).
#[test]
fn inner_loop_gives_commanded_acceleration() {
    let (sc, tr) = run("sim5");
    let cl = &sc.closed_loop();
    let mut checked = 0;
    for s in tr.samples.iter().step_by(97) {
        let x = state_of(s);
        let (dx, aux) = cl.rhs(s.t, &x, s.mode).unwrap();
        // At rest (t = 0) stiction holds the joints: (3.5) needs moving joints.
        if aux.saturated() || x[2] == 0.0 || x[3] == 0.0 {
            continue;
        }
        let q = Vector2::new(x[0], x[1]);
        let qd = Vector2::new(x[2], x[3]);
        let st = task_state(cl.arm(), cl.control_map(), &q, &qd);
        let xdd = st.j * Vector2::new(dx[2], dx[3]) + st.jdot * qd;
        assert!(
            (xdd - aux.v).norm() <= 1e-9 * aux.v.norm().max(1e-3),
            "t = {}: Ẍ = {xdd}, v = {}",
            s.t,
            aux.v
        );
        checked += 1;
    }
    assert!(checked > 90);
}

/// The impedance loop follows its target along simulation 2's run: M_d Ẍ + B(Ẋ − Ẋ_d) +
/// K(X − X_d) = −(F − F_d) (3.14) at every checked sample; with a spring environment
/// F = K_e (X − X_d) this is (3.13).
#[test]
fn impedance_loop_follows_target() {
    let (sc, tr) = run("sim2");
    let cl = &sc.closed_loop();
    let Controller::Impedance(Impedance {
        mass,
        damping,
        stiffness,
        desired_force,
    }) = cl.controller()
    else {
        panic!("sim2 is impedance control")
    };
    for s in tr.samples.iter().step_by(101) {
        let x = state_of(s);
        let (dx, aux) = cl.rhs(s.t, &x, 0).unwrap();
        if aux.saturated() {
            continue;
        }
        let q = Vector2::new(x[0], x[1]);
        let qd = Vector2::new(x[2], x[3]);
        let st = task_state(cl.arm(), cl.control_map(), &q, &qd);
        let xdd = st.j * Vector2::new(dx[2], dx[3]) + st.jdot * qd;
        let r = cl.reference::<f64>(s.t);
        for i in 0..2 {
            let lhs = mass[i] * xdd[i]
                + damping[i] * (st.xd[i] - r.xd[i])
                + stiffness[i] * (st.x[i] - r.x[i]);
            let rhs = -(aux.f[i] - desired_force[i]);
            assert!(
                (lhs - rhs).abs() <= 1e-8 * (1.0 + rhs.abs()),
                "t = {}, axis {i}: {lhs} vs {rhs}",
                s.t
            );
        }
    }
}

/// (4.3)–(4.4): before first contact the hybrid-impedance normal motion obeys
/// m_n n̈ + b_n ṅ = F_dn, so ṅ = (F_dn/b_n)(1 − e^(−b_n t/m_n)) < F_dn/b_n.
#[test]
fn hybrid_impedance_approach_speed() {
    let (_, tr) = run("sim4-approach");
    let (f_dn, b_n, m_n) = (4.0 * deburr::model::grinding::KGF, 100.0, 100.0);
    let first_contact = tr.samples.iter().find(|s| s.depth > 0.0).unwrap().t;
    assert!(first_contact > 0.01, "starts 1 mm outside the edge");
    let mut n = 0;
    for s in tr.samples.iter().filter(|s| s.t < first_contact) {
        let expected = f_dn / b_n * (1.0 - (-b_n * s.t / m_n).exp());
        assert!(
            (s.v_n - expected).abs() <= 1e-6 * expected.max(1e-9) + 1e-12,
            "t = {}: {} vs {expected}",
            s.t,
            s.v_n
        );
        assert!(s.v_n < f_dn / b_n);
        n += 1;
    }
    assert!(n > 10);
}

/// Simulation 5's normal position error stays below 1 µm after the start (t ≥ 0.5 s).
#[test]
fn simulation5_position_error_below_one_micrometre() {
    let (_, tr) = run("sim5");
    let worst = tr
        .samples
        .iter()
        .filter(|s| s.t >= 0.5)
        .map(|s| s.e_n.abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "max |e_n| = {worst:e} m");
}

/// DOPRI5 and ESDIRK34 (both at rtol 1e-6) agree on simulations 2, 5 and 6: positions within
/// 1e-3 of their range at every sample; forces and torques within 2.5e-2 of their range at
/// every sample (isolated instants where v_n crosses zero, the plunge term's one-sided
/// 1.5e5 N·s/m damping, differ by up to 1.6 % in simulation 2) and within 1e-4 in their means
/// over [1, 10] s.
#[test]
fn integrators_agree() {
    use deburr::analysis::metric;
    for name in ["sim2", "sim5", "sim6"] {
        let mut a = scenario::load(name).unwrap();
        a = a.with_options(|o| o.method = Method::Dopri5).unwrap();
        let mut b = a.clone();
        b = b.with_options(|o| o.method = Method::Esdirk34).unwrap();
        let (ta, _) = simulate(a.closed_loop(), a.options(), a.x0(), &mut |_| {}).unwrap();
        let (tb, _) = simulate(b.closed_loop(), b.options(), b.x0(), &mut |_| {}).unwrap();
        for d in deburr::analysis::compare_traces(&ta, &tb) {
            // relative to the range, with floors 1 µm, 1 N, 1 N·m for outputs that stay near 0
            let (tol, floor) = match d.column.as_str() {
                "e_n" | "e_t" => (1e-3, 1e-6),
                "f_n" | "f_t" => (2.5e-2, 1.0),
                _ => (2.5e-2, 1.0),
            };
            assert!(
                d.max_abs <= tol * d.scale.max(floor),
                "{name} {}: |diff| {:e}, range {:e}",
                d.column,
                d.max_abs,
                d.scale
            );
        }
        for c in ["f_n", "f_t", "tau1", "tau2"] {
            let m = format!("mean_{c}");
            let (x, y) = (
                metric(&ta, &m, (1.0, 10.0), None).unwrap(),
                metric(&tb, &m, (1.0, 10.0), None).unwrap(),
            );
            assert!((x - y).abs() <= 1e-4 * y.abs(), "{name} {m}: {x} vs {y}");
        }
    }
}

/// The same scenario gives identical CSV text, byte for byte, run after run.
#[test]
fn runs_are_deterministic() {
    let (_, a) = run("sim7");
    let (_, b) = run("sim7");
    assert_eq!(a.to_csv(), b.to_csv());
    assert!(a.samples.len() == 10_001);
}

/// A zero-order hold at 1 kHz changes simulation 5 only slightly (errors after 1 s stay below
/// 10 µm),
/// and the held torque is constant between samples.
#[test]
fn sampled_data_control() {
    let mut sc = scenario::load("sim5").unwrap();
    sc = sc
        .with_implementation(Some(deburr::sim::Implementation::sampled(1e-3).unwrap()))
        .unwrap();
    sc = sc.with_options(|o| o.output_interval = 2.5e-4).unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    let worst = tr
        .samples
        .iter()
        .filter(|s| s.t >= 1.0)
        .map(|s| s.e_n.abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "max |e_n| = {worst:e} m with ZOH");
    assert!(
        worst > 1e-7,
        "the hold must be visible: continuous control gives 1e-10 m"
    );
    // within one hold period (samples at 0.25, 0.5, 0.75 ms after a tick) τ does not change
    let s = &tr.samples;
    for k in (4..400).step_by(4) {
        assert_eq!(s[k + 1].tau1, s[k + 2].tau1);
        assert_eq!(s[k + 2].tau1, s[k + 3].tau1);
    }
    assert!(sc.closed_loop().arm().torque_limits()[0] > 0.0);
}

/// The time-averaged forces (exact, from the impulse states) do not depend on the integrator,
/// although simulation 1's force has sub-millisecond spikes each time the wheel re-enters the
/// material while plunging (the jump of (2.17) at d = 0): all four methods agree to 1e-4.
#[test]
fn time_averaged_forces_do_not_depend_on_integrator() {
    use deburr::analysis::metric;
    for name in ["sim1", "sim4"] {
        let mut values = Vec::new();
        for m in [
            Method::Dopri5,
            Method::Esdirk34,
            Method::TrBdf2,
            Method::Bdf,
        ] {
            let mut sc = scenario::load(name).unwrap();
            sc = sc.with_options(|o| o.method = m).unwrap();
            let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
            values.push((m, metric(&tr, "avg_f_n", (1.0, 10.0), None).unwrap()));
        }
        let reference = values[0].1;
        for (m, v) in &values {
            assert!(
                (v - reference).abs() <= 1e-4 * reference,
                "{name} {m:?}: {v} vs {reference}"
            );
        }
    }
}

/// Erratum E20 (continued): simulation 5 holds the contour, so its time-averaged normal force is
/// the force that cutting to the contour needs: 5.33 kgf, not the 5.5 kgf simulation 2 commands.
#[test]
fn force_needed_to_cut_to_the_contour() {
    let (_, tr) = run("sim5");
    let f = deburr::analysis::metric(&tr, "avg_f_n_kgf", (1.0, 10.0), None).unwrap();
    assert!((f - 5.33).abs() < 0.02, "{f} kgf");
}
