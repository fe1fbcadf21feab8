//! Task frames: the straight edge, the thesis' ellipse mapping (2.36)–(2.42), the project's
//! normal-distance/arc-length coordinates, and the composite J, J̇ of (2.45).

use crate::common;

use common::reference::{flat, load};
use common::strategies::{joint_rates, near_arc_point, planar_velocity};
use common::{assert_rel, fd_jacobian, m2, v2, FD_STEP, FD_TOL};
use deburr::model::contour::{
    task_state, Contour, Ellipse, EllipseNormalMap, EllipseThesisMap, StraightEdge, TaskMap,
};
use deburr::model::robot::{task_space_dynamics, ElbowBranch, Manipulator, Scara};
use nalgebra::{Matrix2, Vector2};
use num_dual::{Dual64, DualSVec64};
use proptest::prelude::*;

fn thesis_map() -> EllipseThesisMap {
    EllipseThesisMap {
        ellipse: Ellipse::THESIS,
    }
}

fn normal_map() -> EllipseNormalMap {
    EllipseNormalMap::new(Ellipse::THESIS, 0.1).unwrap()
}

fn maps() -> Vec<Contour> {
    vec![
        Contour::Straight(StraightEdge { y0: 0.4 }),
        Contour::EllipseThesis(thesis_map()),
        Contour::EllipseNormal(normal_map()),
    ]
}

/// The dual-number Jacobian of a map's task coordinates.
fn dual_jacobian(map: &Contour, y: &Vector2<f64>) -> Matrix2<f64> {
    num_dual::jacobian(|v: Vector2<DualSVec64<2>>| map.task_coords(&v), y).1
}

/// d/dt J_ct(Y + Ẏ t) at t = 0 by a dual number in t.
fn dual_jacobian_dot(map: &Contour, y: &Vector2<f64>, yd: &Vector2<f64>) -> Matrix2<f64> {
    let t = Dual64::from_re(0.0).derivative();
    let yt = y.map(Dual64::from_re) + yd.map(Dual64::from_re) * t;
    map.jacobian(&yt).map(|e| e.eps)
}

proptest! {
    /// Every map's J_ct equals the dual-number derivative of its L_ct (1e-10 relative: the
    /// normal map's arc length is a 16-point Gauss–Legendre quadrature, exact to ~1e-16).
    #[test]
    fn jct_matches_dual_numbers(y in near_arc_point()) {
        for map in maps() {
            assert_rel(&m2(&map.jacobian(&y)), &m2(&dual_jacobian(&map, &y)), 1e-10, 1e-12, "J_ct vs dual");
        }
    }

    /// Every map's J_ct equals central differences of its L_ct (step 1e-6 m, tolerance 1e-7).
    #[test]
    fn jct_matches_finite_differences(y in near_arc_point()) {
        for map in maps() {
            let fd = fd_jacobian(|v| map.task_coords(v), &y, FD_STEP);
            assert_rel(&m2(&map.jacobian(&y)), &m2(&fd), FD_TOL, 1e-12, "J_ct vs FD");
        }
    }

    /// Every map's closed-form J̇_ct equals the time derivative of J_ct along Y + Ẏ t.
    #[test]
    fn jct_dot_is_time_derivative(y in near_arc_point(), yd in planar_velocity()) {
        for map in maps() {
            let ours = map.jacobian_dot(&y, &yd);
            let dual = dual_jacobian_dot(&map, &y, &yd);
            assert_rel(&m2(&ours), &m2(&dual), 1e-10, 1e-12, "J̇_ct");
        }
    }

    /// The composite J = J_ct J_c equals the dual derivative of L_ct(L(q)), and J̇ q̇ + J q̈ the
    /// time derivative of J q̇ along q + q̇ t + q̈ t²/2 (2.45), for each map.
    #[test]
    fn composite_jacobian_and_derivative(y in near_arc_point(), qd in joint_rates(), qdd in joint_rates()) {
        let arm = Scara::berkeley();
        let q = arm.inverse_kinematics(&y, ElbowBranch::Positive).unwrap();
        for map in maps() {
            let st = task_state(&arm, &map, &q, &qd);
            let jd = num_dual::jacobian(|v: Vector2<DualSVec64<2>>| map.task_coords(&arm.forward_kinematics(&v)), &q).1;
            assert_rel(&m2(&st.j), &m2(&jd), 1e-10, 1e-12, "J");
            let t = Dual64::from_re(0.0).derivative();
            let qt = q.map(Dual64::from_re) + qd.map(Dual64::from_re) * t + qdd.map(Dual64::from_re) * (Dual64::from_re(0.5) * t * t);
            let qdt = qd.map(Dual64::from_re) + qdd.map(Dual64::from_re) * t;
            let acc_dual = (task_state(&arm, &map, &qt, &qdt).xd).map(|e| e.eps);
            let acc = st.jdot * qd + st.j * qdd;
            assert_rel(&v2(&acc), &v2(&acc_dual), 1e-9, 1e-12, "Ẍ");
        }
    }

    /// M_t Ẍ + C_t Ẋ = F_act through (2.26)–(2.29) with the composite J of each map, for
    /// τ = M q̈ + C q̇ (no friction, no contact).
    #[test]
    fn task_space_dynamics_with_composite_jacobian(y in near_arc_point(), qd in joint_rates(), qdd in joint_rates()) {
        let arm = Scara::berkeley();
        let q = arm.inverse_kinematics(&y, ElbowBranch::Positive).unwrap();
        for map in maps() {
            let st = task_state(&arm, &map, &q, &qd);
            let (m, c) = (arm.mass_matrix(&q), arm.coriolis(&q, &qd));
            let tau = m * qdd + c * qd;
            let ts = task_space_dynamics(&m, &c, &st.j, &st.jdot, &Vector2::zeros(), &tau).unwrap();
            let lhs = ts.m_t * (st.j * qdd + st.jdot * qd) + ts.c_t * st.xd;
            assert_rel(&v2(&lhs), &v2(&ts.f_act), 1e-8, 1e-9, "M_t Ẍ + C_t Ẋ vs F_act");
        }
    }

    /// The normal map: Y = P(θ*) + n N̂(θ*) holds, J_ct's first row is N̂ᵀ, and (t̂, n̂) is
    /// right-handed with t̂ along increasing x on the upper arc.
    #[test]
    fn normal_map_geometry(y in near_arc_point()) {
        let map = normal_map();
        let e = Ellipse::THESIS;
        let th = e.foot_parameter(&y);
        let x = map.task_coords(&y);
        prop_assert!((e.point(th) + e.normal(th) * x[0] - y).norm() < 1e-14);
        let (n, t) = map.frame(&y);
        let j = map.jacobian(&y);
        prop_assert!((j.row(0).transpose() - n).norm() < 1e-15);
        prop_assert!((t[0] * n[1] - t[1] * n[0] - 1.0).abs() < 1e-15, "t × n = +z");
        prop_assert!(t[0] > 0.0);
    }
}

/// The thesis' mapping at the SymPy sample points (proofs/derive.py §2): L_ct, J_ct (which
/// SymPy proves equal to the printed (2.42)), J̇_ct, n0, t0, and (2.36) read literally.
#[test]
fn thesis_map_matches_sympy_reference() {
    let map = thesis_map();
    let r = load("ellipse_thesis_map.json");
    for s in r["samples"].as_array().unwrap() {
        let (y, yd) = (flat(&s["y"]), flat(&s["yd"]));
        let (y, yd) = (Vector2::new(y[0], y[1]), Vector2::new(yd[0], yd[1]));
        let (n0, t0) = map.printed_unit_vectors(&y);
        assert_rel(
            &v2(&map.task_coords(&y)),
            &flat(&s["l_ct"]),
            1e-12,
            0.0,
            "L_ct",
        );
        assert_rel(
            &v2(&map.literal_coords(&y)),
            &flat(&s["l_ct_literal"]),
            1e-12,
            0.0,
            "literal",
        );
        assert_rel(
            &m2(&map.jacobian(&y)),
            &flat(&s["j_ct"]),
            1e-12,
            0.0,
            "J_ct",
        );
        assert_rel(
            &m2(&map.jacobian_dot(&y, &yd)),
            &flat(&s["jdot_ct"]),
            1e-12,
            1e-15,
            "J̇_ct",
        );
        assert_rel(&v2(&n0), &flat(&s["n0"]), 1e-12, 0.0, "n0");
        assert_rel(&v2(&t0), &flat(&s["t0"]), 1e-12, 0.0, "t0");
    }
}

/// The normal map at the mpmath sample points (proofs/derive.py §3: foot point by findroot,
/// arc length by quadrature, J_ct by 40-digit central differences), to 1e-12.
#[test]
fn normal_map_matches_reference() {
    let map = normal_map();
    let r = load("ellipse_normal_coords.json");
    for s in r["samples"].as_array().unwrap() {
        let y = flat(&s["y"]);
        let y = Vector2::new(y[0], y[1]);
        let x = map.task_coords(&y);
        let th = Ellipse::THESIS.foot_parameter(&y);
        assert_rel(&[th], &[s["theta"].as_f64().unwrap()], 1e-12, 0.0, "θ");
        assert!(
            (x[0] - s["n"].as_f64().unwrap()).abs() < 1e-15,
            "n = {} vs {}",
            x[0],
            s["n"]
        );
        assert_rel(&[x[1]], &[s["t"].as_f64().unwrap()], 1e-12, 1e-3, "t");
        assert_rel(
            &m2(&map.jacobian(&y)),
            &flat(&s["j_ct"]),
            1e-12,
            0.0,
            "J_ct",
        );
    }
}

/// The arc length's inverse: θ(s(θ)) = θ, and s = 0 at the start point x = 0.1 m.
#[test]
fn arc_length_inverse() {
    let map = normal_map();
    let e = Ellipse::THESIS;
    assert!(map.arc_length(map.theta_start).abs() < 1e-18);
    let th_end = e.theta_at_x(0.2).unwrap();
    let s_end = map.arc_length(th_end);
    assert!(
        s_end > 0.1 && s_end < 0.11,
        "arc 0.1…0.2 m is {s_end} m long"
    );
    assert!((map.theta_at_arc_length(s_end) - th_end).abs() < 1e-14);
}

/// Erratum E12: the printed L_ct contains neither g nor h. It equals (2.36) with (2.39), (2.41)
/// in centred coordinates; (2.36) read literally (Y from the origin) differs when h ≠ 0, and
/// agrees for a centred ellipse.
#[test]
fn printed_mapping_drops_the_centre() {
    let map = thesis_map();
    let y = Vector2::new(0.15, 0.4354);
    let diff = (map.literal_coords(&y) - map.task_coords(&y)).norm();
    assert!(diff > 0.05, "h = 0.25 m moves the literal L_ct by {diff} m");
    let centred = EllipseThesisMap {
        ellipse: Ellipse::new(0.4, 0.2, 0.0, 0.0).unwrap(),
    };
    let yc = Vector2::new(0.15, 0.18);
    assert!((centred.literal_coords(&yc) - centred.task_coords(&yc)).norm() < 1e-15);
}

/// Erratum E13: the printed t0 of (2.41) is n0 turned by +90°, so (n0, t0) is right-handed and
/// (t0, n0) left-handed, unlike the straight edge's (t = +x, n = +y). On simulation 10's arc,
/// travelled towards +x, t0 points backwards: v_t = t0·Ẏ < 0 and (2.17) would give no force.
#[test]
fn printed_tangent_points_against_travel() {
    let map = thesis_map();
    let e = Ellipse::THESIS;
    for x in [0.1, 0.15, 0.2] {
        let th = e.theta_at_x(x).unwrap();
        let y = e.point(th);
        let (n0, t0) = map.frame(&y);
        let travel = Vector2::new(
            1.0,
            -(e.b / e.a) * (x / e.a) / (1.0 - (x / e.a).powi(2)).sqrt(),
        )
        .normalize();
        assert!(
            t0.dot(&travel) < -0.99,
            "t0·travel = {} at x = {x}",
            t0.dot(&travel)
        );
        assert!(
            n0.dot(&e.normal(th)) > 0.999_999,
            "n0 is the outward normal for x > g"
        );
    }
}

/// Erratum E14: n0 of (2.39) has the sign of x − g: it points into the ellipse for x < g and
/// is undefined at x = g (the arc's top), where (2.40) divides by zero.
#[test]
fn printed_normal_flips_left_of_centre() {
    let map = thesis_map();
    let e = Ellipse::THESIS;
    let th = e.theta_at_x(-0.1).unwrap();
    let (n0, _) = map.frame(&e.point(th));
    assert!(n0.dot(&e.normal(th)) < -0.999_999, "n0 = {n0}");
    let top = Vector2::new(e.g, e.h + e.b);
    assert!(!map.delta(&top).is_finite() || !map.task_coords(&top)[0].is_finite());
}

/// Erratum E15: J_ct of (2.42) is not the rotation [n0ᵀ; t0ᵀ] onto the task frame, so J_ct Ẏ
/// is not the velocity along n0, t0, and Jᵀ F with F = [F_n, F_t] is not the physical contact
/// force F_n n0 + F_t t0. The project's coordinates have J_ct = [N̂ᵀ; t̂ᵀ/(1 + κ n)], which is the
/// rotation on the contour.
#[test]
fn printed_jacobian_is_not_the_frame_rotation() {
    let map = thesis_map();
    let e = Ellipse::THESIS;
    let y = e.point(e.theta_at_x(0.15).unwrap());
    let (n0, t0) = map.frame(&y);
    let rot = Matrix2::new(n0[0], n0[1], t0[0], t0[1]);
    let j = map.jacobian(&y);
    assert!((j - rot).norm() > 0.3, "J_ct = {j}, rotation = {rot}"); // 0.39 at x = 0.15 m
    let nm = normal_map();
    let (n, t) = nm.frame(&y);
    let rot_n = Matrix2::new(n[0], n[1], t[0], t[1]);
    assert!((nm.jacobian(&y) - rot_n).norm() < 1e-14);
}

/// Erratum E19: simulation 10's ellipse has perimeter 1.938 m as stated, but its arc
/// 0.1 ≤ x ≤ 0.2 m is 0.1022 m long: 5.3 % of the perimeter, not "approximately 6.5 %".
#[test]
fn ellipse_arc_fraction() {
    let map = normal_map();
    let e = Ellipse::THESIS;
    let rule = deburr::model::contour::GaussLegendre::new();
    let perimeter = 4.0 * rule.integrate(0.0, std::f64::consts::FRAC_PI_2, 8, |t| e.speed(t));
    assert!(
        (perimeter - 1.937_689_644_109_54).abs() < 1e-12,
        "{perimeter}"
    );
    let arc = map.arc_length(e.theta_at_x(0.2).unwrap());
    assert!((arc - 0.102_166_853_576_394).abs() < 1e-13, "{arc}");
    let fraction = arc / perimeter;
    assert!(
        (fraction - 0.0527).abs() < 1e-4 && (0.065 - fraction) > 0.01,
        "{fraction}"
    );
}
