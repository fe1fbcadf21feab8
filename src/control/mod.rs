//! Controllers of chapter III: the computed-torque inner loop (3.2)–(3.4) and the outer loops
//! that choose the task acceleration v (3.5).
//!
//! Every controller implements [`Law`] in its own file (its law, its gains by name with units,
//! its integrator states, its scenario table) and is registered by one line in `registry.rs`
//! (docs/controllers.md, "Adding a controller"). All laws are generic over the scalar type so
//! that the closed loop can be linearised with dual numbers. Diagonal gain matrices are
//! `Vector2` = (normal, tangential).

mod admittance;
mod cartesian_impedance;
mod estimator;
mod force_tracking;
mod forward_dynamics;
mod fuzzy_supervisor;
mod gain;
mod hybrid_impedance;
mod impedance;
mod inertia_estimator;
mod inner_loop;
pub mod law;
mod parallel;
mod registry;
mod schedule;
mod simultaneous;

pub use admittance::{Admittance, AdmittanceOutput, AdmittanceTable};
pub use cartesian_impedance::{CartesianImpedance, CartesianImpedanceTable};
pub use estimator::{
    estimator_rates, nominal_removal_rate, planned_normal_force, window_estimates, Adaptation,
    RemovalEstimator, ESTIMATOR_STATES, MIN_IMPULSE,
};
pub use force_tracking::{ForceTracking, ForceTrackingTable};
pub use forward_dynamics::{ForwardDynamics, ForwardDynamicsTable, VIRTUAL_DAMPING};
pub use fuzzy_supervisor::{
    Consequent, FuzzySupervisor, FuzzySupervisorTable, RuleTable, SetTable, Trapezoid,
};
pub use gain::{Gain, GainKind};
pub use hybrid_impedance::{HybridImpedance, HybridImpedanceTable};
pub use impedance::{Impedance, ImpedanceTable};
pub use inertia_estimator::{
    coriolis_transpose_regressor, dynamics_regressor, inertia_is_physical, momentum_regressor,
    payload_change, InertiaEstimation, InertiaEstimator, InertiaVector, INERTIA_PARAMETERS,
};
pub use inner_loop::{computed_torque, jacobian_transpose};
pub use law::{Actuation, Law, Setting, StateInfo};
pub use parallel::{Parallel, ParallelTable};
pub use registry::{Controller, ControllerTable};
pub use schedule::{GainSchedule, ScheduleRule, ScheduleTable, ScheduledTable};
pub use simultaneous::{GainsTable, SimultaneousPF};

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
/// controller's task coordinates, and the joint angles q (rad) with the task Jacobian J = ∂X/∂q
/// there (m/rad), for a law that works in joint space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<T: Scalar> {
    pub x: Vector2<T>,
    pub xd: Vector2<T>,
    pub f: Vector2<T>,
    pub q: Vector2<T>,
    pub j: nalgebra::Matrix2<T>,
}

impl<T: Scalar> Measurement<T> {
    /// A measurement of the task state alone (q = 0, J = I): for a law that reads only X, Ẋ
    /// and F, as every task-space law does; a joint-space law needs the full measurement.
    pub fn in_task(x: Vector2<T>, xd: Vector2<T>, f: Vector2<T>) -> Self {
        Measurement {
            x,
            xd,
            f,
            q: Vector2::zeros(),
            j: nalgebra::Matrix2::identity(),
        }
    }
}
