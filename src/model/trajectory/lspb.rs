//! Linear segments with parabolic blends, eq. (4.1) (simulation 3).

use nalgebra::Vector2;

use super::{Setpoint, Trajectory};
use crate::error::{require_finite, ModelError};
use crate::number::Sig;

/// The tangential LSPB profile of (4.1) from x_t0 at t = 0 to x_f at t_f with cruise speed V_t:
/// t_b = (x_t0 − x_f + V_t t_f)/V_t, a_t = V_t/t_b;
/// x_t = x_t0 + a_t t²/2 on [0, t_b], (x_f + x_t0 − V_t t_f)/2 + V_t t on (t_b, t_f − t_b],
/// x_f − a_t t_f²/2 + a_t t_f t − a_t t²/2 on (t_f − t_b, t_f]; held at the ends outside [0, t_f].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lspb {
    /// x_t0, m.
    pub x0: f64,
    /// x_f, m.
    pub xf: f64,
    /// V_t, m/s.
    pub v: f64,
    /// t_f, s.
    pub tf: f64,
    tb: f64,
    a: f64,
}

impl Lspb {
    /// A profile, checked: t_f > 0, x_f ≠ x_t0, V_t of the sign of x_f − x_t0 with
    /// |x_f − x_t0|/t_f < |V_t| ≤ 2 |x_f − x_t0|/t_f, so that 0 < t_b ≤ t_f/2 (the blends do not
    /// overlap and the cruise reaches x_f in time).
    pub fn new(x0: f64, xf: f64, v: f64, tf: f64) -> Result<Self, ModelError> {
        // Errors name the scenario file's keys: start, end, speed, final_time.
        for (field, val) in [("start", x0), ("end", xf), ("speed", v), ("final_time", tf)] {
            require_finite(field, val)?;
        }
        if tf <= 0.0 {
            return Err(ModelError::invalid("final_time", tf, "must be > 0"));
        }
        let dist = xf - x0;
        if dist == 0.0 {
            return Err(ModelError::invalid("end", xf, "must differ from start"));
        }
        let (lo, hi) = (dist.abs() / tf, 2.0 * dist.abs() / tf);
        if v.signum() != dist.signum() || !(v.abs() > lo && v.abs() <= hi) {
            return Err(ModelError::invalid(
                "speed",
                v,
                format!(
                    "from {x0} m to {xf} m in {tf} s needs {} < |speed| ≤ {} m/s, with the \
                     sign of end − start (so that the blends, eq. (4.1), fit: 0 < t_b ≤ t_f/2)",
                    Sig(lo, 6),
                    Sig(hi, 6)
                ),
            ));
        }
        let tb = (x0 - xf + v * tf) / v;
        Ok(Lspb {
            x0,
            xf,
            v,
            tf,
            tb,
            a: v / tb,
        })
    }

    /// Simulation 3: from 0.1 m to 0.2 m in 10 s at V_t = 0.015 m/s.
    pub fn thesis() -> Self {
        Self::new(0.1, 0.2, 0.015, 10.0).expect("valid constants")
    }

    /// Blend time t_b, s.
    pub fn blend_time(&self) -> f64 {
        self.tb
    }

    /// Blend acceleration a_t, m/s².
    pub fn acceleration(&self) -> f64 {
        self.a
    }

    /// (x_t, ẋ_t, ẍ_t) at time t, m, m/s, m/s².
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (a, tb, tf, v) = (self.a, self.tb, self.tf, self.v);
        if t <= 0.0 {
            (self.x0, 0.0, 0.0)
        } else if t <= tb {
            (self.x0 + a * t * t / 2.0, a * t, a)
        } else if t <= tf - tb {
            ((self.xf + self.x0 - v * tf) / 2.0 + v * t, v, 0.0)
        } else if t <= tf {
            (
                self.xf - a * tf * tf / 2.0 + a * tf * t - a * t * t / 2.0,
                a * (tf - t),
                -a,
            )
        } else {
            (self.xf, 0.0, 0.0)
        }
    }
}

/// An LSPB along the straight edge y = y0: Y_d = (x_t, y0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LspbLine {
    /// The tangential profile.
    pub profile: Lspb,
    /// The edge's y0, m.
    pub y0: f64,
}

impl Trajectory for LspbLine {
    fn sample(&self, t: f64) -> Setpoint {
        let (x, v, a) = self.profile.eval(t);
        Setpoint {
            pos: Vector2::new(x, self.y0),
            vel: Vector2::new(v, 0.0),
            acc: Vector2::new(a, 0.0),
        }
    }
}
