//! Critical gains: where a scaled gain takes the loop across the stability boundary.

use nalgebra::DMatrix;

use super::eigen_analysis;

/// The result of a bisection on a gain's scale factor g (the gain is g × its scenario value).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GainScale {
    /// The boundary: stable below, unstable above (None: stable up to `searched_to`).
    pub critical: Option<f64>,
    /// The largest factor tried.
    pub searched_to: f64,
}

/// The largest real part of A's eigenvalues.
pub fn spectral_abscissa(a: &DMatrix<f64>) -> f64 {
    eigen_analysis(a)
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Bisection on g in [1, max] for the first g with spectral abscissa ≥ 0, given A(g); the
/// scan doubles g from 1 until unstable, then bisects to relative width 1e-6.
pub fn critical_scale(a_of: impl Fn(f64) -> DMatrix<f64>, max: f64) -> GainScale {
    let unstable = |g: f64| spectral_abscissa(&a_of(g)) >= 0.0;
    if unstable(1.0) {
        return GainScale {
            critical: Some(1.0),
            searched_to: 1.0,
        };
    }
    let (mut lo, mut hi) = (1.0, 2.0);
    while !unstable(hi) {
        lo = hi;
        hi *= 2.0;
        if hi > max {
            return GainScale {
                critical: None,
                searched_to: lo,
            };
        }
    }
    while (hi - lo) > 1e-6 * lo {
        let mid = 0.5 * (lo + hi);
        if unstable(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    GainScale {
        critical: Some(0.5 * (lo + hi)),
        searched_to: hi,
    }
}
