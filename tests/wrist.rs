//! The compliant wrist (model::wrist, docs/deployment.md): its deflection is the contact force
//! over its stiffness, the sensor behind it reads the contact force on average, and as it
//! stiffens the loop approaches the rigid one at first order in 1/k_w.

use deburr::model::robot::Manipulator;
use deburr::model::wrist::Wrist;
use deburr::scenario;
use deburr::sim::{simulate, Implementation, Trace};

/// A critically damped wrist of stiffness k (N/m) carrying 0.05 kg.
fn wrist(k: f64) -> Wrist {
    let m = 0.05;
    Wrist::new(k, 2.0 * (k * m).sqrt(), m).unwrap()
}

fn run(t_end: f64, w: Option<Wrist>) -> (scenario::Scenario, Trace) {
    let mut sc = scenario::load("sim5").unwrap();
    sc.options.t_end = t_end;
    let imp = Implementation::sampled(1e-3).unwrap();
    sc.closed_loop.implementation = Some(match w {
        Some(w) => imp.with_wrist(w),
        None => imp,
    });
    let tr = simulate(&sc.closed_loop, &sc.options, sc.x0, &mut |_| {})
        .unwrap()
        .0;
    (sc, tr)
}

/// On average over 2–6 s of simulation 5 at 1 kHz with a 1e5 N/m wrist, the wheel's offset
/// from the flange, δ = Y − L(q), balances the contact force: k δ = −F (the mean of b δ̇ and of
/// the wheel's inertia vanish at a steady traverse), along n = +y and t = +x, to 1 %; and the
/// sensor behind the wrist reads F_n on average, to 1 %.
#[test]
fn wrist_deflection_is_force_over_stiffness() {
    let k = 1e5;
    let (sc, tr) = run(6.0, Some(wrist(k)));
    let (mut dx, mut dy, mut f_n, mut f_t, mut read, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for s in tr.samples.iter().filter(|s| s.t >= 2.0) {
        let flange = sc
            .closed_loop
            .arm
            .forward_kinematics(&nalgebra::Vector2::new(s.q[0], s.q[1]));
        dx += s.x - flange[0];
        dy += s.y - flange[1];
        f_n += s.f_n;
        f_t += s.f_t;
        read += s.f_sensor[0];
        n += 1.0;
    }
    let (dx, dy, f_n, f_t, read) = (dx / n, dy / n, f_n / n, f_t / n, read / n);
    assert!(f_n > 10.0, "in contact: {f_n} N");
    assert!(
        (k * dy / -f_n - 1.0).abs() < 1e-2,
        "δ_y = {dy} m, F_n = {f_n} N"
    );
    assert!(
        (k * dx / -f_t - 1.0).abs() < 1e-2,
        "δ_x = {dx} m, F_t = {f_t} N"
    );
    assert!(
        (read / f_n - 1.0).abs() < 1e-2,
        "reading {read} N vs F_n {f_n} N"
    );
}

/// As the wrist stiffens the loop approaches the rigid tool's: over 0.5–1 s of simulation 5 at
/// 1 kHz, the mean difference of e_n from the rigid trace is within twice the static deflection
/// F_n/k_w (the wheel sits that far behind the flange) and falls more than fourfold from 1e6 to
/// 1e7 N/m, and the mean difference of F_n falls more than tenfold. Measured: e_n 52.8 µm and
/// 8.5 µm (F_n/k_w: 52 µm and 5.2 µm), F_n −3.52 N and −0.18 N.
#[test]
fn stiff_wrist_approaches_the_rigid_tool() {
    let (_, rigid) = run(1.0, None);
    let diff = |tr: &Trace| {
        let (mut e, mut f, mut force, mut n) = (0.0, 0.0, 0.0, 0.0);
        for (a, b) in tr
            .samples
            .iter()
            .zip(&rigid.samples)
            .filter(|(s, _)| s.t >= 0.5)
        {
            e += a.e_n - b.e_n;
            f += a.f_n - b.f_n;
            force += b.f_n;
            n += 1.0;
        }
        ((e / n).abs(), (f / n).abs(), force / n)
    };
    let (e6, f6, force) = diff(&run(1.0, Some(wrist(1e6))).1);
    let (e7, f7, _) = diff(&run(1.0, Some(wrist(1e7))).1);
    assert!(
        e6 <= 2.0 * force / 1e6,
        "e_n {e6:e} at 1e6 N/m, F_n {force} N"
    );
    assert!(
        e7 <= 2.0 * force / 1e7,
        "e_n {e7:e} at 1e7 N/m, F_n {force} N"
    );
    assert!(e6 / e7 > 4.0, "e_n: {e6:e} → {e7:e}");
    assert!(f6 / f7 > 10.0, "F_n: {f6} → {f7}");
}

/// The sampled-data analysis does not model the wrist, and says so rather than analysing a
/// loop without it.
#[test]
fn sampled_analysis_refuses_a_wrist() {
    let sc = scenario::load("sim5").unwrap();
    let imp = Implementation::sampled(1e-3)
        .unwrap()
        .with_wrist(wrist(1e5));
    let err = deburr::analysis::sampled::assess_sampled(
        "sim5",
        &sc.closed_loop,
        &imp,
        &sc.options,
        sc.x0,
        5.0,
    )
    .unwrap_err();
    assert!(
        matches!(err, deburr::sim::SimError::Unsupported { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("compliant wrist"));
}
