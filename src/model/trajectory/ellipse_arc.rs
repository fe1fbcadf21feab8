//! Motion along the upper arc of the ellipse (simulation 10).

use nalgebra::Vector2;

use super::{Setpoint, Trajectory};
use crate::error::{require_finite, ModelError};
use crate::model::contour::{tangent_of_normal, Ellipse, EllipseNormalMap};

/// Constant speed V_x along x in the reference frame, as the thesis commanded (docs/conventions.md):
/// x = x_0 + V_x t, y = h + b √(1 − u²) with u = (x − g)/a,
/// ẏ = −(b/a) u/√(1 − u²) · V_x, ÿ = −(b/a²)(1 − u²)^(−3/2) · V_x².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseConstantVx {
    /// The ellipse.
    pub ellipse: Ellipse,
    /// x_0, m.
    pub x0: f64,
    /// V_x, m/s.
    pub vx: f64,
}

impl EllipseConstantVx {
    /// Checked: the path x_0 … x_0 + V_x·duration stays inside |x − g| < a. An error names the
    /// scenario's keys: `start` (x_0) where the path starts outside, `vx` where it leaves.
    pub fn new(ellipse: Ellipse, x0: f64, vx: f64, duration: f64) -> Result<Self, ModelError> {
        require_finite("vx", vx)?;
        if ellipse.theta_at_x(x0).is_none() {
            return Err(ModelError::invalid(
                "start",
                x0,
                "must satisfy |x − g| < a on the ellipse",
            ));
        }
        let end = x0 + vx * duration;
        if ellipse.theta_at_x(end).is_none() {
            return Err(ModelError::invalid(
                "vx",
                vx,
                format!(
                    "the path reaches x = start + vx · duration = {end} m, outside the ellipse's \
                     |x − g| < a"
                ),
            ));
        }
        Ok(EllipseConstantVx { ellipse, x0, vx })
    }
}

impl Trajectory for EllipseConstantVx {
    fn sample(&self, t: f64) -> Setpoint {
        let e = &self.ellipse;
        let x = self.x0 + self.vx * t;
        let u = (x - e.g) / e.a;
        let w = (1.0 - u * u).sqrt();
        let dy_dx = -(e.b / e.a) * u / w;
        let d2y_dx2 = -(e.b / (e.a * e.a)) / (w * w * w);
        Setpoint {
            pos: Vector2::new(x, e.h + e.b * w),
            vel: Vector2::new(self.vx, dy_dx * self.vx),
            acc: Vector2::new(0.0, d2y_dx2 * self.vx * self.vx),
        }
    }
}

/// Constant speed V along the arc (constant task-space speed): s = V t, Y_d = P(θ(s)),
/// Ẏ_d = V t̂, Ÿ_d = −κ V² N̂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseConstantSpeed {
    /// The arc-length coordinates that define s.
    pub map: EllipseNormalMap,
    /// V, m/s.
    pub speed: f64,
}

impl Trajectory for EllipseConstantSpeed {
    fn sample(&self, t: f64) -> Setpoint {
        let e = &self.map.ellipse;
        let theta = self.map.theta_at_arc_length(self.speed * t);
        let n = e.normal(theta);
        let tan = tangent_of_normal(&n);
        Setpoint {
            pos: e.point(theta),
            vel: tan * self.speed,
            acc: -n * (e.curvature(theta) * self.speed * self.speed),
        }
    }
}
