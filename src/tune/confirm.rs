//! The final candidates simulated (docs/tuning.md, "Confirmation"): the digital loop of the
//! implementation on the scenario's own rough edge, over burr seeds 1…N with the noise seeded
//! alike (the edges the prediction uses); the objective as simulated, and the constraints only a
//! run decides (the force limit, saturation, divergence).

use rayon::prelude::*;
use serde::Serialize;

use super::evaluate::{Constraint, Problem};
use crate::analysis::Summary;
use crate::model::robot::Manipulator;
use crate::sim::{simulate, Trace};

/// One seed's run through the digital loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedRun {
    pub seed: u64,
    /// RMS e_n and mean e_n after the transient, m.
    pub rms_e_n_m: f64,
    pub mean_e_n_m: f64,
    /// RMS (F_n − F_d) after the transient, N.
    pub rms_force_error_n: f64,
    /// Mean and peak F_n after the transient, N.
    pub mean_f_n_n: f64,
    pub peak_f_n_n: f64,
    /// The largest |τ_i| / τ_i,max over the run.
    pub peak_torque_use: f64,
    /// Time at a torque limit after the transient, s.
    pub time_saturated_s: f64,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
}

/// A candidate simulated over the seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulated {
    pub runs: Vec<SeedRun>,
    /// Means over the seeds that ran.
    pub rms_e_n_m: f64,
    pub mean_e_n_m: f64,
    pub rms_force_error_n: f64,
    pub mean_f_n_n: f64,
    /// The largest over the seeds.
    pub peak_f_n_n: f64,
    pub constraints: Vec<Constraint>,
    /// The first seed's trace, for the figures.
    #[serde(skip)]
    pub first_trace: Option<Trace>,
}

impl Simulated {
    /// Whether every simulated constraint is met.
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(Constraint::met)
    }
}

pub(super) fn rms_after(trace: &Trace, t0: f64, f: impl Fn(&crate::sim::Sample) -> f64) -> f64 {
    let w: Vec<f64> = trace.samples.iter().filter(|s| s.t >= t0).map(f).collect();
    (w.iter().map(|x| x * x).sum::<f64>() / w.len().max(1) as f64).sqrt()
}

/// The time (s) a torque is at its limit from `t0` on: the output samples flagged saturated, each
/// standing for the interval to the next.
pub(super) fn saturated_after(trace: &Trace, t0: f64) -> f64 {
    trace
        .samples
        .windows(2)
        .filter(|w| w[0].t >= t0 && w[0].saturated)
        .map(|w| w[1].t - w[0].t)
        .sum()
}

impl Problem<'_> {
    /// The candidate at `values` run through the digital loop of the implementation over burr
    /// and noise seeds 1…`seeds` (one run if the edge has no random burrs and no noise).
    pub fn simulate(&self, values: &[f64], seeds: usize) -> Simulated {
        let sc = self.scenario;
        let (cl, imp) = self.candidate(values);
        let random = self.edges.len() > 1 || imp.noise.is_some();
        let seeds: Vec<u64> = (1..=if random { seeds as u64 } else { 1 }).collect();
        let limits = cl.arm().torque_limits();
        let fd = cl.controller().desired_force(0)[0];
        let runs: Vec<(SeedRun, Option<Trace>)> = seeds
            .par_iter()
            .map(|&seed| {
                let failed = |why: String| {
                    (
                        SeedRun {
                            seed,
                            rms_e_n_m: f64::NAN,
                            mean_e_n_m: f64::NAN,
                            rms_force_error_n: f64::NAN,
                            mean_f_n_n: f64::NAN,
                            peak_f_n_n: f64::NAN,
                            peak_torque_use: f64::NAN,
                            time_saturated_s: f64::NAN,
                            failure: Some(why),
                        },
                        None,
                    )
                };
                // Seed k's edge ([`super::predict::seed_edges`]); a scenario without random
                // burrs has its own edge for every noise seed.
                let edge = match self.edges.get(seed as usize - 1).or(self.edges.first()) {
                    Some(e) => e.clone(),
                    None => cl.edge().clone(),
                };
                let mut i = imp.clone();
                i.noise.seed = seed;
                let run_loop = match cl.clone().with_edge(edge).with_implementation(Some(i)) {
                    Ok(c) => c,
                    Err(e) => return failed(e.to_string()),
                };
                let (trace, stats) = match simulate(&run_loop, sc.options(), sc.x0(), &mut |_| {}) {
                    Ok(r) => r,
                    Err(e) => return failed(e.to_string()),
                };
                let s = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
                let peak_torque_use = trace
                    .samples
                    .iter()
                    .map(|x| (x.tau1.abs() / limits[0]).max(x.tau2.abs() / limits[1]))
                    .fold(0.0, f64::max);
                (
                    SeedRun {
                        seed,
                        rms_e_n_m: s.e_n.rms,
                        mean_e_n_m: s.e_n.mean,
                        rms_force_error_n: rms_after(&trace, sc.transient(), |x| x.f_n - fd),
                        mean_f_n_n: s.f_n.mean,
                        peak_f_n_n: s.f_n.max,
                        peak_torque_use,
                        time_saturated_s: saturated_after(&trace, sc.transient()),
                        failure: None,
                    },
                    Some(trace),
                )
            })
            .collect();
        let (runs, mut traces): (Vec<SeedRun>, Vec<Option<Trace>>) = runs.into_iter().unzip();
        let first_trace = traces.first_mut().and_then(Option::take);
        let ran: Vec<&SeedRun> = runs.iter().filter(|r| r.failure.is_none()).collect();
        let mean = |f: fn(&SeedRun) -> f64| {
            if ran.is_empty() {
                f64::NAN
            } else {
                ran.iter().map(|r| f(r)).sum::<f64>() / ran.len() as f64
            }
        };
        let peak_f_n_n = ran
            .iter()
            .map(|r| r.peak_f_n_n)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut constraints = Vec::new();
        let failed: Vec<String> = runs
            .iter()
            .filter_map(|r| r.failure.as_ref().map(|f| format!("seed {}: {f}", r.seed)))
            .collect();
        constraints.push(Constraint {
            name: "divergence",
            what: "seeds whose digital run stopped early".into(),
            value: failed.len() as f64,
            limit: 0.0,
            margin: -(failed.len() as f64),
            scale: 1.0,
            worst_at: failed.first().cloned().unwrap_or_default(),
        });
        if let Some(limit) = sc.force_limit() {
            constraints.push(Constraint {
                name: "force_limit",
                what: "peak F_n after the transient over the seeds, N".into(),
                value: peak_f_n_n,
                limit,
                margin: limit - peak_f_n_n,
                scale: limit,
                worst_at: String::new(),
            });
        }
        let window = (sc.options().t_end - sc.transient()).max(1e-12);
        let (saturated, worst) = ran
            .iter()
            .map(|r| (r.time_saturated_s / window, r.seed))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        let limit = self.settings.saturated_fraction;
        constraints.push(Constraint {
            name: "saturation",
            what: "the largest fraction of the time after the transient at a torque limit".into(),
            value: saturated,
            limit,
            margin: limit - saturated,
            scale: limit.max(1e-3),
            worst_at: if worst > 0 {
                format!("seed {worst}")
            } else {
                String::new()
            },
        });
        Simulated {
            rms_e_n_m: mean(|r| r.rms_e_n_m),
            mean_e_n_m: mean(|r| r.mean_e_n_m),
            rms_force_error_n: mean(|r| r.rms_force_error_n),
            mean_f_n_n: mean(|r| r.mean_f_n_n),
            peak_f_n_n,
            runs,
            constraints,
            first_trace,
        }
    }
}
