//! Periodic scallops (figure 4.2b, simulation 9; docs/edges.md).

use crate::error::{require_finite, require_positive, ModelError};
use crate::model::scalar::{c, re, Scalar};

/// Circular arcs of period p and cusp height h_s: burr(s) = R − √(R² − u²) with
/// u = ((s − s0 + p/2) mod p) − p/2 and R = (p²/4 + h_s²)/(2 h_s). A valley (burr 0) lies at s0,
/// the cusps (burr h_s) at s0 ± p/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scallops {
    /// Period p, m.
    pub period: f64,
    /// Cusp height h_s, m.
    pub cusp_height: f64,
    /// A valley's position s0, m.
    pub start: f64,
}

impl Scallops {
    /// Scallops with p ≥ [`super::FINEST_FEATURE`] and 0 < h_s ≤ p/2 (an arc no larger than a half circle).
    pub fn new(period: f64, cusp_height: f64, start: f64) -> Result<Self, ModelError> {
        require_positive("period", period)?;
        if period < super::FINEST_FEATURE {
            return Err(ModelError::invalid(
                "period",
                period,
                format!(
                    "must be ≥ {} m (scallops no narrower than that, docs/edges.md)",
                    super::FINEST_FEATURE
                ),
            ));
        }
        if !(cusp_height.is_finite() && cusp_height > 0.0 && cusp_height <= period / 2.0) {
            return Err(ModelError::invalid(
                "cusp_height",
                cusp_height,
                "must satisfy 0 < h_s ≤ period/2",
            ));
        }
        require_finite("start", start)?;
        Ok(Scallops {
            period,
            cusp_height,
            start,
        })
    }

    /// Simulation 9's scallops: p = 5 mm, h_s = 0.25 mm.
    pub fn thesis(start: f64) -> Self {
        Self::new(5.0e-3, 2.5e-4, start).expect("valid constants")
    }

    /// The arcs' radius R = (p²/4 + h_s²)/(2 h_s), m.
    pub fn radius(&self) -> f64 {
        (self.period * self.period / 4.0 + self.cusp_height * self.cusp_height)
            / (2.0 * self.cusp_height)
    }

    /// Burr height at s, m.
    pub fn height<T: Scalar>(&self, s: T) -> T {
        let p = self.period;
        let shifted = s - c(self.start - p / 2.0);
        let k = (re(shifted) / p).floor();
        let u = shifted - c(k * p + p / 2.0);
        let r: T = c(self.radius());
        r - (r * r - u * u).sqrt()
    }
}
