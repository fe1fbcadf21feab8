//! Controllers of chapter III: the computed-torque inner loop (3.2)–(3.4) and the outer loops
//! that choose the task acceleration v (3.5).
//!
//! Every outer loop implements [`OuterLoop`]; a new controller is one new file and one variant
//! of [`Controller`]. All laws are generic over the scalar type so that the closed loop can be
//! linearised with dual numbers. Diagonal gain matrices are `Vector2` = (normal, tangential).

mod estimator;
mod gain;
mod hybrid_impedance;
mod impedance;
mod inner_loop;
mod schedule;
mod simultaneous;

pub use estimator::{
    estimator_rates, nominal_removal_rate, planned_normal_force, window_estimates, Adaptation,
    RemovalEstimator, ESTIMATOR_STATES, MIN_IMPULSE,
};
pub use gain::{Gain, GainKind};
pub use hybrid_impedance::HybridImpedance;
pub use impedance::Impedance;
pub use inner_loop::computed_torque;
pub use schedule::{GainSchedule, ScheduleRule};
pub use simultaneous::SimultaneousPF;

use nalgebra::Vector2;

use crate::model::scalar::Scalar;

/// Number of integrator states any outer loop may use: ∫e_pn, ∫e_pt, ∫e_fn, ∫e_ft.
pub const INTEGRATORS: usize = 4;

/// The desired motion in the controller's task coordinates: X_d (m), Ẋ_d (m/s), Ẍ_d (m/s²),
/// and the desired force F_d (N) where a plan sets it online (an adaptive plan,
/// docs/adaptive.md); `None`: the controller's own F_d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<T: Scalar> {
    pub x: Vector2<T>,
    pub xd: Vector2<T>,
    pub xdd: Vector2<T>,
    pub f_d: Option<Vector2<T>>,
}

impl<T: Scalar> Reference<T> {
    /// F_d (N): the reference's where it has one, else `own`.
    pub fn desired_force(&self, own: &Vector2<f64>) -> Vector2<T> {
        self.f_d
            .unwrap_or_else(|| own.map(crate::model::scalar::c::<T>))
    }
}

/// What the outer loop measures: X (m), Ẋ (m/s) and the contact force F = [F_n, F_t] (N) in the
/// controller's task coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<T: Scalar> {
    pub x: Vector2<T>,
    pub xd: Vector2<T>,
    pub f: Vector2<T>,
}

/// An outer loop: from reference, measurement and its integrator states z, the task
/// acceleration v and the rates ż.
pub trait OuterLoop {
    /// v (m/s²) and ż.
    fn command<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]);
}

/// The outer loops a scenario can choose.
#[derive(Debug, Clone, PartialEq)]
pub enum Controller {
    /// Impedance control (3.7)/(3.8), or with a desired force (3.14).
    Impedance(Impedance),
    /// Hybrid impedance control (3.17)–(3.19).
    HybridImpedance(HybridImpedance),
    /// Simultaneous position/force control (3.20)–(3.21), one set of gains.
    Simultaneous(SimultaneousPF),
    /// Simultaneous position/force control with gain switching (simulations 7, 8).
    Scheduled(GainSchedule),
}

impl Controller {
    /// Names of the controller's modes; the mode index selects one.
    pub fn mode_names(&self) -> &'static [&'static str] {
        match self {
            Controller::Impedance(_) => &["impedance"],
            Controller::HybridImpedance(_) => &["hybrid_impedance"],
            Controller::Simultaneous(_) => &["position_force"],
            Controller::Scheduled(_) => &["position", "force"],
        }
    }

    /// The same controller with the desired force F_d (N) replaced: an adaptive plan's
    /// (docs/adaptive.md). Impedance (3.14) and simultaneous P/F (3.20) use F_d; the others are
    /// returned unchanged. No allocation: every controller is plain data.
    pub fn with_desired_force(&self, fd: Vector2<f64>) -> Controller {
        let mut c = self.clone();
        match &mut c {
            Controller::Impedance(i) => i.desired_force = fd,
            Controller::Simultaneous(g) => g.desired_force = fd,
            _ => {}
        }
        c
    }

    /// v and ż in mode `mode`.
    pub fn command<T: Scalar>(
        &self,
        mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        match self {
            Controller::Impedance(c) => c.command(r, m, z),
            Controller::HybridImpedance(c) => c.command(r, m, z),
            Controller::Simultaneous(c) => c.command(r, m, z),
            Controller::Scheduled(s) => s.mode(mode).command(r, m, z),
        }
    }
}
