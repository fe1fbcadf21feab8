//! Hybrid impedance control, eqs. (3.15)–(3.19).

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{self, Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, Impedance, Measurement, Reference, INTEGRATORS};
use crate::error::ModelError;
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

/// `kind = "hybrid_impedance"`: (3.17)–(3.19); `position_controlled` is the diagonal of S.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridImpedanceTable {
    /// Diagonal of M_d, kg.
    pub mass: [f64; 2],
    /// Diagonal of B_d, N·s/m.
    pub damping: [f64; 2],
    /// Diagonal of K_d, N/m.
    pub stiffness: [f64; 2],
    pub position_controlled: [bool; 2],
    pub desired_force_kgf: Option<[f64; 2]>,
    pub desired_force: Option<[f64; 2]>,
}

impl Law for HybridImpedance {
    type Table = HybridImpedanceTable;
    const MODES: &'static [&'static str] = &["hybrid_impedance"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = &[Impedance::MASS, Impedance::DAMPING, Impedance::STIFFNESS];

    fn from_table(t: &HybridImpedanceTable, _at: &Setting) -> Result<Self, ModelError> {
        Ok(HybridImpedance {
            mass: law::pair("mass", t.mass, true)?,
            damping: law::pair("damping", t.damping, false)?,
            stiffness: law::pair("stiffness", t.stiffness, false)?,
            position_controlled: t.position_controlled,
            desired_force: law::force_pair("desired_force", t.desired_force_kgf, t.desired_force)?,
        })
    }

    /// v = S Ẍ_d − M_d⁻¹ [B_d (Ẋ − S Ẋ_d) + K_d S (X − X_d) + (F − S′ F_d)], eq. (3.19).
    fn command<T: Scalar>(
        &self,
        _mode: usize,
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

    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        self.desired_force
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        let m = match gain.kind {
            Impedance::MASS => &mut self.mass,
            Impedance::DAMPING => &mut self.damping,
            Impedance::STIFFNESS => &mut self.stiffness,
            _ => return None,
        };
        m.get_mut(gain.axis)
    }

    /// K_d on a force-controlled axis does not act: (3.19) multiplies it by S = 0.
    fn acts(&self, gain: Gain) -> bool {
        !(gain.kind == Impedance::STIFFNESS && !self.position_controlled[gain.axis])
    }
}
