//! The sampled-data analysis (proofs/sampled_data.md): the ZOH discretisation against an
//! independent formula, the simulator's route to A_d against the matrix-exponential route, the
//! discrete poles against exp(λT) as T → 0, discrete certificates verified exactly (and tampered
//! ones rejected), the growth rate of a sampled simulation against max |z|, the predicted noise
//! RMS against a noisy simulation.

use deburr::analysis::sampled::{
    discrete_certificate, discrete_lyapunov, discrete_model, kept_matrix, largest_period,
    linearise_period, sampled_parts, sampled_point, spectral_radius, van_loan, verify_discrete,
    z_poles, Limit,
};
use deburr::analysis::stability::{eigen_analysis, linearise, operating_point, OperatingPoint};
use deburr::model::grinding::Branch;
use deburr::model::sensor::SensorFilter;
use deburr::scenario::{self, Scenario};
use deburr::sim::{ClosedLoop, Implementation, Noise};
use nalgebra::DMatrix;

fn setup(name: &str) -> (Scenario, ClosedLoop, OperatingPoint) {
    let sc = scenario::load(name).unwrap();
    let s0 = sc.closed_loop.physics_map_start();
    let (flat, op) =
        operating_point(&sc.closed_loop, &sc.options, sc.x0, 5.0, (s0, s0 + 0.1)).unwrap();
    (sc, flat, op)
}

fn forced(cl: &ClosedLoop, branch: Branch) -> ClosedLoop {
    let mut c = cl.clone();
    c.forced_branch = Some(branch);
    c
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
fn route_difference(cl: &ClosedLoop, imp: &Implementation, op: &OperatingPoint) -> f64 {
    let w0 = sampled_point(cl, imp, op, 0).unwrap();
    let parts = sampled_parts(cl, imp, op, &w0, 0).unwrap();
    let (a_exp, b_exp) = discrete_model(&parts, imp.sample_period, imp.delay_samples);
    let (a_sim, b_sim) = linearise_period(cl, imp, op, &w0, 0).unwrap();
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
    let (kept, a) = kept_matrix(&a_exp);
    let a_s = DMatrix::from_fn(kept.len(), kept.len(), |i, j| a_sim[(kept[i], kept[j])]);
    let (pe, ps) = (
        z_poles(&a, imp.sample_period),
        z_poles(&a_s, imp.sample_period),
    );
    assert_eq!(pe.len(), ps.len());
    let (re, rs) = (pe[0].modulus, ps[0].modulus);
    assert!(
        (re - rs).abs() <= 1e-4 * re,
        "{imp:?}: spectral radius {re} vs {rs}"
    );
    for p in &pe {
        let nearest = ps
            .iter()
            .map(|q| (p.re - q.re).hypot(p.im - q.im))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 2e-3,
            "{imp:?}: pole {p:?} is {nearest:e} from the nearest"
        );
    }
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
/// spectral radii within 2e-5 (relative).
#[test]
fn simulator_route_matches_exponential_route() {
    for name in ["sim1", "sim5", "sim6"] {
        let (_, flat, op) = setup(name);
        for branch in [Branch::PLUNGING, Branch::RETRACTING] {
            let cl = forced(&flat, branch);
            let (mut at_t, mut at_half) = (0.0f64, 0.0f64);
            for imp in implementations() {
                let d = route_difference(&cl, &imp, &op);
                assert!(d <= 2e-3, "{name} {branch:?} {imp:?}: {d:e}");
                let mut half = imp.clone();
                half.sample_period /= 2.0;
                at_t = at_t.max(d);
                at_half = at_half.max(route_difference(&cl, &half, &op));
            }
            assert!(
                at_half < at_t / 1.5,
                "{name} {branch:?}: {at_t:e} at T, {at_half:e} at T/2"
            );
        }
    }
}
