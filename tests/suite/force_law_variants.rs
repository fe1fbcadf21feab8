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
    let text = include_str!("../../scenarios/sim1.toml");
    let with = text.replace("[grinding]", "[grinding]\nlaw = \"exact_arc\"");
    let dir = std::path::Path::new("scenarios");
    let sc = Scenario::from_toml(&with, "t.toml", dir).unwrap();
    assert_eq!(sc.closed_loop().grinding().law, ForceLaw::ExactArc);
    assert_eq!(
        Scenario::from_toml(text, "t.toml", dir)
            .unwrap()
            .closed_loop()
            .grinding()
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

mod round_wheel {
    //! The `round_wheel` law's leading depth d_ℓ, (1) of proofs/force_law_on_a_rough_edge.md.

    use deburr::model::edge::{Edge, EdgeComponent, LargeBurr, RandomBurrs};
    use deburr::model::grinding::leading_depth;
    use num_dual::Dual64;
    use proptest::prelude::*;

    const R: f64 = 0.0254;
    const N_CONTOUR: f64 = 0.4;
    const H_C: f64 = 0.5e-3;

    /// Simulation 1's edge: 0.5 mm layer, random half-sine burrs up to 0.1 mm, 2 per mm.
    fn rough() -> Edge {
        let burrs = RandomBurrs::new(1e-4, 2000.0, 0.1, 1).unwrap();
        Edge::new(H_C, vec![EdgeComponent::Random(burrs)]).unwrap()
    }

    /// The tip at depth d₀ below the cut layer: n = n_contour − h_c + d₀.
    fn tip(d0: f64) -> f64 {
        N_CONTOUR - H_C + d0
    }

    /// (1) by brute force: ∫₀^X δ′(x) 1[d₀ + burr(s + x) > δ(x)] dx by the midpoint rule on
    /// 400 000 points over X = 12 mm, independent of the scan and its bisection.
    fn brute(edge: &Edge, d0: f64, s: f64) -> f64 {
        let (x_max, m) = (0.012, 400_000);
        let h = x_max / m as f64;
        (0..m)
            .map(|i| {
                let x = (i as f64 + 0.5) * h;
                let drop = R - (R * R - x * x).sqrt();
                if d0 + edge.burr(s + x) > drop {
                    x / (R * R - x * x).sqrt() * h
                } else {
                    0.0
                }
            })
            .sum()
    }

    /// On a flat edge d_ℓ is the tip's depth below the layer, with ∂d_ℓ/∂n = 1, and 0 out of
    /// the stock.
    #[test]
    fn flat_edge_leading_depth_is_the_depth() {
        let flat = Edge::new(H_C, vec![]).unwrap();
        for d0 in [1e-5, 5.5e-4, 1.5e-3] {
            let n = Dual64::new(tip(d0), 1.0);
            let l = leading_depth(&flat, N_CONTOUR, R, n, Dual64::from(0.12));
            assert!(
                (l.re - d0).abs() < 1e-15 && (l.eps - 1.0).abs() < 1e-12,
                "{l:?}"
            );
        }
        assert_eq!(leading_depth(&flat, N_CONTOUR, R, tip(-1e-5), 0.12), 0.0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]

        /// On simulation 1's rough edge, d_ℓ equals the brute-force integral to 0.2 µm plus
        /// the midpoint rule's error: the scan misses no stretch wider than its spacing.
        #[test]
        fn rough_edge_leading_depth_matches_brute_force(d0 in -5e-5..8e-4f64, s in 0.11..0.19f64) {
            let edge = rough();
            let l = leading_depth(&edge, N_CONTOUR, R, tip(d0), s);
            let b = brute(&edge, d0, s);
            prop_assert!((l - b).abs() < 2e-7, "d_ℓ {l} vs brute force {b} (d₀ {d0}, s {s})");
        }

        /// ∂d_ℓ/∂n and ∂d_ℓ/∂s by dual numbers equal central differences (step 5e-9 m) to
        /// 1e-5 of the larger plus three times the difference's own error (estimated from the
        /// step 1e-8 m), or 1e-7 absolute where both vanish. (With the crossings only bisected,
        /// not Newton-refined, a 1e-9 m step met their 1e-13 m noise: 3e-4.)
        #[test]
        fn leading_depth_derivatives_match_finite_differences(d0 in 1e-5..8e-4f64, s in 0.11..0.19f64) {
            let edge = rough();
            let f = |n: f64, s: f64| leading_depth(&edge, N_CONTOUR, R, n, s);
            let n0 = tip(d0);
            let central = |k: usize, h: f64| if k == 0 {
                (f(n0 + h, s) - f(n0 - h, s)) / (2.0 * h)
            } else {
                (f(n0, s + h) - f(n0, s - h)) / (2.0 * h)
            };
            for k in 0..2 {
                // The difference's own error, estimated by halving its step: near a tangency
                // of the wheel and a burr the crossing moves like a square root and the
                // O(h²) term is not small.
                let (coarse, want) = (central(k, 1e-8), central(k, 5e-9));
                let own = (coarse - want).abs();
                let (n, ss) = if k == 0 {
                    (Dual64::new(n0, 1.0), Dual64::from(s))
                } else {
                    (Dual64::from(n0), Dual64::new(s, 1.0))
                };
                let got = leading_depth(&edge, N_CONTOUR, R, n, ss).eps;
                prop_assert!(
                    (got - want).abs() <= 3.0 * own + 1e-5 * got.abs().max(want.abs()) + 1e-7,
                    "∂/∂{}: {got} vs {want} (the difference's own error {own})", ["n", "s"][k]
                );
            }
        }
    }

    /// A rectangular burr of height H whose face is x_b ahead of the tip (tip depth d₀):
    /// d_ℓ = d₀ while x_b > L(d₀ + H), d₀ + (d₀ + H − δ(x_b)) between L(d₀) and L(d₀ + H), and
    /// d₀ + H once x_b < L(d₀), with L(δ) = √(R² − (R − δ)²): the ramp that replaces the thesis'
    /// step (docs/model-variants.md). Its ∂d_ℓ/∂s in the ramp is δ′(x_b), since x_b = s_b − s.
    #[test]
    fn a_rectangular_burr_enters_as_a_ramp() {
        let (d0, big) = (5.5e-4, 1e-3);
        let sb = 0.14;
        let edge = Edge::new(
            H_C,
            vec![EdgeComponent::Large(
                LargeBurr::rectangle(sb, 0.17, big).unwrap(),
            )],
        )
        .unwrap();
        let ahead = |delta: f64| (R * R - (R - delta) * (R - delta)).sqrt();
        let drop = |x: f64| R - (R * R - x * x).sqrt();
        let (l_d, l_dh) = (ahead(d0), ahead(d0 + big));
        println!(
            "the burr is met {:.2} mm ahead; the ramp is {:.2} mm long",
            l_dh * 1e3,
            (l_dh - l_d) * 1e3
        );
        for (x_b, want) in [
            (l_dh + 1e-4, d0),
            (
                0.5 * (l_d + l_dh),
                d0 + (d0 + big - drop(0.5 * (l_d + l_dh))),
            ),
            (l_d - 1e-4, d0 + big),
        ] {
            let s = Dual64::new(sb - x_b, 1.0);
            let l = leading_depth(&edge, N_CONTOUR, R, Dual64::from(tip(d0)), s);
            assert!((l.re - want).abs() < 1e-12, "x_b {x_b}: {} vs {want}", l.re);
            if x_b > l_d && x_b < l_dh {
                let slope = x_b / (R * R - x_b * x_b).sqrt();
                assert!((l.eps - slope).abs() < 1e-9 * slope, "{} vs {slope}", l.eps);
            }
        }
        assert!((l_dh - 8.74e-3).abs() < 1e-5 && (l_dh - l_d - 3.48e-3).abs() < 1e-5);
    }
}
