//! A compliant wrist (tool holder): the wheel, of mass m_w, held on an isotropic spring–damper
//! (stiffness k_w, damping b_w) from the arm's flange, as compliant holders for deburring are
//! built (docs/deployment.md).
//!
//! With δ = Y_w − Y_f the wheel's offset from the flange point Y_f = L(q) (m, reference frame),
//! the holder pulls the flange with S = k_w δ + b_w δ̇ and the wheel with −S. The workpiece pushes
//! the wheel with −F (F = n̂ F_n + t̂ F_t, the force the wheel exerts on the workpiece, (2.17)):
//!
//! - arm: M q̈ + C q̇ + F_s = τ + J_cᵀ S (rigid: S = −F, (2.31));
//! - wheel: m_w (J_c q̈ + J̇_c q̇ + δ̈) = −F − S.
//!
//! A force sensor between flange and holder reads −S in the controller's frame, which equals the
//! contact force F in equilibrium.

use nalgebra::Vector2;

use crate::error::{require_non_negative, require_positive, ModelError};
use crate::model::scalar::{c, Scalar};

/// Number of wrist states: δ (2, m) and δ̇ (2, m/s), reference frame.
pub const WRIST_STATES: usize = 4;

/// The holder's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrist {
    /// k_w, N/m.
    pub stiffness: f64,
    /// b_w, N·s/m.
    pub damping: f64,
    /// m_w, the wheel and the holder's moving part, kg.
    pub mass: f64,
}

impl Wrist {
    /// A validated wrist: stiffness and mass finite and > 0, damping finite and ≥ 0.
    pub fn new(stiffness: f64, damping: f64, mass: f64) -> Result<Self, ModelError> {
        Ok(Wrist {
            stiffness: require_positive("stiffness", stiffness)?,
            damping: require_non_negative("damping", damping)?,
            mass: require_positive("mass", mass)?,
        })
    }

    /// The force S = k_w δ + b_w δ̇ (N) with which the holder pulls the flange.
    pub fn force<T: Scalar>(&self, delta: &Vector2<T>, delta_dot: &Vector2<T>) -> Vector2<T> {
        delta * c::<T>(self.stiffness) + delta_dot * c::<T>(self.damping)
    }

    /// The natural frequency √(k_w/m_w) of the wheel on its holder, rad/s.
    pub fn omega(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
}
