//! The Λm and μ estimator (docs/adaptive.md) against what it must satisfy. On a flat edge with an
//! exact stock model it is exact, and under wear it is the F_n-weighted window mean of the true
//! Λm(τ), both to rounding. On the rough edges its error equals the burrs' term of the removal
//! identity, computed from the true depth.

use deburr::analysis::estimation::estimate_over_trace;
use deburr::scenario::Scenario;
use deburr::sim::{simulate, Trace};

const SIM5: &str = include_str!("../../scenarios/sim5.toml");
const WORN: &str = include_str!("../../scenarios/sim2-worn-wheel.toml");

fn load(text: &str) -> Scenario {
    Scenario::from_toml(
        text,
        "test.toml",
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
    )
    .unwrap()
}

/// The scenario with its burrs removed (the edge at h_c).
fn flat(text: &str) -> Scenario {
    let start = text.find("[[edge.burrs]]").expect("burrs");
    let end = text[start..].find("\n\n").map_or(text.len(), |k| start + k);
    load(&format!("{}{}", &text[..start], &text[end..]))
}

fn run(sc: &Scenario) -> Trace {
    simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .unwrap()
        .0
}

#[test]
fn flat_edge_with_exact_stock_is_exact() {
    let sc = flat(SIM5);
    assert!(sc.closed_loop().edge().burr(0.15_f64) == 0.0);
    let tr = run(&sc);
    let est = estimate_over_trace(
        sc.closed_loop(),
        &tr,
        sc.closed_loop().edge().cut_layer,
        1.0,
    )
    .unwrap();
    let last = est.last().unwrap();
    let l = last.removal_parameter.unwrap();
    println!("flat sim5: Λ̂m/Λm = {}", l / last.true_removal_parameter);
    assert!((l / last.true_removal_parameter - 1.0).abs() < 1e-9);
    assert!((last.mu.unwrap() - last.true_mu).abs() < 1e-12);
}

/// The stock's nominal surface: h_c plus the burrs' mean height over the path's first 0.1 m
/// (as the operating point's flat edge takes it).
fn stock(sc: &Scenario) -> f64 {
    let cl = &sc.closed_loop();
    let s0 = cl.physics_map_start();
    deburr::analysis::stability::flat_edge(cl, (s0, s0 + 0.1))
        .unwrap()
        .edge()
        .cut_layer
}

/// On the rough edges the error is the burrs' term of the removal identity: with β = d − d₀
/// from the true depth, Λ̂m/Λm − 1 = −Σ w b (v_t⁺ + v_n⁺) β Δt / Σ w Λm F_n Δt (to rounding).
/// Measured for sim5 and sim6 (seed 1, T_f = 1 s).
#[test]
fn rough_edge_error_is_the_burrs_term() {
    for (name, text) in [
        ("sim5", SIM5),
        ("sim6", include_str!("../../scenarios/sim6.toml")),
    ] {
        let sc = load(text);
        let cl = &sc.closed_loop();
        let h = stock(&sc);
        let tr = run(&sc);
        let tf = 1.0;
        let est = estimate_over_trace(cl, &tr, h, tf).unwrap();
        let (b, lam) = (cl.grinding().width, cl.grinding().removal_parameter);
        let last = tr.samples.last().unwrap().t;
        let (mut burrs, mut cut) = (0.0, 0.0);
        let mut t_prev = tr.samples[0].t;
        for s in &tr.samples {
            let dt = s.t - t_prev;
            t_prev = s.t;
            if s.f_sensor[0] > 0.0 {
                let w = (-(last - s.t) / tf).exp();
                let d0 = (s.y - cl.n_contour()) + h; // n − surface on the straight edge, n = y
                let beta = s.depth - d0;
                burrs += w * b * (s.v_t.max(0.0) + s.v_n.max(0.0)) * beta * dt;
                cut += w * lam * s.f_sensor[0] * dt;
            }
        }
        let e = est.last().unwrap();
        let ratio = e.removal_parameter.unwrap() / e.true_removal_parameter;
        println!("{name}: Λ̂m/Λm = {ratio}, burrs' term {}", -burrs / cut);
        assert!(
            (ratio - 1.0 + burrs / cut).abs() < 1e-9,
            "{name}: {ratio} vs {}",
            1.0 - burrs / cut
        );
        assert!(
            (e.mu.unwrap() - e.true_mu).abs() < 1e-12,
            "μ̂ exact: F_t = μ F_n"
        );
    }
}

/// Under wear (sim2-worn-wheel on a flat edge) Λ̂m(t) is the F_n-weighted mean of the true
/// Λm(τ) over the window, to rounding: it lags the wheel by about T_f |Λ̇m|/Λm.
#[test]
fn worn_wheel_estimate_is_the_windowed_mean() {
    let sc = flat(WORN);
    let tr = run(&sc);
    let tf = 0.5;
    let est =
        estimate_over_trace(sc.closed_loop(), &tr, sc.closed_loop().edge().cut_layer, tf).unwrap();
    for t in [2.0, 5.0, 8.0] {
        let k = tr.samples.iter().position(|s| s.t >= t).unwrap();
        let (mut num, mut den) = (0.0, 0.0);
        for j in 1..=k {
            let s = &tr.samples[j];
            if s.f_sensor[0] > 0.0 {
                let w = (-(tr.samples[k].t - s.t) / tf).exp() * (s.t - tr.samples[j - 1].t);
                num += w * est[j].true_removal_parameter * s.f_sensor[0];
                den += w * s.f_sensor[0];
            }
        }
        let e = est[k];
        let l = e.removal_parameter.unwrap();
        println!(
            "t {t}: Λ̂m/Λm(t) = {}, window mean/Λm(t) = {}",
            l / e.true_removal_parameter,
            num / den / e.true_removal_parameter
        );
        assert!((l / (num / den) - 1.0).abs() < 1e-9, "t = {t}");
    }
}
