//! The Λm and μ estimator ([`RemovalEstimator`], docs/adaptive.md) run over a trace, as a cell
//! would run it on its measurements at the output interval, and an adaptive loop's own
//! estimates, each with the plant's true values beside it.

use nalgebra::Vector2;

use crate::control::RemovalEstimator;
use crate::error::ModelError;
use crate::model::contour::TaskMap;
use crate::model::edge::Edge;
use crate::sim::{ClosedLoop, Trace};

/// The estimate at one output sample, with the plant's values there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateSample {
    /// Time, s.
    pub t: f64,
    /// Λ̂m, m³/(s·N); `None` before there is enough cutting in the window.
    pub removal_parameter: Option<f64>,
    /// μ̂.
    pub mu: Option<f64>,
    /// The plant's Λm at this time and place, m³/(s·N) (wear and material, docs/adaptive.md).
    pub true_removal_parameter: f64,
    /// The plant's μ here.
    pub true_mu: f64,
}

/// Runs the estimator over `trace` of the closed loop `cl`. It is given the sensor's force
/// (`f_sensor`), the tool's speeds, and the nominal depth of a stock model. The stock is the
/// plate's nominal surface `stock` (m) beyond the desired contour: h_c plus the burrs' mean
/// height, if the model is right. The forgetting time constant is T_f = `forgetting` (s).
pub fn estimate_over_trace(
    cl: &ClosedLoop,
    trace: &Trace,
    stock: f64,
    forgetting: f64,
) -> Result<Vec<EstimateSample>, ModelError> {
    let nominal = Edge::new(stock, vec![])?;
    let mut est = RemovalEstimator::new(cl.grinding.width, cl.grinding.wheel_diameter, forgetting)?;
    let mut out = Vec::with_capacity(trace.samples.len());
    let mut t_prev = trace.samples.first().map_or(0.0, |s| s.t);
    for s in &trace.samples {
        let ns = cl.physics_map.task_coords(&Vector2::new(s.x, s.y));
        let d0 = nominal.depth_of_cut(cl.n_contour, ns[0], ns[1]);
        est.update(s.t - t_prev, s.f_sensor[0], s.f_sensor[1], s.v_n, s.v_t, d0);
        t_prev = s.t;
        out.push(with_truth(cl, s, est.removal_parameter(), est.mu()));
    }
    Ok(out)
}

/// The estimates an adaptive loop planned with, at each output sample of its trace, with the
/// plant's values there; `None` for a loop without an adaptive plan.
pub fn loop_estimates(cl: &ClosedLoop, trace: &Trace) -> Option<Vec<EstimateSample>> {
    cl.adaptation?;
    Some(
        trace
            .samples
            .iter()
            .map(|s| {
                let e = s.estimates;
                with_truth(cl, s, e.map(|e| e[0]), e.map(|e| e[1]))
            })
            .collect(),
    )
}

/// An estimate at sample `s` with the plant's Λm (wear and material) and μ there.
fn with_truth(
    cl: &ClosedLoop,
    s: &crate::sim::Sample,
    removal_parameter: Option<f64>,
    mu: Option<f64>,
) -> EstimateSample {
    let ns = cl.physics_map.task_coords(&Vector2::new(s.x, s.y));
    let (m, true_mu) = cl.process.material(ns[1], cl.grinding.mu);
    EstimateSample {
        t: s.t,
        removal_parameter,
        mu,
        true_removal_parameter: cl.process.at(&cl.grinding, s.t).removal_parameter * m,
        true_mu,
    }
}
