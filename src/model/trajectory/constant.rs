//! Constant-speed straight-line motion (simulations 1, 2, 4–9).

use nalgebra::Vector2;

use super::{Setpoint, Trajectory};

/// Y_d(t) = Y_0 + V t: constant velocity V (m/s) from Y_0 (m). The thesis' straight edge uses
/// Y_0 = (0.1, 0.4) m and V = (0.01, 0) m/s (impulsive acceleration at the start, as the thesis
/// notes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantSpeed {
    /// Y_0, m.
    pub start: Vector2<f64>,
    /// V, m/s.
    pub velocity: Vector2<f64>,
}

impl Trajectory for ConstantSpeed {
    fn sample(&self, t: f64) -> Setpoint {
        Setpoint {
            pos: self.start + self.velocity * t,
            vel: self.velocity,
            acc: Vector2::zeros(),
        }
    }
}
