//! The sampled loop's response to the edge's height (proofs/sampled_edge_response.md): the
//! height's input columns against one period of the simulator's own code, and the describing-
//! function prediction of the burrs' deviation against the digital loop.

use deburr::analysis::sampled::{
    burr_response, edge_model, edge_model_mixed, edge_place, period_map, sampled_point, ModeAt,
    NOISE, SAMPLED,
};
use deburr::analysis::stability::{operating_point, operating_points};
use deburr::model::edge::Edge;
use deburr::model::grinding::Branch;
use deburr::scenario;
use deburr::sim::{simulate, Implementation, Noise};

/// The height's columns b_plant + b_reading of one branch (Van Loan's Γ_h of a central
/// difference of the plant's rates, and an ideal sensor's reading through B_w) against the
/// central difference of one period of the digital loop's own code ([`period_map`]: the sampled
/// controller, the delay, DOPRI5 on the plant with the force law held on the branch) with the
/// layer raised and lowered by Δ = 1 µm, a constant height over the period.
/// Step and tolerance: the period map is integrated to rtol 1e-10 on states of order 0.4 m and
/// 50 N, so its difference quotient carries up to ~4e-11/Δ = 4e-5 relative to the column; the
/// force law's truncation at Δ is (Δ/d)² = 4e-6 of the plunge arc's part. Bound: 1e-3 of the
/// column's largest entry, on simulation 5 at 5 s, with and without a one-sample delay.
#[test]
fn height_columns_match_the_period_map() {
    let sc = scenario::load("sim5").unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    let dh = 1e-6;
    let at = ModeAt {
        gain_mode: 0,
        branch: Branch::PLUNGING,
    };
    let raised = |d: f64| {
        let e = flat.edge();
        flat.clone().with_edge(Edge {
            cut_layer: e.cut_layer + d,
            components: e.components.clone(),
        })
    };
    for delay in [0, 1] {
        let imp = Implementation::new(1e-3, delay, None, Noise::NONE, None, None).unwrap();
        let (model, _) = edge_model_mixed(&flat, &imp, &op, 0, &[(Branch::PLUNGING, 1.0)]).unwrap();
        let w0 = sampled_point(&flat, &imp, &op, at).unwrap();
        let n = [0.0; NOISE];
        let step =
            |d: f64| period_map(&raised(d), &imp, &op, &w0, &n, at, &|x: &f64| x.abs()).unwrap();
        let (up, down) = (step(dh), step(-dh));
        let column = &model.b_plant + &model.b_reading;
        let scale = column.amax();
        for i in 0..SAMPLED {
            let fd = (up[i] - down[i]) / (2.0 * dh);
            assert!(
                (fd - column[i]).abs() <= 1e-3 * scale,
                "delay {delay}, state {i}: period map {fd:e}, columns {:e} (scale {scale:e})",
                column[i]
            );
        }
        assert!(
            model.b_reading.amax() > 0.0,
            "an ideal sensor reads the height"
        );
    }
}

/// The prediction's accuracy as docs/tuning.md states it: the burrs' deviation of e_n (the
/// digital loop on the rough edge minus on the flat edge, 1 kHz, one sample of delay, ideal
/// sensor, seed 1) against [`burr_response`] on the describing function, simulation 9 at the
/// thesis' gains after the transient. Measured: RMS 11.1 µm simulated, 6.24 µm predicted,
/// correlation 0.945. The claim checked: within a factor of 2 below, not above, and correlated
/// above 0.9; a sign or a column wrong, or the describing function replaced by either branch
/// (plunging: 0.11 µm, correlation 0.003; retracting: unstable), fails it.
#[test]
fn burr_response_follows_the_digital_loop() {
    let sc = scenario::load("sim9").unwrap();
    let cl = sc.closed_loop();
    let imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None).unwrap();
    let opts = sc.options();
    let (s0, t0) = (cl.physics_map_start(), sc.transient());
    let times: Vec<f64> = (0..6)
        .map(|k| t0 + (opts.t_end - t0) * k as f64 / 5.0)
        .collect();
    let (flat, ops, trace) = operating_points(cl, opts, sc.x0(), &times, (s0, s0 + 0.1)).unwrap();
    let models: Vec<_> = ops
        .iter()
        .map(|op| edge_model(&flat, &imp, op, 0).unwrap())
        .collect();
    let place = edge_place(&flat, &trace);
    let offset = flat.edge().cut_layer - cl.edge().cut_layer;
    let edge = cl.edge().clone();
    let height = |t: f64| edge.burr(place(t)) - offset;
    let predicted = burr_response(&models, 1e-3, t0, opts.t_end, &height);
    let run = |c: &deburr::sim::ClosedLoop| {
        let d = c.clone().with_implementation(Some(imp.clone())).unwrap();
        simulate(&d, opts, sc.x0(), &mut |_| {}).unwrap().0
    };
    let (rough, smooth) = (run(cl), run(&flat));
    let at = |tr: &deburr::sim::Trace, t: f64| {
        let k = tr.samples.partition_point(|s| s.t < t - 1e-9);
        tr.samples[k.min(tr.samples.len() - 1)].e_n
    };
    let (mut ss, mut sp, mut sx) = (0.0, 0.0, 0.0);
    for r in &predicted {
        let d = at(&rough, r.t) - at(&smooth, r.t);
        ss += d * d;
        sp += r.e_n * r.e_n;
        sx += d * r.e_n;
    }
    let n = predicted.len() as f64;
    let (sim, pred, corr) = ((ss / n).sqrt(), (sp / n).sqrt(), sx / (ss * sp).sqrt());
    assert!(
        pred <= sim && pred >= 0.5 * sim && corr > 0.9,
        "RMS δe_n simulated {sim:e} m, predicted {pred:e} m, correlation {corr}"
    );
}
