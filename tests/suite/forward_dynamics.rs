//! FZI's forward-dynamics compliance control on the joint servo (control/forward_dynamics.rs,
//! model/robot/servo.rs, docs/controllers.md "Forward-dynamics compliance" and "Joint servo"):
//! the virtual model's inertia against its kinetic energy, one digital sample at the controller's
//! rate against FZI's cycle written out, the servo's torque in the closed loop, and the digital
//! loop's convergence to the continuous loop as T → 0.

use crate::common::strategies::joint_rates;
use crate::friction_models::divergence;
use deburr::control::{
    Controller, ForwardDynamics, Law, Measurement, Reference, INTEGRATORS, VIRTUAL_DAMPING,
};
use deburr::model::robot::FrictionModel;
use deburr::model::scalar::sign;
use deburr::scenario::{self, Scenario};
use deburr::sim::{Eval, STATES};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

const NAME: &str = "forward_dynamics5";

fn law(sc: &Scenario) -> ForwardDynamics {
    match sc.closed_loop().controller() {
        Controller::ForwardDynamics(c) => *c,
        other => panic!("{NAME} runs {}", other.kind()),
    }
}

/// The virtual model's kinetic energy at (q, q̇), J: the light link's mass at the elbow and its
/// 1e-6 kg·m², the unit mass at the tool and its unit rotational inertia about the tool, with
/// the points' velocities by central differences of their positions along q̇ (step h = 1e-6 s:
/// truncation ~h²|q̇|³L ~ 1e-12, round-off ~ε L/h ~ 1e-10 of the velocities).
fn kinetic_energy(law: &ForwardDynamics, q: &Vector2<f64>, qd: &Vector2<f64>) -> f64 {
    let (l1, l2) = law.lengths;
    let elbow = |q: &Vector2<f64>| Vector2::new(l1 * q[0].cos(), l1 * q[0].sin());
    let tool = |q: &Vector2<f64>| {
        elbow(q) + Vector2::new(l2 * (q[0] + q[1]).cos(), l2 * (q[0] + q[1]).sin())
    };
    let h = 1e-6;
    let (qp, qm) = (q + qd * h, q - qd * h);
    let ve = (elbow(&qp) - elbow(&qm)) / (2.0 * h);
    let vt = (tool(&qp) - tool(&qm)) / (2.0 * h);
    0.5 * law.link_mass * ve.norm_squared()
        + 0.5 * 1e-6 * qd[0] * qd[0]
        + 0.5 * vt.norm_squared()
        + 0.5 * (qd[0] + qd[1]).powi(2)
}

proptest! {
    /// H(q) is the Hessian of the kinetic energy in q̇: by polarisation of the quadratic form,
    /// H_ij = T(e_i + e_j) − T(e_i) − T(e_j) (i ≠ j), H_ii = 2 T(e_i), within 1e-8 of its largest
    /// entry (the differences' error above, times a few).
    #[test]
    fn virtual_inertia_is_the_kinetic_energy_hessian(q in crate::common::strategies::joint_angles()) {
        let sc = scenario::load(NAME).unwrap();
        let l = law(&sc);
        let h = l.virtual_inertia(&q);
        let e = [Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)];
        let t = |v: &Vector2<f64>| kinetic_energy(&l, &q, v);
        let reference = Matrix2::from_fn(|i, j| {
            if i == j { 2.0 * t(&e[i]) } else { t(&(e[i] + e[j])) - t(&e[i]) - t(&e[j]) }
        });
        prop_assert!((h - reference).amax() <= 1e-8 * reference.amax(), "{h} vs {reference}");
    }

    /// One sample of the digital loop at the controller's rate (T = T_c, the rectangle rule
    /// z + T ż of `Law::step`) is FZI's cycle, written out here: e = K (x_d − x) + (F_d − F),
    /// f = s (p e + d (e − e_prev)/Δt), q̈ = H⁻¹ Jᵀ f, q_c = q + q̇_v Δt, q̇_v' = 0.9 (q̇_v + q̈ Δt),
    /// e_prev' = e, and the velocity command is q̇_v'. At random states, forces and a random d
    /// gain; to round-off (1e-12 relative).
    #[test]
    fn one_sample_at_the_controller_rate_is_fzis_cycle(
        q in crate::common::strategies::joint_angles(),
        qd_v in prop::array::uniform2(-0.5..0.5f64),
        e_prev in prop::array::uniform2(-20.0..20.0f64),
        dx in prop::array::uniform2(-1e-3..1e-3f64),
        f in prop::array::uniform2(0.0..80.0f64),
        d in 0.0..0.01f64,
    ) {
        let sc = scenario::load(NAME).unwrap();
        let mut l = law(&sc);
        l.d_gain = Vector2::new(d, 2.0 * d);
        let r = Reference { x: Vector2::new(0.4, 0.2), xd: Vector2::new(0.0, 0.01),
            xdd: Vector2::zeros(), f_d: None };
        let j = sc.closed_loop().arm().params(); // lengths only
        let jt = Matrix2::new(
            -j.length.l1 * q[0].sin() - j.length.l2 * (q[0] + q[1]).sin(), -j.length.l2 * (q[0] + q[1]).sin(),
            j.length.l1 * q[0].cos() + j.length.l2 * (q[0] + q[1]).cos(), j.length.l2 * (q[0] + q[1]).cos());
        let m = Measurement { x: r.x + Vector2::from(dx), xd: Vector2::zeros(), f: Vector2::from(f),
            q, j: jt };
        let z = [qd_v[0], qd_v[1], e_prev[0], e_prev[1]];
        let (q_c, zdot) = l.command::<f64>(0, &r, &m, &z);
        let next = l.step(&z, &zdot, l.cycle);
        let qd_c = l.joint_velocity_command::<f64>(0, &r, &m, &z);

        let e = Vector2::from_fn(|i, _| l.stiffness[i] * (r.x[i] - m.x[i]) + l.desired_force[i] - f[i]);
        let force = Vector2::from_fn(|i, _| {
            l.error_scale * (l.p_gain[i] * e[i] + l.d_gain[i] * (e[i] - e_prev[i]) / l.virtual_step)
        });
        let qdd = l.virtual_inertia(&q).try_inverse().unwrap() * (jt.transpose() * force);
        let dt = l.virtual_step;
        let qd_next = (Vector2::from(qd_v) + qdd * dt) * 0.9; // FZI's 10 % damping
        assert_eq!(VIRTUAL_DAMPING, 0.9);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
        for i in 0..2 {
            prop_assert!(close(q_c[i], q[i] + qd_v[i] * dt), "q_c[{i}]");
            prop_assert!(close(next[i], qd_next[i]), "q̇_v'[{i}] {} vs {}", next[i], qd_next[i]);
            prop_assert!(close(qd_c[i], qd_next[i]), "q̇_c[{i}]");
            prop_assert!(close(next[2 + i], e[i]), "e_prev'[{i}] {} vs {}", next[2 + i], e[i]);
        }
    }

    /// In the closed loop the joint servo applies τ = K_p (q_c − q) + K_d (q̇_c − q̇) + F̂_s with
    /// the law's commands, at random joint states and virtual velocities (1e-9 relative: a few
    /// roundings of terms up to ~100 N·m).
    #[test]
    fn closed_loop_torque_is_the_servo_on_the_commands(
        dq in prop::array::uniform2(-0.05..0.05f64),
        qd in joint_rates(),
        qd_v in prop::array::uniform2(-0.5..0.5f64),
        t in 0.0..10.0f64,
    ) {
        let sc = scenario::load(NAME).unwrap();
        let cl = sc.closed_loop();
        let l = law(&sc);
        let x0 = sc.x0();
        let q = Vector2::new(x0[0] + dq[0], x0[1] + dq[1]);
        let qd = qd * 0.1;
        let mut state = [0.0; STATES];
        state[..4].copy_from_slice(&[q[0], q[1], qd[0], qd[1]]);
        state[4] = qd_v[0];
        state[5] = qd_v[1];
        let (_, aux) = cl.rhs_at(t, &state, &Eval::mode(0)).unwrap();
        // The law's own commands at the loop's measurement (tested against FZI's cycle above).
        let ctl = deburr::model::contour::task_state(cl.arm(), cl.control_map(), &q, &qd);
        let r = cl.reference::<f64>(t);
        let m = Measurement { x: ctl.x, xd: ctl.xd, f: aux.f, // the straight edge: the controller's frame is the physics'
            q, j: ctl.j };
        let z: [f64; INTEGRATORS] = [qd_v[0], qd_v[1], 0.0, 0.0];
        let (q_c, _) = l.command::<f64>(0, &r, &m, &z);
        let qd_c = l.joint_velocity_command::<f64>(0, &r, &m, &z);
        let th = cl.arm().params().friction;
        let servo = cl.servo().unwrap();
        let tau = Vector2::from_fn(|i, _| {
            servo.kp[i] * (q_c[i] - q[i]) + servo.kd[i] * (qd_c[i] - qd[i])
                + [th.th1, th.th2][i] * sign(qd[i])
        });
        let scale = tau.amax().max(aux.tau_cmd.amax());
        prop_assert!((aux.tau_cmd - tau).amax() <= 1e-9 * scale, "τ {:?} vs {:?}", aux.tau_cmd, tau);
    }
}

/// The digital loop tends to the continuous loop as T → 0 for a law on the joint servo too
/// (the tolerances of tests/suite/friction_models.rs: at T = 1e-5 s within 1 µm in mean and max
/// e_n and 0.5 % in mean F_n over 1–2 s, and no further than at T = 1e-4 s).
#[test]
fn forward_dynamics_digital_loop_converges_to_the_continuous_loop() {
    let failures = divergence(NAME, FrictionModel::Thesis);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A loop built in the library with a joint-position law on an arm without a servo (the
/// scenario builder refuses it) is refused before any time passes, saying so, continuous and
/// digital alike; not reported as a singular Jacobian.
#[test]
fn a_joint_position_law_without_a_servo_is_refused_as_such() {
    let fzi = scenario::load(NAME).unwrap();
    let sc = scenario::load("sim5").unwrap();
    let cl = sc
        .closed_loop()
        .clone()
        .with_controller(fzi.closed_loop().controller().clone());
    let digital = cl
        .clone()
        .with_implementation(Some(deburr::sim::Implementation::sampled(2e-3).unwrap()))
        .unwrap();
    for cl in [cl, digital] {
        match deburr::sim::simulate(&cl, sc.options(), sc.x0(), &mut |_| {}) {
            Err(deburr::sim::SimError::Setup { message }) => {
                assert!(message.contains("joint servo"), "{message}")
            }
            other => panic!("{other:?}"),
        }
    }
}
