//! The large burrs of simulations 7 and 8 (docs/edges.md).

use crate::error::{require_finite, require_non_negative, ModelError};
use crate::model::scalar::{c, Scalar};

/// A large burr: a trapezoid from `start` to `end` with linear ramps up to `plateau_start` and
/// down from `plateau_end`, of height `height` (m). A rectangle has no ramps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LargeBurr {
    /// Where the burr begins, m.
    pub start: f64,
    /// Where the plateau begins, m.
    pub plateau_start: f64,
    /// Where the plateau ends, m.
    pub plateau_end: f64,
    /// Where the burr ends, m.
    pub end: f64,
    /// Plateau height, m.
    pub height: f64,
}

impl LargeBurr {
    /// A trapezoid with start ≤ plateau_start ≤ plateau_end ≤ end and height ≥ 0.
    pub fn trapezoid(
        start: f64,
        plateau_start: f64,
        plateau_end: f64,
        end: f64,
        height: f64,
    ) -> Result<Self, ModelError> {
        let pts = [
            ("start", start),
            ("plateau_start", plateau_start),
            ("plateau_end", plateau_end),
            ("end", end),
        ];
        for w in pts.windows(2) {
            if !(w[0].1.is_finite() && w[1].1.is_finite() && w[0].1 <= w[1].1) {
                return Err(ModelError::invalid(
                    w[1].0,
                    w[1].1,
                    format!("must be finite and ≥ {} = {}", w[0].0, w[0].1),
                ));
            }
        }
        require_non_negative("height", height)?;
        Ok(LargeBurr {
            start,
            plateau_start,
            plateau_end,
            end,
            height,
        })
    }

    /// A rectangle on start ≤ s ≤ end.
    pub fn rectangle(start: f64, end: f64, height: f64) -> Result<Self, ModelError> {
        require_finite("start", start)?;
        if !(end.is_finite() && end >= start) {
            return Err(ModelError::invalid(
                "end",
                end,
                format!("must be finite and ≥ start = {start}"),
            ));
        }
        Self::trapezoid(start, start, end, end, height)
    }

    /// Simulation 7: 0.14 ≤ x ≤ 0.17 m, 1.0 mm high.
    pub fn thesis_rectangle() -> Self {
        Self::rectangle(0.14, 0.17, 1.0e-3).expect("valid constants")
    }

    /// Simulation 8: ramps on 0.13–0.14 and 0.18–0.19 m, a 1.0 mm plateau between.
    pub fn thesis_trapezoid() -> Self {
        Self::trapezoid(0.13, 0.14, 0.18, 0.19, 1.0e-3).expect("valid constants")
    }

    /// Burr height at s, m.
    pub fn height<T: Scalar>(&self, s: T) -> T {
        let h: T = c(self.height);
        if s < c(self.start) || s > c(self.end) {
            T::zero()
        } else if s < c(self.plateau_start) {
            h * (s - c(self.start)) / c(self.plateau_start - self.start)
        } else if s > c(self.plateau_end) {
            h * (c::<T>(self.end) - s) / c(self.end - self.plateau_end)
        } else {
            h
        }
    }
}
