//! The layout of the continuous state x = [q1, q2, q̇1, q̇2, z1 … z4, ∫F_n, ∫F_t] (rad, rad/s,
//! the controller's integrator states, N·s) and a typed view of it.

use nalgebra::Vector2;

use crate::control::INTEGRATORS;
use crate::model::scalar::Scalar;

/// Index of the joint angles q1, q2 (rad) in the state.
pub const Q: usize = 0;
/// Index of the joint rates q̇1, q̇2 (rad/s).
pub const QD: usize = 2;
/// Index of the controller's integrator states z (control::Law::STATES).
pub const Z: usize = 4;
/// Index of the impulse states ∫F_n dt, ∫F_t dt (N·s), which make time-averaged forces exact
/// however short the force's spikes.
pub const IMPULSE: usize = Z + INTEGRATORS;
/// Number of continuous states: q (2), q̇ (2), controller integrators, impulses (2).
pub const STATES: usize = IMPULSE + 2;

/// A typed view of a continuous state x = [q, q̇, z, ∫F] (or of its rates).
#[derive(Debug, Clone, Copy)]
pub struct StateView<'a, T>(pub &'a [T]);

impl<T: Scalar> StateView<'_, T> {
    /// q, rad.
    pub fn q(&self) -> Vector2<T> {
        Vector2::new(self.0[Q], self.0[Q + 1])
    }
    /// q̇, rad/s.
    pub fn qd(&self) -> Vector2<T> {
        Vector2::new(self.0[QD], self.0[QD + 1])
    }
    /// The controller's integrator states z.
    pub fn z(&self) -> [T; INTEGRATORS] {
        std::array::from_fn(|i| self.0[Z + i])
    }
    /// [∫F_n dt, ∫F_t dt], N·s.
    pub fn impulse(&self) -> Vector2<T> {
        Vector2::new(self.0[IMPULSE], self.0[IMPULSE + 1])
    }
}
