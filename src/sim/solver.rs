//! Integration of the closed loop with diffsol: Dormand–Prince 5(4) and stiff methods, the force
//! law's switching surfaces and the controller's mode switches located as events.

use std::cell::Cell;
use std::time::Instant;

use diffsol::{
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverStopReason, Vector,
};
use num_dual::Dual64;

use super::adaptive::{Adaptive, Rates, ESTIMATOR_ATOL_SCALE};
use super::closed_loop::{Aux, ClosedLoop, IMPULSE, STATES};
use super::dopri5::dopri5_tableau;
use super::stiction::{near_limit, Probe, Rule, Stiction};
use super::trace::{Sample, Trace};
use crate::control::{window_estimates, GainSchedule, ESTIMATOR_STATES, MIN_IMPULSE};
use crate::model::edge::Edge;
use crate::model::robot::FrictionModel;

pub use super::method::Method;

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerances per state are rtol × these scales: q 1e-4 rad, q̇ 1e-5 rad/s,
    /// ∫e_p 1e-5 m·s, ∫e_f 1e-2 N·s, impulses 1e-2 N·s.
    pub atol_scale: [f64; STATES],
    /// End time, s.
    pub t_end: f64,
    /// Output interval, s.
    pub output_interval: f64,
    /// Give up after this many accepted steps.
    pub max_steps: usize,
    /// Give up after this many events (a chattering surface the run cannot resolve).
    pub max_events: usize,
    /// Give up once the run has taken this much wall time, s ([`SimError::Budget`]); `None`,
    /// no limit. A sweep's `point_budget_s` sets it. The same run stops at another simulated
    /// time on another machine, so a run that reaches it is reported, never used.
    pub max_wall_time_s: Option<f64>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            method: Method::Dopri5,
            rtol: 1e-6,
            atol_scale: [1e-4, 1e-4, 1e-5, 1e-5, 1e-5, 1e-5, 1e-2, 1e-2, 1e-2, 1e-2],
            t_end: 10.0,
            output_interval: 1e-3,
            max_steps: 5_000_000,
            max_events: 200_000,
            max_wall_time_s: None,
        }
    }
}

/// Solver statistics of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SolverStats {
    pub steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
    pub jacobian_vector_products: usize,
    pub events: usize,
    /// Events by surface: [d = 0, v_n = 0, v_t = 0, mode switch, edge discontinuity, an
    /// adaptive plan's estimate becoming available, a joint's stick–slip transition].
    pub events_by_surface: [usize; 7],
    pub mode_switches: usize,
    pub wall_time_s: f64,
    /// With an adaptive plan: the estimates Λ̂m (m³/(s·N)) and μ̂ at the end of the run.
    pub estimates: Option<(f64, f64)>,
}

/// A run that could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The run could not be set up (before any time passed).
    #[error("the run cannot be set up: {message}")]
    Setup { message: String },
    #[error("the ODE solver failed at t = {t} s: {message}")]
    Solver { t: f64, message: String },
    #[error("the task Jacobian is singular at t = {t} s (a path through a singularity)")]
    Singular { t: f64 },
    #[error("more than {max} events by t = {t} s: the motion chatters on a switching surface")]
    EventStorm { t: f64, max: usize },
    /// The run spent its wall-time budget ([`SolverOptions::max_wall_time_s`]).
    #[error(
        "the run spent its wall-time budget of {} s by t = {} s (simulated)",
        crate::number::Num(*budget_s),
        crate::number::Num(*t)
    )]
    Budget { t: f64, budget_s: f64 },
    /// A sampled loop whose tracking error grew past a bound: unstable as implemented.
    #[error(
        "the loop is unstable as implemented: at t = {t} s the tracking error is \
         e_n = {e_n:.3e} m, e_t = {e_t:.3e} m, beyond {bound} m (see `deburr analyze` for the \
         growing mode)"
    )]
    Unstable {
        t: f64,
        e_n: f64,
        e_t: f64,
        bound: f64,
    },
}

/// Number of root functions besides the edge's discontinuities: d, v_n, v_t, mode switch.
const BASE_ROOTS: usize = 4;

/// Hysteresis bands of the force law's surfaces d = 0 (m), v_n = 0 and v_t = 0 (m/s): a
/// crossing is an event once the variable is this far beyond the surface, so a motion that
/// stays on a surface (v_n ≈ 0 while the plunge damping holds the tool) does not restart the
/// solver at every step. Across v_n = 0 and v_t = 0 the force is continuous (a kink), and within
/// the band it changes by at most 1.5e5 N·s/m × 1e-9 m/s = 1.5e-4 N.
const BAND: [f64; 3] = [1e-12, 1e-9, 1e-9];

/// Integrates the closed loop from `x0` at t = 0 and samples it every output interval: the
/// continuous loop of the thesis, or, when the closed loop has an implementation, the digital
/// loop ([`super::digital`]). `progress` is called with the simulated time now and then.
pub fn simulate(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    progress: &mut dyn FnMut(f64),
) -> Result<(Trace, SolverStats), SimError> {
    if let Some(imp) = &cl.implementation {
        if cl.adaptation.is_some() {
            return Err(SimError::Setup {
                message: "the adaptive plan runs in the continuous loop only, not with a digital \
                          implementation (docs/adaptive.md)"
                    .into(),
            });
        }
        return super::digital::simulate_digital(cl, imp, opts, x0, progress);
    }
    let started = Instant::now();
    let adaptive = match &cl.adaptation {
        Some(a) => Some(Adaptive {
            plan: *a,
            stock: Edge::new(a.stock, vec![]).map_err(|e| SimError::Setup {
                message: e.to_string(),
            })?,
            ready: Cell::new(false),
        }),
        None => None,
    };
    let n = STATES + adaptive.as_ref().map_or(0, |_| ESTIMATOR_STATES);
    let ctx = Ctx {
        cl,
        mode: Cell::new(0),
        mode_since: Cell::new(0.0),
        reset_integrators: Cell::new(false),
        rhs_evals: Cell::new(0),
        jvp_evals: Cell::new(0),
        singular_at: Cell::new(None),
        breaks: cl.edge.discontinuities(),
        side: Cell::new([false; 3]),
        adaptive,
        stiction: Some({
            let th = cl.arm.params().friction;
            let rule = match cl.friction {
                FrictionModel::StickSlip => Rule::Threshold,
                FrictionModel::Thesis => Rule::Filippov,
            };
            Stiction::new(rule, [th.th1, th.th2], &x0)
        }),
    };
    let nroots = ctx.stick_roots() + if ctx.stiction.is_some() { 2 } else { 0 };
    // The joints stiction holds at the start, and those it cannot, started, before the solver
    // first evaluates the roots.
    let mut x0 = x0;
    if let Some(st) = &ctx.stiction {
        let mut full = x0.to_vec();
        full.resize(n, 0.0);
        let y = st.settle(&full, &|y, stuck| ctx.probe(0.0, y, stuck));
        st.clear();
        x0.copy_from_slice(&y[..STATES]);
    }
    let atol: Vec<f64> = opts
        .atol_scale
        .iter()
        .chain(&ESTIMATOR_ATOL_SCALE[..n - STATES])
        .map(|s| s * opts.rtol)
        .collect();
    let build = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(opts.rtol)
        .atol(atol)
        .rhs_implicit(
            |x, _p, t, y| ctx.rhs(t, x, y),
            |x, _p, t, v, y| ctx.jvp(t, x, v, y),
        )
        .init(
            move |_p, _t, y| {
                y[..STATES].copy_from_slice(&x0);
                y[STATES..].iter_mut().for_each(|v| *v = 0.0);
            },
            n,
        )
        .root(|x, _p, t, g| ctx.roots(t, x, g), nroots)
        .reset(|x, _p, _t, y| {
            y.copy_from_slice(x);
            if ctx.reset_integrators.get() {
                y[4..IMPULSE].iter_mut().for_each(|z| *z = 0.0);
            }
            if let Some(st) = &ctx.stiction {
                st.apply(&mut y[..]);
            }
        })
        .build();
    let mut problem = build.map_err(|e| SimError::Setup {
        message: e.to_string(),
    })?;
    problem.ode_options.max_number_timesteps = opts.max_steps;
    problem.ode_options.max_error_test_failures = 100;
    let err = |e: diffsol::DiffsolError| SimError::Setup {
        message: e.to_string(),
    };
    let (trace, mut stats) = match opts.method {
        Method::Dopri5 => {
            let tab = dopri5_tableau();
            let state = problem.rk_state(&tab).map_err(err)?;
            drive(
                problem.explicit_rk_solver(state, tab).map_err(err)?,
                &ctx,
                opts,
                progress,
            )?
        }
        Method::Tsit45 => drive(problem.tsit45().map_err(err)?, &ctx, opts, progress)?,
        Method::Esdirk34 => drive(
            problem.esdirk34::<NalgebraLU<f64>>().map_err(err)?,
            &ctx,
            opts,
            progress,
        )?,
        Method::TrBdf2 => drive(
            problem.tr_bdf2::<NalgebraLU<f64>>().map_err(err)?,
            &ctx,
            opts,
            progress,
        )?,
        Method::Bdf => drive(
            problem.bdf::<NalgebraLU<f64>>().map_err(err)?,
            &ctx,
            opts,
            progress,
        )?,
    };
    stats.estimates = trace
        .samples
        .last()
        .and_then(|s| s.estimates)
        .map(|[l, mu]| (l, mu));
    stats.rhs_evaluations = ctx.rhs_evals.get();
    stats.jacobian_vector_products = ctx.jvp_evals.get();
    stats.wall_time_s = started.elapsed().as_secs_f64();
    Ok((trace, stats))
}

/// The shared, interior-mutable context of the closures: the discrete state and counters.
struct Ctx<'a> {
    cl: &'a ClosedLoop,
    mode: Cell<usize>,
    mode_since: Cell<f64>,
    reset_integrators: Cell<bool>,
    rhs_evals: Cell<usize>,
    jvp_evals: Cell<usize>,
    singular_at: Cell<Option<f64>>,
    breaks: Vec<f64>,
    /// For d, v_n, v_t: whether the variable is on the positive side of its surface.
    side: Cell<[bool; 3]>,
    adaptive: Option<Adaptive>,
    /// Under [`FrictionModel::StickSlip`], the joints' stick–slip phases; `None` under the
    /// thesis' friction.
    stiction: Option<Stiction>,
}

impl Ctx<'_> {
    /// Index of the first stick–slip root (the two come last).
    fn stick_roots(&self) -> usize {
        BASE_ROOTS + self.breaks.len() + usize::from(self.adaptive.is_some())
    }

    /// The joints stiction holds now.
    fn stuck(&self) -> [bool; 2] {
        self.stiction.as_ref().map_or([false; 2], |s| s.stuck())
    }

    /// The stick–slip rule's [`Probe`] at the full state `x` with the joints in `stuck` held.
    fn probe(&self, t: f64, x: &[f64], stuck: [bool; 2]) -> Option<Probe> {
        self.rhs_held(t, x, stuck).ok().map(|(dx, aux, _)| Probe {
            friction: aux.friction,
            qdd: nalgebra::Vector2::new(dx[2], dx[3]),
            near_limit: self.near_limit(&aux.tau_cmd),
        })
    }

    /// [`near_limit`] of the commanded torque (N·m) with this arm's limits and friction.
    fn near_limit(&self, tau_cmd: &nalgebra::Vector2<f64>) -> [bool; 2] {
        let arm = &self.cl.arm;
        let th = arm.params().friction;
        let lim = crate::model::robot::Manipulator::torque_limits(arm);
        near_limit(tau_cmd, [lim[0], lim[1]], [th.th1, th.th2])
    }

    /// The closed loop's right-hand side in the current mode at the full state `x` (the loop's
    /// states, then the estimator's with an adaptive plan), the joints in `stuck` held: with an
    /// adaptive plan that has its estimate, F_d is planned from it (eq. (4) of
    /// proofs/adaptive_estimation.md).
    fn rhs_held<T: crate::model::Scalar>(
        &self,
        t: f64,
        x: &[T],
        stuck: [bool; 2],
    ) -> Result<Rates<T>, super::closed_loop::RhsError> {
        let s: [T; STATES] = std::array::from_fn(|i| x[i]);
        let Some(a) = &self.adaptive else {
            let at = super::closed_loop::Eval {
                stuck,
                ..super::closed_loop::Eval::mode(self.mode.get())
            };
            let (dx, aux) = self.cl.rhs_at(t, &s, &at)?;
            return Ok((dx, aux, [T::zero(); ESTIMATOR_STATES]));
        };
        a.rates(self.cl, t, x, self.mode.get(), stuck)
    }

    /// [`Ctx::rhs_held`] with the joints stiction holds now.
    fn closed_loop_rhs<T: crate::model::Scalar>(
        &self,
        t: f64,
        x: &[T],
    ) -> Result<Rates<T>, super::closed_loop::RhsError> {
        self.rhs_held(t, x, self.stuck())
    }

    fn eval(&self, t: f64, x: &[f64]) -> Option<Rates<f64>> {
        match self.closed_loop_rhs(t, x) {
            Ok(r) => Some(r),
            Err(_) => {
                if self.singular_at.get().is_none() {
                    self.singular_at.set(Some(t));
                }
                None
            }
        }
    }

    fn rhs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        self.rhs_evals.set(self.rhs_evals.get() + 1);
        match self.eval(t, x) {
            Some((dx, _, de)) => {
                y[..STATES].copy_from_slice(&dx);
                let k = y.len() - STATES;
                y[STATES..].copy_from_slice(&de[..k]);
            }
            None => y.iter_mut().for_each(|v| *v = f64::NAN),
        }
    }

    /// J·v as the directional derivative of the right-hand side with a dual number. With an
    /// adaptive plan the Jacobian is block lower-triangular: the loop's rates are
    /// differentiated in the loop's states only, and F_d's dependence on the estimator's
    /// states is left out (docs/adaptive.md, "The adaptive plan"). That block only speeds up
    /// Newton's convergence, not the solution, which the error control sets
    /// (`adaptive::the_adaptive_loop_is_solved_alike_by_bdf_and_dopri5`); leaving it out makes
    /// the estimator's columns free, −v_e/T_f, instead of a dual evaluation each.
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], y: &mut [f64]) {
        self.jvp_evals.set(self.jvp_evals.get() + 1);
        let decay = self
            .adaptive
            .as_ref()
            .map_or(0.0, |a| -1.0 / a.plan.forgetting);
        for i in STATES..y.len() {
            y[i] = decay * v[i];
        }
        if v[..STATES].iter().all(|vi| *vi == 0.0) {
            y[..STATES].iter_mut().for_each(|yi| *yi = 0.0);
            return;
        }
        let mut s = [Dual64::from(0.0); STATES + ESTIMATOR_STATES];
        for (i, si) in s.iter_mut().enumerate().take(x.len()) {
            *si = Dual64::new(x[i], if i < STATES { v[i] } else { 0.0 });
        }
        match self.closed_loop_rhs(t, &s[..x.len()]) {
            Ok((dx, _, de)) => {
                for i in 0..STATES {
                    y[i] = dx[i].eps;
                }
                for i in STATES..y.len() {
                    y[i] += de[i - STATES].eps;
                }
            }
            Err(_) => y.iter_mut().for_each(|v| *v = f64::NAN),
        }
    }

    /// Root functions: d, v_n, v_t, the schedule's switching function, s − s_k at the edge's
    /// discontinuities.
    fn roots(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let Some((_, aux, _)) = self.eval(t, x) else {
            g.iter_mut().for_each(|v| *v = 1.0);
            return;
        };
        let side = self.side.get();
        let vals = [aux.depth, aux.v_n, aux.v_t];
        for i in 0..3 {
            // Hysteresis: a crossing counts once the variable is BAND[i] beyond the surface.
            g[i] = if side[i] {
                vals[i] + BAND[i]
            } else {
                vals[i] - BAND[i]
            };
        }
        g[3] = self.switch_function(t, &aux);
        for (k, b) in self.breaks.iter().enumerate() {
            g[BASE_ROOTS + k] = aux.s - b;
        }
        if let Some(a) = &self.adaptive {
            g[BASE_ROOTS + self.breaks.len()] = if a.ready.get() {
                1.0
            } else {
                x[STATES + 1] - MIN_IMPULSE
            };
        }
        if let Some(st) = &self.stiction {
            let k = self.stick_roots();
            let now = Probe {
                friction: aux.friction,
                qdd: nalgebra::Vector2::new(f64::NAN, f64::NAN),
                near_limit: self.near_limit(&aux.tau_cmd),
            };
            g[k..k + 2].copy_from_slice(&st.roots(x, &now, &|y, stuck| self.probe(t, y, stuck)));
        }
    }

    /// Position mode: F_n − threshold; force mode after the dwell: e_n − return_error; else 1.
    fn switch_function(&self, t: f64, aux: &Aux<f64>) -> f64 {
        match self.cl.controller.schedule() {
            Some(s) => match self.mode.get() {
                GainSchedule::POSITION => aux.f[0] - s.rule.threshold(),
                _ if t - self.mode_since.get() >= s.rule.min_dwell => {
                    aux.e[0] - s.rule.return_error
                }
                _ => 1.0,
            },
            None => 1.0,
        }
    }

    fn sample(&self, t: f64, x: &[f64]) -> Option<Sample> {
        let (_, aux, _) = self.eval(t, x)?;
        let estimates = match &self.adaptive {
            Some(a) if a.ready.get() => {
                Some(window_estimates(&std::array::from_fn(|i| x[STATES + i])))
            }
            _ => None,
        };
        let tau = [aux.tau[0], aux.tau[1]];
        Some(Sample {
            t,
            x: aux.y[0],
            y: aux.y[1],
            e_n: aux.e[0],
            e_t: aux.e[1],
            f_n: aux.f[0],
            f_t: aux.f[1],
            tau1: tau[0],
            tau2: tau[1],
            mode: self.mode.get(),
            depth: aux.depth,
            v_n: aux.v_n,
            v_t: aux.v_t,
            saturated: aux.saturated(),
            q: [x[0], x[1]],
            qd: [x[2], x[3]],
            impulse: [x[IMPULSE], x[IMPULSE + 1]],
            z: [x[4], x[5], x[6], x[7]],
            f_sensor: [aux.f[0], aux.f[1]],
            estimates,
        })
    }

    /// A mode switch due now, if the schedule asks for one.
    fn due_switch(&self, t: f64, x: &[f64]) -> Option<usize> {
        let Some(s) = self.cl.controller.schedule() else {
            return None;
        };
        let (_, aux, _) = self.eval(t, x)?;
        s.next_mode(
            self.mode.get(),
            t - self.mode_since.get(),
            aux.f[0],
            aux.e[0],
        )
    }
}

/// The event loop around one diffsol solver.
fn drive<'a, Eqn, S>(
    mut solver: S,
    ctx: &Ctx<'_>,
    opts: &SolverOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(Trace, SolverStats), SimError>
where
    Eqn: OdeEquations<T = f64, V = NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let mut stats = SolverStats::default();
    let n_out = (opts.t_end / opts.output_interval).round() as usize;
    let mut samples = Vec::with_capacity(n_out + 1);
    let mut next_out = 0usize;
    let n = solver.state().y.len();
    let mut buf = NalgebraVec::zeros(n, Default::default());
    let fail = |t: f64, e: diffsol::DiffsolError| match ctx.singular_at.get() {
        Some(ts) => SimError::Singular { t: ts },
        None => SimError::Solver {
            t,
            message: e.to_string(),
        },
    };

    // Initial mode from the initial state (a run may start above a switching threshold).
    let x0: Vec<f64> = solver.state().y.batch_as_slice(0).to_vec();
    if let Some((_, aux, _)) = ctx.eval(0.0, &x0) {
        ctx.side
            .set([aux.depth > 0.0, aux.v_n > 0.0, aux.v_t > 0.0]);
    }
    if let Some(m) = ctx.due_switch(0.0, &x0) {
        ctx.mode.set(m);
    }
    let next_stop = |ctx: &Ctx<'_>, now: f64| -> f64 {
        let mut stop = opts.t_end;
        if let Some(s) = ctx.cl.controller.schedule() {
            if ctx.mode.get() == GainSchedule::FORCE {
                let expiry = ctx.mode_since.get() + s.rule.min_dwell;
                if expiry > now + 1e-12 && expiry < stop {
                    stop = expiry;
                }
            }
        }
        stop
    };
    let mut stop = next_stop(ctx, 0.0);
    let t0 = solver.state().t;
    if stop > t0 {
        solver.set_stop_time(stop).map_err(|e| fail(t0, e))?;
    }
    let mut last_progress = 0.0;
    let started = Instant::now();

    loop {
        let t_prev = solver.state().t;
        if let Some(budget_s) = opts.max_wall_time_s {
            if stats.steps % 256 == 0 && started.elapsed().as_secs_f64() > budget_s {
                return Err(SimError::Budget {
                    t: t_prev,
                    budget_s,
                });
            }
        }
        let reason = solver.step().map_err(|e| fail(t_prev, e))?;
        let (t_now, at_event) = match reason {
            OdeSolverStopReason::InternalTimestep => (solver.state().t, None),
            OdeSolverStopReason::RootFound(t_root, idx) => (t_root, Some(idx)),
            OdeSolverStopReason::TstopReached => (solver.state().t, None),
        };
        stats.steps += 1;
        // Outputs up to t_now, from the step's dense output.
        while next_out <= n_out {
            let t_out = next_out as f64 * opts.output_interval;
            if t_out > t_now + 1e-12 * opts.t_end.max(1.0) {
                break;
            }
            let t_eval = t_out.min(solver.state().t).max(t_prev.min(t_out));
            if t_out <= solver.state().t {
                solver
                    .interpolate_inplace(t_eval, &mut buf)
                    .map_err(|e| fail(t_eval, e))?;
            } else {
                buf.copy_from(&solver.state().y.clone());
            }
            if let Some(s) = ctx.sample(t_out, buf.batch_as_slice(0)) {
                samples.push(s);
            }
            next_out += 1;
        }
        let at_stop = matches!(reason, OdeSolverStopReason::TstopReached)
            || (at_event.is_some() && (t_now - stop).abs() <= 1e-12 * opts.t_end.max(1.0));
        if at_event.is_some() || at_stop {
            if let Some(idx) = at_event {
                stats.events += 1;
                if stats.events > opts.max_events {
                    return Err(SimError::EventStorm {
                        t: t_now,
                        max: opts.max_events,
                    });
                }
                solver.state_mut_back(t_now).map_err(|e| fail(t_now, e))?;
                let edge_roots = BASE_ROOTS + ctx.breaks.len();
                let stick_roots = ctx.stick_roots();
                stats.events_by_surface[if idx < edge_roots {
                    idx.min(BASE_ROOTS)
                } else if idx < stick_roots {
                    BASE_ROOTS + 1
                } else {
                    BASE_ROOTS + 2
                }] += 1;
                if let (Some(st), true) = (&ctx.stiction, idx >= stick_roots) {
                    let y: Vec<f64> = solver.state().y.batch_as_slice(0).to_vec();
                    st.event(&y, idx - stick_roots, &|y, stuck| {
                        ctx.probe(t_now, y, stuck)
                    });
                }

                if let (Some(a), true) = (&ctx.adaptive, idx == edge_roots) {
                    a.ready.set(true);
                }
                if idx < 3 {
                    let mut side = ctx.side.get();
                    side[idx] = !side[idx];
                    ctx.side.set(side);
                }
                if std::env::var_os("DEBURR_TRACE_EVENTS").is_some() {
                    eprintln!("event {idx} at t = {t_now:.12e}");
                }
            }
            if t_now >= opts.t_end * (1.0 - 1e-14) {
                break;
            }
            let y: Vec<f64> = solver.state().y.batch_as_slice(0).to_vec();
            ctx.reset_integrators.set(false);
            // A mode switch due now: at the schedule's root, or when the dwell has expired.
            if let Some(m) = ctx.due_switch(t_now, &y) {
                switch_mode(ctx, m, t_now, &mut stats);
            }
            // Any joint the event or the switch leaves at or past its stick–slip surface, at
            // the state the reset makes.
            if let Some(st) = &ctx.stiction {
                let mut y = y;
                if ctx.reset_integrators.get() {
                    y[4..IMPULSE].iter_mut().for_each(|z| *z = 0.0);
                }
                st.settle(&y, &|y, stuck| ctx.probe(t_now, y, stuck));
            }
            solver.apply_reset().map_err(|e| fail(t_now, e))?;
            ctx.reset_integrators.set(false);
            if let Some(st) = &ctx.stiction {
                st.clear();
            }
            stop = next_stop(ctx, t_now);
            if stop > t_now {
                solver.set_stop_time(stop).map_err(|e| fail(t_now, e))?;
            }
        }
        if t_now - last_progress >= 0.1 {
            progress(t_now);
            last_progress = t_now;
        }
    }
    let st = solver.get_statistics();
    stats.steps = st.number_of_steps;
    stats.rejected_steps = st.number_of_error_test_failures;
    Ok((Trace::new(&ctx.cl.controller, samples), stats))
}

fn switch_mode(ctx: &Ctx<'_>, mode: usize, t: f64, stats: &mut SolverStats) {
    ctx.mode.set(mode);
    ctx.mode_since.set(t);
    if let Some(s) = ctx.cl.controller.schedule() {
        ctx.reset_integrators.set(s.rule.reset_integrators);
    }
    stats.mode_switches += 1;
}
