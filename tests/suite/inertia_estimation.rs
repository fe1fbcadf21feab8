//! The inner loop's inertia estimation (`control::InertiaEstimator`, proofs/inertia_estimation.md):
//! its regressors against the independent rigid-body model, its recovery of the constants from
//! an exactly simulated arm, and the wrong-tool scenarios.

use crate::common;
use common::assert_rel;
use common::rigid_body;
use common::strategies::{joint_angles, joint_rates};
use deburr::analysis::Summary;
use deburr::control::{
    coriolis_transpose_regressor, dynamics_regressor, momentum_regressor, InertiaEstimation,
    InertiaEstimator,
};
use deburr::model::robot::{Manipulator, Scara, ScaraParams};
use deburr::scenario;
use deburr::sim::{simulate, SolverStats};
use nalgebra::{Matrix2, Vector2, Vector3};
use proptest::prelude::*;

fn lumped(arm: &Scara) -> Vector3<f64> {
    let (p1, p2, p3) = arm.p();
    Vector3::new(p1, p2, p3)
}

/// Ṁ(q, q̇) by a central difference of the rigid-body M along q̇, step h = 1e-6 s: truncation
/// h²|M‴|/6 ≈ 1e-12 and rounding ε|M|/h ≈ 1e-9 (|M| ≈ 5 kg·m²), so 1e-7 relative is loose.
fn mdot(p: &ScaraParams, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    let h = 1e-6;
    (rigid_body::mass_matrix(p, &(q + qd * h)) - rigid_body::mass_matrix(p, &(q - qd * h)))
        / (2.0 * h)
}

proptest! {
    /// W(q, q̇) p = M(q) q̇, with M summed body by body (tests/suite/common/rigid_body.rs).
    #[test]
    fn momentum_regressor_is_the_rigid_body_momentum(q in joint_angles(), qd in joint_rates()) {
        let arm = Scara::berkeley();
        let w = momentum_regressor(&q, &qd) * lumped(&arm);
        let mm = rigid_body::mass_matrix(arm.params(), &q);
        let m = mm * qd;
        // Relative to the terms' scale |M| |q̇|: an entry's terms may cancel.
        let scale = mm.norm() * qd.norm();
        assert_rel(w.as_slice(), m.as_slice(), 1e-12, scale, "W p against M q̇");
    }

    /// V(q, q̇) p = Cᵀ q̇ with the rigid body's Christoffel C, and d/dt(M q̇) − Cᵀ q̇ = M q̈ + C q̇
    /// (the identity the regression rests on: Ṁ = C + Cᵀ, by a central difference).
    #[test]
    fn coriolis_transpose_regressor_closes_the_momentum_identity(
        q in joint_angles(), qd in joint_rates(), qdd in joint_rates()
    ) {
        let arm = Scara::berkeley();
        let p = arm.params();
        let c = rigid_body::coriolis(p, &q, &qd);
        let v = coriolis_transpose_regressor(&q, &qd) * lumped(&arm);
        let ct = c.transpose() * qd;
        // Relative to the terms' scale |C| |q̇|: Cᵀ q̇'s first entry is h q̇2 q̇1 − h q̇1 q̇2 = 0,
        // and the second may be small against its terms.
        let scale = c.norm() * qd.norm();
        assert_rel(v.as_slice(), ct.as_slice(), 1e-12, scale, "V p against Cᵀ q̇");
        let dmomentum = mdot(p, &q, &qd) * qd + rigid_body::mass_matrix(p, &q) * qdd;
        let lhs = dmomentum - ct;
        let rhs = rigid_body::mass_matrix(p, &q) * qdd + c * qd;
        // The difference quotient's error (about 4e-9 N·m here, from `mdot`) against the terms'
        // scale |M| |q̈| + |C| |q̇|, not the sum's, whose entries may cancel.
        let scale = rigid_body::mass_matrix(p, &q).norm() * qdd.norm() + c.norm() * qd.norm();
        assert_rel(lhs.as_slice(), rhs.as_slice(), 1e-7, scale, "d/dt(M q̇) − Cᵀ q̇");
    }

    /// Y(q, q̇, q̈) p = M q̈ + C q̇ of (2.31), against the rigid-body model.
    #[test]
    fn dynamics_regressor_is_the_rigid_body_inverse_dynamics(
        q in joint_angles(), qd in joint_rates(), qdd in joint_rates()
    ) {
        let arm = Scara::berkeley();
        let p = arm.params();
        let y = dynamics_regressor(&q, &qd, &qdd) * lumped(&arm);
        let (mm, cc) = (rigid_body::mass_matrix(p, &q), rigid_body::coriolis(p, &q, &qd));
        let tau = mm * qdd + cc * qd;
        // Relative to the terms' scale |M| |q̈| + |C| |q̇|.
        let scale = mm.norm() * qdd.norm() + cc.norm() * qd.norm();
        assert_rel(y.as_slice(), tau.as_slice(), 1e-12, scale, "Y p against M q̈ + C q̇");
    }
}

/// The plant of the identification test: (2.31) with slipping Coulomb friction,
/// q̈ = M⁻¹(τ − C q̇ − th sgn q̇), integrated by classical RK4 at h = 1e-5 s under a torque held
/// over each 1 ms sample.
fn rk4_sample(arm: &Scara, x: &mut [f64; 4], tau: &Vector2<f64>) {
    let th = arm.params().friction;
    let f = |x: &[f64; 4]| {
        let q = Vector2::new(x[0], x[1]);
        let qd = Vector2::new(x[2], x[3]);
        let fr = Vector2::new(th.th1 * qd[0].signum(), th.th2 * qd[1].signum());
        let qdd =
            arm.mass_matrix(&q).try_inverse().unwrap() * (tau - arm.coriolis(&q, &qd) * qd - fr);
        [x[2], x[3], qdd[0], qdd[1]]
    };
    let h = 1e-5;
    for _ in 0..100 {
        let k1 = f(x);
        let at = |k: &[f64; 4], s: f64| std::array::from_fn::<f64, 4, _>(|i| x[i] + s * k[i]);
        let k2 = f(&at(&k1, h / 2.0));
        let k3 = f(&at(&k2, h / 2.0));
        let k4 = f(&at(&k3, h));
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

/// The estimator recovers θ = [p1, p2, p3, th1, th2] of an arm carrying a 6.81 kg tool from a
/// model that believes 1.81 kg (p2 57 % low) and friction 20 % low, under a held multi-sine
/// torque at 1 kHz, from exact measurements and no contact.
///
/// What is exact and what is not: the filter's discrete identity is exact, the held torque is
/// exact; the trapezoid V̄ over a 1 ms sample errs by T²|V̈|/12 ≈ 1e-7 N·m at these speeds, and
/// the prior (σ = the model's values) pulls θ̂ by about (sd/σ)² of the prior's error, which the
/// test bounds from the estimator's own standard deviations. Measured: every constant within
/// 6e-6 relative. The test was run against two wrong regressors: V with its sign flipped
/// (p2 49 % low, th2 0.0007 N·m, 1 630 samples refused) and W's 2 q̇1 + q̇2 written q̇1 + q̇2
/// (p3 33 % low); each fails it.
#[test]
fn recursive_least_squares_recovers_the_tool_and_friction() {
    let plant = Scara::berkeley();
    let model = plant.perturbed([0.0; 3], -0.2, -5.0).unwrap();
    let (p1, p2, p3) = model.p();
    let th = model.params().friction;
    let settings = InertiaEstimation::new(2.0, None, 1.0, 0.5, 1e-3, 3.0).unwrap();
    let mut est = InertiaEstimator::new(settings, 1e-3, [p1, p2, p3, th.th1, th.th2]).unwrap();
    let mut x = [0.3, 1.2, 0.0, 0.0];
    let mut held = Vector2::zeros();
    let mut used = 0;
    for k in 0..4000 {
        let t = k as f64 * 1e-3;
        let q = Vector2::new(x[0], x[1]);
        let qd = Vector2::new(x[2], x[3]);
        if est.update(&q, &qd, &held, &Vector2::zeros()) {
            used += 1;
        }
        use std::f64::consts::TAU;
        held = Vector2::new(
            40.0 * (TAU * 0.7 * t).sin() + 15.0 * (TAU * 2.3 * t).sin(),
            8.0 * (TAU * 1.1 * t).sin() + 4.0 * (TAU * 3.7 * t).cos(),
        );
        rk4_sample(&plant, &mut x, &held);
    }
    let (t1, t2, t3) = plant.p();
    let truth = [t1, t2, t3, 5.5, 0.9];
    let prior = [p1, p2, p3, th.th1, th.th2];
    let got = est.estimate();
    let sd = est.standard_deviations();
    assert!(used > 3500, "{used} of 4000 samples used");
    for i in 0..5 {
        let sigma = prior[i];
        let pull = (sd[i] / sigma).powi(2) * (prior[i] - truth[i]).abs();
        let tol = 3.0 * pull + 1e-4 * truth[i];
        assert!(
            (got[i] - truth[i]).abs() <= tol,
            "θ_{i}: {} against the plant's {} (prior {}, tolerance {tol:e})",
            got[i],
            truth[i],
            prior[i]
        );
    }
    assert_eq!(est.rejected, 0);
}

fn run(name: &str) -> (Summary, SolverStats) {
    let sc = scenario::load(name).unwrap();
    let (trace, stats) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    (
        Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats),
        stats,
    )
}

/// The wrong-tool scenarios: sim5 as deployed, its inner loop believing a 1.81 kg tool where
/// the arm carries 6.81 kg, with friction 20 % low. Estimated online, the friction is found
/// within 1 % and the tangential lag the under-compensated friction leaves goes; p1 and p3 move
/// most of the way to the plant's; p2, which this slow straight traverse hardly excites, stays
/// near the prior within its standard deviation.
#[test]
fn wrong_tool_identified_online() {
    let (fixed, _) = run("sim5-wrong-tool");
    let (adapted, stats) = run("sim5-wrong-tool-adaptive");
    let r = stats.inertia.expect("the adaptive scenario estimates");
    let plant = Scara::berkeley();
    let (t1, t2, t3) = plant.p();
    let e = r.estimate;
    assert!((e[3] / 5.5 - 1.0).abs() < 0.01, "th1 {}", e[3]);
    assert!((e[4] / 0.9 - 1.0).abs() < 0.01, "th2 {}", e[4]);
    let model = plant.perturbed([0.0; 3], -0.2, -5.0).unwrap().p();
    let closer =
        |got: f64, prior: f64, truth: f64| (got - truth).abs() < 0.5 * (prior - truth).abs();
    assert!(
        closer(e[0], model.0, t1),
        "p1 {} (prior {}, plant {t1})",
        e[0],
        model.0
    );
    assert!(
        closer(e[2], model.2, t3),
        "p3 {} (prior {}, plant {t3})",
        e[2],
        model.2
    );
    assert!(
        (e[1] - model.1).abs() <= r.standard_deviation[1],
        "p2 {}",
        e[1]
    );
    let _ = t2;
    assert!(
        fixed.e_t.mean > 400e-6,
        "fixed model: mean e_t {}",
        fixed.e_t.mean
    );
    assert!(
        adapted.e_t.mean.abs() < 20e-6,
        "adapted: mean e_t {}",
        adapted.e_t.mean
    );
}
