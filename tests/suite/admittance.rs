//! ros2_control's admittance rule (control/admittance.rs, docs/controllers.md "Admittance"):
//! its equation against an independent statement of it, its semi-implicit Euler against the
//! closed form of that integrator, the force it holds in contact (a physical law of its
//! integral action), and the digital loop's convergence to the continuous loop as T → 0.

use crate::friction_models::{divergence, stats};
use deburr::control::{
    Admittance, AdmittanceOutput, Controller, Law, Measurement, Reference, INTEGRATORS,
};
use deburr::model::grinding::KGF;
use deburr::model::robot::FrictionModel;
use deburr::scenario;
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

/// ros2_control's test parameters on one axis (admittance_controller/test/test_params.yaml:
/// mass 5.5 kg, damping ratio 2.828427, stiffness 214.1 N/m), joint damping 5 1/s.
fn ros2_test_law() -> Admittance {
    Admittance {
        mass: Vector2::new(5.5, 6.6),
        damping_ratio: Vector2::new(2.828427, 2.828427),
        stiffness: Vector2::new(214.1, 214.2),
        velocity_damping: Vector2::new(5.0, 5.0),
        selected_axes: [true, false],
        desired_force: Vector2::new(40.0, 0.0),
        servo_kp: Vector2::new(400.0, 400.0),
        servo_kd: Vector2::new(40.0, 40.0),
        output: AdmittanceOutput::ComputedTorque,
        filter_coefficient: 0.05,
    }
}

proptest! {
    /// ż = [w, a] with a = (s·(F_d − F) − D w − K (x − x_r))/M − c_v w, D = 2ζ√(MK) written
    /// out here from ros2_control's calculate_admittance_rule, and the servo's v = ẍ_r + a +
    /// k_p (x_r + p − x) + k_d (ẋ_r + w − ẋ), at random states, references and forces. Exact
    /// to round-off (1e-12 relative): the same arithmetic in another order.
    #[test]
    fn admittance_rates_are_ros2s_rule(
        p in prop::array::uniform2(-1e-3..1e-3f64),
        w in prop::array::uniform2(-1e-2..1e-2f64),
        x in prop::array::uniform2(0.3..0.5f64),
        dx in prop::array::uniform2(-1e-3..1e-3f64),
        xd in prop::array::uniform2(-0.02..0.02f64),
        f in prop::array::uniform2(-80.0..80.0f64),
    ) {
        let law = ros2_test_law();
        let r = Reference { x: Vector2::from(x), xd: Vector2::new(0.01, 0.0),
            xdd: Vector2::new(0.1, -0.2), f_d: None };
        let m = Measurement::in_task(Vector2::from(x) + Vector2::from(dx), Vector2::from(xd),
            Vector2::from(f));
        let z = [p[0], p[1], w[0], w[1]];
        let (v, zdot) = law.command::<f64>(0, &r, &m, &z);
        for i in 0..2 {
            let d = 2.0 * law.damping_ratio[i] * (law.mass[i] * law.stiffness[i]).sqrt();
            let s = if law.selected_axes[i] { 1.0 } else { 0.0 };
            let a = (s * (law.desired_force[i] - f[i]) - d * w[i] - law.stiffness[i] * dx[i])
                / law.mass[i] - law.velocity_damping[i] * w[i];
            let v_ref = r.xdd[i] + a + law.servo_kp[i] * (p[i] - dx[i])
                + law.servo_kd[i] * (r.xd[i] + w[i] - xd[i]);
            prop_assert!((zdot[i] - w[i]).abs() <= 1e-15);
            prop_assert!((zdot[2 + i] - a).abs() <= 1e-12 * a.abs().max(1.0), "a {} vs {}", zdot[2 + i], a);
            prop_assert!((v[i] - v_ref).abs() <= 1e-12 * v_ref.abs().max(1.0), "v {} vs {}", v[i], v_ref);
        }
    }
}

/// With the servo ideal (x = x_r + p, ẋ = ẋ_r + w), no force error and ζ = c_v = 0, the rule is
/// the undamped oscillator p̈ = −ω² p, ω² = K/M. ros2_control's semi-implicit Euler
/// (w ← w + T a, then p ← p + T w) is then the linear map [p, w] ↦ [[1 − T²ω², T], [−Tω², 1]]
/// [p, w], of determinant 1: its N-th power (by repeated squaring here) is what N steps of
/// `Law::step` must give, and the amplitude stays within (1 + ωT) of the start, where the
/// rectangle rule z += T ż grows it by (1 + ω²T²)^(N/2) (e^5 ≈ 148 for ω = 10 rad/s,
/// T = 1 ms, N = 10⁵).
#[test]
fn semi_implicit_euler_is_ros2s_integrator_and_keeps_an_undamped_oscillation() {
    let mut law = ros2_test_law();
    law.damping_ratio = Vector2::zeros();
    law.velocity_damping = Vector2::zeros();
    law.mass = Vector2::new(2.0, 2.0);
    law.stiffness = Vector2::new(200.0, 200.0); // ω = 10 rad/s
    let (t, n, omega) = (1e-3, 100_000usize, 10.0f64);
    let r = Reference {
        x: Vector2::new(0.4, 0.1),
        xd: Vector2::zeros(),
        xdd: Vector2::zeros(),
        f_d: None,
    };
    let mut z = [1e-3, 0.0, 0.0, 0.0];
    let (mut peak, mut peak_rect) = (0.0f64, 0.0f64);
    let mut z_rect = z;
    for _ in 0..n {
        let meas = |z: &[f64; INTEGRATORS]| {
            Measurement::in_task(
                r.x + Vector2::new(z[0], z[1]),
                Vector2::new(z[2], z[3]),
                law.desired_force,
            )
        };
        let (_, zdot) = law.command::<f64>(0, &r, &meas(&z), &z);
        z = law.step(&z, &zdot, t);
        let (_, zd_rect) = law.command::<f64>(0, &r, &meas(&z_rect), &z_rect);
        z_rect = std::array::from_fn(|i| z_rect[i] + t * zd_rect[i]);
        peak = peak.max(z[0].abs());
        peak_rect = peak_rect.max(z_rect[0].abs());
    }
    // The closed form: the step matrix to the N-th power.
    let step = Matrix2::new(1.0 - t * t * omega * omega, t, -t * omega * omega, 1.0);
    let (mut pow, mut base, mut k) = (Matrix2::identity(), step, n);
    while k > 0 {
        if k & 1 == 1 {
            pow *= base;
        }
        base *= base;
        k >>= 1;
    }
    let expected = pow * Vector2::new(1e-3, 0.0);
    assert!(
        (z[0] - expected[0]).abs() <= 1e-9 * 1e-3 && (z[2] - expected[1]).abs() <= 1e-9 * 1e-2,
        "after {n} steps: p = {:e}, w = {:e}; closed form {:e}, {:e}",
        z[0],
        z[2],
        expected[0],
        expected[1]
    );
    assert!(peak <= 1e-3 * (1.0 + omega * t), "peak {peak:e}");
    assert!(
        peak_rect > 100.0 * 1e-3,
        "the rectangle rule would grow: {peak_rect:e}"
    );
}

/// With K_n = 0 the normal axis integrates the force error (ẇ = (F_d − F)/M − c_v w, and
/// ṗ = w): at rest w = 0 and ẇ = 0, so the time-average F_n over the cut is F_d. On the task of
/// simulation 5 (`admittance5`, F_d = 5 kgf) the continuous run holds it within 0.5 %, and the
/// force the sign of the rule makes (a wrong sign runs away from the surface, never cuts).
#[test]
fn admittance_holds_the_desired_force_on_simulation_5s_task() {
    let sc = scenario::load("admittance5").unwrap();
    let Controller::Admittance(a) = &sc.closed_loop().controller() else {
        panic!("admittance5 is not an admittance")
    };
    assert_eq!(a.damping()[0], 0.0, "D = 2ζ√(MK) = 0 where K = 0");
    let [_, _, f_n] = stats("admittance5", FrictionModel::Thesis, None);
    assert!(
        (f_n - 5.0 * KGF).abs() <= 5e-3 * 5.0 * KGF,
        "mean F_n {f_n} N against F_d {} N",
        5.0 * KGF
    );
}

/// The digital loop tends to the continuous loop as T → 0 for the admittance too, with its own
/// integrator (semi-implicit Euler) and its force filter (α per sample, so a time constant
/// T (1 − α)/α that vanishes with T), on the computed-torque loop and on the joint servo: at T = 1e-5 s within 1 µm in mean and max e_n and 0.5 % in
/// mean F_n over 1–2 s, and no further than at T = 1e-4 s (the tolerances of
/// tests/suite/friction_models.rs).
#[test]
fn admittance_digital_loop_converges_to_the_continuous_loop() {
    for name in ["admittance5", "admittance5-servo"] {
        let failures = divergence(name, FrictionModel::Thesis);
        assert!(failures.is_empty(), "{name}: {}", failures.join("\n"));
    }
}

/// The sampled analysis of `admittance5` (no delay). Without ros2_control's force filter
/// (α = 1), while plunging: a pole outside the unit circle at 1 kHz (z ≈ −1.07, the alternating
/// mode of the virtual mass against the plunge damping), inside at 10 kHz. With ros2_control's
/// default α = 0.05 at 1 kHz (a 19 ms filter) the plunging mode is stable (the filter no
/// longer passes the 500 Hz alternation) and the retracting mode is not (|z| > 1, as without
/// the filter: the lightly damped 21 Hz contact pair, docs/controllers.md, "Admittance"). At
/// 10 kHz the digital loop with the filter holds F_d (time-average F_n over 0.1–2 s within
/// 1 %). The 1 kHz digital run is *not* asserted: the unstable mode shows there as bounded
/// chatter.
#[test]
fn admittance_sampled_analysis_and_the_10_khz_loop() {
    use deburr::analysis::sampled::{sampled_parts, sampled_point, ModeAt};
    use deburr::analysis::stability::operating_point;
    use deburr::model::grinding::Branch;
    use deburr::sim::{simulate, Implementation};
    let sc = scenario::load("admittance5").unwrap();
    let Controller::Admittance(law) = sc.closed_loop().controller().clone() else {
        panic!("admittance5 is not an admittance")
    };
    assert_eq!(law.filter_coefficient, 0.05, "ros2_control's default α");
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    let radius = |alpha: f64, period: f64, plunging: bool| {
        let cl = flat
            .clone()
            .with_controller(Controller::Admittance(Admittance {
                filter_coefficient: alpha,
                ..law
            }));
        let at = ModeAt {
            gain_mode: 0,
            branch: if plunging {
                Branch::PLUNGING
            } else {
                Branch::RETRACTING
            },
        };
        let imp = Implementation::sampled(period).unwrap();
        let w0 = sampled_point(&cl, &imp, &op, at).unwrap();
        let parts = sampled_parts(&cl, &imp, &op, &w0, at).unwrap();
        deburr::analysis::sampled::radius(&parts, period, 0)
    };
    let (r_slow, r_fast) = (radius(1.0, 1e-3, true), radius(1.0, 1e-4, true));
    assert!(
        r_slow > 1.05 && r_fast < 1.0,
        "no filter, plunging: |z| {r_slow} at 1 ms, {r_fast} at 0.1 ms"
    );
    let (plunging, retracting) = (radius(0.05, 1e-3, true), radius(0.05, 1e-3, false));
    assert!(
        plunging < 1.0 && retracting > 1.0,
        "α = 0.05 at 1 ms: |z| {plunging} plunging, {retracting} retracting"
    );
    let sc = sc
        .with_implementation(Some(Implementation::sampled(1e-4).unwrap()))
        .unwrap()
        .with_duration(2.0)
        .unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    let (a, b) = (tr.samples[100], tr.samples[tr.samples.len() - 1]);
    let f_n = (b.impulse[0] - a.impulse[0]) / (b.t - a.t);
    assert!(
        (f_n - 5.0 * KGF).abs() <= 0.01 * 5.0 * KGF,
        "F_n {f_n} N at 10 kHz"
    );
}

/// ros2_controllers #1169's first answer (docs/controllers.md, "What the admittance parameters
/// do"): on an axis without stiffness ζ does nothing, because D = 2ζ√(MK) = 0 there. The exact
/// linearisation of `admittance5` (K_n = 0) at its operating point is the same matrix, entry for
/// entry, for ζ_n = 0.5 and ζ_n = 5, and the gain list the searches scale leaves ζ_n out; with
/// K_n = 214.1 N/m the two matrices differ and ζ_n is listed.
#[test]
fn damping_ratio_does_nothing_on_an_axis_without_stiffness() {
    use deburr::analysis::stability::{linearise, operating_point};
    use deburr::control::Gain;
    use deburr::model::grinding::Branch;
    let sc = scenario::load("admittance5").unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let zeta_n = Gain {
        kind: Admittance::DAMPING_RATIO,
        axis: 0,
    };
    let k_n = Gain {
        kind: Admittance::STIFFNESS,
        axis: 0,
    };
    for (k, acts) in [(0.0, false), (214.1, true)] {
        let c = sc.closed_loop().controller().with_gain(0, k_n, k);
        let cl = sc.closed_loop().clone().with_controller(c.clone());
        let (flat, op) = operating_point(&cl, sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
        let a = |zeta: f64| {
            let c = flat.controller().with_gain(0, zeta_n, zeta);
            linearise(&flat.clone().with_controller(c), &op, Branch::PLUNGING, 0)
                .unwrap()
                .a
        };
        let (a1, a2) = (a(0.5), a(5.0));
        assert_eq!(a1 == a2, !acts, "K_n = {k}: A for ζ 0.5 and 5");
        let listed = c.gains(0).iter().any(|(g, _)| *g == zeta_n);
        assert_eq!(listed, acts, "K_n = {k}: ζ_n among the gains that act");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(50))]
    /// [`AdmittanceOutput::JointServo`]'s commands against the arm's own kinematics on
    /// `admittance5-servo`'s edge, at random joint states and offsets: q_c = q + J⁻¹ (x_c − x) is
    /// one Newton step of the inverse kinematics of x_c, so the task position it reaches, x(q_c),
    /// misses x_c by second order in |x_c − x| (halving an offset of 0.1–1 mm divides the miss by
    /// 4 ± 0.4; the third-order term gives the spread), and q_c = q exactly at x = x_c; and
    /// J q̇_c = ẋ_r + w, the commanded task velocity, to round-off (1e-12 m/s).
    #[test]
    fn admittance_joint_command_is_a_newton_step_of_the_inverse_kinematics(
        q1 in -0.6..0.2f64,
        q2 in 1.0..2.2f64,
        qd in prop::array::uniform2(-0.1..0.1f64),
        angle in 0.0..std::f64::consts::TAU,
        size in 1e-4..1e-3f64,
        w in prop::array::uniform2(-0.01..0.01f64),
    ) {
        use deburr::model::contour::task_state;
        let sc = scenario::load("admittance5-servo").unwrap();
        let cl = sc.closed_loop();
        let Controller::Admittance(law) = cl.controller().clone() else {
            panic!("admittance5-servo is not an admittance")
        };
        prop_assert_eq!(law.output, AdmittanceOutput::JointServo);
        let (q, qd) = (Vector2::new(q1, q2), Vector2::from(qd));
        let st = task_state(cl.arm(), cl.control_map(), &q, &qd);
        let m = Measurement { x: st.x, xd: st.xd, f: Vector2::new(40.0, 28.0), q, j: st.j };
        let dir = Vector2::new(angle.cos(), angle.sin());
        let r = Reference { x: st.x, xd: Vector2::new(0.01, 0.0), xdd: Vector2::zeros(), f_d: None };
        let miss = |offset: f64| {
            let p = dir * offset;
            let (q_c, qd_c) = law.joint_commands(&r, &m, &[p[0], p[1], w[0], w[1]]);
            let reached = task_state(cl.arm(), cl.control_map(), &q_c, &qd).x;
            let v = (st.j * qd_c - Vector2::new(0.01 + w[0], w[1])).norm();
            (q_c, v, (reached - (st.x + p)).norm())
        };
        let (q_rest, v, _) = miss(0.0);
        prop_assert_eq!(q_rest, q);
        prop_assert!(v <= 1e-12, "J q̇_c − ẋ_c = {}", v);
        let ratio = miss(size).2 / miss(size / 2.0).2;
        prop_assert!((ratio - 4.0).abs() <= 0.4, "miss ratio {} at {} m", ratio, size);
    }
}

/// ros2_control's force filter in both the sampled model and the digital loop
/// (`filters::exponentialSmoothing`, F_f,k = α F_k + (1 − α) F_f,k−1). In the sampled model of
/// `admittance5` at 1 kHz the smoothed reading's rows are the rule: ∂F_f'/∂F_f = (1 − α) I and
/// ∂F_f'/∂n_F = α I exactly (the force noise enters the reading before the filter). In the
/// digital loop on the plunging branch at 1 kHz without delay, the alternating torque,
/// |τ_k − 2τ_(k−1) + τ_(k−2)|/4 of τ₁, after the start's transient (samples 100–600): without
/// the filter (α = 1, the pole at z ≈ −1.07 of `admittance_sampled_analysis_and_the_10_khz_loop`)
/// the bounded chatter of docs/controllers.md, 0.041 N·m at most; with α = 0.05 what is left is
/// the burrs' 20 Hz torque's own second difference, 0.0028 N·m at most and falling. Asserted:
/// below 1/10 of the unfiltered.
#[test]
fn admittance_force_filter_is_ros2s_exponential_smoothing() {
    use deburr::analysis::sampled::{
        discrete_model, sampled_parts, sampled_point, ModeAt, NOISE, W_F,
    };
    use deburr::analysis::stability::operating_point;
    use deburr::model::grinding::Branch;
    use deburr::sim::Implementation;
    let sc = scenario::load("admittance5").unwrap();
    let Controller::Admittance(law) = sc.closed_loop().controller().clone() else {
        panic!("admittance5 is not an admittance")
    };
    let alpha = law.filter_coefficient;
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    let at = ModeAt {
        gain_mode: 0,
        branch: Branch::PLUNGING,
    };
    let imp = Implementation::sampled(1e-3).unwrap();
    let w0 = sampled_point(&flat, &imp, &op, at).unwrap();
    let parts = sampled_parts(&flat, &imp, &op, &w0, at).unwrap();
    let (a, b) = discrete_model(&parts, 1e-3, 0);
    for i in 0..2 {
        for j in 0..2 {
            let eye = if i == j { 1.0 } else { 0.0 };
            assert!((a[(W_F + i, W_F + j)] - (1.0 - alpha) * eye).abs() <= 1e-15);
            assert!((b[(W_F + i, NOISE - 2 + j)] - alpha * eye).abs() <= 1e-15);
        }
    }
    let alternation = |alpha: f64| {
        let cl = sc
            .closed_loop()
            .clone()
            .with_controller(Controller::Admittance(Admittance {
                filter_coefficient: alpha,
                ..law
            }))
            .with_implementation(Some(Implementation::sampled(1e-3).unwrap()))
            .unwrap();
        let mut opts = *sc.options();
        opts.output_interval = 1e-3;
        opts.t_end = 0.6;
        let (tr, _) =
            deburr::sim::simulate_held(&cl, &opts, sc.x0(), Branch::PLUNGING, &mut |_| {}).unwrap();
        let alt: Vec<f64> = tr
            .samples
            .windows(3)
            .map(|w| ((w[2].tau1 - 2.0 * w[1].tau1 + w[0].tau1) / 4.0).abs())
            .collect();
        let env: Vec<f64> = alt
            .chunks(100)
            .map(|c| c.iter().cloned().fold(0.0, f64::max))
            .collect();
        env[1..].iter().cloned().fold(0.0, f64::max)
    };
    let (raw, smoothed) = (alternation(1.0), alternation(alpha));
    assert!(
        smoothed <= 0.1 * raw,
        "alternating τ₁ over samples 100–600: {raw} N·m without the filter, {smoothed} with"
    );
}
