//! Hybrid impedance control, eqs. (3.15)–(3.19).

use nalgebra::Vector2;

use super::{Measurement, OuterLoop, Reference, INTEGRATORS};
use crate::model::scalar::{c, Scalar};

/// M_d (Ẍ − S Ẍ_d) + B_d (Ẋ − S Ẋ_d) + K_d S (X − X_d) = −(F − S′ F_d), eq. (3.17), with the
/// selection S = diag(s) (1: position control, 0: force control) and S′ = I − S. The thesis'
/// simulation 4 has S = diag(0, 1): force control along n, position control along t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridImpedance {
    /// Diagonal of M_d, kg.
    pub mass: Vector2<f64>,
    /// Diagonal of B_d, N·s/m.
    pub damping: Vector2<f64>,
    /// Diagonal of K_d, N/m (only the position-controlled entries act).
    pub stiffness: Vector2<f64>,
    /// Diagonal of S: true where position is controlled.
    pub position_controlled: [bool; 2],
    /// F_d, N (only the force-controlled entries act).
    pub desired_force: Vector2<f64>,
}

impl OuterLoop for HybridImpedance {
    /// v = S Ẍ_d − M_d⁻¹ [B_d (Ẋ − S Ẋ_d) + K_d S (X − X_d) + (F − S′ F_d)], eq. (3.19).
    fn command<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        _z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let v = Vector2::from_fn(|i, _| {
            let (s, s_prime) = if self.position_controlled[i] {
                (T::one(), T::zero())
            } else {
                (T::zero(), T::one())
            };
            s * r.xdd[i]
                - (c::<T>(self.damping[i]) * (m.xd[i] - s * r.xd[i])
                    + c::<T>(self.stiffness[i]) * s * (m.x[i] - r.x[i])
                    + (m.f[i] - s_prime * c(self.desired_force[i])))
                    / c(self.mass[i])
        });
        (v, [T::zero(); INTEGRATORS])
    }
}
