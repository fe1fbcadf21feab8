//! The objective a candidate is predicted to reach during the search (docs/tuning.md,
//! "Objective"): the digital loop on the flat edge without noise, the burrs' response through
//! the sampled loop linearised along the path (proofs/sampled_edge_response.md), and the
//! measurement noise's stationary RMS (proofs/sampled_data.md), in quadrature with the rest.

use serde::Serialize;

use super::confirm::rms_after;
use super::evaluate::Problem;
use super::settings::Objective;
use crate::analysis::sampled::{burr_response, edge_model, edge_place, noise_at, ModeAt};
use crate::analysis::stability::OperatingPoint;
use crate::model::edge::Edge;
use crate::scenario::Scenario;
use crate::sim::{simulate, ClosedLoop, Implementation, Noise, Trace};
use crate::sweep::seeds::with_burr_seed;

/// The objective the search predicts, and its parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Prediction {
    /// RMS e_n after the transient, m: the mean over the burr seeds.
    pub rms_e_n_m: f64,
    /// RMS (F_n − F_d) after the transient, N.
    pub rms_force_error_n: f64,
    /// RMS e_n of the digital loop on the flat edge alone (no burrs, no noise), m.
    pub flat_rms_e_n_m: f64,
    /// RMS of the burrs' part of e_n alone (the mean over the seeds), m.
    pub burr_rms_e_n_m: f64,
    /// The noise's stationary RMS of e_n, m.
    pub noise_rms_e_n_m: f64,
    /// The path's instants whose describing-function loop is not stable, where the plunging
    /// branch's linearisation stood in for the burrs' response, of `points`.
    pub plunging_points: usize,
    pub points: usize,
}

impl Prediction {
    /// The objective's value, relative to `reference` for the weighted sum.
    pub fn objective(&self, objective: Objective, reference: &Prediction) -> f64 {
        objective_of(
            objective,
            (self.rms_e_n_m, self.rms_force_error_n),
            (reference.rms_e_n_m, reference.rms_force_error_n),
        )
    }
}

/// The objective of (RMS e_n (m), RMS (F_n − F_d) (N)), relative to `reference`'s for the
/// weighted sum.
pub fn objective_of(objective: Objective, value: (f64, f64), reference: (f64, f64)) -> f64 {
    match objective {
        Objective::Contour => value.0,
        Objective::Force => value.1,
        Objective::Weighted { contour_weight } => {
            contour_weight * value.0 / reference.0.max(1e-12)
                + (1.0 - contour_weight) * value.1 / reference.1.max(1e-12)
        }
    }
}

/// The scenario's edges for burr seeds 1…`seeds` (its own edge alone if it has no random
/// burrs), as the confirmation runs them.
pub fn seed_edges(scenario: &Scenario, seeds: usize) -> Vec<Edge> {
    let text = scenario.source_text();
    let own = || vec![scenario.closed_loop().edge().clone()];
    if with_burr_seed(text, 1).is_none() {
        return own();
    }
    let edges: Vec<Edge> = (1..=seeds.max(1) as u64)
        .filter_map(|seed| {
            let t = with_burr_seed(text, seed)?;
            Scenario::from_toml(&t, scenario.origin(), scenario.dir())
                .ok()
                .map(|s| s.closed_loop().edge().clone())
        })
        .collect();
    if edges.is_empty() {
        own()
    } else {
        edges
    }
}

impl Problem<'_> {
    /// The prediction for the candidate whose flat-edge loop is `flat` (continuous, the burrs
    /// at their mean height) with its operating points `points` along the path and `trace`:
    /// - the digital loop of `imp` without noise on the flat edge: its e_n and F_n at the
    ///   samples after the transient (the sampling, the delay and the start-up that the
    ///   continuous run does not have);
    /// - plus, for each burr seed's edge, the burrs' deviations ([`burr_response`], the height
    ///   h = burr(s(t)) − h̄ along the flat run's s(t));
    /// - the RMS of the sum over the window, the mean over the seeds, with the noise's
    ///   stationary variance at the points added.
    ///
    /// An error names what could not be computed (the digital run failed, or the burrs'
    /// response grew without bound).
    pub(super) fn predict(
        &self,
        flat: &ClosedLoop,
        imp: &Implementation,
        points: &[OperatingPoint],
        trace: &Trace,
    ) -> Result<Prediction, String> {
        let sc = self.scenario;
        let t0 = sc.transient();
        let t_end = sc.options().t_end;
        let fd = flat.controller().desired_force(0)[0];
        let mut quiet = imp.clone();
        quiet.noise = Noise::NONE;
        let digital = flat
            .clone()
            .with_implementation(Some(quiet))
            .map_err(|e| e.to_string())?;
        let (run, _) = simulate(&digital, sc.options(), sc.x0(), &mut |_| {})
            .map_err(|e| format!("the digital run on the flat edge: {e}"))?;
        if run.samples.is_empty() {
            return Err("the digital run on the flat edge output no sample".into());
        }
        let gain_modes = flat.controller().mode_names().len().max(1);
        let models: Vec<_> = points
            .iter()
            .filter_map(|op| {
                let mode = trace
                    .nearest(op.t)
                    .map_or(0, |s| s.mode)
                    .min(gain_modes - 1);
                edge_model(flat, imp, op, mode).ok()
            })
            .collect();
        let place = edge_place(flat, trace);
        let flat_ms_e = rms_after(&run, t0, |s| s.e_n).powi(2);
        let flat_ms_f = rms_after(&run, t0, |s| s.f_n - fd).powi(2);
        let (mut ms_e, mut ms_f, mut burr_e) = (Vec::new(), Vec::new(), Vec::new());
        for edge in &self.edges {
            // The flat edge's layer is the scenario's h_c plus its burrs' mean: the height
            // input is what each seed's edge has above that.
            let offset = flat.edge().cut_layer - edge.cut_layer;
            let height = |t: f64| edge.burr(place(t)) - offset;
            let response = if models.is_empty() {
                Vec::new()
            } else {
                burr_response(&models, imp.sample_period, t0, t_end, &height)
            };
            if response.is_empty() {
                ms_e.push(flat_ms_e);
                ms_f.push(flat_ms_f);
                burr_e.push(0.0);
                continue;
            }
            let m = response.len() as f64;
            let (mut se, mut sf, mut sb) = (0.0, 0.0, 0.0);
            for r in &response {
                let Some(s) = run.nearest(r.t) else { continue };
                se += (s.e_n + r.e_n).powi(2);
                sf += (s.f_n + r.f_n - fd).powi(2);
                sb += r.e_n * r.e_n;
            }
            if !(se.is_finite() && sf.is_finite()) {
                return Err("the burrs' linear response grew without bound".into());
            }
            ms_e.push(se / m);
            ms_f.push(sf / m);
            burr_e.push((sb / m).sqrt());
        }
        let (mut ve, mut vf) = (0.0, 0.0);
        if imp.noise.is_some() {
            let at = ModeAt {
                gain_mode: 0,
                branch: crate::model::grinding::Branch::PLUNGING,
            };
            let gains: Vec<_> = points
                .iter()
                .filter_map(|op| noise_at(flat, imp, op, at))
                .collect();
            let m = gains.len().max(1) as f64;
            ve = gains.iter().map(|g| g.e_n_rms_m.powi(2)).sum::<f64>() / m;
            vf = gains.iter().map(|g| g.f_n_rms_n.powi(2)).sum::<f64>() / m;
        }
        let k = ms_e.len().max(1) as f64;
        Ok(Prediction {
            rms_e_n_m: ms_e.iter().map(|v| (v + ve).sqrt()).sum::<f64>() / k,
            rms_force_error_n: ms_f.iter().map(|v| (v + vf).sqrt()).sum::<f64>() / k,
            flat_rms_e_n_m: flat_ms_e.sqrt(),
            burr_rms_e_n_m: burr_e.iter().sum::<f64>() / k,
            noise_rms_e_n_m: ve.sqrt(),
            plunging_points: models.iter().filter(|m| !m.describing).count(),
            points: models.len(),
        })
    }
}
