//! The sampled-data analysis (proofs/sampled_data.md): the ZOH discretisation against an
//! independent formula, the simulator's route to A_d against the matrix-exponential route, the
//! discrete poles against exp(λT) as T → 0, discrete certificates verified exactly (and tampered
//! ones rejected), the growth rate of a sampled simulation against max |z|, the predicted noise
//! RMS against a noisy simulation, and the assessment the same on one thread as on all.

use crate::common;

use deburr::analysis::sampled::{
    assess_sampled, assess_sampled_modes, discrete_certificate, discrete_lyapunov, discrete_model,
    kept_matrix, largest_period, largest_period_of, linearise_period, period_bands,
    period_bands_of, radius, sampled_parts, sampled_point, spectral_radius, van_loan,
    verify_discrete, z_poles, Limit, ModeAt, Radii,
};
use deburr::analysis::stability::{eigen_analysis, linearise, operating_point, OperatingPoint};
use deburr::model::grinding::Branch;
use deburr::model::sensor::SensorFilter;
use deburr::scenario::{self, Scenario};
use deburr::sim::{ClosedLoop, Implementation, Noise};
use nalgebra::DMatrix;

fn setup(name: &str) -> (Scenario, ClosedLoop, OperatingPoint) {
    let sc = scenario::load(name).unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    (sc, flat, op)
}

/// Gain mode 0 with the force law held on `branch`.
fn mode_at(branch: Branch) -> ModeAt {
    ModeAt {
        gain_mode: 0,
        branch,
    }
}

fn implementation(period: f64, delay: usize, sensor: Option<SensorFilter>) -> Implementation {
    Implementation::new(period, delay, sensor, Noise::NONE, None, None).unwrap()
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, &b| a.max(b.abs()))
}

fn second_order_200() -> Option<SensorFilter> {
    Some(SensorFilter::second_order(200.0, 0.7).unwrap())
}

/// The implementations the route and certificate tests use: ideal sensor without delay, and a
/// 200 Hz second-order sensor with a one-sample delay, both at 1 kHz; a first-order 500 Hz
/// sensor at 0.5 ms.
fn implementations() -> Vec<Implementation> {
    vec![
        implementation(1e-3, 0, None),
        implementation(1e-3, 1, second_order_200()),
        implementation(5e-4, 0, Some(SensorFilter::first_order(500.0).unwrap())),
    ]
}

/// Van Loan's block exponential (nalgebra's Padé `exp`) against the closed form of a
/// diagonalisable A = V Λ V⁻¹: Φ = V e^(ΛT) V⁻¹, Γ = V diag((e^(λT) − 1)/λ) V⁻¹ B.
#[test]
fn van_loan_matches_eigendecomposition() {
    let v = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, -0.2, 0.3, 1.0, 0.4, -0.1, 0.2, 1.0]);
    let lambda = [-3.0, -40.0, 2.5];
    let vinv = v.clone().try_inverse().unwrap();
    let a = &v * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&lambda)) * &vinv;
    let b = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.5, 2.0, -1.0, 0.3]);
    for period in [1e-4, 1e-2, 0.3] {
        let (phi, gamma) = van_loan(&a, &b, period);
        let diag = |f: &dyn Fn(f64) -> f64| {
            DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                3,
                lambda.iter().map(|&l| f(l)),
            ))
        };
        let phi_ref = &v * diag(&|l| (l * period).exp()) * &vinv;
        let gamma_ref = &v * diag(&|l| (l * period).exp_m1() / l) * &vinv * &b;
        assert!(
            max_abs(&(&phi - &phi_ref)) <= 1e-12 * max_abs(&phi_ref),
            "Φ at T = {period}"
        );
        assert!(
            max_abs(&(&gamma - &gamma_ref)) <= 1e-12 * max_abs(&gamma_ref),
            "Γ at T = {period}"
        );
    }
}

/// The largest difference between the two routes' A_d and B_w, relative to each row's largest
/// entry of the exponential route.
fn route_difference(cl: &ClosedLoop, imp: &Implementation, op: &OperatingPoint, at: ModeAt) -> f64 {
    let w0 = sampled_point(cl, imp, op, at).unwrap();
    let parts = sampled_parts(cl, imp, op, &w0, at).unwrap();
    let (a_exp, b_exp) = discrete_model(&parts, imp.sample_period, imp.delay_samples);
    let (a_sim, b_sim) = linearise_period(cl, imp, op, &w0, at).unwrap();
    let mut worst: f64 = 0.0;
    for (m_exp, m_sim) in [(&a_exp, &a_sim), (&b_exp, &b_sim)] {
        for i in 0..m_exp.nrows() {
            let row = (0..m_exp.ncols())
                .map(|j| m_exp[(i, j)].abs())
                .fold(0.0, f64::max);
            for j in 0..m_exp.ncols() {
                let d = (m_exp[(i, j)] - m_sim[(i, j)]).abs();
                if d > 0.0 {
                    worst = worst.max(d / row);
                }
            }
        }
    }
    // The spectra: each pole of one route within 2e-3 of one of the other's, the spectral radii
    // within 1e-4.
    common::assert_routes_agree(&a_exp, &a_sim, imp.sample_period, &format!("{imp:?}"));
    worst
}

/// The simulator's route (dual numbers through one period of `period_map`: the sampled
/// controller, the delay and the digital loop's DOPRI5 on the plant, its derivative parts under
/// error control) against the exponential route (A_p, B_p, K by dual numbers, Van Loan,
/// assembly). They differ by the frozen linearisation only: the exponential route holds the arm
/// at the period's start, while over T the tool moves v_t T = 10 µm along the edge and the arm's
/// configuration with it (relative change ~ v_t T / link length ~ 3e-5). Measured at 1 kHz and
/// 2 kHz over simulations 1, 5, 6, plunging and retracting, three implementations: every entry
/// within 1.1e-3 of its row's largest (most within 1e-4); the difference shrinks when T is
/// halved (the frozen linearisation's error vanishes with T); poles within 9e-4 of each other,
/// spectral radii within 2e-5 (relative). One exception, measured and bounded apart:
/// `cartesian_impedance5` retracting, at most 1.73e-2 at 1 kHz (200 Hz sensor, one sample of
/// delay; ideal sensor 1.10e-2, 5.7e-3 at 2 kHz, 2.9e-3 at 4 kHz), bounded by 2e-2 (the
/// ∂q̇/∂q₁ entries, where the retracting branch's contact stiffness b v_t/Λm acts). The
/// difference is first order in T like the others', only larger. The likely cause, not yet shown:
/// the retracting branch is held at an operating point that plunges (v_n = 1.8e-5 m/s), so the
/// plunge damping's ≈ 2.7 N vanishes from the force balance; a law applied through Jᵀ has no
/// contact-force feed-forward to absorb it, so the arm accelerates within the period and the
/// frozen linearisation drifts faster than under computed torque.
#[test]
fn simulator_route_matches_exponential_route() {
    for name in [
        "sim1",
        "sim5",
        "sim6",
        "admittance5",
        "cartesian_impedance5",
    ] {
        let (_, flat, op) = setup(name);
        for branch in [Branch::PLUNGING, Branch::RETRACTING] {
            let (cl, at) = (flat.clone(), mode_at(branch));
            let (mut at_t, mut at_half) = (0.0f64, 0.0f64);
            for imp in implementations() {
                let d = route_difference(&cl, &imp, &op, at);
                let bound = if name == "cartesian_impedance5" && !branch.plunging {
                    2e-2
                } else {
                    2e-3
                };
                assert!(d <= bound, "{name} {branch:?} {imp:?}: {d:e}");
                let mut half = imp.clone();
                half.sample_period /= 2.0;
                at_t = at_t.max(d);
                at_half = at_half.max(route_difference(&cl, &half, &op, at));
            }
            assert!(
                at_half < at_t / 1.5,
                "{name} {branch:?}: {at_t:e} at T, {at_half:e} at T/2"
            );
        }
    }
}

/// As T → 0 the sampled loop approaches the continuous one (the exact linearisation of
/// `ClosedLoop::rhs`, tests/stability.rs): (A_d − I)/T → A at first order (the ZOH and the
/// rectangular rule of the integrators are first-order accurate), on the same states; and the
/// poles z → e^(λT), the equivalent poles s = ln(z)/T → λ, at first order for simple poles and
/// at order ½ where λ is a double pole (simulation 5's pair at −20 1/s, split by 2.8e-6: a
/// perturbation ε of a Jordan block moves its eigenvalues by √ε). Measured (relative to |λ|max,
/// T = 1 µs → 0.1 µs): matrices sim1 plunging 2.3e-2 → 2.2e-3, poles sim5 plunging 3.1e-3 →
/// 9.9e-4 (order ½).
#[test]
fn discrete_poles_approach_exp_lambda_t() {
    for name in ["sim1", "sim5", "sim6", "sim9"] {
        let (_, flat, op) = setup(name);
        for branch in [Branch::PLUNGING, Branch::RETRACTING] {
            let lin = linearise(&flat, &op, branch, 0).unwrap();
            let lambda = eigen_analysis(&lin.a).unwrap();
            let scale = lambda.iter().map(|p| p.re.hypot(p.im)).fold(0.0, f64::max);
            let (cl, at) = (flat.clone(), mode_at(branch));
            let (mut matrix, mut poles) = (Vec::new(), Vec::new());
            let mut fastest = max_abs(&(&lin.a * &lin.a));
            for period in [1e-6, 1e-7] {
                let imp = implementation(period, 0, None);
                let w0 = sampled_point(&cl, &imp, &op, at).unwrap();
                let parts = sampled_parts(&cl, &imp, &op, &w0, at).unwrap();
                let (a_d, _) = discrete_model(&parts, period, 0);
                fastest = fastest.max(max_abs(&(&parts.a_p * &parts.a_p)));
                let (kept, a) = kept_matrix(&a_d);
                assert_eq!(kept, lin.kept, "{name} {branch:?}: states kept");
                let rate = (&a - DMatrix::identity(a.nrows(), a.ncols())) / period;
                matrix.push(max_abs(&(&rate - &lin.a)) / max_abs(&lin.a));
                let z = z_poles(&a, period).unwrap();
                let worst = lambda
                    .iter()
                    .map(|l| {
                        z.iter()
                            .map(|p| (p.s_re - l.re).hypot(p.s_im - l.im))
                            .fold(f64::INFINITY, f64::min)
                    })
                    .fold(0.0, f64::max);
                poles.push(worst / scale);
            }
            let what = format!("{name} {branch:?}: matrix {matrix:?}, poles {poles:?}");
            let order = (matrix[0] / matrix[1]).log10();
            assert!((0.9..1.1).contains(&order), "{what}: matrix order {order}");
            // First order with a unit constant: ‖(A_d − I)/T − A‖ ≤ max(‖A²‖, ‖A_p²‖) T (e^(AT)
            // = I + AT + A²T²/2 + …; the open plant A_p holds the contact's fast modes that the
            // continuous loop's force compensation cancels and the held torque does not), norms
            // the largest entry.
            let a2 = fastest / max_abs(&lin.a);
            assert!(matrix[1] <= a2 * 1e-7, "{what}: bound {}", a2 * 1e-7);
            let order = (poles[0] / poles[1]).log10();
            assert!((0.45..1.1).contains(&order), "{what}: pole order {order}");
            assert!(poles[1] <= (scale * 1e-7).sqrt(), "{what}");
        }
    }
}

/// Discrete certificates: found for every Schur-stable mode tried and verified exactly; none for
/// an unstable one; a tampered certificate (P made asymmetric, P made indefinite, ρ raised to 1,
/// a certificate carried over to an unstable A_d) is rejected, each for its own reason; the
/// JSON round trip keeps it valid.
#[test]
fn discrete_certificates_verify_and_tampered_ones_fail() {
    use deburr::analysis::sampled::{DiscreteCertificate, DiscreteCertificateError as E};
    use num_rational::BigRational;
    let (_, flat, op) = setup("sim5");
    let (cl, at) = (flat.clone(), mode_at(Branch::PLUNGING));
    let model = |imp: &Implementation| {
        let w0 = sampled_point(&cl, imp, &op, at).unwrap();
        let parts = sampled_parts(&cl, imp, &op, &w0, at).unwrap();
        kept_matrix(&discrete_model(&parts, imp.sample_period, imp.delay_samples).0).1
    };
    let stable = model(&implementation(1e-3, 1, second_order_200()));
    let r = spectral_radius(&stable);
    assert!(r < 1.0);
    let cert = discrete_certificate(&stable).expect("a certificate for a stable A_d");
    assert_eq!(verify_discrete(&cert), Ok(()));
    let rho: f64 = num_traits::ToPrimitive::to_f64(&cert.rho).unwrap();
    assert!(rho >= r && rho < 1.0, "ρ = {rho}, max |z| = {r}");
    let back = DiscreteCertificate::from_json(&cert.to_json()).unwrap();
    assert_eq!(back, cert);

    // Unstable: simulation 5 sampled at 60 ms (beyond its 50 ms limit).
    let unstable = model(&implementation(6e-2, 0, None));
    assert!(spectral_radius(&unstable) > 1.0);
    assert!(discrete_certificate(&unstable).is_none());

    let mut t = cert.clone();
    t.p[0][1] += BigRational::new(1.into(), 1_000_000.into());
    assert_eq!(verify_discrete(&t), Err(E::NotSymmetric));
    let mut t = cert.clone();
    t.p[0][0] = -t.p[0][0].clone();
    assert_eq!(verify_discrete(&t), Err(E::PNotPositive(0)));
    let mut t = cert.clone();
    t.rho = BigRational::from_integer(1.into());
    assert!(matches!(verify_discrete(&t), Err(E::NotContracting(_))));
    let mut t = cert.clone();
    t.rho = BigRational::new(1.into(), 2.into());
    assert!(
        matches!(verify_discrete(&t), Err(E::NotDecreasing(_))),
        "ρ below max |z|"
    );
    // The same P for another loop of the same size: the 60 ms one.
    let other = model(&implementation(6e-2, 1, second_order_200()));
    assert_eq!(other.nrows(), stable.nrows());
    let mut t = cert.clone();
    t.a = (0..other.nrows())
        .map(|i| {
            (0..other.ncols())
                .map(|j| BigRational::from_float(other[(i, j)]).unwrap())
                .collect()
        })
        .collect();
    assert!(matches!(verify_discrete(&t), Err(E::NotDecreasing(_))));
}

/// The discrete Lyapunov equation Σ = AΣAᵀ + Q: the scalar case Σ = q/(1 − a²), and the residual
/// of a 4 × 4 case against the series Σ_k A^k Q A^kᵀ summed to convergence.
#[test]
fn discrete_lyapunov_solves_its_equation() {
    let a = DMatrix::from_element(1, 1, 0.9);
    let q = DMatrix::from_element(1, 1, 2.0);
    let s = discrete_lyapunov(&a, &q).unwrap();
    assert!((s[(0, 0)] - 2.0 / (1.0 - 0.81)).abs() < 1e-12);
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.5, 0.2, 0.0, 0.1, -0.3, 0.6, 0.1, 0.0, 0.0, 0.2, 0.7, -0.2, 0.1, 0.0, 0.3, 0.4,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.5, 1.0, 0.0, -1.0, 0.2, 0.3]);
    let q = &b * b.transpose();
    let s = discrete_lyapunov(&a, &q).unwrap();
    let mut series = DMatrix::zeros(4, 4);
    let mut ak = DMatrix::identity(4, 4);
    for _ in 0..400 {
        series += &ak * &q * ak.transpose();
        ak = &a * ak;
    }
    assert!(max_abs(&(&s - &series)) < 1e-12 * max_abs(&series));
}

/// The growth and decay rates of a sampled simulation near its stability boundary match |z| of
/// A_d. Simulation 5 with a 200 Hz sensor and a one-sample delay has its boundary at T_max ≈ 2.76
/// ms, where a real pole crosses z = −1 (the torque alternates from sample to sample). Sampled at
/// 0.98, 1.02 and 1.05 T_max (the force law held on the plunging branch, as the linearisation,
/// so that the simulated loop is smooth: `sim::simulate_held`), the alternating part of τ₁, |τ_k − 2τ_(k−1) + τ_(k−2)|/4,
/// is that mode alone; its envelope over blocks of 100 samples, from sample 100 to 300 (after
/// the start's transient, before the torque saturates and bounds the growth), gives the rate
/// per sample, ln|z| of the mode. The operating point is the state at 1 s, where the blocks
/// lie (linearised at 5 s instead, 30 mm further along the edge, the predicted rate is 13 %
/// off at 1.02 T_max: the boundary moves with the arm's configuration). Measured vs predicted
/// ln|z|: −0.00883 vs −0.00870 (0.98), 0.00694 vs 0.00715 (1.02), 0.01629 vs 0.01651 (1.05).
#[test]
fn growth_rate_matches_largest_z() {
    use deburr::analysis::sampled::radius;
    let sc = scenario::load("sim5").unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 1.0, (s0, s0 + 0.1)).unwrap();
    let (cl, at) = (flat.clone(), mode_at(Branch::PLUNGING));
    let base = implementation(1e-3, 1, second_order_200());
    let w0 = sampled_point(&cl, &base, &op, at).unwrap();
    let parts = sampled_parts(&cl, &base, &op, &w0, at).unwrap();
    let Limit::Found(t_max) = largest_period(&parts, 1) else {
        panic!("a boundary")
    };
    for f in [0.98, 1.02, 1.05] {
        let period = t_max * f;
        let (a_d, _) = discrete_model(&parts, period, 1);
        let poles = z_poles(&kept_matrix(&a_d).1, period).unwrap();
        // The alternating mode: the real pole on the negative axis of largest modulus.
        let alternating = poles
            .iter()
            .filter(|p| p.re < 0.0 && p.im == 0.0)
            .map(|p| p.modulus)
            .fold(0.0, f64::max);
        if f > 1.0 {
            assert_eq!(
                alternating,
                radius(&parts, period, 1),
                "the mode that destabilises"
            );
        }
        let predicted = alternating.ln();
        let mut c = cl.clone();
        c = c
            .with_implementation(Some(implementation(period, 1, second_order_200())))
            .unwrap();
        let mut opts = *sc.options();
        opts.output_interval = period;
        opts.t_end = period * 600.0;
        let (tr, _) =
            deburr::sim::simulate_held(&c, &opts, sc.x0(), at.branch, &mut |_| {}).unwrap();
        let alt: Vec<f64> = tr
            .samples
            .windows(3)
            .map(|w| ((w[2].tau1 - 2.0 * w[1].tau1 + w[0].tau1) / 4.0).abs())
            .collect();
        assert!(
            tr.samples[..300].iter().all(|s| !s.saturated),
            "T = {period}"
        );
        let env: Vec<f64> = alt
            .chunks(100)
            .map(|c| c.iter().cloned().fold(0.0, f64::max))
            .collect();
        let measured = (env[3] / env[1]).ln() / 200.0;
        assert!(
            (measured - predicted).abs() <= 0.05 * predicted.abs(),
            "T = {f} T_max: ln|z| measured {measured}, predicted {predicted}"
        );
    }
}

/// The predicted noise RMS (the discrete Lyapunov equation's stationary covariance) against the
/// RMS of (noisy − noise-free) sampled simulations of simulation 5 at 1 kHz, force noise 0.5 N,
/// angle noise 1e-5 rad, velocity noise 1e-4 rad/s, the force law held on the plunging branch
/// (the linearisation's), pooled over six seeds from 2 s to 10 s. The outputs are dominated by
/// the slow poles (time constants up to 1.3 s), so each seed's RMS scatters by ±25 %; pooled, the
/// expected scatter is about ±10 %, and the bound is 20 %. Measured: with a 200 Hz sensor and a
/// one-sample delay e_n 4.42 vs 4.91 µm, F_n 2.65 vs 2.62 N; ideal sensor without delay e_n
/// 5.78 vs 5.57 µm, F_n 5.30 vs 4.80 N.
#[test]
fn predicted_noise_rms_matches_simulation() {
    use deburr::analysis::sampled::{noise_gain, output_rows};
    let (sc, flat, op) = setup("sim5");
    let (cl, at) = (flat.clone(), mode_at(Branch::PLUNGING));
    let noise = Noise {
        force_std: 0.5,
        q_std: 1e-5,
        qd_std: 1e-4,
        seed: 1,
    };
    for (delay, sensor) in [(1, second_order_200()), (0, None)] {
        let imp = Implementation::new(1e-3, delay, sensor, noise, None, None).unwrap();
        let w0 = sampled_point(&cl, &imp, &op, at).unwrap();
        let parts = sampled_parts(&cl, &imp, &op, &w0, at).unwrap();
        let (a_d, b_d) = discrete_model(&parts, 1e-3, delay);
        let (kept, a) = kept_matrix(&a_d);
        let b = DMatrix::from_fn(kept.len(), b_d.ncols(), |i, j| b_d[(kept[i], j)]);
        let rows = output_rows(&cl, &imp, &op, &w0, at.branch).unwrap();
        let predicted = noise_gain(&a, &b, &kept, &rows, &noise).unwrap();

        let mut c = cl.clone();
        let mut quiet = imp.clone();
        quiet.noise = Noise::NONE;
        c = c.with_implementation(Some(quiet)).unwrap();
        let (clean, _) = deburr::sim::simulate(&c, sc.options(), sc.x0(), &mut |_| {}).unwrap();
        let (mut se, mut sf, mut n) = (0.0, 0.0, 0.0);
        for seed in 1..=6 {
            let mut noisy = imp.clone();
            noisy.noise.seed = seed;
            c = c.with_implementation(Some(noisy)).unwrap();
            let (tr, _) = deburr::sim::simulate(&c, sc.options(), sc.x0(), &mut |_| {}).unwrap();
            for (a, b) in tr
                .samples
                .iter()
                .zip(&clean.samples)
                .filter(|(s, _)| s.t >= 2.0)
            {
                se += (a.e_n - b.e_n).powi(2);
                sf += (a.f_n - b.f_n).powi(2);
                n += 1.0;
            }
        }
        let (e_n, f_n) = ((se / n).sqrt(), (sf / n).sqrt());
        let what = format!(
            "delay {delay}: e_n {e_n:e} vs {:e} m, F_n {f_n} vs {} N",
            predicted.e_n_rms_m, predicted.f_n_rms_n
        );
        assert!((e_n / predicted.e_n_rms_m - 1.0).abs() <= 0.2, "{what}");
        assert!((f_n / predicted.f_n_rms_n - 1.0).abs() <= 0.2, "{what}");
    }
}

/// The discrete common-Lyapunov SDP: two diagonal contractions share P = I (found), with
/// P ⪰ I although that cone is left out where a mode is Schur-stable (implied:
/// P = Σ (Aᵏ)ᵀ Q Aᵏ ⪰ Q ⪰ I); two nilpotent matrices (each with max |z| = 0) whose product has
/// |z| = 3.24 can share no quadratic Lyapunov function (it would make every product of them a
/// contraction): infeasible. An unstable mode alone keeps the cone: without it P = −3 I would
/// satisfy 1.2² P − P ⪯ −I, and the SDP must say infeasible instead.
#[test]
fn common_discrete_lyapunov_feasible_and_infeasible() {
    use deburr::analysis::stability::{common_discrete_lyapunov, Common};
    let a1 = DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.0, 0.5]);
    let a2 = DMatrix::from_row_slice(2, 2, &[0.3, 0.0, 0.0, 0.8]);
    match common_discrete_lyapunov(&[a1.clone(), a2.clone()]) {
        Common::Found(p) => {
            for a in [&a1, &a2] {
                let q = &p - a.transpose() * &p * a;
                assert!(q.symmetric_eigenvalues().min() > 0.99, "{q}");
            }
            assert!(p.symmetric_eigenvalues().min() > 0.99, "{p}");
        }
        other => panic!("{other:?}"),
    }
    let unstable = DMatrix::from_row_slice(2, 2, &[1.2, 0.0, 0.0, 1.2]);
    assert_eq!(common_discrete_lyapunov(&[unstable]), Common::Infeasible);
    let n1 = DMatrix::from_row_slice(2, 2, &[0.0, 1.8, 0.0, 0.0]);
    let n2 = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.8, 0.0]);
    assert!(spectral_radius(&(&n1 * &n2)) > 3.2);
    assert_eq!(common_discrete_lyapunov(&[n1, n2]), Common::Infeasible);
}

/// The robust box of simulation 1 at 1 kHz behind a 5 Hz first-order sensor (stable there) while
/// plunging: a common P over the vertices of p̂ ± 10 % × Λm ×/÷ 2, verified exactly at every
/// vertex and grid point; with an ideal sensor the vertices are unstable and none is claimed.
#[test]
fn robust_box_verifies_or_names_the_unstable_vertex() {
    use deburr::analysis::sampled::robust_box;
    let sc = scenario::load("sim1").unwrap();
    let spec = common::flat_edge_spec(&sc);
    let filtered = implementation(1e-3, 0, Some(SensorFilter::first_order(5.0).unwrap()));
    let b = robust_box(
        sc.closed_loop(),
        &filtered,
        &spec,
        ("plunging", Branch::PLUNGING),
        0.1,
        2.0,
    );
    assert!(b.common_verified, "{b:?}");
    assert_eq!((b.grid_verified, b.grid_points), (9, 9), "{b:?}");
    assert!(b.vertex_radii.iter().all(|r| *r < 1.0));
    let ideal = implementation(1e-3, 0, None);
    let b = robust_box(
        sc.closed_loop(),
        &ideal,
        &spec,
        ("plunging", Branch::PLUNGING),
        0.1,
        2.0,
    );
    assert!(!b.common_verified);
    assert!(b.note.contains("is unstable"), "{}", b.note);
}

/// Determinism: the assessment runs its modes and robust boxes on all cores; on one thread it
/// gives the same report, to the bit (its JSON), and the same certificates.
#[test]
fn sampled_assessment_is_the_same_on_one_thread() {
    let sc = scenario::load("sim8").unwrap();
    let imp = implementation(1e-3, 1, second_order_200());
    let run = || {
        let (a, certs) =
            assess_sampled("sim8", sc.closed_loop(), &imp, sc.options(), sc.x0(), 5.0).unwrap();
        let certs: Vec<String> = certs
            .iter()
            .map(|(name, c)| format!("{name}: {:?} {:?}", c.rho, c.p))
            .collect();
        (serde_json::to_string(&a).unwrap(), certs)
    };
    let parallel = run();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    assert_eq!(parallel.0, one.0);
    assert_eq!(parallel.1, one.1);
    assert!(parallel.0.contains("\"robust\""));
}

/// The modes alone (`assess_sampled_modes`, what the claims' facts and the sampling margin read)
/// are the full assessment's modes, to the bit (their JSON), with the same certificates and no
/// robust boxes, on a loop with two gain modes and a sensor.
#[test]
fn sampled_modes_alone_are_the_full_assessment_s_modes() {
    let sc = scenario::load("sim8").unwrap();
    let imp = implementation(1e-3, 1, second_order_200());
    let args = (sc.closed_loop(), &imp, sc.options(), sc.x0());
    let (full, full_certs) = assess_sampled("sim8", args.0, args.1, args.2, args.3, 5.0).unwrap();
    let (modes, certs) = assess_sampled_modes("sim8", args.0, args.1, args.2, args.3, 5.0).unwrap();
    let json = |v: &serde_json::Value| v.to_string();
    let of = |a: &deburr::analysis::sampled::SampledAnalysis| {
        let mut v = serde_json::to_value(a).unwrap();
        v.as_object_mut().unwrap().remove("robust");
        v
    };
    assert_eq!(json(&of(&full)), json(&of(&modes)));
    let text = |c: &[(String, deburr::analysis::sampled::DiscreteCertificate)]| -> Vec<String> {
        c.iter()
            .map(|(name, c)| format!("{name}: {:?} {:?}", c.rho, c.p))
            .collect()
    };
    assert_eq!(text(&full_certs), text(&certs));
    assert!(
        full.modes.len() >= 6,
        "two gain modes, three contact modes each"
    );
    assert!(!full.robust.is_empty());
    assert!(modes.robust.is_empty());
}

/// The period scans' memo (`Radii`) returns `radius`'s own values, bit for bit, whichever
/// delay or period comes first, and the scans on it are the scans without it: simulation 5
/// plunging behind a 200 Hz sensor.
#[test]
fn remembered_radii_are_the_radii() {
    let (_, flat, op) = setup("sim5");
    let imp = implementation(1e-3, 1, second_order_200());
    let at = mode_at(Branch::PLUNGING);
    let w0 = sampled_point(&flat, &imp, &op, at).unwrap();
    let parts = sampled_parts(&flat, &imp, &op, &w0, at).unwrap();
    let mut radii = Radii::new(&parts);
    for (t, d) in [
        (1e-3, 1),
        (1e-3, 0),
        (2.5e-4, 0),
        (2.5e-4, 1),
        (1e-3, 1),
        (0.2, 0),
    ] {
        assert_eq!(
            radii.at(t, d).to_bits(),
            radius(&parts, t, d).to_bits(),
            "T = {t}, delay {d}"
        );
    }
    for d in [0, 1] {
        assert_eq!(largest_period_of(&mut radii, d), largest_period(&parts, d));
        assert_eq!(period_bands_of(&mut radii, d), period_bands(&parts, d));
    }
}
