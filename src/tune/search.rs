//! The search: argmin's particle swarm over the box of the decision variables (each candidate of
//! a generation costed in parallel), then Nelder–Mead from the best point found (the swarm's, or
//! the start if that is better). Seeded: the same seed gives the same points on any number of
//! threads, since the swarm draws its random numbers in one thread and a generation's costs are
//! collected in order.

use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error, Executor, Solver, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand_chacha::rand_core::SeedableRng;

/// What the search minimises, over points in its own coordinates.
pub trait Cost: Sync {
    /// The cost at `x`; finite, lower is better.
    fn cost(&self, x: &[f64]) -> f64;
}

impl<F: Fn(&[f64]) -> f64 + Sync> Cost for F {
    fn cost(&self, x: &[f64]) -> f64 {
        self(x)
    }
}

/// The search's budget and seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    pub particles: usize,
    /// The swarm's generations; Nelder–Mead then takes up to 4 × this many steps.
    pub iterations: u64,
    pub seed: u64,
    /// A wall-time budget (s) for each stage; `None`: none.
    pub time_budget_s: Option<f64>,
}

/// The best point found.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    pub best: Vec<f64>,
    pub cost: f64,
    /// The cost at the start.
    pub start_cost: f64,
    /// Cost evaluations made.
    pub evaluations: usize,
    /// Whether a stage stopped at the time budget, not at its iteration count.
    pub budget_reached: bool,
}

struct Counted<'a, C: Cost> {
    cost: &'a C,
    bounds: &'a (Vec<f64>, Vec<f64>),
    count: &'a AtomicUsize,
    progress: &'a (dyn Fn(usize) + Sync),
}

impl<C: Cost> CostFunction for Counted<'_, C> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        // Nelder–Mead is unbounded: a point outside the box is costed at its projection on it.
        let clamped: Vec<f64> = x
            .iter()
            .zip(self.bounds.0.iter().zip(&self.bounds.1))
            .map(|(&v, (&lo, &hi))| v.clamp(lo, hi))
            .collect();
        let c = self.cost.cost(&clamped);
        let n = self.count.fetch_add(1, Ordering::Relaxed) + 1;
        (self.progress)(n);
        Ok(if c.is_finite() { c } else { f64::MAX })
    }
}

/// The cost evaluations [`minimise`] makes at most with these settings and `n` variables.
pub fn evaluations_bound(s: &SearchSettings, n: usize) -> usize {
    1 + s.particles * (s.iterations as usize + 1) + (n + 1) + 4 * s.iterations as usize * (n + 2)
}

/// Minimises `cost` over the box `bounds` from `start` (inside it): the particle swarm, then
/// Nelder–Mead from the better of its best and `start` (an initial simplex of steps of 5 % of
/// each variable's range), the result clamped to the box. `progress` gets the number of
/// evaluations so far.
pub fn minimise(
    cost: &impl Cost,
    bounds: (Vec<f64>, Vec<f64>),
    start: &[f64],
    s: &SearchSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Found, String> {
    let count = AtomicUsize::new(0);
    let problem = |b| Counted {
        cost,
        bounds: b,
        count: &count,
        progress,
    };
    let start_cost =
        CostFunction::cost(&problem(&bounds), &start.to_vec()).map_err(|e| e.to_string())?;
    let swarm = ParticleSwarm::new(bounds.clone(), s.particles)
        .with_rng_generator(rand_chacha::ChaCha8Rng::seed_from_u64(s.seed));
    let res = budget(Executor::new(problem(&bounds), swarm), s.time_budget_s)
        .configure(|st| st.max_iters(s.iterations))
        .run()
        .map_err(|e| format!("the particle swarm failed: {e}"))?;
    let mut budget_reached = timed_out(res.state().get_termination_reason());
    let (mut best, mut best_cost) = match res.state().get_best_param() {
        Some(p) if res.state().get_best_cost() < start_cost => {
            (p.position.clone(), res.state().get_best_cost())
        }
        _ => (start.to_vec(), start_cost),
    };
    if !budget_reached {
        let simplex: Vec<Vec<f64>> = std::iter::once(best.clone())
            .chain((0..best.len()).map(|i| {
                let mut p = best.clone();
                let step = 0.05 * (bounds.1[i] - bounds.0[i]);
                p[i] = if p[i] + step <= bounds.1[i] {
                    p[i] + step
                } else {
                    p[i] - step
                };
                p
            }))
            .collect();
        let nm = NelderMead::new(simplex)
            .with_sd_tolerance(1e-6)
            .map_err(|e| e.to_string())?;
        let res = budget(Executor::new(problem(&bounds), nm), s.time_budget_s)
            .configure(|st| st.max_iters(4 * s.iterations))
            .run()
            .map_err(|e| format!("Nelder–Mead failed: {e}"))?;
        budget_reached = timed_out(res.state().get_termination_reason());
        if let Some(p) = res.state().get_best_param() {
            if res.state().get_best_cost() < best_cost {
                best = p.clone();
                best_cost = res.state().get_best_cost();
            }
        }
    }
    for (i, b) in best.iter_mut().enumerate() {
        *b = b.clamp(bounds.0[i], bounds.1[i]);
    }
    Ok(Found {
        best,
        cost: best_cost,
        start_cost,
        evaluations: count.load(Ordering::Relaxed),
        budget_reached,
    })
}

fn budget<O, S: Solver<O, I>, I: State>(
    e: Executor<O, S, I>,
    seconds: Option<f64>,
) -> Executor<O, S, I> {
    match seconds {
        Some(t) => e.timeout(std::time::Duration::from_secs_f64(t)),
        None => e,
    }
}

fn timed_out(reason: Option<&argmin::core::TerminationReason>) -> bool {
    matches!(reason, Some(argmin::core::TerminationReason::Timeout))
}

/// The boundary between a value where `stable` holds and one where it does not, by geometric
/// bisection to a relative width `rel` (both > 0): the last value where it holds (the sampled
/// analysis' own bisection, [`crate::analysis::sampled::bisect`]).
pub fn boundary(stable: &dyn Fn(f64) -> bool, good: f64, bad: f64, rel: f64) -> f64 {
    crate::analysis::sampled::bisect(&mut |x| stable(x), good, bad, rel)
}
