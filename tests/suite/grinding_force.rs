//! The grinding-force law (2.17), its linearisation (2.18)–(2.21) and impedance (2.22).

use crate::common;

use common::reference::{flat, load};
use common::strategies::{nominal, ten_percent};
use common::{assert_rel, m2, v2};
use deburr::model::grinding::{
    contact_angle_exact, contact_angle_thesis, force, force_on_branch, impedance,
    plunge_coefficient_exact, Branch, GrindingParams, LinearForce, Nominal, KGF,
    PLUNGE_COEFFICIENT,
};
use nalgebra::{Complex, Vector2};
use proptest::prelude::*;

fn params() -> GrindingParams {
    GrindingParams::thesis()
}

proptest! {
    /// For perturbations within 10 % of a nominal, F(2.17) − F_linear equals the exact
    /// second-order remainder (b/Λm)(Δv_t + Δv_n)Δd (and μ times it), to rounding
    /// (1e-9 of F), and |remainder|/|F| ≤ ε²/(1 − ε)² = 1/81 at ε = 10 %.
    #[test]
    fn linearisation_remainder_is_exact_and_bounded(nom in nominal(), pert in ten_percent()) {
        let p = params();
        let (v_t0, v_n0, d0) = nom;
        let n = Nominal::new(v_t0, v_n0, d0).unwrap();
        let lin = LinearForce::exact(&p, &n);
        let (dd, dvn, dvt) = (pert.0 * d0, pert.1 * v_n0, pert.2 * v_t0);
        let f = force_on_branch(&p, Branch::PLUNGING, d0 + dd, v_n0 + dvn, v_t0 + dvt);
        let fl = lin.evaluate(&Vector2::new(dd, 0.0), &Vector2::new(dvn, dvt));
        let r = LinearForce::remainder(&p, dd, dvn, dvt);
        let err = f - fl - r;
        prop_assert!(err.norm() <= 1e-9 * f.norm(), "F − F_lin − R = {err}, F = {f}");
        let bound = LinearForce::relative_remainder_bound(0.1);
        prop_assert!((f - fl).norm() <= bound * f.norm() * (1.0 + 1e-12), "|R|/|F| = {} > {bound}", (f - fl).norm() / f.norm());
    }

    /// The force is zero exactly where (2.17) says: d ≤ 0, or v_t ≤ 0 and v_n ≤ 0; positive
    /// otherwise; F_t = μ F_n always.
    #[test]
    fn force_zero_set(d in -1e-3..1e-3f64, v_n in -0.01..0.01f64, v_t in -0.02..0.02f64) {
        let p = params();
        let f = force(&p, d, v_n, v_t);
        let zero = d <= 0.0 || (v_t <= 0.0 && v_n <= 0.0);
        prop_assert_eq!(f[0] == 0.0, zero, "F = {} at d = {}, v_n = {}, v_t = {}", f, d, v_n, v_t);
        if !zero { prop_assert!(f[0] > 0.0); }
        prop_assert!((f[1] - p.mu * f[0]).abs() <= 1e-15 * f[0].abs());
    }

    /// (2.17) with σ_n = (0.285 D/d + 1) b/Λm written out, against the implementation that
    /// avoids dividing by d.
    #[test]
    fn force_matches_printed_form(d in 1e-6..2e-3f64, v_n in 0.0..0.01f64, v_t in 0.0..0.02f64) {
        let p = params();
        let f = force(&p, d, v_n, v_t);
        let u = |a: f64| if a > 0.0 { 1.0 } else { 0.0 };
        let fn_printed = u(d) * (u(v_t) * p.sigma_t() * v_t + u(v_n) * p.sigma_n(d) * v_n) * d;
        prop_assert!((f[0] - fn_printed).abs() <= 1e-12 * fn_printed.abs().max(1e-12));
    }

    /// Z(iω) ΔX̂ is the complex amplitude of F_linear − F_0 for ΔX(t) = Re(ΔX̂ e^{iωt}),
    /// measured by projecting 64 samples of one period on e^{iωt} (an independent route).
    #[test]
    fn impedance_is_frequency_response(nom in nominal(), omega in 0.1..1000.0f64, a in -1e-4..1e-4f64, ph in 0.0..6.28f64) {
        let p = params();
        let lin = LinearForce::exact(&p, &Nominal::new(nom.0, nom.1, nom.2).unwrap());
        let amp = [Complex::new(a, 0.0), Complex::from_polar(2e-4, ph)];
        let k = 64;
        let mut proj = [Complex::new(0.0, 0.0); 2];
        for i in 0..k {
            let t = 2.0 * std::f64::consts::PI * i as f64 / (k as f64 * omega);
            let e = Complex::from_polar(1.0, omega * t);
            let dx = Vector2::new((amp[0] * e).re, (amp[1] * e).re);
            let dxd = Vector2::new((amp[0] * e * Complex::new(0.0, omega)).re, (amp[1] * e * Complex::new(0.0, omega)).re);
            let df = lin.evaluate(&dx, &dxd) - lin.f0;
            for j in 0..2 { proj[j] += Complex::new(df[j], 0.0) * e.conj() * (2.0 / k as f64); }
        }
        let z = impedance(&lin, Complex::new(0.0, omega));
        for j in 0..2 {
            let pred = z[(j, 0)] * amp[0] + z[(j, 1)] * amp[1];
            prop_assert!((pred - proj[j]).norm() <= 1e-9 * pred.norm().max(1e-12), "row {j}: {pred} vs {}", proj[j]);
        }
    }
}

/// After (2.22): "in the normal direction z_nn has both capacitive and resistive properties,
/// while in the tangential direction z_tt has only resistive properties". The classes are those
/// of (1.3) on the velocity form Z_v = Z/s of (1.4), Z of (2.22) mapping displacement to force as
/// (1.1) does. So |z_nn(iω)/iω| grows without bound as ω → 0, like k_d/ω (capacitive), and
/// tends to k_vn as ω → ∞ (resistive); z_tt(iω)/iω is μ k_vt at every ω (resistive only).
/// Checked at three nominals, ω from 1e-6 to 1e10 rad/s, to 1e-9 relative.
#[test]
fn environment_is_capacitive_normal_and_resistive_tangential() {
    let p = params();
    for (v_t, v_n, d0) in [
        (0.01, 0.0, 0.55e-3),
        (0.01, 1e-3, 0.55e-3),
        (0.015, 5e-4, 1.55e-3),
    ] {
        let lin = LinearForce::exact(&p, &Nominal::new(v_t, v_n, d0).unwrap());
        let (k_d, k_vn, k_vt) = (lin.k_e[(0, 0)], lin.b_e[(0, 0)], lin.b_e[(0, 1)]);
        assert!(k_d > 0.0 && k_vn > 0.0 && k_vt > 0.0);
        let zv = |w: f64| {
            let s = Complex::new(0.0, w);
            impedance(&lin, s).map(|z| z / s)
        };
        // Capacitive in n: |Z_v,nn(iω)| · ω → k_d as ω → 0, so |Z_v,nn(0)| = ∞.
        let w = 1e-6;
        let low = zv(w)[(0, 0)].norm() * w;
        assert!(
            (low - k_d).abs() <= 1e-9 * k_d,
            "ω |z_v,nn| = {low}, k_d = {k_d}"
        );
        // Its resistive part: Z_v,nn(iω) → k_vn as ω → ∞.
        let high = zv(1e10)[(0, 0)];
        assert!(
            (high - k_vn).norm() <= 1e-9 * k_vn,
            "z_v,nn(i 1e10) = {high}, k_vn = {k_vn}"
        );
        // Resistive only in t: Z_v,tt(iω) = μ k_vt, real, at every ω.
        for w in [1e-6, 1.0, 1e6] {
            let z = zv(w)[(1, 1)];
            let want = p.mu * k_vt;
            assert!(
                (z.re - want).abs() <= 1e-9 * want && z.im.abs() <= 1e-9 * want,
                "z_v,tt(i{w}) = {z}, μ k_vt = {want}"
            );
        }
    }
}

/// K_e, B_e, F_0 at the SymPy sample nominals (proofs/derive.py §4), exact linearisation and
/// the thesis' k_d, to 1e-12 relative.
#[test]
fn linearisation_matches_sympy_reference() {
    let p = params();
    let r = load("grinding_linearisation.json");
    let rp = &r["params"];
    assert_rel(
        &[p.width, p.wheel_diameter, p.mu, p.removal_parameter],
        &[
            rp["width"].as_f64().unwrap(),
            rp["wheel_diameter"].as_f64().unwrap(),
            rp["mu"].as_f64().unwrap(),
            rp["removal_parameter"].as_f64().unwrap(),
        ],
        1e-15,
        0.0,
        "params",
    );
    for s in r["samples"].as_array().unwrap() {
        let nm = &s["nominal"];
        let n = Nominal::new(
            nm["v_t"].as_f64().unwrap(),
            nm["v_n"].as_f64().unwrap(),
            nm["d0"].as_f64().unwrap(),
        )
        .unwrap();
        let ex = LinearForce::exact(&p, &n);
        let th = LinearForce::thesis(&p, &n);
        assert_rel(&v2(&ex.f0), &flat(&s["f0"]), 1e-12, 0.0, "F_0");
        assert_rel(&m2(&ex.k_e), &flat(&s["k_e"]), 1e-12, 0.0, "K_e");
        assert_rel(&m2(&ex.b_e), &flat(&s["b_e"]), 1e-12, 0.0, "B_e");
        assert_rel(
            &m2(&th.k_e),
            &flat(&s["k_e_thesis"]),
            1e-12,
            0.0,
            "K_e (thesis)",
        );
        assert_rel(&v2(&th.f0), &flat(&s["f0"]), 1e-12, 0.0, "F_0 (thesis)");
        assert_rel(&m2(&th.b_e), &flat(&s["b_e"]), 1e-12, 0.0, "B_e (thesis)");
    }
}

/// Erratum E10: the printed k_d = σ_t ẋ_td + σ_n ẋ_nd holds σ_n fixed, but σ_n depends on d;
/// the derivative is σ_t ẋ_td + (b/Λm) ẋ_nd. They agree at ẋ_nd = 0 (every simulation's
/// nominal) and differ, here by a factor 3.4, when the tool plunges at 1 mm/s.
#[test]
fn thesis_kd_ignores_depth_dependence_of_sigma_n() {
    let p = params();
    let at_rest = Nominal::new(0.01, 0.0, 0.55e-3).unwrap();
    assert_rel(
        &m2(&LinearForce::thesis(&p, &at_rest).k_e),
        &m2(&LinearForce::exact(&p, &at_rest).k_e),
        1e-14,
        0.0,
        "ẋ_nd = 0",
    );
    let plunging = Nominal::new(0.01, 0.001, 0.55e-3).unwrap();
    let kd_thesis = LinearForce::thesis(&p, &plunging).k_e[(0, 0)];
    let kd_exact = LinearForce::exact(&p, &plunging).k_e[(0, 0)];
    let expected = p.sigma_t() * 0.01 + p.width / p.removal_parameter * 0.001;
    assert!((kd_exact - expected).abs() < 1e-9 * expected);
    assert!(
        kd_thesis / kd_exact > 3.0,
        "k_d thesis {kd_thesis} N/m vs exact {kd_exact} N/m"
    );
}

/// Erratum E11: "K_e and B_e are positive definite" — both are rank one (det = 0) and K_e's
/// symmetric part [[k_d, μk_d/2], [μk_d/2, 0]] is indefinite.
#[test]
fn ke_and_be_are_singular() {
    let p = params();
    let lin = LinearForce::thesis(&p, &Nominal::new(0.01, 0.0, 0.55e-3).unwrap());
    assert!(lin.k_e.determinant().abs() <= 1e-12 * lin.k_e.norm_squared());
    assert!(lin.b_e.determinant().abs() <= 1e-12 * lin.b_e.norm_squared());
    let sym = (lin.k_e + lin.k_e.transpose()) * 0.5;
    let ev = nalgebra::SymmetricEigen::new(sym).eigenvalues;
    assert!(ev.min() < 0.0 && ev.max() > 0.0, "eigenvalues {ev}");
}

/// Erratum E1: with Λm = 1.0e-8 m³/(s·kgf) the thesis' own figures follow, 5.5 kgf at
/// d = 0.55 mm and 15.5 kgf at 1.55 mm (V = 0.01 m/s, b = 10 mm); the printed unit
/// m³/(min·kgf) makes Λm 60 times smaller in SI and the force 60 times larger (330 kgf).
#[test]
fn removal_parameter_is_per_second() {
    let p = params();
    for (d, kgf) in [(0.55e-3, 5.5), (1.55e-3, 15.5)] {
        let f = force(&p, d, 0.0, 0.01)[0] / KGF;
        assert!((f - kgf).abs() < 1e-12, "{f} kgf");
    }
    let per_minute = GrindingParams {
        removal_parameter: 1.0e-8 / 60.0 / KGF,
        ..p
    };
    let f_min = force(&per_minute, 0.55e-3, 0.0, 0.01)[0] / KGF;
    assert!((f_min - 330.0).abs() < 1e-9, "{f_min} kgf");
}

/// Erratum E2: Hahn and Lindsay's range 0.00035 … 0.0028 in³/(min·lbf) is
/// 1.264e-8 … 1.012e-7 m³/(min·kgf); the thesis prints 1.2644423e-7 … 1.0115538e-9.
#[test]
fn hahn_lindsay_range_in_si() {
    let in3 = 0.0254_f64.powi(3);
    let lbf_per_kgf = KGF / 4.4482216152605;
    let lo = 0.00035 * in3 * lbf_per_kgf;
    let hi = 0.0028 * in3 * lbf_per_kgf;
    assert!(
        (lo - 1.264e-8).abs() < 1e-11 && (hi - 1.012e-7).abs() < 1e-10,
        "{lo:e} … {hi:e}"
    );
    assert!((lo / 60.0 - 2.11e-10).abs() < 1e-12 && (hi / 60.0 - 1.69e-9).abs() < 1e-11);
    assert!((1.2644423e-7 / lo - 10.0).abs() < 0.01 && (hi / 1.0115538e-9 - 100.0).abs() < 0.1);
}

/// Erratum E9: (2.11) expands arccos about 0 although its argument 1 − 2d/D is near 1; the
/// printed θ ≈ π/2 − 1 + 2d/D stays at 0.571 rad as d → 0 while the true angle tends to 0 like
/// 2√(d/D). Hence the plunge term of (2.17) jumps at d = 0: from 0.285 D v_n b/Λm (d → 0⁺) to 0.
#[test]
fn contact_angle_expansion_and_plunge_jump() {
    let dw = 0.0508;
    for d in [1e-6, 1e-4, 5e-4] {
        let exact = contact_angle_exact(d, dw);
        assert!((exact / (2.0 * (d / dw).sqrt()) - 1.0).abs() < 0.01);
        assert!(contact_angle_thesis(d, dw) > 0.57);
    }
    assert!((plunge_coefficient_exact() - PLUNGE_COEFFICIENT).abs() < 5e-4);
    let p = params();
    let v_n = 1e-3;
    let just_in = force(&p, 1e-15, v_n, 0.0)[0];
    let jump = PLUNGE_COEFFICIENT * p.wheel_diameter * v_n * p.width / p.removal_parameter;
    assert!(
        (just_in - jump).abs() < 1e-9 * jump,
        "F_n(0⁺) = {just_in} N, expected {jump} N"
    );
    assert_eq!(force(&p, 0.0, v_n, 0.0)[0], 0.0);
    assert!(
        (jump / KGF - 14.478).abs() < 1e-3,
        "the jump is {} kgf at 1 mm/s",
        jump / KGF
    );
}

/// Bad parameters and nominals are rejected with the field named.
#[test]
fn invalid_parameters_are_rejected() {
    let e = GrindingParams::new(0.01, 0.0508, 0.7, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("removal_parameter") && e.contains("> 0"), "{e}");
    let e = Nominal::new(0.0, 0.0, 1e-3).unwrap_err().to_string();
    assert!(e.contains("v_t"), "{e}");
    let e = Nominal::new(0.01, -1.0, 1e-3).unwrap_err().to_string();
    assert!(e.contains("v_n"), "{e}");
}
