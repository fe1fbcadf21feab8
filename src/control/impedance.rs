//! Hogan's impedance control, eqs. (3.7)–(3.8), and its modification with a desired force (3.14).

use nalgebra::Vector2;

use super::{Measurement, OuterLoop, Reference, INTEGRATORS};
use crate::model::scalar::{c, Scalar};

/// Target impedance M_d Ẍ + B(Ẋ − Ẋ_d) + K(X − X_d) = −(F − F_d), with diagonal M_d (kg),
/// B (N·s/m), K (N/m) and desired force F_d (N); F_d = 0 is (3.7), F_d ≠ 0 is (3.14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impedance {
    pub mass: Vector2<f64>,
    pub damping: Vector2<f64>,
    pub stiffness: Vector2<f64>,
    pub desired_force: Vector2<f64>,
}

impl OuterLoop for Impedance {
    /// v = −M_d⁻¹ [(F − F_d) + B(Ẋ − Ẋ_d) + K(X − X_d)], eq. (3.8) (with F_d: (3.14), (4.2)).
    /// As printed, the target has M_d Ẍ, not M_d (Ẍ − Ẍ_d).
    fn command<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        _z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let fd = r.desired_force(&self.desired_force);
        let v = Vector2::from_fn(|i, _| {
            -((m.f[i] - fd[i])
                + c::<T>(self.damping[i]) * (m.xd[i] - r.xd[i])
                + c::<T>(self.stiffness[i]) * (m.x[i] - r.x[i]))
                / c(self.mass[i])
        });
        (v, [T::zero(); INTEGRATORS])
    }
}
