//! Desired trajectories of the tool point in the reference frame (chapter IV).
//!
//! A trajectory gives Y_d(t), Ẏ_d(t), Ÿ_d(t) in m, m/s, m/s²; a task map turns them into
//! X_d, Ẋ_d, Ẍ_d. Time t in s from the start of the run.

mod constant;
mod ellipse_arc;
mod lspb;

pub use constant::ConstantSpeed;
pub use ellipse_arc::{EllipseConstantSpeed, EllipseConstantVx};
pub use lspb::{Lspb, LspbLine};

use nalgebra::Vector2;

/// Desired position, velocity and acceleration at one instant, reference frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    /// Y_d, m.
    pub pos: Vector2<f64>,
    /// Ẏ_d, m/s.
    pub vel: Vector2<f64>,
    /// Ÿ_d, m/s².
    pub acc: Vector2<f64>,
}

/// A desired motion of the tool point.
pub trait Trajectory {
    /// The set-point at time t ≥ 0 (s).
    fn sample(&self, t: f64) -> Setpoint;
}
