//! The plant between two samples: an adaptive Dormand–Prince 5(4) on a fixed-size state,
//! generic over the scalar type.
//!
//! Between samples the controller's output is held, so the plant is an ODE of its own. It is
//! integrated here rather than by diffsol because (i) it must run on dual numbers, so that the
//! derivative of one sampling period's flow, the discrete-time A_d of the analysis, comes from
//! this very code (the step sizes are chosen on real parts, so the dual part is the exact
//! derivative of the numerical flow), and (ii) a run restarts at every sample (10 000 times in
//! 10 s at 1 kHz) and this keeps each restart free of allocation. Coefficients: the same
//! tableau as [`crate::sim::dopri5_tableau`] (Dormand & Prince 1980).

use crate::model::scalar::{c, re, Scalar};
use crate::sim::dopri5::{A, B, B_HAT, C};

/// Step-size control of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepControl {
    /// Relative tolerance; the absolute tolerance of state i is rtol × scale[i].
    pub rtol: f64,
    /// Give up after this many steps within one call.
    pub max_steps: usize,
    /// A step that crosses a surface the caller watches is halved until it is this short (s),
    /// then accepted and the call returns there (event location by bisection).
    pub locate: f64,
}

/// How a call of [`integrate`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// At t1.
    Reached,
    /// At a located crossing at time t < t1, within `locate` after it.
    Crossed { t: f64 },
}

/// Why one interval could not be integrated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepFailure {
    /// The step size fell below 1e-14 of the interval or of t (a discontinuity it cannot cross,
    /// or a solution that blows up), at this time.
    #[error("the step size underflowed at t = {t} s")]
    Underflow { t: f64 },
    /// More than `max_steps` steps.
    #[error("more steps than allowed within one interval, at t = {t} s")]
    TooManySteps { t: f64 },
    /// The right-hand side returned a non-finite value, at this time.
    #[error("the right-hand side is not finite at t = {t} s")]
    NotFinite { t: f64 },
}

/// Counters of [`integrate`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepStats {
    pub steps: usize,
    pub rejected: usize,
    pub rhs_evaluations: usize,
}

/// Integrates ẋ = f(t, x) from t0 to t1 in place with DOPRI5 and error control
/// ‖err‖ = max_i |err_i| / (rtol (scale_i + |x_i|)), starting from step `h` (updated to the
/// last accepted step's successor, carried to the next interval). The last step lands on t1
/// exactly. `crossed(old, new)` tells whether an accepted step crossed a surface the caller
/// must act on (a joint's velocity through zero, a stuck joint's holding torque through its
/// limit); such a step is bisected down to `locate` and the call returns just after the
/// crossing with [`StepOutcome::Crossed`].
#[allow(clippy::too_many_arguments)]
pub fn integrate<T: Scalar, const N: usize>(
    f: &mut impl FnMut(f64, &[T; N]) -> [T; N],
    t0: f64,
    t1: f64,
    x: &mut [T; N],
    h: &mut f64,
    scale: &[f64; N],
    ctl: &StepControl,
    stats: &mut StepStats,
    crossed: &mut impl FnMut(&[T; N], &[T; N]) -> bool,
) -> Result<StepOutcome, StepFailure> {
    integrate_measured(f, t0, t1, x, h, scale, ctl, stats, crossed, &|v: &T| {
        re(*v).abs()
    })
}

/// [`integrate`] with the error measured by `magnitude` instead of the real part's modulus.
/// For dual numbers, a magnitude that includes the derivative parts puts them under error
/// control too: with the steps chosen on real parts alone, a stiff mode that the real solution
/// no longer excites (it has decayed) is integrated at the edge of the method's stability
/// region, and the derivative of the numerical flow, though exact for that flow, misses the
/// true flow's derivative in that mode.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn integrate_measured<T: Scalar, const N: usize>(
    f: &mut impl FnMut(f64, &[T; N]) -> [T; N],
    t0: f64,
    t1: f64,
    x: &mut [T; N],
    h: &mut f64,
    scale: &[f64; N],
    ctl: &StepControl,
    stats: &mut StepStats,
    crossed: &mut impl FnMut(&[T; N], &[T; N]) -> bool,
    magnitude: &impl Fn(&T) -> f64,
) -> Result<StepOutcome, StepFailure> {
    let mut t = t0;
    let span = t1 - t0;
    if span <= 0.0 {
        return Ok(StepOutcome::Reached);
    }
    // While locating a crossing: the end of the step that crossed. A crossing that the shorter
    // steps do not reproduce by then was the long step's error, and step growth resumes.
    let mut bracket: Option<f64> = None;
    // The first stage of the next step: f at the last accepted (t, x) (DOPRI5's FSAL), `None`
    // until the first step evaluates it. `f` is called at one place, so that the compiler can
    // inline the right-hand side into the stages.
    let mut k1: Option<[T; N]> = None;
    let mut steps = 0usize;
    loop {
        let remaining = t1 - t;
        if remaining <= 1e-15 * t1.abs().max(span) {
            return Ok(StepOutcome::Reached);
        }
        let last = *h >= remaining * (1.0 - 1e-12);
        let step = if last { remaining } else { *h };
        if step < 1e-14 * t1.abs().max(span) {
            return Err(StepFailure::Underflow { t });
        }
        let hs: T = c(step);
        let mut k = [[T::zero(); N]; 7];
        for s in 0..7 {
            if s == 0 {
                if let Some(k1) = k1 {
                    k[0] = k1;
                    continue;
                }
            }
            let mut xs = *x;
            for (j, kj) in k.iter().enumerate().take(s) {
                let a = A[s][j];
                if a != 0.0 {
                    let a: T = c(a);
                    for i in 0..N {
                        xs[i] += hs * a * kj[i];
                    }
                }
            }
            k[s] = f(t + C[s] * step, &xs);
            stats.rhs_evaluations += 1;
        }
        k1 = Some(k[0]);
        // 5th-order solution (row 7 of A is b: FSAL) and error estimate.
        let mut x_new = *x;
        let mut err = 0.0f64;
        let mut finite = true;
        for i in 0..N {
            let mut incr = T::zero();
            let mut e = T::zero();
            for s in 0..7 {
                if B[s] != 0.0 {
                    incr += c::<T>(B[s]) * k[s][i];
                }
                e += c::<T>(B[s] - B_HAT[s]) * k[s][i];
            }
            x_new[i] += hs * incr;
            finite &= re(x_new[i]).is_finite();
            let tol = ctl.rtol * (scale[i] + magnitude(&x_new[i]));
            err = err.max(step * magnitude(&e) / tol);
        }
        steps += 1;
        if steps > ctl.max_steps {
            return Err(StepFailure::TooManySteps { t });
        }
        if !finite || !err.is_finite() {
            // Retry smaller: a non-finite stage is a step that went too far.
            stats.rejected += 1;
            *h = step * 0.1;
            if *h < 1e-14 * t1.abs().max(span) {
                return Err(StepFailure::NotFinite { t });
            }
            continue;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        // A step across a watched surface is bisected whatever its error estimate: the
        // estimate is poor across the surface's kink or jump, which lies within the last step.
        if crossed(x, &x_new) {
            if step > ctl.locate {
                // Bisect: the crossing lies within this step.
                bracket = Some(bracket.map_or(t + step, |b| b.min(t + step)));
                *h = step * 0.5;
                continue;
            }
            *x = x_new;
            stats.steps += 1;
            *h = step;
            return Ok(StepOutcome::Crossed {
                t: if last { t1 } else { t + step },
            });
        }
        if err <= 1.0 {
            *x = x_new;
            t = if last { t1 } else { t + step };
            k1 = Some(k[6]);
            stats.steps += 1;
            // A last step cut short keeps the full step for the next interval.
            if bracket.is_some_and(|b| t >= b) {
                bracket = None;
            }
            if !last && bracket.is_none() {
                *h = step * factor;
            }
        } else {
            stats.rejected += 1;
            *h = step * factor.min(1.0);
        }
    }
}
