//! The limits of a sampled implementation, each by a scan and a bisection on the spectral
//! radius of A_d: the largest stable sample period, the lowest force-sensor cut-off and the
//! largest uniform error on the inner loop's p̂ (proofs/sampled_data.md).

use nalgebra::DMatrix;
use serde::Serialize;

use super::discretise::{discrete_model, reduce_sampled, sampled_parts, SampledParts};
use super::period::sampled_point;
use super::poles::spectral_radius;
use super::SampledError;
use crate::analysis::stability::OperatingPoint;
use crate::model::sensor::SensorFilter;
use crate::sim::{ClosedLoop, Implementation};

/// A stability limit found on a scanned range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum Limit {
    /// The boundary, to a relative 1e-3.
    Found(f64),
    /// Stable over the whole scanned range, to this end of it.
    BeyondRange(f64),
    /// Unstable already at the range's start (this value).
    Never(f64),
}

impl Limit {
    /// The number, whichever kind.
    pub fn value(&self) -> f64 {
        match *self {
            Limit::Found(v) | Limit::BeyondRange(v) | Limit::Never(v) => v,
        }
    }
}

/// A_d on its kept states.
pub fn kept_matrix(a: &DMatrix<f64>) -> (Vec<usize>, DMatrix<f64>) {
    let kept = reduce_sampled(a);
    let m = DMatrix::from_fn(kept.len(), kept.len(), |i, j| a[(kept[i], kept[j])]);
    (kept, m)
}

/// max |z| of the closed sampled loop of `parts` at period T (s) and delay (samples).
pub fn radius(parts: &SampledParts, period: f64, delay: usize) -> f64 {
    spectral_radius(&kept_matrix(&discrete_model(parts, period, delay).0).1)
}

/// Walks a geometric grid from `start` by factor `step` for `n` points while `stable(x)`, then
/// bisects (geometrically, to a relative 1e-3) between the last stable and the first unstable
/// point.
fn scan(start: f64, step: f64, n: usize, stable: &mut dyn FnMut(f64) -> bool) -> Limit {
    if !stable(start) {
        return Limit::Never(start);
    }
    let mut good = start;
    for k in 1..n {
        let x = start * step.powi(k as i32);
        if stable(x) {
            good = x;
            continue;
        }
        let mut bad = x;
        while (bad / good).ln().abs() > 1e-3 {
            let mid = (good * bad).sqrt();
            if stable(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        return Limit::Found(good);
    }
    Limit::BeyondRange(good)
}

/// The largest stable sample period (s) with `delay` samples of delay, scanned from 10 µs up
/// by factors of 1.25 to 0.5 s.
pub fn largest_period(parts: &SampledParts, delay: usize) -> Limit {
    scan(1e-5, 1.25, 50, &mut |t| radius(parts, t, delay) < 1.0)
}

/// The lowest force-sensor cut-off (Hz) that keeps the implementation stable: the
/// implementation's filter (order and damping; first order if it has an ideal sensor) scanned
/// from 10 kHz down by factors of 0.8 to about 1 Hz.
pub fn lowest_cutoff(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    mode: usize,
) -> Result<Limit, SampledError> {
    let mut err = None;
    let filter = |hz: f64| match imp.sensor {
        Some(SensorFilter::SecondOrder { damping, .. }) => SensorFilter::second_order(hz, damping),
        _ => SensorFilter::first_order(hz),
    };
    let limit = scan(1e4, 0.8, 42, &mut |hz| {
        let mut trial = imp.clone();
        trial.sensor = filter(hz).ok();
        match stable_with(cl, &trial, op, mode) {
            Ok(s) => s,
            Err(e) => {
                err = Some(e);
                false
            }
        }
    });
    match err {
        Some(e) => Err(e),
        None => Ok(limit),
    }
}

/// The largest uniform relative error ε on p̂1…p̂3 (p̂ = (1 + ε) p for ε > 0, and (1 − ε) p)
/// that keeps the implementation stable, each sign scanned from 1 % by factors of 1.15 to
/// 90 %; friction and payload of the model exact. Returns (over-estimate, under-estimate).
pub fn model_error_margin(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    mode: usize,
) -> Result<(Limit, Limit), SampledError> {
    let mut out = [Limit::Never(0.0); 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        let mut err = None;
        let limit = scan(0.01, 1.15, 29, &mut |eps| {
            if eps > 0.9 {
                return false;
            }
            let e = sign * eps;
            let mut trial = imp.clone();
            match cl.arm.perturbed([e; 3], 0.0, 0.0) {
                Ok(m) => trial.model = Some(m),
                Err(_) => return false,
            }
            match stable_with(cl, &trial, op, mode) {
                Ok(s) => s,
                Err(e) => {
                    err = Some(e);
                    false
                }
            }
        });
        if let Some(e) = err {
            return Err(e);
        }
        out[k] = limit;
    }
    Ok((out[0], out[1]))
}

/// Whether the implementation is stable at the operating point in a mode.
pub fn stable_with(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    mode: usize,
) -> Result<bool, SampledError> {
    let w0 = sampled_point(cl, imp, op, mode)?;
    let parts = sampled_parts(cl, imp, op, &w0, mode)?;
    Ok(radius(&parts, imp.sample_period, imp.delay_samples) < 1.0)
}
