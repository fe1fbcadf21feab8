//! Dynamics of the SCARA arm: M, C, friction, saturation, passivity, and agreement with the
//! SymPy derivation and with an independent rigid-body model.

use crate::common;

use common::reference::{flat, load};
use common::rigid_body;
use common::strategies::{joint_angles, joint_rates};
use common::{assert_rel, m2, v2};
use deburr::model::robot::{printed_coriolis, Manipulator, Scara, ScaraParams};
use nalgebra::{Matrix2, SymmetricEigen, Vector2};
use num_dual::DualSVec64;
use proptest::prelude::*;

fn mdot(arm: &Scara, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    // Ṁ = Σ_k ∂M/∂q_k q̇_k by dual numbers through the model's own M.
    let qdual = Vector2::new(
        DualSVec64::<2>::from_re(q[0]).derivative(0),
        DualSVec64::<2>::from_re(q[1]).derivative(1),
    );
    arm.mass_matrix(&qdual).map(|e| {
        let g = e.eps.unwrap_generic(nalgebra::U2, nalgebra::U1);
        g[0] * qd[0] + g[1] * qd[1]
    })
}

proptest! {
    /// M(q) is symmetric positive definite for every q (eigenvalues of the corrected M).
    #[test]
    fn mass_matrix_is_symmetric_positive_definite(q1 in -10.0..10.0f64, q2 in -10.0..10.0f64) {
        let m = Scara::berkeley().mass_matrix(&Vector2::new(q1, q2));
        prop_assert_eq!(m[(0, 1)], m[(1, 0)]);
        let ev = SymmetricEigen::new(m).eigenvalues;
        prop_assert!(ev.min() > 0.0, "eigenvalues {ev}");
    }

    /// Ṁ − 2C is skew-symmetric for the Christoffel C.
    #[test]
    fn mdot_minus_2c_is_skew_symmetric(q in joint_angles(), qd in joint_rates()) {
        let arm = Scara::berkeley();
        let n = mdot(&arm, &q, &qd) - arm.coriolis(&q, &qd) * 2.0;
        let s = n + n.transpose();
        prop_assert!(s.abs().max() < 1e-13 * (1.0 + n.abs().max()), "N + Nᵀ = {s}");
    }

    /// Erratum E4: the printed factorisation gives the same C q̇ as ours …
    #[test]
    fn printed_coriolis_has_same_product(q in joint_angles(), qd in joint_rates()) {
        let arm = Scara::berkeley();
        let (_, p2, _) = arm.p();
        let ours = arm.coriolis(&q, &qd) * qd;
        let printed = printed_coriolis(p2, &q, &qd) * qd;
        assert_rel(&v2(&ours), &v2(&printed), 1e-14, 1e-12, "C q̇");
    }

    /// The model's M and C equal the independent rigid-body model's to 1e-12 relative.
    #[test]
    fn model_matches_independent_rigid_body(q in joint_angles(), qd in joint_rates()) {
        let arm = Scara::berkeley();
        let p = ScaraParams::berkeley();
        assert_rel(&m2(&arm.mass_matrix(&q)), &m2(&rigid_body::mass_matrix(&p, &q)), 1e-12, 0.0, "M");
        assert_rel(&m2(&arm.coriolis(&q, &qd)), &m2(&rigid_body::coriolis(&p, &q, &qd)), 1e-12, 1e-12, "C");
    }

    /// M_t Ẍ + C_t Ẋ = F_act through (2.26)–(2.29) with X = Y (J = J_c), for τ = M q̈ + C q̇.
    #[test]
    fn task_space_dynamics_reproduce_joint_dynamics(q in joint_angles(), qd in joint_rates(), qdd in joint_rates()) {
        let arm = Scara::berkeley();
        let (m, c, j) = (arm.mass_matrix(&q), arm.coriolis(&q, &qd), arm.jacobian(&q));
        let jdot = arm.jacobian_dot(&q, &qd);
        let tau = m * qdd + c * qd;
        let ts = deburr::model::robot::task_space_dynamics(&m, &c, &j, &jdot, &Vector2::zeros(), &tau).unwrap();
        let xd = j * qd;
        let xdd = j * qdd + jdot * qd;
        let lhs = ts.m_t * xdd + ts.c_t * xd;
        assert_rel(&v2(&lhs), &v2(&ts.f_act), 1e-9, 1e-9, "M_t Ẍ + C_t Ẋ vs F_act");
    }
}

/// The closed form's p1, p2, p3 (chapter II, corrected p2) as docs/conventions.md gives them, and as SymPy
/// derives them from the Lagrangian.
#[test]
fn lumped_inertias_match_spec_and_sympy() {
    let (p1, p2, p3) = Scara::berkeley().p();
    assert!(
        (p1 - 4.48313).abs() < 5e-6 && (p2 - 0.761238).abs() < 5e-7 && (p3 - 0.544491).abs() < 5e-7,
        "{p1} {p2} {p3}"
    );
    let r = load("scara_dynamics.json");
    assert_rel(
        &[p1, p2, p3],
        &[
            r["p1"].as_f64().unwrap(),
            r["p2"].as_f64().unwrap(),
            r["p3"].as_f64().unwrap(),
        ],
        1e-14,
        0.0,
        "p",
    );
    let printed = ScaraParams::berkeley().p2_printed();
    assert_rel(
        &[printed],
        &[r["p2_printed"].as_f64().unwrap()],
        1e-14,
        0.0,
        "p2 printed",
    );
}

/// Erratum E3: the printed p2 = l1 l2c m1 + l1 l2 mp makes M(q) indefinite (at q2 = 0:
/// p2² = 10.18 > p3 (p1 − p3) = 2.14 kg²·m⁴), so it cannot be an inertia matrix.
#[test]
fn printed_p2_makes_mass_matrix_indefinite() {
    let p = ScaraParams::berkeley();
    let (p1, p3, p2) = (p.p1(), p.p3(), p.p2_printed());
    assert!(p2 * p2 > p3 * (p1 - p3));
    let m = Scara::mass_matrix_with(&Vector2::new(0.0, 0.0), p1, p2, p3);
    let ev = SymmetricEigen::new(m).eigenvalues;
    assert!(ev.min() < -0.6, "eigenvalues {ev}"); // −0.665 kg·m²
                                                  // The corrected p2 satisfies the condition.
    assert!(p.p2() * p.p2() < p3 * (p1 - p3));
}

/// Erratum E4 (continued): … but Ṁ − 2C is not skew-symmetric for the printed factorisation.
#[test]
fn printed_coriolis_is_not_skew() {
    let arm = Scara::berkeley();
    let (q, qd) = (Vector2::new(0.3, 1.1), Vector2::new(0.7, -0.4));
    let n = mdot(&arm, &q, &qd) - printed_coriolis(arm.p().1, &q, &qd) * 2.0;
    assert!((n + n.transpose()).abs().max() > 0.1, "N = {n}");
}

/// M, C, C q̇ and the kinematics at the SymPy sample points (proofs/derive.py §1), to 1e-12
/// relative to each quantity's largest entry.
#[test]
fn model_matches_sympy_reference() {
    let arm = Scara::berkeley();
    let r = load("scara_dynamics.json");
    for s in r["samples"].as_array().unwrap() {
        let q = flat(&s["q"]);
        let qd = flat(&s["qd"]);
        let (q, qd) = (Vector2::new(q[0], q[1]), Vector2::new(qd[0], qd[1]));
        let c = arm.coriolis(&q, &qd);
        assert_rel(
            &v2(&arm.forward_kinematics(&q)),
            &flat(&s["position"]),
            1e-12,
            0.0,
            "position",
        );
        assert_rel(
            &m2(&arm.jacobian(&q)),
            &flat(&s["jacobian"]),
            1e-12,
            0.0,
            "jacobian",
        );
        assert_rel(
            &v2(&arm.jacobian_dot_qd(&q, &qd)),
            &flat(&s["jdot_qd"]),
            1e-12,
            1e-12,
            "jdot_qd",
        );
        assert_rel(
            &m2(&arm.mass_matrix(&q)),
            &flat(&s["mass_matrix"]),
            1e-12,
            0.0,
            "M",
        );
        assert_rel(&m2(&c), &flat(&s["coriolis"]), 1e-12, 1e-12, "C");
        assert_rel(
            &v2(&(c * qd)),
            &flat(&s["coriolis_qd"]),
            1e-12,
            1e-12,
            "C q̇",
        );
    }
}

/// Free motion with friction and contact off is passive: the kinetic energy changes by exactly
/// the work of τ, ΔT = ∫ τ·q̇ dt. Classical RK4, h = 1e-4 s, over 2 s; tolerance 1e-9 J
/// (RK4's global error here is ~1e-12 J). The same check fails with a wrong C q̇ (sign flipped).
#[test]
fn free_motion_energy_balance() {
    let arm = Scara::berkeley();
    let tau = |t: f64| Vector2::new(3.0 * (2.0 * t).sin(), 0.8 * (3.0 * t).cos());
    let run = |sign: f64| {
        // state: q (2), q̇ (2), work W
        let f = |t: f64, s: &[f64; 5]| -> [f64; 5] {
            let (q, qd) = (Vector2::new(s[0], s[1]), Vector2::new(s[2], s[3]));
            let u = tau(t);
            let qdd = arm.mass_matrix(&q).try_inverse().unwrap()
                * (u - arm.coriolis(&q, &qd) * qd * sign);
            [qd[0], qd[1], qdd[0], qdd[1], u.dot(&qd)]
        };
        let (h, n) = (1e-4, 20_000);
        let mut s = [0.2, 1.4, 0.5, -0.3, 0.0];
        let ke =
            |s: &[f64; 5]| arm.kinetic_energy(&Vector2::new(s[0], s[1]), &Vector2::new(s[2], s[3]));
        let ke0 = ke(&s);
        for i in 0..n {
            let t = i as f64 * h;
            let add = |a: &[f64; 5], b: &[f64; 5], k: f64| {
                std::array::from_fn::<f64, 5, _>(|j| a[j] + k * b[j])
            };
            let k1 = f(t, &s);
            let k2 = f(t + h / 2.0, &add(&s, &k1, h / 2.0));
            let k3 = f(t + h / 2.0, &add(&s, &k2, h / 2.0));
            let k4 = f(t + h, &add(&s, &k3, h));
            s = std::array::from_fn(|j| {
                s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
        }
        (ke(&s) - ke0, s[4])
    };
    let (dke, work) = run(1.0);
    assert!(dke.abs() > 0.01, "the run must exchange energy: ΔT = {dke}");
    assert!((dke - work).abs() < 1e-9, "ΔT = {dke} J, W = {work} J");
    let (dke_wrong, work_wrong) = run(-1.0);
    assert!(
        (dke_wrong - work_wrong).abs() > 1e-4,
        "a wrong C q̇ must break the balance"
    );
}

/// Coulomb friction with stiction (erratum E6: at rest the cases test the applied torque):
/// moving joints feel th·sign(q̇); a joint at rest holds while |τ| ≤ th and breaks away beyond.
#[test]
fn coulomb_friction_with_stiction() {
    let arm = Scara::berkeley();
    let f = |qd: [f64; 2], tau: [f64; 2]| arm.friction(&Vector2::from(qd), &Vector2::from(tau));
    assert_eq!(f([0.1, -0.2], [0.0, 0.0]), Vector2::new(5.5, -0.9));
    assert_eq!(f([0.0, 0.0], [3.0, -0.5]), Vector2::new(3.0, -0.5));
    assert_eq!(f([0.0, 0.0], [-8.0, 2.0]), Vector2::new(-5.5, 0.9));
    assert_eq!(f([0.0, 0.0], [5.5, 0.9]), Vector2::new(5.5, 0.9));
}

/// τ saturates at 245.0 and 39.2 N·m (chapter IV).
#[test]
fn torque_saturation_at_limits() {
    let arm = Scara::berkeley();
    assert_eq!(
        arm.saturate(&Vector2::new(300.0, -50.0)),
        Vector2::new(245.0, -39.2)
    );
    assert_eq!(
        arm.saturate(&Vector2::new(-100.0, 10.0)),
        Vector2::new(-100.0, 10.0)
    );
}

/// A parameter file with a negative mass is rejected, naming the field and the value.
#[test]
fn bad_parameter_file_names_field() {
    let bad = deburr::model::robot::BERKELEY_SCARA_TOML.replace("m4 = 4.85", "m4 = -4.85");
    let err = ScaraParams::from_toml_str(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("mass.m4") && err.contains("-4.85") && err.contains("≥ 0"),
        "{err}"
    );
    let unknown =
        deburr::model::robot::BERKELEY_SCARA_TOML.replace("m4 = 4.85", "m4 = 4.85\nm5 = 1.0");
    let err = ScaraParams::from_toml_str(&unknown, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("m5"), "{err}");
}
