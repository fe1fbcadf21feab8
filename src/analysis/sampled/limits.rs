//! The limits of a sampled implementation, each by a scan and a bisection on the spectral
//! radius of A_d: the largest stable sample period, the bands of stable force-sensor cut-offs and
//! the largest uniform error on the inner loop's p̂ (proofs/sampled_data.md).

use nalgebra::DMatrix;
use serde::Serialize;

use super::discretise::{
    discrete_model, discrete_model_from, reduce_sampled, sampled_parts, van_loan, SampledParts,
};
use super::layout::ModeAt;
use super::period::sampled_point;
use super::poles::spectral_radius;
use super::SampledError;
use crate::analysis::stability::OperatingPoint;
use crate::model::sensor::SensorFilter;
use crate::sim::{ClosedLoop, Implementation};
use std::collections::HashMap;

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

/// A sampled loop is asymptotically stable if max |z| < 1 − STABLE_MARGIN. A pole within 1e-9 of
/// the unit circle (at 1 kHz, a time constant beyond 11 days) is taken as marginal, not stable:
/// it is the discrete image of the continuous analysis' λ = 0 (an integrator that winds up,
/// such as a force-error integrator out of contact), which rounding puts on either side of 1.
pub const STABLE_MARGIN: f64 = 1e-9;

/// Whether a spectral radius is that of an asymptotically stable loop.
pub fn is_stable(radius: f64) -> bool {
    radius < 1.0 - STABLE_MARGIN
}

/// The verdict's class of a sampled mode of spectral radius max |z|, in the words of the
/// continuous verdict (docs/stability.md, "Verdict"): stable inside the unit circle by more than
/// [`STABLE_MARGIN`], marginal on it (the image z = e^(λT) of λ = 0), unstable outside.
pub fn sampled_class(radius: f64) -> crate::analysis::stability::Class {
    use crate::analysis::stability::Class;
    if is_stable(radius) {
        Class::Stable
    } else if radius <= 1.0 + STABLE_MARGIN {
        Class::Marginal
    } else {
        Class::Unstable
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

/// [`radius`] of one mode's `parts`, remembered: the period scans of a mode (the largest stable
/// period and the stable bands, each without and with the delay) visit the same periods, the
/// same grid and bisection points, and each period's ZOH serves both delays. Every value is
/// [`radius`]'s own, bit for bit: the memo only skips recomputing it.
pub struct Radii<'a> {
    parts: &'a SampledParts,
    /// The plant's ZOH (Φ, Γ) by the period's bits.
    zoh: HashMap<u64, (DMatrix<f64>, DMatrix<f64>)>,
    /// max |z| by the period's bits and the delay.
    radius: HashMap<(u64, usize), f64>,
}

impl<'a> Radii<'a> {
    pub fn new(parts: &'a SampledParts) -> Self {
        Radii {
            parts,
            zoh: HashMap::new(),
            radius: HashMap::new(),
        }
    }

    /// max |z| at period T (s) and delay (samples), as [`radius`].
    pub fn at(&mut self, period: f64, delay: usize) -> f64 {
        let key = (period.to_bits(), delay);
        if let Some(&r) = self.radius.get(&key) {
            return r;
        }
        let parts = self.parts;
        let (phi, gamma) = self
            .zoh
            .entry(key.0)
            .or_insert_with(|| van_loan(&parts.a_p, &parts.b_p, period));
        let a = discrete_model_from(parts, phi, gamma, period, delay).0;
        let r = spectral_radius(&kept_matrix(&a).1);
        self.radius.insert(key, r);
        r
    }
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
        return Limit::Found(bisect(stable, good, x, 1e-3));
    }
    Limit::BeyondRange(good)
}

/// The boundary between `good`, where `stable` holds, and `bad`, where it does not, by geometric
/// bisection to a relative width `rel` (|ln(bad/good)| ≤ rel): the last value where it holds.
pub fn bisect(stable: &mut dyn FnMut(f64) -> bool, mut good: f64, mut bad: f64, rel: f64) -> f64 {
    while (bad / good).ln().abs() > rel {
        let mid = (good * bad).sqrt();
        if stable(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// The largest stable sample period (s) with `delay` samples of delay, scanned from 10 µs up
/// by factors of 1.25 to 0.5 s.
pub fn largest_period(parts: &SampledParts, delay: usize) -> Limit {
    largest_period_of(&mut Radii::new(parts), delay)
}

/// [`largest_period`] on a mode's remembered radii.
pub fn largest_period_of(radii: &mut Radii<'_>, delay: usize) -> Limit {
    scan(1e-5, 1.25, 50, &mut |t| is_stable(radii.at(t, delay)))
}

/// A band of a scanned quantity (sample period in s, cut-off in Hz) over which the loop is
/// stable; an end at the scanned range's edge is open (the band may extend beyond it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    pub lo: f64,
    pub hi: f64,
    pub lo_open: bool,
    pub hi_open: bool,
}

/// The stable bands of `stable` over a geometric grid from `lo` to `hi` (factor `step`), each
/// boundary refined by geometric bisection to 1e-3 relative.
fn bands_on_grid<E>(
    lo: f64,
    hi: f64,
    step: f64,
    stable: &mut dyn FnMut(f64) -> Result<bool, E>,
) -> Result<Vec<Band>, E> {
    let n = ((hi / lo).ln() / step.ln()).ceil() as usize;
    let grid: Vec<f64> = (0..=n)
        .map(|k| (lo * step.powi(k as i32)).min(hi))
        .collect();
    let mut flags = Vec::with_capacity(grid.len());
    for &x in &grid {
        flags.push(stable(x)?);
    }
    let mut boundary = |mut good: f64, mut bad: f64| -> Result<f64, E> {
        while (bad / good).ln().abs() > 1e-3 {
            let mid = (good * bad).sqrt();
            if stable(mid)? {
                good = mid;
            } else {
                bad = mid;
            }
        }
        Ok(good)
    };
    let mut bands = Vec::new();
    let mut k = 0;
    while k < grid.len() {
        if !flags[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k + 1 < grid.len() && flags[k + 1] {
            k += 1;
        }
        let (lo_open, hi_open) = (start == 0, k + 1 == grid.len());
        let lo = if lo_open {
            grid[0]
        } else {
            boundary(grid[start], grid[start - 1])?
        };
        let hi = if hi_open {
            grid[k]
        } else {
            boundary(grid[k], grid[k + 1])?
        };
        bands.push(Band {
            lo,
            hi,
            lo_open,
            hi_open,
        });
        k += 1;
    }
    Ok(bands)
}

/// Sample-period scan range, s.
pub const PERIOD_RANGE: (f64, f64) = (1e-5, 0.5);

/// The sample periods (s) at which the loop is stable with `delay` samples of delay, as bands
/// over 10 µs … 0.5 s (grid factor 1.25). Stability need not be monotone in T: a delay can damp a
/// mode that the continuous loop leaves unstable.
pub fn period_bands(parts: &SampledParts, delay: usize) -> Vec<Band> {
    period_bands_of(&mut Radii::new(parts), delay)
}

/// [`period_bands`] on a mode's remembered radii.
pub fn period_bands_of(radii: &mut Radii<'_>, delay: usize) -> Vec<Band> {
    let (lo, hi) = PERIOD_RANGE;
    bands_on_grid::<std::convert::Infallible>(lo, hi, 1.25, &mut |t| {
        Ok(is_stable(radii.at(t, delay)))
    })
    .unwrap_or_default()
}

/// Cut-off scan range, Hz.
pub const CUTOFF_RANGE: (f64, f64) = (1.0, 1e4);

/// The force-sensor cut-offs (Hz) that keep the implementation stable, as bands: the
/// implementation's filter (order and damping; first order if it has an ideal sensor) on a
/// geometric grid from 1 Hz to 10 kHz (factor 1.25). Stability need not be monotone in the
/// cut-off (a sensor can be slow enough to filter the contact's fast dynamics out, or fast
/// enough not to add lag, and unstable between).
pub fn cutoff_bands(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<Vec<Band>, SampledError> {
    let filter = |hz: f64| match imp.sensor {
        Some(SensorFilter::SecondOrder { damping, .. }) => SensorFilter::second_order(hz, damping),
        _ => SensorFilter::first_order(hz),
    };
    let (lo, hi) = CUTOFF_RANGE;
    bands_on_grid(lo, hi, 1.25, &mut |hz| {
        let mut trial = imp.clone();
        trial.sensor = filter(hz).ok();
        stable_with(cl, &trial, op, at)
    })
}

/// The largest uniform relative error ε on p̂1…p̂3 (p̂ = (1 + ε) p for ε > 0, and (1 − ε) p)
/// that keeps the implementation stable, each sign scanned from 1 % by factors of 1.15 to
/// 87.5 %; friction and payload of the model exact. Returns (over-estimate, under-estimate).
pub fn model_error_margin(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<(Limit, Limit), SampledError> {
    let mut out = [Limit::Never(0.0); 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        let mut err = None;
        let limit = scan(0.01, 1.15, 33, &mut |eps| {
            let e = sign * eps;
            let mut trial = imp.clone();
            match cl.arm.perturbed([e; 3], 0.0, 0.0) {
                Ok(m) => trial.model = Some(m),
                Err(_) => return false,
            }
            match stable_with(cl, &trial, op, at) {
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
    at: ModeAt,
) -> Result<bool, SampledError> {
    radius_with(cl, imp, op, at).map(is_stable)
}

/// max |z| of the implementation at the operating point in a mode, and whether its held torque
/// is at a limit there (a joint whose column of the plant's B_p is zero: the actuator saturates,
/// no feedback reaches the plant through it, and the linearisation sees an open loop whose
/// poles sit at z = 1).
pub fn radius_saturation_with(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<(f64, bool), SampledError> {
    let w0 = sampled_point(cl, imp, op, at)?;
    let parts = sampled_parts(cl, imp, op, &w0, at)?;
    let saturated = (0..parts.b_p.ncols()).any(|j| parts.b_p.column(j).iter().all(|&b| b == 0.0));
    Ok((
        radius(&parts, imp.sample_period, imp.delay_samples),
        saturated,
    ))
}

/// A_d of the implementation at the operating point in a mode, on its kept states
/// (exponential route).
pub fn kept_discrete(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<DMatrix<f64>, SampledError> {
    let w0 = sampled_point(cl, imp, op, at)?;
    let parts = sampled_parts(cl, imp, op, &w0, at)?;
    Ok(kept_matrix(&discrete_model(&parts, imp.sample_period, imp.delay_samples).0).1)
}

/// max |z| of the implementation at the operating point in a mode (exponential route).
pub fn radius_with(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<f64, SampledError> {
    let w0 = sampled_point(cl, imp, op, at)?;
    let parts = sampled_parts(cl, imp, op, &w0, at)?;
    Ok(radius(&parts, imp.sample_period, imp.delay_samples))
}
