//! The compliant wrist (model::wrist, docs/deployment.md): its deflection is the contact force
//! over its stiffness, the sensor behind it reads the contact force on average, and as it
//! stiffens the loop approaches the rigid one at first order in 1/k_w.

use crate::common;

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
    sc = sc
        .with_friction(deburr::model::robot::FrictionModel::StickSlip)
        .unwrap();
    sc = sc.with_options(|o| o.t_end = t_end).unwrap();
    let imp = Implementation::sampled(1e-3).unwrap();
    sc = sc
        .with_implementation(Some(match w {
            Some(w) => imp.with_wrist(w),
            None => imp,
        }))
        .unwrap();
    let tr = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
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
            .closed_loop()
            .arm()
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
/// 8.5 µm (F_n/k_w: 52 µm and 5.2 µm), F_n −3.52 N and −0.18 N. All three arms have
/// `friction = "stick_slip"`, with which these were measured. Under the thesis' friction the
/// same comparison gives e_n 61.1 µm and 12.8 µm and F_n 5.26 N and 3.67 N (over 1.5–2 s: 51.7
/// and 6.6 µm, 4.34 and 0.61 N): the start from rest, where the two friction models differ,
/// takes longer to fade with a wrist; docs/deployment.md, "Not yet done".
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

/// The sampled-data analysis models the wrist: its state w carries the wheel's offset (δ, δ̇),
/// and the simulator's route (dual numbers through one period) agrees with the exponential
/// route (Van Loan on the plant with the wrist) on the spectral radius to 1e-4 and on every pole
/// to 2e-3, for simulation 5 at 1 kHz with a 1e5 N/m wrist, plunging and retracting; the wrist's
/// four states are kept (they act on the loop).
#[test]
fn sampled_routes_agree_with_a_wrist() {
    use deburr::analysis::sampled::{
        discrete_model, linearise_period, sampled_parts, sampled_point, W_D,
    };
    use deburr::analysis::stability::operating_point;
    use deburr::model::grinding::Branch;
    let sc = scenario::load("sim5").unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    let imp = Implementation::sampled(1e-3)
        .unwrap()
        .with_wrist(wrist(1e5));
    for branch in [Branch::PLUNGING, Branch::RETRACTING] {
        let (cl, at) = (
            flat.clone(),
            deburr::analysis::sampled::ModeAt {
                gain_mode: 0,
                branch,
            },
        );
        let w0 = sampled_point(&cl, &imp, &op, at).unwrap();
        let parts = sampled_parts(&cl, &imp, &op, &w0, at).unwrap();
        let (a_exp, _) = discrete_model(&parts, 1e-3, 0);
        let (a_sim, _) = linearise_period(&cl, &imp, &op, &w0, at).unwrap();
        let kept = common::assert_routes_agree(&a_exp, &a_sim, 1e-3, &format!("{branch:?}"));
        assert!((W_D..W_D + 4).all(|k| kept.contains(&k)), "{kept:?}");
    }
}
