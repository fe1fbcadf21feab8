//! Critical gains: where a scaled gain takes the loop across the stability boundary.

use nalgebra::DMatrix;

use super::eigen_analysis;

/// A gain's margins in one mode: the factors g (the gain is g × its scenario value) at which
/// the loop crosses the stability boundary, above and below the scenario's g = 1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GainScale {
    /// The upper boundary: stable on [1, upper), unstable at it (None: stable up to
    /// `searched[1]`).
    pub upper: Option<f64>,
    /// The lower boundary: stable on (lower, 1], unstable at it (None: stable down to
    /// `searched[0]`, the gain may all but vanish).
    pub lower: Option<f64>,
    /// The smallest and the largest factor tried.
    pub searched: [f64; 2],
}

impl GainScale {
    /// The boundary nearer to the scenario's g = 1 in log scale, upper if tied; None if neither
    /// side has a boundary within the search.
    pub fn nearest(&self) -> Option<f64> {
        let up = self.upper.map_or(f64::INFINITY, f64::log10);
        let down = self.lower.map_or(f64::INFINITY, |l| -l.log10());
        if up <= down {
            self.upper.or(self.lower)
        } else {
            self.lower
        }
    }

    /// The gain margin in dB the narrower side leaves, 20 |log₁₀| of [`GainScale::nearest`]:
    /// 20 log₁₀ of min(upper, 1/lower).
    pub fn margin_db(&self) -> Option<f64> {
        self.nearest().map(|g| 20.0 * g.log10().abs())
    }
}

/// The largest real part of A's eigenvalues; infinite if they cannot be computed, which the
/// critical-gain search counts as unstable (a boundary is never claimed beyond a failure).
pub fn spectral_abscissa(a: &DMatrix<f64>) -> f64 {
    eigen_analysis(a).map_or(f64::INFINITY, |poles| {
        poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
    })
}

/// The first factor from 1 in direction `step` (×2 up, ×½ down) at which `unstable` holds, to
/// relative width 1e-6 by bisection, or None within `limit` (a factor beyond which the search
/// stops); and the last factor tried.
fn boundary(unstable: &dyn Fn(f64) -> bool, step: f64, limit: f64) -> (Option<f64>, f64) {
    let beyond = |g: f64| if step > 1.0 { g > limit } else { g < limit };
    let (mut stable, mut next) = (1.0, step);
    while !unstable(next) {
        stable = next;
        next *= step;
        if beyond(next) {
            return (None, stable);
        }
    }
    while (next - stable).abs() > 1e-6 * stable.min(next) {
        let mid = 0.5 * (stable + next);
        if unstable(mid) {
            next = mid;
        } else {
            stable = mid;
        }
    }
    (Some(0.5 * (stable + next)), next)
}

/// The margins of a gain, given A(g) with the gain at g × its value: bisection for the first g
/// with spectral abscissa ≥ 0, upwards from 1 (doubling to `max`) and downwards (halving to
/// 1/`max`). A loop unstable at g = 1 has both boundaries at 1.
pub fn critical_scale(a_of: impl Fn(f64) -> DMatrix<f64>, max: f64) -> GainScale {
    let unstable = |g: f64| spectral_abscissa(&a_of(g)) >= 0.0;
    if unstable(1.0) {
        return GainScale {
            upper: Some(1.0),
            lower: Some(1.0),
            searched: [1.0, 1.0],
        };
    }
    let (upper, hi) = boundary(&unstable, 2.0, max);
    let (lower, lo) = boundary(&unstable, 0.5, 1.0 / max);
    GainScale {
        upper,
        lower,
        searched: [lo, hi],
    }
}
