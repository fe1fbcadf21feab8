//! The tuner's known answer (proofs/sampled_force_feedback.md): one axis of impedance control on
//! a computed-torque inner loop against a damping contact, sampled with a zero-order hold, with
//! and without one sample of delay. Its lower bound on the target mass is in closed form, (2)
//! and (3) of the note; the loop is built from the library's own zero-order hold
//! (`analysis::sampled::van_loan`) and spectral radius, the boundary found by the tuner's
//! bisection, and the tuner's optimiser asked for the smallest mass with max |z| ≤ 1 − ε.

use deburr::analysis::sampled::{spectral_radius, van_loan};
use deburr::tune::{boundary, minimise, SearchSettings};
use nalgebra::DMatrix;

/// One axis: the arm's inertia m (kg), the contact's damping c (N·s/m), the target damping B
/// (N·s/m), the period T (s) and the delay (0 or 1 samples).
#[derive(Debug, Clone, Copy)]
struct Axis {
    m: f64,
    c: f64,
    b: f64,
    t: f64,
    delay: usize,
}

impl Axis {
    /// Φ and Γ of m v̇ = u − c v under the zero-order hold, by the library's Van Loan.
    fn hold(&self) -> (f64, f64) {
        let a = DMatrix::from_element(1, 1, -self.c / self.m);
        let b = DMatrix::from_element(1, 1, 1.0 / self.m);
        let (phi, gamma) = van_loan(&a, &b, self.t);
        (phi[(0, 0)], gamma[(0, 0)])
    }

    /// A_d with target mass M: u_k = c v_k − g v_k, g = m (c + B)/M (the note's "The loop").
    fn a_d(&self, mass: f64) -> DMatrix<f64> {
        let (phi, gamma) = self.hold();
        let k = self.c - self.m * (self.c + self.b) / mass;
        if self.delay == 0 {
            DMatrix::from_element(1, 1, phi + gamma * k)
        } else {
            DMatrix::from_row_slice(2, 2, &[phi, gamma, k, 0.0])
        }
    }

    /// The closed-form smallest mass with max |z| ≤ 1 − ε: (2) and (3) of the note at ε = 0;
    /// with a margin, Γg = 2 − ε (no delay: the real pole at −(1 − ε)) and
    /// Γg = (1 − ε)² + 1 − Φ (delay: the complex pair of modulus √a₀ = 1 − ε).
    fn closed_form(&self, eps: f64) -> f64 {
        let phi = (-self.c * self.t / self.m).exp();
        let gamma = (1.0 - phi) / self.c;
        let gm = gamma * self.m * (self.c + self.b);
        if self.delay == 0 {
            gm / (2.0 - eps)
        } else {
            gm / ((1.0 - eps).powi(2) + 1.0 - phi)
        }
    }
}

fn cases() -> Vec<Axis> {
    let mut v = Vec::new();
    for &t in &[1e-4, 1e-3, 4e-3] {
        for &c in &[100.0, 2000.0, 3e4] {
            for &b in &[0.0, 200.0] {
                for &m in &[0.5, 5.0] {
                    for delay in [0, 1] {
                        v.push(Axis { m, c, b, t, delay });
                    }
                }
            }
        }
    }
    v
}

/// Tolerance 1e-6 relative (the issue's): the bisection runs to 1e-10, Van Loan's Φ and Γ are
/// accurate to rounding (a 2 × 2 exponential, |cT/m| ≤ 240), and the radius near the boundary
/// moves by O(1) per unit relative change of M, so the boundary is found to ~1e-10.
#[test]
fn sampled_force_feedback_mass_boundary_matches_the_closed_form() {
    for ax in cases() {
        let exact = ax.closed_form(0.0);
        let stable = |mass: f64| spectral_radius(&ax.a_d(mass)) < 1.0;
        assert!(
            stable(exact * 1.01) && !stable(exact * 0.99),
            "{ax:?}: the sides"
        );
        let found = boundary(&stable, exact * 10.0, exact / 10.0, 1e-10);
        assert!(
            (found / exact - 1.0).abs() < 1e-6,
            "{ax:?}: boundary {found} vs closed form {exact}"
        );
        // With a margin ε = 0.05: the same to 1e-6.
        let eps = 0.05;
        let exact_eps = ax.closed_form(eps);
        let found_eps = boundary(
            &|mass| spectral_radius(&ax.a_d(mass)) <= 1.0 - eps,
            exact_eps * 10.0,
            exact_eps / 10.0,
            1e-10,
        );
        assert!(
            (found_eps / exact_eps - 1.0).abs() < 1e-6,
            "{ax:?}: margin boundary {found_eps} vs {exact_eps}"
        );
    }
}

/// The delay doubles the bound to first order in cT/m (the note's limits (c + B)T/2, (c + B)T).
#[test]
fn one_sample_of_delay_doubles_the_smallest_target_mass() {
    let ax = Axis {
        m: 5.0,
        c: 100.0,
        b: 200.0,
        t: 1e-4,
        delay: 0,
    };
    let none = ax.closed_form(0.0);
    let one = Axis { delay: 1, ..ax }.closed_form(0.0);
    assert!(
        (none / ((ax.c + ax.b) * ax.t / 2.0) - 1.0).abs() < 1e-2,
        "{none}"
    );
    assert!((one / none - 2.0).abs() < 1e-2, "{one} / {none}");
}

/// The tuner's optimiser, asked for the smallest target mass with max |z| ≤ 1 − ε, answers on
/// the stable side of the closed-form boundary and within 1 % of it (the swarm and Nelder–Mead
/// stop at a cost tolerance, not on the boundary itself), from a start 50× above it and bounds
/// ×/÷ 100.
#[test]
fn tuner_finds_the_smallest_target_mass_on_the_stable_side() {
    let eps = 0.02;
    for ax in cases().into_iter().step_by(5) {
        let exact = ax.closed_form(eps);
        let cost = |x: &[f64]| {
            let mass = 10f64.powf(x[0]);
            let r = spectral_radius(&ax.a_d(mass));
            if r <= 1.0 - eps {
                mass / exact
            } else {
                1e3 * (1.0 + r - (1.0 - eps))
            }
        };
        let start = (50.0 * exact).log10();
        let bounds = (vec![(exact / 100.0).log10()], vec![(exact * 100.0).log10()]);
        let s = SearchSettings {
            particles: 8,
            iterations: 20,
            seed: 7,
            time_budget_s: None,
        };
        let found = minimise(&cost, bounds, &[start], &s, &|_| {}).expect("the search runs");
        let mass = 10f64.powf(found.best[0]);
        assert!(
            spectral_radius(&ax.a_d(mass)) <= 1.0 - eps,
            "{ax:?}: the answer {mass} is unstable (boundary {exact})"
        );
        assert!(mass >= exact * (1.0 - 1e-9), "{ax:?}: {mass} below {exact}");
        assert!(
            mass <= exact * 1.01,
            "{ax:?}: {mass} not within 1 % of {exact}"
        );
    }
}

/// The same seed gives the same answer to the bit on one thread and on two.
#[test]
fn tuner_search_is_deterministic_across_thread_counts() {
    let ax = Axis {
        m: 2.0,
        c: 2000.0,
        b: 200.0,
        t: 1e-3,
        delay: 1,
    };
    let exact = ax.closed_form(0.02);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        pool.install(|| {
            let cost = |x: &[f64]| {
                let mass = 10f64.powf(x[0]);
                let r = spectral_radius(&ax.a_d(mass));
                if r <= 0.98 {
                    mass / exact
                } else {
                    1e3 * (1.0 + r)
                }
            };
            let s = SearchSettings {
                particles: 6,
                iterations: 5,
                seed: 3,
                time_budget_s: None,
            };
            minimise(
                &cost,
                (vec![(exact / 100.0).log10()], vec![(exact * 100.0).log10()]),
                &[(10.0 * exact).log10()],
                &s,
                &|_| {},
            )
            .expect("runs")
        })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.best[0].to_bits(), two.best[0].to_bits());
    assert_eq!(one.evaluations, two.evaluations);
}
