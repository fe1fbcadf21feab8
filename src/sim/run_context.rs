//! The context of one continuous run (`super::solver::simulate`): the closed loop, its
//! discrete state (controller mode, contact sides, stuck joints) and counters, shared by the
//! solver's closures through interior mutability, and what they evaluate from it: the
//! right-hand side with an adaptive plan's estimator, the root functions of the events (contact
//! surfaces, mode switches, edge discontinuities, stick–slip), the output samples, the schedule's
//! switches.

use std::cell::{Cell, RefCell};

use num_dual::Dual64;

use super::adaptive::{Adaptive, Rates};
use super::closed_loop::{Aux, ClosedLoop, IMPULSE, STATES};
use super::closed_loop::{StateView, Q, QD};
use super::solver::BASE_ROOTS;
use super::stiction::{near_limit, Now, Probe, Stiction};
use super::trace::{Outputs, Sample};
use crate::control::{window_estimates, GainSchedule, ESTIMATOR_STATES, MIN_IMPULSE};

/// Hysteresis bands of the force law's surfaces d = 0 (m), v_n = 0 and v_t = 0 (m/s): a
/// crossing is an event once the variable is this far beyond the surface, so a motion that
/// stays on a surface (v_n ≈ 0 while the plunge damping holds the tool) does not restart the
/// solver at every step. Across v_n = 0 and v_t = 0 the force is continuous (a kink), and within
/// the band it changes by at most 1.5e5 N·s/m × 1e-9 m/s = 1.5e-4 N.
const BAND: [f64; 3] = [1e-12, 1e-9, 1e-9];

/// The shared, interior-mutable context of the closures: the discrete state and counters.
pub(super) struct Ctx<'a> {
    pub(super) cl: &'a ClosedLoop,
    pub(super) mode: Cell<usize>,
    pub(super) mode_since: Cell<f64>,
    pub(super) reset_integrators: Cell<bool>,
    pub(super) rhs_evals: Cell<usize>,
    pub(super) jvp_evals: Cell<usize>,
    pub(super) singular_at: Cell<Option<f64>>,
    pub(super) breaks: Vec<f64>,
    /// For d, v_n, v_t: whether the variable is on the positive side of its surface.
    pub(super) side: Cell<[bool; 3]>,
    pub(super) adaptive: Option<Adaptive>,
    /// The joints held at rest: by stiction under `stick_slip`, sliding at rest while saturated
    /// under the thesis' friction (the rule of `super::stiction`).
    pub(super) stiction: Stiction,
    /// The last evaluation of [`Ctx::rhs`] without an adaptive plan, kept where the method
    /// evaluates its roots where it last evaluated the right-hand side (an explicit Runge–Kutta
    /// method's last stage is its step's end: `Method::is_implicit` is false). `None` where
    /// not kept.
    pub(super) last: Option<RefCell<Option<LastEval>>>,
}

/// One evaluation of the right-hand side in f64 and what it depended on besides (t, x): the
/// controller's mode and the joints held. The right-hand side is a function of these alone, so
/// the same inputs, bit for bit, give the same [`Aux`].
#[derive(Clone, Copy)]
pub(super) struct LastEval {
    t: f64,
    x: [f64; STATES],
    mode: usize,
    stuck: [bool; 2],
    aux: Aux<f64>,
}

impl LastEval {
    fn matches(&self, t: f64, x: &[f64], mode: usize, stuck: [bool; 2]) -> bool {
        self.t.to_bits() == t.to_bits()
            && self.mode == mode
            && self.stuck == stuck
            && x.len() == STATES
            && self
                .x
                .iter()
                .zip(x)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Ctx<'_> {
    /// Index of the first stick–slip root (the two come last).
    pub(super) fn stick_roots(&self) -> usize {
        BASE_ROOTS + self.breaks.len() + usize::from(self.adaptive.is_some())
    }

    /// The joints stiction holds now.
    pub(super) fn stuck(&self) -> [bool; 2] {
        self.stiction.stuck()
    }

    /// The stick–slip rule's [`Probe`] at the full state `x` with the joints in `stuck` held.
    pub(super) fn probe(&self, t: f64, x: &[f64], stuck: [bool; 2]) -> Option<Probe> {
        self.rhs_held(t, x, stuck).ok().map(|(dx, aux, _)| Probe {
            friction: aux.friction,
            qdd: nalgebra::Vector2::new(dx[2], dx[3]),
            near_limit: self.near_limit(&aux.tau_cmd),
        })
    }

    /// [`near_limit`] of the commanded torque (N·m) with this arm's limits and friction.
    pub(super) fn near_limit(&self, tau_cmd: &nalgebra::Vector2<f64>) -> [bool; 2] {
        let arm = &self.cl.arm;
        let th = arm.params().friction;
        let lim = crate::model::robot::Manipulator::torque_limits(arm);
        near_limit(tau_cmd, [lim[0], lim[1]], [th.th1, th.th2])
    }

    /// The closed loop's right-hand side in the current mode at the full state `x` (the loop's
    /// states, then the estimator's with an adaptive plan), the joints in `stuck` held: with an
    /// adaptive plan that has its estimate, F_d is planned from it (eq. (4) of
    /// proofs/adaptive_estimation.md).
    pub(super) fn rhs_held<T: crate::model::Scalar>(
        &self,
        t: f64,
        x: &[T],
        stuck: [bool; 2],
    ) -> Result<Rates<T>, super::closed_loop::RhsError> {
        let s: [T; STATES] = std::array::from_fn(|i| x[i]);
        let Some(a) = &self.adaptive else {
            let (dx, aux) = self.loop_rates(t, &s, self.mode.get(), stuck)?;
            return Ok((dx, aux, [T::zero(); ESTIMATOR_STATES]));
        };
        a.rates(self.cl, t, x, self.mode.get(), stuck)
    }

    /// The closed loop's own rates and auxiliary quantities at its state `s` in the controller's
    /// mode `mode`, the joints in `stuck` held (no adaptive plan).
    fn loop_rates<T: crate::model::Scalar>(
        &self,
        t: f64,
        s: &[T; STATES],
        mode: usize,
        stuck: [bool; 2],
    ) -> Result<([T; STATES], Aux<T>), super::closed_loop::RhsError> {
        let at = super::closed_loop::Eval {
            stuck,
            ..super::closed_loop::Eval::mode(mode)
        };
        self.cl.rhs_at(t, s, &at)
    }

    /// Records `t` as the first time the right-hand side could not be evaluated.
    fn note_singular(&self, t: f64) {
        if self.singular_at.get().is_none() {
            self.singular_at.set(Some(t));
        }
    }

    /// [`Ctx::rhs_held`] with the joints stiction holds now.
    pub(super) fn closed_loop_rhs<T: crate::model::Scalar>(
        &self,
        t: f64,
        x: &[T],
    ) -> Result<Rates<T>, super::closed_loop::RhsError> {
        self.rhs_held(t, x, self.stuck())
    }

    pub(super) fn eval(&self, t: f64, x: &[f64]) -> Option<Rates<f64>> {
        match self.closed_loop_rhs(t, x) {
            Ok(r) => Some(r),
            Err(_) => {
                self.note_singular(t);
                None
            }
        }
    }

    pub(super) fn rhs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        self.rhs_evals.set(self.rhs_evals.get() + 1);
        if self.adaptive.is_none() && x.len() == STATES {
            // The loop's own rates, read in place: no copy of the auxiliary quantities unless
            // they are kept for the roots.
            let s: [f64; STATES] = std::array::from_fn(|i| x[i]);
            let (mode, stuck) = (self.mode.get(), self.stuck());
            match self.loop_rates(t, &s, mode, stuck) {
                Ok((dx, aux)) => {
                    y.copy_from_slice(&dx);
                    if let Some(last) = &self.last {
                        *last.borrow_mut() = Some(LastEval {
                            t,
                            x: s,
                            mode,
                            stuck,
                            aux,
                        });
                    }
                }
                Err(_) => {
                    self.note_singular(t);
                    y.iter_mut().for_each(|v| *v = f64::NAN);
                }
            }
            return;
        }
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
    pub(super) fn jvp(&self, t: f64, x: &[f64], v: &[f64], y: &mut [f64]) {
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
    pub(super) fn roots(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let kept = self.last.as_ref().and_then(|last| {
            let last = last.borrow();
            last.as_ref()
                .filter(|e| e.matches(t, x, self.mode.get(), self.stuck()))
                .map(|e| e.aux)
        });
        let Some(aux) = kept.or_else(|| self.eval(t, x).map(|(_, aux, _)| aux)) else {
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
        let k = self.stick_roots();
        let now = Now {
            friction: aux.friction,
            near_limit: self.near_limit(&aux.tau_cmd),
        };
        g[k..k + 2].copy_from_slice(
            &self
                .stiction
                .roots(x, &now, &|y, stuck| self.probe(t, y, stuck)),
        );
    }

    /// Position mode: F_n − threshold; force mode after the dwell: e_n − return_error; else 1.
    pub(super) fn switch_function(&self, t: f64, aux: &Aux<f64>) -> f64 {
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

    pub(super) fn sample(&self, t: f64, x: &[f64]) -> Option<Sample> {
        let (_, aux, _) = self.eval(t, x)?;
        let estimates = match &self.adaptive {
            Some(a) if a.ready.get() => {
                Some(window_estimates(&std::array::from_fn(|i| x[STATES + i])))
            }
            _ => None,
        };
        let v = StateView(x);
        Some(Sample::new(
            t,
            self.mode.get(),
            &Outputs::from(&aux),
            [x[Q], x[Q + 1]],
            [x[QD], x[QD + 1]],
            [x[IMPULSE], x[IMPULSE + 1]],
            v.z(),
            [aux.f[0], aux.f[1]],
            estimates,
        ))
    }

    /// A mode switch due now, if the schedule asks for one.
    pub(super) fn due_switch(&self, t: f64, x: &[f64]) -> Option<usize> {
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
