//! Kinematics of the SCARA arm: forward kinematics, J_c (2.34), J̇_c q̇, inverse kinematics.

use crate::common;

use common::strategies::{joint_angles, joint_rates};
use common::{assert_rel, fd_jacobian, m2, v2, FD_STEP, FD_TOL};
use deburr::model::robot::{ElbowBranch, Manipulator, Scara};
use nalgebra::Vector2;
use num_dual::{Dual64, DualSVec64};
use proptest::prelude::*;

proptest! {
    /// J_c (2.34) equals the central difference of the forward kinematics
    /// (step FD_STEP = 1e-6 rad, tolerance FD_TOL = 1e-7 relative).
    #[test]
    fn jacobian_matches_finite_differences(q in joint_angles()) {
        let arm = Scara::berkeley();
        let fd = fd_jacobian(|q| arm.forward_kinematics(q), &q, FD_STEP);
        assert_rel(&m2(&arm.jacobian(&q)), &m2(&fd), FD_TOL, 1e-12, "J_c vs FD");
    }

    /// J_c (2.34) equals the dual-number derivative of the forward kinematics, to 1e-14.
    #[test]
    fn jacobian_matches_dual_numbers(q in joint_angles()) {
        let arm = Scara::berkeley();
        let (_, jd) = num_dual::jacobian(|v: Vector2<DualSVec64<2>>| arm.forward_kinematics(&v), &q);
        assert_rel(&m2(&arm.jacobian(&q)), &m2(&jd), 1e-14, 1e-12, "J_c vs dual");
    }

    /// J̇_c q̇ + J_c q̈ = d/dt [J_c(q(t)) q̇(t)] along q(t) = q + q̇ t + q̈ t²/2 at t = 0, the time
    /// derivative taken with a dual number in t.
    #[test]
    fn jdot_qd_is_time_derivative_of_velocity(q in joint_angles(), qd in joint_rates(), qdd in joint_rates()) {
        let arm = Scara::berkeley();
        let t = Dual64::from_re(0.0).derivative();
        let half = Dual64::from_re(0.5);
        let qt = q.map(Dual64::from_re) + qd.map(Dual64::from_re) * t + qdd.map(Dual64::from_re) * (half * t * t);
        let qdt = qd.map(Dual64::from_re) + qdd.map(Dual64::from_re) * t;
        let vel = arm.jacobian(&qt) * qdt;
        let acc_dual = vel.map(|v| v.eps);
        let acc = arm.jacobian_dot_qd(&q, &qd) + arm.jacobian(&q) * qdd;
        assert_rel(&v2(&acc), &v2(&acc_dual), 1e-13, 1e-12, "Ÿ");
    }

    /// Inverse kinematics on the q2 > 0 branch returns the joint angles (mod 2π).
    #[test]
    fn inverse_kinematics_round_trip(q in joint_angles()) {
        let arm = Scara::berkeley();
        let y = arm.forward_kinematics(&q);
        let back = arm.inverse_kinematics(&y, ElbowBranch::Positive).unwrap();
        let wrap = |a: f64| (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        prop_assert!(wrap(back[0] - q[0]).abs() < 1e-9 && (back[1] - q[1]).abs() < 1e-9, "{back} vs {q}");
    }
}

/// The start point (0.1, 0.4) m on the q2 > 0 branch is q ≈ (40.57°, 95.71°) (docs/conventions.md).
#[test]
fn start_point_joint_angles() {
    let arm = Scara::berkeley();
    let q = arm
        .inverse_kinematics(&Vector2::new(0.1, 0.4), ElbowBranch::Positive)
        .unwrap();
    assert!(
        (q[0].to_degrees() - 40.57).abs() < 0.005,
        "q1 = {}°",
        q[0].to_degrees()
    );
    assert!(
        (q[1].to_degrees() - 95.71).abs() < 0.005,
        "q2 = {}°",
        q[1].to_degrees()
    );
    let y = arm.forward_kinematics(&q);
    assert!((y - Vector2::new(0.1, 0.4)).norm() < 1e-15);
}

/// A point beyond l1 + l2 = 0.6 m is out of reach.
#[test]
fn inverse_kinematics_out_of_reach() {
    let arm = Scara::berkeley();
    assert!(arm
        .inverse_kinematics(&Vector2::new(0.5, 0.4), ElbowBranch::Positive)
        .is_none());
}

/// Erratum E5: (2.33) as printed, a matrix L_c times q, is not the forward kinematics; its
/// Jacobian is not (2.34) either. (2.34) is the Jacobian of the trigonometric form.
#[test]
fn printed_forward_kinematics_is_a_typo() {
    let arm = Scara::berkeley();
    let q = Vector2::new(0.708, 1.6704);
    let fk = arm.forward_kinematics(&q);
    let printed = arm.printed_lc_times_q(&q);
    assert!((fk - printed).norm() > 0.1, "fk {fk} vs printed {printed}");
    let fd = fd_jacobian(|q| arm.printed_lc_times_q(q), &q, FD_STEP);
    assert!((fd - arm.jacobian(&q)).norm() > 0.1);
}
