//! Integration of the closed loop with diffsol: Dormand–Prince 5(4) and stiff methods, the force
//! law's switching surfaces and the controller's mode switches located as events.

use std::cell::{Cell, RefCell};
use std::time::Instant;

use diffsol::{
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverStopReason, Vector,
};

use super::adaptive::{Adaptive, ESTIMATOR_ATOL_SCALE};
use super::closed_loop::{ClosedLoop, IMPULSE, STATES, Z};
use super::dopri5::dopri5_tableau;
use super::run_context::Ctx;
use super::stiction::{Rule, Stiction};
use super::trace::Trace;
use crate::control::{GainSchedule, ESTIMATOR_STATES};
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
    /// Give up after this many accepted steps (the continuous loop: in the run; a digital loop:
    /// within one sample period).
    pub max_steps: usize,
    /// A digital loop: give up after this many accepted steps in the whole run; `None`, no
    /// limit beyond `max_steps` per sample. The benchmark sets it (docs/benchmark.md, "Cells
    /// and runs"), so that a run stops at the same simulated time on every machine.
    pub max_run_steps: Option<usize>,
    /// Give up after this many events (a chattering surface the run cannot resolve).
    pub max_events: usize,
    /// Give up once the run has taken this much wall time, s ([`SimError::Budget`]); `None`,
    /// no limit. A sweep's `point_budget_s` sets it. The same run stops at another simulated
    /// time on another machine, so a run that reaches it is reported, never used.
    pub max_wall_time_s: Option<f64>,
}

/// The most output samples a run may hold (about 200 bytes each): bounded before a run asks
/// for memory it cannot have.
pub const MAX_OUTPUT_SAMPLES: usize = 1_000_000;

/// Steps per simulated second of the stiffest built-in scenarios (simulations 1 and 3: about
/// 47 000 steps in 10 s, most of them after contact re-entries).
pub const STIFF_STEPS_PER_SECOND: usize = 5_000;

/// The longest run a scenario may ask for, s: the default step budget (5 000 000) at
/// [`STIFF_STEPS_PER_SECOND`]. (The thesis' runs are 10 s.)
pub const MAX_DURATION: f64 = 1000.0;

impl SolverOptions {
    /// Options with `method` at relative tolerance `rtol` (in the method's range,
    /// [`Method::check_rtol`]) to `t_end` (s, finite and > 0), output every `output_interval`
    /// (s, > 0, at most `t_end`, at most [`MAX_OUTPUT_SAMPLES`] samples), the rest the defaults.
    /// An error names the field (`rtol`, `duration`, `output_interval`), its value and the rule.
    pub fn new(
        method: Method,
        rtol: f64,
        t_end: f64,
        output_interval: f64,
    ) -> Result<Self, crate::error::Invalid> {
        use crate::error::Invalid;
        let rtol = method
            .check_rtol(rtol)
            .map_err(|rule| Invalid::new("rtol", rtol, rule))?;
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(Invalid::new("duration", t_end, "must be finite and > 0"));
        }
        if t_end > MAX_DURATION {
            return Err(Invalid::new(
                "duration",
                crate::number::Num(t_end),
                format!(
                    "must be at most {} s: longer runs cannot finish within the solver's {} \
                     steps at the stiff scenarios' {} steps per simulated second",
                    crate::number::Num(MAX_DURATION),
                    SolverOptions::default().max_steps,
                    STIFF_STEPS_PER_SECOND
                ),
            ));
        }
        if !(output_interval.is_finite() && output_interval > 0.0) {
            return Err(Invalid::new(
                "output_interval",
                output_interval,
                "must be finite and > 0",
            ));
        }
        if output_interval > t_end {
            return Err(Invalid::new(
                "output_interval",
                output_interval,
                "must not exceed duration",
            ));
        }
        let samples = t_end / output_interval;
        if !(samples <= MAX_OUTPUT_SAMPLES as f64) {
            return Err(Invalid::new(
                "output_interval",
                output_interval,
                format!(
                    "duration / output_interval = {} s / {} s = {samples:.3e} output samples, \
                     at most {MAX_OUTPUT_SAMPLES}: raise output_interval or shorten duration",
                    crate::number::Num(t_end),
                    crate::number::Num(output_interval)
                ),
            ));
        }
        Ok(SolverOptions {
            method,
            rtol,
            t_end,
            output_interval,
            ..SolverOptions::default()
        })
    }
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
            max_run_steps: None,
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
    /// Digital loop: the samples at which the controller's torque-step limit held a joint's
    /// command back (`control::Law::torque_step_limit`).
    pub torque_step_limited: usize,
    /// Digital loop with inertia estimation: the inner loop's identified model at the end.
    pub inertia: Option<InertiaReport>,
}

/// The inner loop's identified arm model at the end of a digital run
/// (`control::InertiaEstimator`).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct InertiaReport {
    /// θ̂ = [p̂1, p̂2, p̂3 (kg·m²), tĥ1, tĥ2 (N·m)].
    pub estimate: [f64; 5],
    /// √P_ii, in θ's units.
    pub standard_deviation: [f64; 5],
    /// Samples whose regression updated θ̂.
    pub updates: usize,
    /// Updates refused at the bound or for an indefinite M̂.
    pub rejected: usize,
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
        "the run spent its wall-time budget of {} s by t = {:.3} s (simulated): stopped",
        crate::number::Num(*budget_s),
        t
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
pub(super) const BASE_ROOTS: usize = 4;

/// The digital loop of `cl` (which must have an implementation) with the force law held on
/// `branch` of (2.17) whatever the state: a contact mode's model run in time, to check its
/// sampled-data linearisation against (tests/suite/sampled_data.rs). Not a simulation of the
/// process: the real force law switches branches.
pub fn simulate_held(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    branch: crate::model::grinding::Branch,
    progress: &mut dyn FnMut(f64),
) -> Result<(Trace, SolverStats), SimError> {
    let Some(imp) = &cl.implementation else {
        return Err(SimError::Setup {
            message: "a held branch runs the digital loop: give the loop an implementation".into(),
        });
    };
    super::digital::simulate_digital(cl, imp, opts, x0, Some(branch), progress)
}

/// Integrates the closed loop from `x0` at t = 0 and samples it every output interval: the
/// continuous loop of the thesis, or, when the closed loop has an implementation, the digital
/// loop ([`super::digital`]). `progress` is called with the simulated time now and then.
pub fn simulate(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    progress: &mut dyn FnMut(f64),
) -> Result<(Trace, SolverStats), SimError> {
    // A loop built by hand (the scenario builder refuses it) whose controller commands joint
    // positions on an arm without a servo: said as it is, not as a singular Jacobian.
    if cl.controller.actuation() == crate::control::Actuation::JointServo && cl.servo.is_none() {
        return Err(SimError::Setup {
            message: super::RhsError::NoServo.to_string(),
        });
    }
    if let Some(imp) = &cl.implementation {
        if cl.adaptation.is_some() {
            return Err(SimError::Setup {
                message: "the adaptive plan runs in the continuous loop only, not with a digital \
                          implementation (docs/adaptive.md)"
                    .into(),
            });
        }
        return super::digital::simulate_digital(cl, imp, opts, x0, None, progress);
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
        last: (!opts.method.is_implicit() && adaptive.is_none()).then(|| RefCell::new(None)),
        adaptive,
        stiction: {
            let th = cl.arm.params().friction;
            let rule = match cl.friction {
                FrictionModel::StickSlip => Rule::Threshold,
                FrictionModel::Thesis => Rule::Filippov,
            };
            Stiction::new(rule, [th.th1, th.th2], &x0)
        },
    };
    let nroots = ctx.stick_roots() + 2;
    // The joints stiction holds at the start, and those it cannot, started, before the solver
    // first evaluates the roots.
    let mut x0 = x0;
    {
        let mut full = x0.to_vec();
        full.resize(n, 0.0);
        let y = ctx
            .stiction
            .settle(&full, &|y, stuck| ctx.probe(0.0, y, stuck));
        ctx.stiction.clear();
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
                y[Z..IMPULSE].iter_mut().for_each(|z| *z = 0.0);
            }
            ctx.stiction.apply(&mut y[..]);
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
                if idx >= stick_roots {
                    let y: Vec<f64> = solver.state().y.batch_as_slice(0).to_vec();
                    ctx.stiction.event(&y, idx - stick_roots, &|y, stuck| {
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
            {
                let mut y = y;
                if ctx.reset_integrators.get() {
                    y[Z..IMPULSE].iter_mut().for_each(|z| *z = 0.0);
                }
                ctx.stiction
                    .settle(&y, &|y, stuck| ctx.probe(t_now, y, stuck));
            }
            solver.apply_reset().map_err(|e| fail(t_now, e))?;
            ctx.reset_integrators.set(false);
            ctx.stiction.clear();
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
