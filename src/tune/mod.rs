//! Certified gain tuning, `deburr tune` (docs/tuning.md; proofs/sampled_force_feedback.md for
//! what bounds the gains): the controller's named gains (and the sensor's cut-off) searched in
//! log coordinates for the best contour accuracy or force regulation the implementation allows,
//! subject to the sampled loop being stable with a margin along the whole path, over an
//! uncertainty box of Λm and p̂, in every contact and gain mode, with a gain margin on every
//! tuned gain; the best candidates then simulated through the digital loop over seeds, and the
//! result certified with exact discrete Lyapunov certificates.
//!
//! Data flow: `space` (the variables) → `evaluate` (a candidate's linear constraints and
//! prediction) → `search` (argmin's swarm and Nelder–Mead over the penalised cost) → `confirm`
//! (the digital loop over seeds) → `certify` (exact certificates at the result).

mod certify;
mod confirm;
mod evaluate;
mod predict;
mod report;
mod search;
mod settings;
mod space;

use std::sync::Mutex;

pub use certify::{Certification, PointCertificate};
pub use confirm::{SeedRun, Simulated};
pub use evaluate::{Constraint, Evaluation, GainMarginDb, Predict, Problem};
pub use predict::{objective_of, seed_edges, Prediction};
pub use report::{figures, markdown, tuned_file};
pub use search::{boundary, evaluations_bound, minimise, Cost, Found, SearchSettings};
pub use settings::{
    parse_range, Objective, TuneSettings, UncertaintyBox, BOX_PARAMETERS, DEFAULT_WEIGHT,
    OBJECTIVES,
};
pub use space::{gain_name, sensor_cutoff, Space, Target, Variable};

use crate::analysis::sampled::{along_path, path_times, AlongPath, PATH_POINTS};
use crate::error::Invalid;
use crate::scenario::Scenario;
use crate::sim::Implementation;

/// Why a tune could not be made (an infeasible search is not an error: it is the answer).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// A setting or the scenario breaks a rule.
    #[error(transparent)]
    Invalid(#[from] Invalid),
    /// The scenario's own gains could not be evaluated (its run to the operating points failed).
    #[error("{scenario}: the scenario's own gains could not be evaluated: {reason}")]
    Start { scenario: String, reason: String },
    /// The optimiser failed.
    #[error("{scenario}: the search failed: {reason}")]
    Search { scenario: String, reason: String },
}

/// One candidate: its values, the linear analysis' constraints and prediction at the
/// certificate's density, and its simulation over the seeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    pub values: Vec<f64>,
    pub evaluation: Evaluation,
    pub simulated: Simulated,
}

impl Candidate {
    /// Every constraint met, linear and simulated.
    pub fn feasible(&self) -> bool {
        self.evaluation.feasible() && self.simulated.feasible()
    }
}

/// A tune's answer.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Tuning {
    pub scenario: String,
    pub settings: TuneSettings,
    pub space: Space,
    /// The scenario's own gains, assessed as the result is.
    pub start: Candidate,
    /// The tuned gains: of the [`CONFIRMED_CANDIDATES`] best by the prediction, the one with the
    /// best simulated objective among those that met every constraint; `None` if none did.
    pub result: Option<Candidate>,
    /// The candidates confirmed and rejected, with the constraint that failed.
    pub rejected: Vec<(Vec<f64>, String)>,
    /// The result's certificate.
    pub certification: Option<Certification>,
    /// When no candidate met the linear constraints: the one that came closest, as the search
    /// evaluated it.
    pub closest: Option<Evaluation>,
    /// The sampled loop along the path (analyze's 21 instants), every mode's largest max |z|,
    /// at the scenario's gains and at the tuned ones.
    pub along_path_before: Option<AlongPath>,
    pub along_path_after: Option<AlongPath>,
    /// Each tuned gain's margins at the result, dB, scaled alone up and down to the boundary.
    pub gain_margins: Vec<GainMarginDb>,
    /// The search's cost evaluations, and whether it stopped at its time budget.
    pub evaluations: usize,
    pub budget_reached: bool,
}

/// How far a tune has got: evaluations of the search (of at most `of`), then a stage's name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    Search { done: usize, of: usize },
    Stage(&'static str),
}

/// The cost of a candidate that could not be evaluated (a run failed): above every infeasible
/// one's, so that the search moves from failures toward violations and from those toward
/// feasible points. (When failures cost less than a large violation, sim1 with a 200 Hz sensor
/// drew the whole swarm into gains whose flat-edge runs fail.)
pub const FAILED_COST: f64 = 1e15;

/// The penalised cost of one evaluation: a failure [`FAILED_COST`]; an infeasible point
/// 10³ (1 + its violation), at most FAILED_COST/10; a feasible one its objective relative to
/// `reference` (the start's: ≈ 1).
fn penalised(ev: &Evaluation, objective: Objective, reference: (f64, f64)) -> f64 {
    if ev.failure.is_some() {
        return FAILED_COST;
    }
    match ev.prediction {
        Some(p) if ev.feasible() => {
            let own = objective_of(objective, reference, reference).max(1e-300);
            objective_of(objective, (p.rms_e_n_m, p.rms_force_error_n), reference) / own
        }
        _ if ev.feasible() => FAILED_COST,
        _ => (1e3 * (1.0 + ev.violation())).min(0.1 * FAILED_COST),
    }
}

/// Candidates confirmed at most, best first, before a tune gives up.
pub const CONFIRMED_CANDIDATES: usize = 4;

/// Tunes the scenario `sc` for the implementation `imp` (docs/tuning.md). `progress` hears the
/// search's evaluations and each later stage.
pub fn tune(
    sc: &Scenario,
    imp: &Implementation,
    settings: &TuneSettings,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Tuning, TuneError> {
    settings.validate()?;
    if sc.closed_loop().adaptation().is_some() {
        return Err(Invalid::new(
            "controller.adaptation",
            "(present)",
            "an adaptive plan runs in the continuous loop only: tune the scenario without it",
        )
        .into());
    }
    let space = Space::of(sc.closed_loop().controller(), imp, settings)?;
    if let Some(tau) = settings.anti_windup_time {
        if sc
            .closed_loop()
            .controller()
            .with_anti_windup(tau)
            .is_none()
        {
            return Err(Invalid::new(
                "--anti-windup",
                tau.to_string(),
                format!(
                    "the {} controller has no force integrator to bleed",
                    sc.closed_loop().controller().kind()
                ),
            )
            .into());
        }
    }
    // The scenario's own gains as the scenario has them; the candidates with the anti-windup.
    let own = Problem::new(sc, imp, &space, settings);
    let start_values = space.values(&space.start());
    progress(Progress::Stage("the scenario's own gains"));
    let start_eval = own.evaluate_with(&start_values, settings.search_points, Predict::Always);
    let problem = Problem {
        anti_windup_time: settings.anti_windup_time,
        lag_limit: start_eval.lag_m.map(evaluate::lag_limit),
        edges: own.edges.clone(),
        ..own
    };
    // The objective's scale: the own gains' prediction, or where their digital run fails (gains
    // that do not survive the implementation, the reason to tune) their continuous flat-edge
    // errors.
    let reference = match (start_eval.prediction, start_eval.continuous_errors) {
        (Some(p), _) => (p.rms_e_n_m, p.rms_force_error_n),
        (None, Some(c)) => c,
        (None, None) => {
            return Err(TuneError::Start {
                scenario: sc.name().into(),
                reason: start_eval.failure.unwrap_or_default(),
            })
        }
    };
    let seen: Mutex<Vec<(Vec<f64>, f64)>> = Mutex::new(Vec::new());
    let cost = |x: &[f64]| {
        let values = space.values(x);
        let ev = problem.evaluate(&values, settings.search_points);
        let c = penalised(&ev, settings.objective, reference);
        seen.lock().expect("not poisoned").push((values, c));
        c
    };
    let search = SearchSettings {
        particles: settings.particles,
        iterations: settings.iterations as u64,
        seed: settings.seed,
        time_budget_s: settings.time_budget_s,
    };
    let of = evaluations_bound(&search, space.len());
    let found = minimise(&cost, space.bounds(), &space.start(), &search, &|done| {
        progress(Progress::Search { done, of })
    })
    .map_err(|reason| TuneError::Search {
        scenario: sc.name().into(),
        reason,
    })?;
    // The feasible points seen, best first; ties by value so that the order is the same
    // whatever order the threads finished in.
    let mut seen = seen.into_inner().expect("not poisoned");
    seen.sort_by(|a, b| a.1.total_cmp(&b.1).then_with(|| cmp_values(&a.0, &b.0)));
    seen.dedup_by(|a, b| a.0 == b.0);
    let closest = seen
        .first()
        .filter(|(_, c)| *c >= 1e3)
        .map(|(v, _)| problem.evaluate(v, settings.search_points));
    seen.retain(|(_, c)| *c < 1e3);
    progress(Progress::Stage("the scenario's own gains simulated"));
    let own = Problem {
        lag_limit: problem.lag_limit,
        ..own
    };
    let start = Candidate {
        values: start_values.clone(),
        evaluation: own.evaluate_with(&start_values, settings.certify_points, Predict::Always),
        simulated: own.simulate(&start_values, settings.seeds),
    };
    // The best candidates by the prediction, each confirmed along the dense path and simulated;
    // of those that pass, the best by the simulated objective (the prediction's burrs are a
    // describing function, the simulation has the loop itself).
    let mut rejected = Vec::new();
    let mut confirmed: Vec<Candidate> = Vec::new();
    for (values, _) in seen.into_iter().take(CONFIRMED_CANDIDATES) {
        progress(Progress::Stage(
            "a candidate confirmed along the dense path and simulated",
        ));
        let evaluation = problem.evaluate(&values, settings.certify_points);
        if !evaluation.feasible() {
            rejected.push((
                values,
                first_failure(&evaluation.constraints, &evaluation.failure),
            ));
            continue;
        }
        let simulated = problem.simulate(&values, settings.seeds);
        if !simulated.feasible() {
            rejected.push((values, first_failure(&simulated.constraints, &None)));
            continue;
        }
        confirmed.push(Candidate {
            values,
            evaluation,
            simulated,
        });
    }
    let simulated_reference = (start.simulated.rms_e_n_m, start.simulated.rms_force_error_n);
    let simulated_objective = |c: &Candidate| {
        objective_of(
            settings.objective,
            (c.simulated.rms_e_n_m, c.simulated.rms_force_error_n),
            simulated_reference,
        )
    };
    let result = confirmed
        .into_iter()
        .enumerate()
        .min_by(|(i, a), (j, b)| {
            simulated_objective(a)
                .total_cmp(&simulated_objective(b))
                .then(i.cmp(j))
        })
        .map(|(_, c)| c);
    let certification = match &result {
        Some(r) => {
            progress(Progress::Stage("the result certified"));
            Some(
                problem
                    .certify(&r.values, settings.certify_points)
                    .map_err(|reason| TuneError::Start {
                        scenario: sc.name().into(),
                        reason,
                    })?,
            )
        }
        None => None,
    };
    let path = |p: &Problem<'_>, values: &[f64]| {
        let (cl, i) = p.candidate(values);
        let t_end = sc.options().t_end;
        along_path(
            &cl,
            &i,
            sc.options(),
            sc.x0(),
            &path_times(sc.transient(), t_end, PATH_POINTS),
        )
        .ok()
    };
    let along_path_before = path(&own, &start_values);
    let gain_margins = match &result {
        Some(r) => {
            progress(Progress::Stage("the result's gain margins"));
            problem.gain_margins(&r.values, settings.certify_points)
        }
        None => Vec::new(),
    };
    let along_path_after = result.as_ref().and_then(|r| path(&problem, &r.values));
    Ok(Tuning {
        gain_margins,
        along_path_before,
        along_path_after,
        scenario: sc.name().into(),
        settings: settings.clone(),
        space,
        start,
        result,
        rejected,
        certification,
        closest,
        evaluations: found.evaluations,
        budget_reached: found.budget_reached,
    })
}

/// The scenario's own gains checked as a tune checks its result (every linear constraint at
/// `settings.certify_points` instants, the tangential lag left out: it is relative to the gains a
/// tune started from): how a tuned file is re-verified from disk.
pub fn check(
    sc: &Scenario,
    imp: &Implementation,
    settings: &TuneSettings,
) -> Result<Evaluation, TuneError> {
    settings.validate()?;
    let space = Space::of(sc.closed_loop().controller(), imp, settings)?;
    let problem = Problem::new(sc, imp, &space, settings);
    Ok(problem.evaluate(&space.values(&space.start()), settings.certify_points))
}

fn cmp_values(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or(std::cmp::Ordering::Equal)
}

fn first_failure(constraints: &[Constraint], failure: &Option<String>) -> String {
    if let Some(f) = failure {
        return f.clone();
    }
    constraints
        .iter()
        .find(|c| !c.met())
        .map(|c| {
            format!(
                "{}: {} = {} > {} ({})",
                c.name, c.what, c.value, c.limit, c.worst_at
            )
        })
        .unwrap_or_default()
}
