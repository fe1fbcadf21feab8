//! Stability analysis: the exact linearisation against closed forms and finite differences,
//! eigenvalues, Lyapunov certificates verified in exact arithmetic, critical gains.

use crate::common;

use deburr::analysis::stability::{
    critical_scale, eigen_analysis, linearise, lyapunov_certificate, operating_point, task_point,
    task_rhs, verify_certificate, Certificate,
};
use deburr::control::Controller;
use deburr::model::grinding::GrindingParams;
use deburr::model::grinding::{Branch, LinearForce, Nominal};
use deburr::scenario;
use deburr::sim::{ClosedLoop, IMPULSE};
use nalgebra::{DMatrix, Matrix2};

fn setup(
    name: &str,
) -> (
    scenario::Scenario,
    ClosedLoop,
    deburr::analysis::stability::OperatingPoint,
) {
    let sc = scenario::load(name).unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    (sc, flat, op)
}

/// Roots of a real polynomial (coefficients highest degree first) from its companion matrix,
/// with nalgebra (independent of faer), sorted like `eigen_analysis`.
fn roots(c: &[f64]) -> Vec<(f64, f64)> {
    let n = c.len() - 1;
    let comp = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -c[j + 1] / c[0]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let ev = comp.complex_eigenvalues();
    let mut r: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
    r.sort_by(|a, b| {
        a.0.partial_cmp(&b.0)
            .unwrap()
            .then(a.1.partial_cmp(&b.1).unwrap())
    });
    r
}

fn assert_same_spectrum(a: &DMatrix<f64>, expected: &[(f64, f64)], rel: f64, what: &str) {
    let got = eigen_analysis(a).unwrap();
    assert_eq!(got.len(), expected.len(), "{what}: {got:?} vs {expected:?}");
    let mut used = vec![false; expected.len()];
    for p in &got {
        let (k, d) = expected
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, e)| (k, ((p.re - e.0).powi(2) + (p.im - e.1).powi(2)).sqrt()))
            .min_by(|x, y| x.1.partial_cmp(&y.1).unwrap())
            .unwrap();
        let scale = (expected[k].0.powi(2) + expected[k].1.powi(2))
            .sqrt()
            .max(1e-9);
        assert!(
            d <= rel * scale,
            "{what}: λ = {} {:+}i, nearest expected {:?}, |diff| {d:e}",
            p.re,
            p.im,
            expected[k]
        );
        used[k] = true;
    }
}

/// K_e = [[∂F_n/∂d, 0], [∂F_t/∂d, 0]] and B_e = ∂F/∂(v_n, v_t) at the operating point, by dual
/// numbers through the plunging branch of (2.17).
fn env_at(cl: &ClosedLoop, op: &deburr::analysis::stability::OperatingPoint) -> LinearForce {
    env_on(cl, op, Branch::PLUNGING)
}

/// As [`env_at`], on any branch of (2.17).
fn env_on(
    cl: &ClosedLoop,
    op: &deburr::analysis::stability::OperatingPoint,
    branch: Branch,
) -> LinearForce {
    use nalgebra::Vector3;
    use num_dual::DualSVec64;
    let (f, j) = num_dual::jacobian(
        |v: Vector3<DualSVec64<3>>| {
            deburr::model::grinding::force_on_branch(&cl.grinding(), branch, v[0], v[1], v[2])
        },
        &Vector3::new(op.depth, op.v_n, op.v_t),
    );
    let _ = Nominal::new(op.v_t, 0.0, op.depth).unwrap();
    LinearForce {
        f0: f,
        k_e: Matrix2::new(j[(0, 0)], 0.0, j[(1, 0)], 0.0),
        b_e: Matrix2::new(j[(0, 1)], j[(0, 2)], j[(1, 1)], j[(1, 2)]),
    }
}

/// Simulation 5: the PD loops put double poles at −20 in both directions, in every contact mode,
/// and the Lyapunov certificate proves a decay rate of at least 0.99 × 20 1/s.
#[test]
fn simulation5_double_poles_at_minus_20() {
    let (_, flat, op) = setup("sim5");
    for (_, branch) in [
        ("p", Branch::PLUNGING),
        ("r", Branch::RETRACTING),
        ("o", Branch::OUT_OF_CONTACT),
    ] {
        let lin = linearise(&flat, &op, branch, 0).unwrap();
        assert_eq!(lin.kept, vec![0, 1, 2, 3]);
        // double roots split by √ε: tolerance 1e-6 relative
        assert_same_spectrum(&lin.a, &[(-20.0, 0.0); 4], 1e-6, "sim5");
        // the certified decay rate is maximised: 0.99 of the supremum 20 1/s
        let c = lyapunov_certificate(&lin.a).expect("a certificate");
        let alpha = num_traits::ToPrimitive::to_f64(&c.alpha).unwrap();
        assert!(alpha >= 0.99 * 20.0 * (1.0 - 1e-6), "α = {alpha}");
    }
}

/// Impedance control (simulation 1, plunging): the eigenvalues are the roots of
/// det(M_d s² + (B + B_e) s + (K + K_e)) with the exact linearisation of (2.17) at the operating
/// point — (3.13) with the environment's damping as well as its stiffness.
#[test]
fn impedance_poles_match_closed_form() {
    let (_, flat, op) = setup("sim1");
    let Controller::Impedance(imp) = flat.controller() else {
        panic!()
    };
    let lin = linearise(&flat, &op, Branch::PLUNGING, 0).unwrap();
    // the environment's K_e, B_e at the operating point itself (v_n = −3.7e-8 m/s there), by
    // dual numbers through the plunging branch of (2.17)
    let env = env_at(&flat, &op);
    // det of [[m s² + (b_n + B11) s + (k_n + K11), B12 s + K12], [B21 s + K21, m s² + (b_t + B22) s + (k_t + K22)]]
    let (b, k) = (env.b_e, env.k_e);
    let m = imp.mass;
    let p11 = [
        m[0],
        imp.damping[0] + b[(0, 0)],
        imp.stiffness[0] + k[(0, 0)],
    ];
    let p22 = [
        m[1],
        imp.damping[1] + b[(1, 1)],
        imp.stiffness[1] + k[(1, 1)],
    ];
    let p12 = [0.0, b[(0, 1)], k[(0, 1)]];
    let p21 = [0.0, b[(1, 0)], k[(1, 0)]];
    let mul = |a: [f64; 3], c: [f64; 3]| {
        let mut r = [0.0; 5];
        for i in 0..3 {
            for j in 0..3 {
                r[i + j] += a[i] * c[j];
            }
        }
        r
    };
    let (d1, d2) = (mul(p11, p22), mul(p12, p21));
    let poly: Vec<f64> = (0..5).map(|i| d1[i] - d2[i]).collect();
    assert_same_spectrum(&lin.a, &roots(&poly), 1e-6, "impedance");
    let _ = Matrix2::<f64>::zeros();
}

/// The roots of det(M s² + B s + K) for 2 × 2 coefficient matrices (highest degree first).
fn quadratic_matrix_poly_roots(
    m: Matrix2<f64>,
    b: Matrix2<f64>,
    k: Matrix2<f64>,
) -> Vec<(f64, f64)> {
    let entry = |i: usize, j: usize| [m[(i, j)], b[(i, j)], k[(i, j)]];
    let mul = |a: [f64; 3], c: [f64; 3]| {
        let mut r = [0.0; 5];
        for i in 0..3 {
            for j in 0..3 {
                r[i + j] += a[i] * c[j];
            }
        }
        r
    };
    let (d1, d2) = (mul(entry(0, 0), entry(1, 1)), mul(entry(0, 1), entry(1, 0)));
    let poly: Vec<f64> = (0..5).map(|i| d1[i] - d2[i]).collect();
    roots(&poly)
}

/// Hybrid impedance control (simulation 4, S = diag(0, 1)): from (3.17) with the linearised
/// process, M_d ΔẌ + (B_d + B_e) ΔẊ + (K_d S + K_e) ΔX = 0, so the eigenvalues are the roots of
/// det(M_d s² + (B_d + B_e) s + (K_d S + K_e)), on the plunging and on the retracting branch
/// (where one pair crosses into the right half-plane).
#[test]
fn hybrid_impedance_poles_match_closed_form() {
    let (_, flat, op) = setup("sim4");
    let Controller::HybridImpedance(h) = flat.controller() else {
        panic!()
    };
    let s = Matrix2::new(
        if h.position_controlled[0] { 1.0 } else { 0.0 },
        0.0,
        0.0,
        if h.position_controlled[1] { 1.0 } else { 0.0 },
    );
    let md = Matrix2::from_diagonal(&h.mass);
    let bd = Matrix2::from_diagonal(&h.damping);
    let kd = Matrix2::from_diagonal(&h.stiffness);
    for branch in [Branch::PLUNGING, Branch::RETRACTING] {
        let lin = linearise(&flat, &op, branch, 0).unwrap();
        assert_eq!(lin.kept, vec![0, 1, 2, 3]);
        let env = env_on(&flat, &op, branch);
        let expected = quadratic_matrix_poly_roots(md, bd + env.b_e, kd * s + env.k_e);
        assert_same_spectrum(&lin.a, &expected, 1e-6, "hybrid impedance");
    }
}

/// Simultaneous P/F (simulation 6, plunging): per direction, normal
/// s³ + (k_d + k_f k_vn) s² + (k_p + k_f k_d^e + k_fi k_vn) s + (k_i + k_fi k_d^e) and tangential
/// s³ + k_d s² + k_p s + k_i (the normal force feeds back only along n).
#[test]
fn simultaneous_pf_characteristic_polynomials() {
    let (_, flat, op) = setup("sim6");
    let Controller::Simultaneous(g) = flat.controller() else {
        panic!()
    };
    let lin = linearise(&flat, &op, Branch::PLUNGING, 0).unwrap();
    let env = env_at(&flat, &op);
    let (kde, kvn) = (env.k_e[(0, 0)], env.b_e[(0, 0)]);
    let normal = [
        1.0,
        g.kd[0] + g.kf[0] * kvn,
        g.kp[0] + g.kf[0] * kde + g.kfi[0] * kvn,
        g.ki[0] + g.kfi[0] * kde,
    ];
    let tangential = [1.0, g.kd[1], g.kp[1], g.ki[1]];
    let mut expected = roots(&normal);
    expected.extend(roots(&tangential));
    // the normal polynomial's roots span 6 decades (stiff): 1e-5 relative
    assert_same_spectrum(&lin.a, &expected, 1e-5, "sim6");
}

/// The dual-number A equals central finite differences of the nonlinear closed loop in task
/// coordinates: step h = 1e-7 × max(|ξ_j|, scale_j); tolerance 1e-4 of the column's largest
/// entry (truncation) plus the rounding floor 1e-14 × max|f| / h.
#[test]
fn dual_jacobian_matches_finite_differences() {
    for name in ["sim1", "sim4", "sim6", "sim10"] {
        let (_, flat, op) = setup(name);
        for branch in [Branch::PLUNGING, Branch::RETRACTING] {
            let lin = linearise(&flat, &op, branch, 0).unwrap();
            let cl = flat.clone();
            let at = deburr::sim::Eval::on_branch(0, branch);
            let xi0 = task_point(&cl, &op);
            let scales = [1e-3, 1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-1, 1e-1];
            for j in 0..IMPULSE {
                let h = 1e-7 * xi0[j].abs().max(scales[j]);
                let mut p = xi0;
                let mut m = xi0;
                p[j] += h;
                m[j] -= h;
                let fp = task_rhs(&cl, &op, &p, &at).unwrap();
                let fm = task_rhs(&cl, &op, &m, &at).unwrap();
                let col: Vec<f64> = (0..IMPULSE).map(|i| (fp[i] - fm[i]) / (2.0 * h)).collect();
                let big = (0..IMPULSE)
                    .map(|i| lin.full[(i, j)].abs())
                    .fold(1e-9, f64::max);
                let fmax = fp
                    .iter()
                    .chain(fm.iter())
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
                let floor = 1e-14 * fmax / h;
                for i in 0..IMPULSE {
                    assert!(
                        (col[i] - lin.full[(i, j)]).abs() <= 1e-4 * big + floor,
                        "{name} ∂f{i}/∂ξ{j}: FD {} vs dual {}",
                        col[i],
                        lin.full[(i, j)]
                    );
                }
            }
        }
    }
}

/// Every certificate in proofs/certificates/ verifies in exact rational arithmetic, and a
/// perturbed copy of each (P's first entry negated; α made 10⁶ times larger) is rejected.
#[test]
fn certificates_verify_exactly() {
    let mut n = 0;
    for (path, v) in common::committed_certificates() {
        if v.get("kind").is_some() {
            continue; // a passivity certificate: tests/passivity.rs
        }
        let c = Certificate::from_json(&v).unwrap();
        verify_certificate(&c).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut bad = c.clone();
        bad.p[0][0] = -bad.p[0][0].clone();
        assert!(
            verify_certificate(&bad).is_err(),
            "{}: negated P₀₀ accepted",
            path.display()
        );
        let mut fast = c.clone();
        fast.alpha = &fast.alpha * num_rational::BigRational::from_integer(1_000_000.into());
        assert!(
            verify_certificate(&fast).is_err(),
            "{}: α × 10⁶ accepted",
            path.display()
        );
        n += 1;
    }
    assert!(n >= 25, "{n} certificates");
}

/// A known-unstable system gets no certificate; a stable one does, and it verifies.
#[test]
fn unstable_system_gets_no_certificate() {
    let unstable = DMatrix::from_row_slice(2, 2, &[0.1, 1.0, 0.0, -1.0]);
    assert!(lyapunov_certificate(&unstable).is_none());
    let stable = DMatrix::from_row_slice(2, 2, &[-0.1, 10.0, 0.0, -1.0]);
    let c = lyapunov_certificate(&stable).unwrap();
    assert!(verify_certificate(&c).is_ok());
}

/// The thesis: "large values of force integral gain led to instability" (simulation 6). With the
/// operating point rebalanced for each gain (the integrator ∫e_f holding the same command, as the
/// steady cut of the scaled loop would), the normal force integral gain k_fi is critical while
/// cutting and retracting at the Routh–Hurwitz bound of the normal cubic (proofs/
/// closed_loop_poles.md), k_fi* = k_d (k_p + k_f k_d^e)/k_d^e (k_vn = 0 on that branch), to
/// 1e-5; while plunging the plunge damping k_vn keeps a₂a₁ > a₀ for every k_fi and no critical
/// value exists (searched to 1e6 × the scenario's).
#[test]
fn simulation6_critical_force_integral_gain() {
    use deburr::analysis::stability::rebalanced;
    let (_, flat, op) = setup("sim6");
    let Controller::Simultaneous(g) = flat.controller() else {
        panic!()
    };
    for branch in [Branch::PLUNGING, Branch::RETRACTING] {
        let a_of = |f: f64| {
            let mut c = flat.clone();
            let mut ctl = c.controller().clone();
            if let Controller::Simultaneous(g) = &mut ctl {
                g.kfi[0] *= f;
            }
            c = c.with_controller(ctl);
            let o = rebalanced(&flat, &c, &op, branch, 0);
            linearise(&c, &o, branch, 0).unwrap().a
        };
        let s = critical_scale(a_of, 1e6);
        let env = env_on(&flat, &op, branch);
        let (kde, kvn) = (env.k_e[(0, 0)], env.b_e[(0, 0)]);
        let a2 = g.kd[0] + g.kf[0] * kvn;
        let slack = a2 * kvn - kde; // a₂a₁ − a₀ = a₂(k_p + k_f k_de) + k_fi (a₂ k_vn − k_de)
        if branch == Branch::PLUNGING {
            assert!(slack > 0.0, "{slack}");
            assert_eq!(s.upper, None, "{s:?}");
        } else {
            assert_eq!(kvn, 0.0);
            let routh = a2 * (g.kp[0] + g.kf[0] * kde) / -slack;
            let kfi = s.upper.expect("a finite critical gain") * g.kfi[0];
            assert!((kfi - routh).abs() <= 1e-5 * routh, "{kfi} vs {routh}");
            // just above it the loop is unstable and gets no certificate
            assert!(lyapunov_certificate(&a_of(s.upper.unwrap() * 1.01)).is_none());
        }
    }
}

/// The lower gain margin by the same Routh–Hurwitz condition (proofs/closed_loop_poles.md): while
/// retracting (k_vn = 0, a₂ = k_d) the normal cubic needs a₂a₁ > a₀, so k_d, scaled alone, is
/// critical from below at k_d* = k_fi k_d^e / (k_p + k_f k_d^e), to 1e-5; the search from above
/// meets no boundary (a₂ only grows). Scaled through [`Controller::with_gain_scaled`], the named
/// gain the analysis scales.
#[test]
fn simulation6_lower_critical_normal_damping_gain() {
    use deburr::analysis::stability::rebalanced;
    use deburr::control::{Gain, SimultaneousPF};
    let (_, flat, op) = setup("sim6");
    let Controller::Simultaneous(g) = flat.controller() else {
        panic!()
    };
    let branch = Branch::RETRACTING;
    let kd_n = Gain {
        kind: SimultaneousPF::KD,
        axis: 0,
    };
    let a_of = |f: f64| {
        let mut c = flat.clone();
        c = c.with_controller(flat.controller().with_gain_scaled(0, kd_n, f));
        let o = rebalanced(&flat, &c, &op, branch, 0);
        linearise(&c, &o, branch, 0).unwrap().a
    };
    let s = critical_scale(a_of, 1e6);
    let env = env_on(&flat, &op, branch);
    let kde = env.k_e[(0, 0)];
    assert_eq!(env.b_e[(0, 0)], 0.0);
    let routh = g.kfi[0] * kde / (g.kp[0] + g.kf[0] * kde);
    let kd = s.lower.expect("a lower boundary") * g.kd[0];
    assert!((kd - routh).abs() <= 1e-5 * routh, "{kd} vs {routh}");
    assert_eq!(s.upper, None, "{s:?}");
    assert!(s.margin_db().unwrap() > 0.0);
    assert!((s.margin_db().unwrap() + 20.0 * s.lower.unwrap().log10()).abs() < 1e-12);
}

/// The common-Lyapunov SDP (clarabel, PSD cone): two stable oscillators with orthogonal
/// elongations, A₁ = [[−0.1, 1], [−10, −0.1]] and A₂ = [[−0.1, 10], [−1, −0.1]], which switching
/// can destabilise, share no quadratic Lyapunov function; a mode with itself does, verified
/// exactly.
#[test]
fn common_lyapunov_sdp() {
    use deburr::analysis::stability::{common_lyapunov, verify_common, Common};
    let a1 = DMatrix::from_row_slice(2, 2, &[-0.1, 1.0, -10.0, -0.1]);
    let a2 = DMatrix::from_row_slice(2, 2, &[-0.1, 10.0, -1.0, -0.1]);
    assert_eq!(
        common_lyapunov(&[a1.clone(), a2.clone()]),
        Common::Infeasible
    );
    match common_lyapunov(&[a1.clone(), a1.clone()]) {
        Common::Found(p) => assert!(verify_common(&p, &[a1.clone()])),
        other => panic!("{other:?}"),
    }
    let a3 = DMatrix::from_row_slice(2, 2, &[-1.0, 0.5, 0.0, -2.0]);
    match common_lyapunov(&[a1.clone(), a3.clone()]) {
        Common::Found(p) => assert!(verify_common(&p, &[a1, a3])),
        other => panic!("{other:?}"),
    }
}

/// Per scenario: simulation 5's contact modes share a quadratic Lyapunov function (stable under
/// arbitrary switching between them); simulation 1's do not, and a dwell time is given instead.
#[test]
fn scenarios_common_lyapunov() {
    let sc5 = scenario::load("sim5").unwrap();
    let a5 = deburr::study::analyze_scenario(&sc5, "sim5", 5.0, 0, None, &|| {})
        .unwrap()
        .analysis;
    assert!(
        a5.common_lyapunov_p.is_some(),
        "{}",
        a5.common_lyapunov_note
    );
    let sc1 = scenario::load("sim1").unwrap();
    let a1 = deburr::study::analyze_scenario(&sc1, "sim1", 5.0, 0, None, &|| {})
        .unwrap()
        .analysis;
    assert!(a1.common_lyapunov_p.is_none());
    assert!(
        a1.common_lyapunov_note.contains("infeasible"),
        "{}",
        a1.common_lyapunov_note
    );
    let t = a1.dwell_time_s.expect("a dwell time");
    assert!(t > 0.0 && t.is_finite(), "{t}");
}

/// Robustness maps, which are sweeps: every grid point's operating point is re-solved. On a
/// 2 × 2 grid over Λm × μ of simulation 6, the corner (Λm = 2e-10, μ = 0.3) equals an
/// independent assessment: the scenario's closed loop with those parameters set directly (not
/// through a scenario file), its operating point solved by the first of the grid's solver
/// attempts that succeeds, linearised per cutting mode.
#[test]
fn robustness_maps_resolve_the_operating_point() {
    use deburr::analysis::stability::{grid_attempts, spectral_abscissa};
    use deburr::model::grinding::KGF;
    let sc = scenario::load("sim6").unwrap();
    let spec = common::flat_edge_spec(&sc);
    let (_, _, nominal) = setup("sim6");
    let maps =
        deburr::sweep::maps::robustness_maps(&sc, "sim6", nominal.edge_layer, 5.0, 2, &|| {})
            .unwrap();
    let m = &maps[0];
    assert_eq!((m.x.len(), m.y.len()), (2, 2));
    assert!((m.x[1] - 1e-8).abs() < 1e-20 && (m.x[0] - 2e-10).abs() < 1e-22);
    assert_eq!(m.y, vec![0.3, 1.0]);
    let c = sc.closed_loop().clone().with_grinding(GrindingParams {
        removal_parameter: 2e-10 / KGF,
        mu: 0.3,
        ..sc.closed_loop().grinding().clone()
    });
    let (flat, op) = grid_attempts(sc.options())
        .iter()
        .find_map(|o| operating_point(&c, o, sc.x0(), 5.0, spec.s_range).ok())
        .unwrap();
    assert!(op.depth > 0.0);
    assert!(m.in_contact[0][0]);
    for (k, branch) in [Branch::PLUNGING, Branch::RETRACTING]
        .into_iter()
        .enumerate()
    {
        let direct = spectral_abscissa(&linearise(&flat, &op, branch, 0).unwrap().a);
        assert_eq!(m.abscissa[k][0][0], direct, "mode {k}");
    }
    // the operating point moved with the parameters: at the nominal Λm = 1e-8 the cut is deeper
    assert!(
        (nominal.depth - op.depth).abs() > 1e-3 * nominal.depth,
        "{} vs {}",
        nominal.depth,
        op.depth
    );
}

/// A map's abscissa is exactly 0 (marginal) for an exact zero eigenvalue seen through rounding,
/// and the measured value otherwise: A = Q D Qᵀ with Q a rotation, so its eigenvalues are D's up
/// to rounding (about 1e-16 × 1e4 here). A slow pole at −1e-4, far above that, is kept.
#[test]
fn map_abscissa_marks_zero_eigenvalues_marginal() {
    use deburr::analysis::stability::{map_abscissa, spectral_abscissa};
    use nalgebra::{DMatrix, Rotation3, Vector3};
    let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0));
    let q = Rotation3::from_axis_angle(&axis, 0.7);
    let q = DMatrix::from_fn(3, 3, |i, j| q[(i, j)]);
    let a = |slow: f64| {
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![slow, -1.0, -1e4]));
        &q * d * q.transpose()
    };
    let zero = a(0.0);
    // the raw abscissa is rounding about 0, not 0's sign
    assert!(
        spectral_abscissa(&zero).abs() < 1e-9,
        "{}",
        spectral_abscissa(&zero)
    );
    assert_eq!(map_abscissa(&zero), 0.0);
    let slow = map_abscissa(&a(-1e-4));
    assert!((slow + 1e-4).abs() < 1e-9, "{slow}");
    let unstable = map_abscissa(&a(1e-4));
    assert!((unstable - 1e-4).abs() < 1e-9, "{unstable}");
}

/// A matrix with a non-finite entry has no eigenvalues: an error naming its size, not a panic;
/// the searches that scan eigenvalues count it as unstable (a critical gain is never claimed
/// beyond it), a map marks it as no answer, and no certificate is issued.
#[test]
fn eigen_analysis_of_a_non_finite_matrix_is_an_error() {
    use deburr::analysis::stability::{map_abscissa, spectral_abscissa};
    use deburr::analysis::AnalysisError;
    let bad = DMatrix::from_row_slice(2, 2, &[-1.0, f64::NAN, 0.0, -2.0]);
    assert_eq!(eigen_analysis(&bad), Err(AnalysisError::Eigen { n: 2 }));
    assert_eq!(spectral_abscissa(&bad), f64::INFINITY);
    assert!(map_abscissa(&bad).is_nan());
    assert!(lyapunov_certificate(&bad).is_none());
    let inf = DMatrix::from_row_slice(1, 1, &[f64::NEG_INFINITY]);
    assert!(eigen_analysis(&inf).is_err());
    // and a finite one still works
    let ok = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
    assert_eq!(spectral_abscissa(&ok), -1.0);
}

/// Simulation 8's schedule across its gain modes (proofs/switching_with_resets.md): per cutting
/// contact mode, multiple Lyapunov functions with the reset's jump conditions, verified exactly.
/// The force mode's slowest decay (5.0e-4 1/s, its tangential integral) makes the dwell they
/// need about ln(μ_pf μ_fp)/(2 α_force): tens of thousands of seconds against the rule's 0.1 s,
/// which the report says is not shown enough.
#[test]
fn schedule_switching_is_assessed_with_resets() {
    let sc = scenario::load("sim8").unwrap();
    let a = deburr::study::analyze_scenario(&sc, "sim8", 5.0, 0, None, &|| {})
        .unwrap()
        .analysis;
    let note = &a.common_lyapunov_note;
    for contact in ["plunging", "retracting"] {
        let part = note
            .split("; ")
            .find(|p| p.starts_with(&format!("across gain modes, {contact}: multiple Lyapunov")))
            .unwrap_or_else(|| panic!("no {contact} part in: {note}"));
        assert!(
            part.contains("verified exactly") && part.contains("not shown"),
            "{part}"
        );
        let needed: f64 = part
            .split("only with ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no dwell in: {part}"));
        assert!((1e3..1e6).contains(&needed), "{contact}: {needed} s");
    }
}
