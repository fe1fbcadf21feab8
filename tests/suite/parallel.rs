//! Parallel force/position control (control/parallel.rs, docs/controllers.md "Parallel
//! force/position"): against the thesis' (3.21) under the mapping k_i = 0, k_f = K_P K_F,
//! k_fi = K_P K_I (an independent implementation of the same loop), the source's claim that the
//! force wins on the axis with force integral action while the other axis tracks its position,
//! and the digital loop's convergence as T → 0.

use crate::friction_models::{divergence, stats};
use deburr::control::{Law, Measurement, Parallel, Reference, SimultaneousPF};
use deburr::model::grinding::KGF;
use deburr::model::robot::FrictionModel;
use deburr::scenario;
use deburr::sim::simulate;
use nalgebra::Vector2;
use proptest::prelude::*;

const NAME: &str = "parallel5";

proptest! {
    /// v and ż of the parallel law equal (3.21)'s with k_i = 0, k_f = K_P K_F, k_fi = K_P K_I,
    /// at random gains, states, references and forces (the ∫e_p states of (3.21) at zero, as
    /// the parallel law leaves them); to round-off (1e-12 relative).
    #[test]
    fn parallel_is_3_21_with_the_force_loop_scaled_by_kp(
        kp in prop::array::uniform2(10.0..1000.0f64),
        kd in prop::array::uniform2(1.0..100.0f64),
        kf in prop::array::uniform2(0.0..1e-4f64),
        ki in prop::array::uniform2(0.0..1e-3f64),
        e in prop::array::uniform2(-1e-3..1e-3f64),
        ed in prop::array::uniform2(-1e-2..1e-2f64),
        f in prop::array::uniform2(0.0..80.0f64),
        zf in prop::array::uniform2(-10.0..10.0f64),
    ) {
        let fd = Vector2::new(49.0, 0.0);
        let par = Parallel { kp: kp.into(), kd: kd.into(), kf: kf.into(), ki: ki.into(), desired_force: fd, anti_windup_time: None };
        let pf = SimultaneousPF {
            kp: kp.into(), kd: kd.into(), ki: Vector2::zeros(),
            kf: Vector2::from_fn(|i, _| kp[i] * kf[i]),
            kfi: Vector2::from_fn(|i, _| kp[i] * ki[i]),
            desired_force: fd, anti_windup_time: None,
        };
        let r = Reference { x: Vector2::new(0.4, 0.2), xd: Vector2::new(0.0, 0.01),
            xdd: Vector2::new(0.1, -0.2), f_d: None };
        let m = Measurement::in_task(r.x - Vector2::from(e), r.xd - Vector2::from(ed), Vector2::from(f));
        let z = [0.0, 0.0, zf[0], zf[1]];
        let (v1, z1) = par.command::<f64>(0, &r, &m, &z);
        let (v2, z2) = pf.command::<f64>(0, &r, &m, &z);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
        for i in 0..2 {
            prop_assert!(close(v1[i], v2[i]), "v[{i}] {} vs {}", v1[i], v2[i]);
            prop_assert!(close(z1[2 + i], z2[2 + i]), "ż_f[{i}]");
            prop_assert!(z1[i] == 0.0, "the parallel law integrates no position error");
        }
    }
}

/// The source's claim, on `parallel5` (K_I > 0 along n, K_F = K_I = 0 along t): the force wins
/// along n, the time-average F_n over 1–10 s within 0.5 % of F_d = 5 kgf (at rest the
/// integrator's rate F_d − F is zero), while t is a PD position loop on a computed-torque inner
/// loop, exact when the model is: max |e_t| below 1 µm.
#[test]
fn force_wins_on_the_force_axis_and_position_on_the_other() {
    let f_n = stats(NAME, FrictionModel::Thesis, None)[2];
    assert!(
        (f_n - 5.0 * KGF).abs() <= 5e-3 * 5.0 * KGF,
        "mean F_n {f_n} N"
    );
    let sc = scenario::load(NAME).unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    let e_t = tr
        .samples
        .iter()
        .filter(|s| s.t >= 1.0)
        .map(|s| s.e_t.abs())
        .fold(0.0, f64::max);
    assert!(e_t < 1e-6, "max |e_t| {e_t:e} m");
}

/// The digital loop tends to the continuous loop as T → 0 (the tolerances of
/// tests/suite/friction_models.rs).
#[test]
fn parallel_digital_loop_converges_to_the_continuous_loop() {
    let failures = divergence(NAME, FrictionModel::Thesis);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
