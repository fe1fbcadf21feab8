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

/// The trajectories a scenario can choose, dispatched without dynamic calls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Path {
    /// Constant velocity along a line.
    Constant(ConstantSpeed),
    /// LSPB (4.1) along the straight edge.
    Lspb(LspbLine),
    /// The ellipse arc at constant V_x (as the thesis commanded).
    EllipseVx(EllipseConstantVx),
    /// The ellipse arc at constant speed along the arc.
    EllipseSpeed(EllipseConstantSpeed),
}

impl Path {
    /// The traverse speed a force plan uses, m/s: |Ẏ_d| of a constant-speed path, the cruise
    /// speed |V_t| of an LSPB (4.1), and |Ẏ_d(0)| on the ellipse.
    pub fn cruise_speed(&self) -> f64 {
        match self {
            Path::Constant(p) => p.velocity.norm(),
            Path::Lspb(p) => p.profile.v.abs(),
            Path::EllipseVx(_) | Path::EllipseSpeed(_) => self.sample(0.0).vel.norm(),
        }
    }

    /// The same path traversed k times as fast, Y_d^k(t) = Y_d(k t) (so Ẏ_d^k = k Ẏ_d(k t),
    /// Ÿ_d^k = k² Ÿ_d(k t)); `None` for k ≤ 0, a non-finite k or an LSPB that the factor makes
    /// invalid.
    pub fn retimed(&self, k: f64) -> Option<Path> {
        if !(k.is_finite() && k > 0.0) {
            return None;
        }
        Some(match *self {
            Path::Constant(p) => Path::Constant(ConstantSpeed {
                velocity: p.velocity * k,
                ..p
            }),
            Path::Lspb(p) => Path::Lspb(LspbLine {
                profile: Lspb::new(
                    p.profile.x0,
                    p.profile.xf,
                    p.profile.v * k,
                    p.profile.tf / k,
                )
                .ok()?,
                ..p
            }),
            Path::EllipseVx(p) => Path::EllipseVx(EllipseConstantVx { vx: p.vx * k, ..p }),
            Path::EllipseSpeed(p) => Path::EllipseSpeed(EllipseConstantSpeed {
                speed: p.speed * k,
                ..p
            }),
        })
    }
}

impl Trajectory for Path {
    fn sample(&self, t: f64) -> Setpoint {
        match self {
            Path::Constant(p) => p.sample(t),
            Path::Lspb(p) => p.sample(t),
            Path::EllipseVx(p) => p.sample(t),
            Path::EllipseSpeed(p) => p.sample(t),
        }
    }
}
