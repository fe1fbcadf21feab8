//! One candidate's constraints and predicted objective (docs/tuning.md, "Constraints"): the
//! sampled loop of the implementation along the path, over the uncertainty box, in every contact
//! and gain mode; the gain margin of every tuned gain; the contour error and force error the
//! linear analysis predicts.

use rayon::prelude::*;
use serde::Serialize;

use super::confirm::{rms_after, saturated_after};
use super::predict::Prediction;
use super::settings::TuneSettings;
use super::space::{Space, Target};
use crate::analysis::sampled::{
    is_stable, mode_list, path_times, radius_saturation_with, saturation_along, ModeAt,
};
use crate::analysis::stability::{grid_attempts, operating_points, rebalanced, OperatingPoint};
use crate::control::Controller;
use crate::scenario::Scenario;
use crate::sim::{ClosedLoop, Implementation, Trace};

/// A tuned gain's margins, dB: how far it can be scaled up and down alone before the sampled
/// loop loses stability (`None`: beyond ×/÷ 100).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainMarginDb {
    pub gain: String,
    pub up_db: Option<f64>,
    pub down_db: Option<f64>,
}

/// A constraint at a candidate: its value, its limit and the margin (≥ 0: met).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Constraint {
    /// `stability`, `gain_margin`, `force_limit`, `saturation`, `divergence`.
    pub name: &'static str,
    /// What it bounds, in words, with the limit's unit.
    pub what: String,
    pub value: f64,
    pub limit: f64,
    /// limit − value for an upper bound; ≥ 0 when met.
    pub margin: f64,
    /// The size of a unit of violation, in the value's unit: the search's penalty is the unmet
    /// margin over it (for max |z|, ε: a mode on the unit circle is one unit).
    pub scale: f64,
    /// Where the value is worst (the point, the box corner, the mode, the gain).
    pub worst_at: String,
}

impl Constraint {
    /// Whether it is met.
    pub fn met(&self) -> bool {
        self.margin >= 0.0 && self.margin.is_finite()
    }

    /// What the search pays for it: 0 when met. For a bound on max |z| (`stability`,
    /// `gain_margin`, whose scale is the distance d₀ = 1 − limit asked from the unit circle), a
    /// mode at distance d ∈ (0, d₀) costs ln(d₀/d), so that a slow mode is not nearly as good as
    /// a fast one, and a mode on or outside the circle 30 + (|z| − 1)/d₀ more; any other, the
    /// unmet margin over its scale.
    pub fn penalty(&self) -> f64 {
        if self.met() {
            return 0.0;
        }
        if !self.margin.is_finite() {
            return 1e6;
        }
        if matches!(self.name, "stability" | "gain_margin") {
            let d = 1.0 - self.value;
            let d0 = self.scale;
            return if d > 0.0 {
                (d0 / d).ln().max(0.0)
            } else {
                30.0 + (-d) / d0
            };
        }
        -self.margin / self.scale
    }
}

/// Steps a side of the gain-margin grid at the result ([`Problem::gain_margin`]).
pub const GAIN_MARGIN_STEPS: usize = 4;

/// When [`Problem::evaluate_with`] predicts the objective (a digital run and the burrs'
/// response, the dearest part of an evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Predict {
    Always,
    WhereFeasible,
}

/// A candidate's constraints and prediction; `failure` where no answer could be computed (a run
/// to the operating points that failed), which counts as infeasible.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    pub values: Vec<f64>,
    pub constraints: Vec<Constraint>,
    pub prediction: Option<Prediction>,
    /// The largest |e_t| after the transient on the nominal flat edge, m.
    pub lag_m: Option<f64>,
    /// RMS e_n (m) and RMS (F_n − F_d) (N) after the transient of the continuous loop on the
    /// nominal flat edge: the objective's scale where the prediction could not be made.
    pub continuous_errors: Option<(f64, f64)>,
    pub failure: Option<String>,
}

impl Evaluation {
    /// Every constraint met, and nothing failed.
    pub fn feasible(&self) -> bool {
        self.failure.is_none() && self.constraints.iter().all(Constraint::met)
    }

    /// The sum of the constraints' penalties ([`Constraint::penalty`]), 0 when feasible.
    pub fn violation(&self) -> f64 {
        self.constraints.iter().map(Constraint::penalty).sum()
    }
}

/// What a tune evaluates candidates of: the scenario, its implementation, the variables.
pub struct Problem<'a> {
    pub scenario: &'a Scenario,
    pub implementation: &'a Implementation,
    pub space: &'a Space,
    pub settings: &'a TuneSettings,
    /// The anti-windup bleed τ (s) every candidate gets; `None` for the scenario's own law.
    pub anti_windup_time: Option<f64>,
    /// The largest |e_t| (m) after the transient a candidate's flat-edge run may have: the
    /// objective is one axis, and the tune must not buy it with the other ([`lag_limit`]);
    /// `None` for the scenario's own gains, which set it.
    pub lag_limit: Option<f64>,
    /// The edges of the burr seeds the prediction and the confirmation run
    /// ([`super::predict::seed_edges`]).
    pub edges: Vec<crate::model::edge::Edge>,
}

/// The max |z| a bound on it counts for a point (`None`: not counted). A held torque at its
/// limit leaves no feedback through that joint, the linearisation an open loop: out of contact
/// that is the approach at full torque, which the simulated runs judge (saturation, divergence),
/// so it is not counted; while cutting it fails, as max |z| = 2 at least, so the search moves
/// away. A radius that could not be computed (NaN) counts as unstable.
fn counted_radius(radius: f64, saturated: bool, out_of_contact: bool) -> Option<f64> {
    match (saturated, out_of_contact) {
        (true, true) => None,
        (true, false) => Some(radius.max(2.0)),
        _ if radius.is_nan() => Some(f64::INFINITY),
        _ => Some(radius),
    }
}

/// The tangential lag allowed: twice the scenario's own gains' largest |e_t| on the flat edge
/// after the transient, or 1 mm if that is more.
pub fn lag_limit(own_lag: f64) -> f64 {
    (2.0 * own_lag).max(1e-3)
}

/// One Λm of the box: the flat-edge loop and its operating points along the path.
pub(super) struct Family {
    pub lambda_factor: f64,
    pub flat: ClosedLoop,
    pub points: Vec<OperatingPoint>,
    pub trace: Trace,
}

impl<'a> Problem<'a> {
    /// The problem of tuning `scenario` for `implementation` over `space`: the scenario's own law
    /// (no anti-windup added), no lag limit.
    pub fn new(
        scenario: &'a Scenario,
        implementation: &'a Implementation,
        space: &'a Space,
        settings: &'a TuneSettings,
    ) -> Self {
        Problem {
            scenario,
            implementation,
            space,
            settings,
            anti_windup_time: None,
            lag_limit: None,
            edges: super::predict::seed_edges(scenario, settings.seeds),
        }
    }
}

impl Problem<'_> {
    /// The continuous closed loop and the implementation at `values`.
    pub fn candidate(&self, values: &[f64]) -> (ClosedLoop, Implementation) {
        let cl = self.scenario.closed_loop();
        let (mut c, imp) = self
            .space
            .apply(cl.controller(), self.implementation, values);
        if let Some(tau) = self.anti_windup_time {
            c = c.with_anti_windup(tau).unwrap_or(c);
        }
        let mut continuous = cl.clone().with_controller(c);
        continuous.implementation = None;
        (continuous, imp)
    }

    /// The box's Λm values' flat-edge runs with their operating points at `points` instants of
    /// the path, in the order of the box's factors.
    pub(super) fn families(&self, cl: &ClosedLoop, points: usize) -> Result<Vec<Family>, String> {
        let opts = self.scenario.options();
        let times = path_times(self.scenario.transient(), opts.t_end, points);
        let s0 = cl.physics_map_start();
        self.settings
            .uncertainty
            .lambda_factors()
            .par_iter()
            .map(|&f| {
                let mut g = cl.grinding().clone();
                g.removal_parameter *= f;
                let c = cl.clone().with_grinding(g);
                let mut last = String::new();
                for o in grid_attempts(opts) {
                    match operating_points(&c, &o, self.scenario.x0(), &times, (s0, s0 + 0.1)) {
                        Ok((flat, points, trace)) => {
                            return Ok(Family {
                                lambda_factor: f,
                                flat,
                                points,
                                trace,
                            })
                        }
                        Err(e) => last = e.to_string(),
                    }
                }
                Err(format!("the flat-edge run at Λm ×{f}: {last}"))
            })
            .collect()
    }

    /// The implementation with the inner loop's model p̂ scaled by `factor` on top of its own.
    pub(super) fn with_model_factor(
        &self,
        cl: &ClosedLoop,
        imp: &Implementation,
        factor: f64,
    ) -> Option<Implementation> {
        if factor == 1.0 {
            return Some(imp.clone());
        }
        let base = imp.model.clone().unwrap_or_else(|| cl.arm().clone());
        let mut i = imp.clone();
        i.model = Some(base.perturbed([factor - 1.0; 3], 0.0, 0.0).ok()?);
        Some(i)
    }

    /// The candidate at `values` with a path family of `points` instants: every constraint the
    /// linear analysis decides, and the prediction where they are all met (the search's cost of
    /// an infeasible candidate is its violation alone).
    pub fn evaluate(&self, values: &[f64], points: usize) -> Evaluation {
        self.evaluate_with(values, points, Predict::WhereFeasible)
    }

    /// [`Problem::evaluate`], predicting the objective always or only where the linear
    /// constraints are met.
    pub fn evaluate_with(&self, values: &[f64], points: usize, predict: Predict) -> Evaluation {
        let (cl, imp) = self.candidate(values);
        let mut ev = Evaluation {
            values: values.to_vec(),
            constraints: Vec::new(),
            prediction: None,
            lag_m: None,
            continuous_errors: None,
            failure: None,
        };
        let families = match self.families(&cl, points) {
            Ok(f) => f,
            Err(e) => {
                ev.failure = Some(e);
                return ev;
            }
        };
        let modes = mode_list(cl.controller().mode_names());
        // The gain margin on a grid inside its range at the result's density, at its ends in
        // the search ([`Problem::gain_margin`]).
        let steps = if points >= self.settings.certify_points {
            GAIN_MARGIN_STEPS
        } else {
            1
        };
        // Stability over the path × box × modes.
        let mut worst = (f64::NEG_INFINITY, String::new());
        let mut saturated_out = 0usize;
        for fam in &families {
            for pf in self.settings.uncertainty.p_factors() {
                let Some(i) = self.with_model_factor(&cl, &imp, pf) else {
                    continue;
                };
                let radii = saturation_along(&fam.flat, &i, &fam.points, &modes);
                for ((name, _), r) in modes.iter().zip(&radii) {
                    let out_of_contact = name.ends_with("out_of_contact");
                    for (k, &(rk, saturated)) in r.iter().enumerate() {
                        let Some(rk) = counted_radius(rk, saturated, out_of_contact) else {
                            saturated_out += 1;
                            continue;
                        };
                        if rk > worst.0 {
                            worst = (
                                rk,
                                format!(
                                    "t = {:.2} s, Λm ×{}, p̂ ×{}, {name}",
                                    fam.points[k].t, fam.lambda_factor, pf
                                ),
                            );
                        }
                    }
                }
            }
        }
        let limit = 1.0
            - self
                .settings
                .margin_for(imp.sample_period, self.scenario.options().t_end);
        ev.constraints.push(Constraint {
            name: "stability",
            what: format!(
                "max |z| over {} instants of the path, the box's corners and every mode{}",
                families.first().map_or(0, |f| f.points.len()),
                if saturated_out > 0 {
                    format!(
                        " ({saturated_out} out-of-contact points at a torque limit left to the \
                         simulation)"
                    )
                } else {
                    String::new()
                }
            ),
            value: worst.0,
            limit,
            margin: limit - worst.0,
            scale: 1.0 - limit,
            worst_at: worst.1,
        });
        // A torque at its limit on the flat edge opens the loop there: the linearisation would
        // see a loop without feedback (poles at z = 1), not a stable one.
        let t0 = self.scenario.transient();
        let (saturated, at) = families
            .iter()
            .map(|f| (saturated_after(&f.trace, t0), f.lambda_factor))
            .fold((0.0, 1.0), |a, b| if b.0 > a.0 { b } else { a });
        ev.constraints.push(Constraint {
            name: "flat_saturation",
            what: "time at a torque limit after the transient on the flat edge, s".into(),
            value: saturated,
            limit: 0.0,
            margin: -saturated,
            scale: 0.01,
            worst_at: format!("Λm ×{at}"),
        });
        let Some(nominal) = families.iter().find(|f| f.lambda_factor == 1.0) else {
            ev.failure = Some("no nominal Λm in the box".into());
            return ev;
        };
        ev.constraints
            .push(self.gain_margin(&nominal.flat, &imp, &nominal.points, &modes, steps));
        let fd = cl.controller().desired_force(0)[0];
        ev.continuous_errors = Some((
            rms_after(&nominal.trace, t0, |s| s.e_n),
            rms_after(&nominal.trace, t0, |s| s.f_n - fd),
        ));
        if predict == Predict::Always || ev.constraints.iter().all(Constraint::met) {
            match self.predict(&nominal.flat, &imp, &nominal.points, &nominal.trace) {
                Ok(p) => ev.prediction = Some(p),
                Err(e) => ev.failure = Some(format!("the prediction: {e}")),
            }
        }
        let lag = nominal
            .trace
            .samples
            .iter()
            .filter(|s| s.t >= t0)
            .map(|s| s.e_t.abs())
            .fold(0.0, f64::max);
        ev.lag_m = Some(lag);
        if let Some(limit) = self.lag_limit {
            ev.constraints.push(Constraint {
                name: "tangential_lag",
                what: "largest |e_t| after the transient on the flat edge, m".into(),
                value: lag,
                limit,
                margin: limit - lag,
                scale: limit,
                worst_at: "Λm ×1".into(),
            });
        }
        ev
    }

    /// The largest max |z| at the nominal box point over `points` and `modes` with gain `k` of
    /// the space scaled by `factor` (the operating point kept, its integrator rebalanced), and
    /// where; saturated out-of-contact points are left out as in the constraint.
    fn scaled_radius(
        &self,
        flat: &ClosedLoop,
        imp: &Implementation,
        points: &[OperatingPoint],
        modes: &[(String, ModeAt)],
        k: usize,
        factor: f64,
    ) -> (f64, String) {
        let v = &self.space.variables[k];
        let Target::Gain { mode, gain, .. } = v.target else {
            return (f64::NEG_INFINITY, String::new());
        };
        let scaled: Controller = flat.controller().with_gain_scaled(mode, gain, factor);
        let changed = flat.clone().with_controller(scaled);
        let mut worst = (f64::NEG_INFINITY, String::new());
        for (name, at) in modes {
            for op in points {
                let op2 = rebalanced(flat, &changed, op, at.branch, at.gain_mode);
                let (r, saturated) = radius_saturation_with(&changed, imp, &op2, *at)
                    .unwrap_or((f64::INFINITY, false));
                let Some(r) = counted_radius(r, saturated, name.ends_with("out_of_contact")) else {
                    continue;
                };
                if r > worst.0 {
                    worst = (
                        r,
                        format!("{} ×{:.3}, t = {:.2} s, {name}", v.name, factor, op.t),
                    );
                }
            }
        }
        worst
    }

    /// Each tuned gain's margins at `values` (dB, up and down): the factor at which the sampled
    /// loop at the nominal box point, over `points` instants and every mode, first loses Schur
    /// stability, scaling that gain alone upwards and downwards (bisection to 1e-3 in the log,
    /// searched to ×/÷ 100; `None`: stable to there).
    pub fn gain_margins(&self, values: &[f64], points: usize) -> Vec<GainMarginDb> {
        let (cl, imp) = self.candidate(values);
        let Ok(families) = self.families(&cl, points) else {
            return Vec::new();
        };
        let Some(nominal) = families.iter().find(|f| f.lambda_factor == 1.0) else {
            return Vec::new();
        };
        let modes = mode_list(cl.controller().mode_names());
        let gains: Vec<usize> = (0..self.space.len())
            .filter(|&k| matches!(self.space.variables[k].target, Target::Gain { .. }))
            .collect();
        gains
            .par_iter()
            .map(|&k| {
                let stable = |f: f64| {
                    is_stable(
                        self.scaled_radius(&nominal.flat, &imp, &nominal.points, &modes, k, f)
                            .0,
                    )
                };
                let side = |up: bool| {
                    let end = if up { 100.0 } else { 0.01 };
                    if !stable(1.0) {
                        return Some(0.0);
                    }
                    if stable(end) {
                        return None;
                    }
                    let f =
                        super::search::boundary(&stable, 1.0, end, 1e-3 * std::f64::consts::LN_10);
                    Some(20.0 * f.log10().abs())
                };
                GainMarginDb {
                    gain: self.space.variables[k].name.clone(),
                    up_db: side(true),
                    down_db: side(false),
                }
            })
            .collect()
    }

    /// Each tuned gain scaled alone by g^(j/steps) and g^(−j/steps), j = 1…`steps`, g the margin
    /// factor, at the nominal box point, every instant and mode: the largest max |z| (the
    /// operating point kept, its integrator rebalanced as the critical-gain search does). Limit:
    /// Schur stability. The search checks the ends (`steps` 1); the result the whole range on
    /// a grid of four steps a side (`steps` 4: 1.5 dB apart at 6 dB), so that a band of
    /// instability inside the range is not missed.
    fn gain_margin(
        &self,
        flat: &ClosedLoop,
        imp: &Implementation,
        points: &[OperatingPoint],
        modes: &[(String, ModeAt)],
        steps: usize,
    ) -> Constraint {
        let g = self.settings.gain_margin_factor();
        let jobs: Vec<(usize, f64)> = self
            .space
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v.target, Target::Gain { .. }))
            .flat_map(|(k, _)| {
                (1..=steps).flat_map(move |j| {
                    let f = g.powf(j as f64 / steps as f64);
                    [(k, f), (k, 1.0 / f)]
                })
            })
            .collect();
        let results: Vec<(f64, String)> = jobs
            .par_iter()
            .map(|&(k, factor)| self.scaled_radius(flat, imp, points, modes, k, factor))
            .collect();
        let worst = results
            .into_iter()
            .fold((f64::NEG_INFINITY, String::new()), |a, b| {
                if b.0 > a.0 {
                    b
                } else {
                    a
                }
            });
        let limit = 1.0 - crate::analysis::sampled::STABLE_MARGIN;
        Constraint {
            name: "gain_margin",
            what: format!(
                "max |z| with any one tuned gain scaled within ×/÷ {:.3} ({} dB{}), the path's \
                 instants, every mode",
                g,
                self.settings.gain_margin_db,
                if steps > 1 {
                    format!(", {steps} steps a side")
                } else {
                    ", at the ends".to_string()
                }
            ),
            value: worst.0,
            limit,
            margin: if is_stable(worst.0) {
                limit - worst.0
            } else {
                (limit - worst.0).min(-1e-12)
            },
            scale: self
                .settings
                .margin_for(imp.sample_period, self.scenario.options().t_end),
            worst_at: worst.1,
        }
    }
}
