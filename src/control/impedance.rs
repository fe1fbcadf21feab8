//! Hogan's impedance control, eqs. (3.7)–(3.8), and its modification with a desired force (3.14).

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{self, AdaptationTable, ForcePlanTable, Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, Measurement, Reference, INTEGRATORS};
use crate::error::ModelError;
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

/// `kind = "impedance"`: (3.7) or, with a desired force, (3.14): given (`desired_force_kgf`,
/// `desired_force` in N), or planned from the wheel the controller assumes
/// (`desired_force_plan`), and optionally re-planned online (`adaptation`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpedanceTable {
    /// Diagonal of M_d, kg.
    pub mass: [f64; 2],
    /// Diagonal of B, N·s/m.
    pub damping: [f64; 2],
    /// Diagonal of K, N/m.
    pub stiffness: [f64; 2],
    pub desired_force_kgf: Option<[f64; 2]>,
    pub desired_force: Option<[f64; 2]>,
    pub desired_force_plan: Option<ForcePlanTable>,
    /// Re-plan F_d online from estimates of Λm and μ (needs `desired_force_plan`).
    pub adaptation: Option<AdaptationTable>,
}

impl Impedance {
    /// M_d, kg.
    pub const MASS: GainKind = GainKind::new("mass", "kg");
    /// B, N·s/m.
    pub const DAMPING: GainKind = GainKind::new("damping", "N·s/m");
    /// K, N/m.
    pub const STIFFNESS: GainKind = GainKind::new("stiffness", "N/m");

    /// v = −M_d⁻¹ [(F − F_d) + B(Ẋ − Ẋ_d) + K(X − X_d)], eq. (3.8) (with F_d: (3.14), (4.2)).
    /// As printed, the target has M_d Ẍ, not M_d (Ẍ − Ẍ_d).
    pub fn acceleration<T: Scalar>(&self, r: &Reference<T>, m: &Measurement<T>) -> Vector2<T> {
        let fd = r.desired_force(&self.desired_force);
        Vector2::from_fn(|i, _| {
            -((m.f[i] - fd[i])
                + c::<T>(self.damping[i]) * (m.xd[i] - r.xd[i])
                + c::<T>(self.stiffness[i]) * (m.x[i] - r.x[i]))
                / c(self.mass[i])
        })
    }
}

impl Law for Impedance {
    type Table = ImpedanceTable;
    const MODES: &'static [&'static str] = &["impedance"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = &[Self::MASS, Self::DAMPING, Self::STIFFNESS];

    fn from_table(t: &ImpedanceTable, at: &Setting) -> Result<Self, ModelError> {
        Ok(Impedance {
            mass: law::pair("mass", t.mass, true)?,
            damping: law::pair("damping", t.damping, false)?,
            stiffness: law::pair("stiffness", t.stiffness, false)?,
            desired_force: law::desired_force(
                t.desired_force_kgf,
                t.desired_force,
                t.desired_force_plan.as_ref(),
                at,
            )?,
        })
    }

    /// (3.8); no integrator states.
    fn command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        _z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        (self.acceleration(r, m), [T::zero(); INTEGRATORS])
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        let m = match gain.kind {
            Self::MASS => &mut self.mass,
            Self::DAMPING => &mut self.damping,
            Self::STIFFNESS => &mut self.stiffness,
            _ => return None,
        };
        m.get_mut(gain.axis)
    }

    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        self.desired_force
    }

    fn with_desired_force(&self, fd: Vector2<f64>) -> Self {
        Impedance {
            desired_force: fd,
            ..*self
        }
    }

    fn adaptation(t: &ImpedanceTable) -> Option<(&AdaptationTable, Option<&ForcePlanTable>)> {
        t.adaptation
            .as_ref()
            .map(|a| (a, t.desired_force_plan.as_ref()))
    }
}
