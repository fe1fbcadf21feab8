//! The force law's variants (docs/model-variants.md): the exact contact arc of (2.10) in the
//! plunge term, against the geometry it comes from, the thesis' law where they coincide, its
//! limit at d → 0, and its derivatives (which the stability analysis uses) against finite
//! differences.

use deburr::model::grinding::{
    contact_angle_exact, force_on_branch, Branch, ForceLaw, GrindingParams,
};
use num_dual::Dual64;
use proptest::prelude::*;

fn exact() -> GrindingParams {
    GrindingParams {
        law: ForceLaw::ExactArc,
        ..GrindingParams::thesis()
    }
}

proptest! {
    /// While plunging, the exact arc's F_n is [v_t d + (D/2) θ v_n] b/Λm with θ = arccos(1 − 2d/D)
    /// the contact angle of (2.10) (`contact_angle_exact`, computed apart), and F_t = μ F_n.
    #[test]
    fn exact_arc_plunge_term_is_the_contact_arc(d in 1e-6..2e-3f64, v_n in 0.0..0.01f64, v_t in 0.0..0.02f64) {
        let p = exact();
        let f = force_on_branch(&p, Branch::PLUNGING, d, v_n, v_t);
        let arc = 0.5 * p.wheel_diameter * contact_angle_exact(d, p.wheel_diameter);
        let want = (v_t * d + arc * v_n) * p.width / p.removal_parameter;
        prop_assert!((f[0] - want).abs() <= 1e-12 * want.abs().max(1e-9), "{} vs {want}", f[0]);
        prop_assert!((f[1] - p.mu * f[0]).abs() <= 1e-12 * f[0].abs());
    }

    /// Where nothing plunges (v_n ≤ 0, the retracting branch, a flat edge's steady traverse) the
    /// two laws are the same law.
    #[test]
    fn laws_coincide_without_plunging(d in 1e-6..2e-3f64, v_n in -0.01..0.0f64, v_t in 0.0..0.02f64) {
        let thesis = force_on_branch(&GrindingParams::thesis(), Branch::RETRACTING, d, v_n, v_t);
        let arc = force_on_branch(&exact(), Branch::RETRACTING, d, v_n, v_t);
        prop_assert_eq!(thesis, arc);
    }

    /// ∂F/∂(d, v_n, v_t) by dual numbers (what the exact linearisation uses) equals the central
    /// difference with step h = 1e-6 × the variable (d ≥ 2 µm, so the step stays inside
    /// contact), to 1e-6 relative: the difference's error is O(h²) times the third
    /// derivative, and arccos's grows like d^(−5/2), 1e-6 at d = 2 µm.
    #[test]
    fn exact_arc_derivatives_match_finite_differences(d in 2e-6..2e-3f64, v_n in 1e-4..0.01f64, v_t in 1e-3..0.02f64) {
        let p = exact();
        let f = |x: [f64; 3]| force_on_branch(&p, Branch::PLUNGING, x[0], x[1], x[2])[0];
        let x0 = [d, v_n, v_t];
        for k in 0..3 {
            let dual: [Dual64; 3] = std::array::from_fn(|i| {
                Dual64::new(x0[i], if i == k { 1.0 } else { 0.0 })
            });
            let g = force_on_branch(&p, Branch::PLUNGING, dual[0], dual[1], dual[2])[0].eps;
            let h = 1e-6 * x0[k];
            let (mut up, mut down) = (x0, x0);
            up[k] += h;
            down[k] -= h;
            let fd = (f(up) - f(down)) / (2.0 * h);
            prop_assert!((g - fd).abs() <= 1e-6 * g.abs(), "∂F/∂x{k}: {g} vs {fd}");
        }
    }
}

/// As d → 0⁺ while plunging, the exact arc tends to √(D d) (θ ≈ 2√(d/D)), so the plunge force
/// vanishes with the depth: no jump at d = 0, unlike the thesis' 0.285 D v_n b/Λm
/// (docs/errata.md E9). At d = 1e-10 m and v_n = 1 mm/s: the thesis' law gives 14.5 kgf, the
/// exact arc 2.3e-3 kgf, within 1e-6 of √(D d) v_n b/Λm.
#[test]
fn exact_arc_vanishes_at_zero_depth() {
    let p = exact();
    let (d, v_n) = (1e-10, 1e-3);
    let f = force_on_branch(&p, Branch::PLUNGING, d, v_n, 0.0)[0];
    let root = (p.wheel_diameter * d).sqrt() * v_n * p.width / p.removal_parameter;
    assert!((f / root - 1.0).abs() < 1e-6, "{f} vs {root}");
    let thesis = force_on_branch(&GrindingParams::thesis(), Branch::PLUNGING, d, v_n, 0.0)[0];
    println!(
        "F_n at d = 1e-10 m: thesis {} kgf, exact arc {} kgf",
        thesis / 9.80665,
        f / 9.80665
    );
    assert!(thesis / 9.80665 > 14.0 && f / 9.80665 < 3e-3);
}

/// A scenario file selects the law with `[grinding] law`; an unknown name is refused naming
/// the field and the names it takes.
#[test]
fn scenario_files_select_the_law() {
    use deburr::scenario::Scenario;
    let text = include_str!("../scenarios/sim1.toml");
    let with = text.replace("[grinding]", "[grinding]\nlaw = \"exact_arc\"");
    let dir = std::path::Path::new("scenarios");
    let sc = Scenario::from_toml(&with, "t.toml", dir).unwrap();
    assert_eq!(sc.closed_loop.grinding.law, ForceLaw::ExactArc);
    assert_eq!(
        Scenario::from_toml(text, "t.toml", dir)
            .unwrap()
            .closed_loop
            .grinding
            .law,
        ForceLaw::Thesis
    );
    let bad = text.replace("[grinding]", "[grinding]\nlaw = \"exact\"");
    let e = Scenario::from_toml(&bad, "t.toml", dir)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("exact") && e.contains("exact_arc") && e.contains("thesis"),
        "{e}"
    );
}
