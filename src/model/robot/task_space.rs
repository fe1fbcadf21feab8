//! Task-space dynamics of the arm, eqs. (2.26)–(2.29).

use nalgebra::{Matrix2, Vector2};

use crate::model::scalar::Scalar;

/// The coefficients of (2.28), M_t Ẍ + C_t Ẋ + F_st = F_act − F (no gravity in the plane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskSpaceDynamics<T: Scalar> {
    /// M_t = J⁻ᵀ M J⁻¹, kg (task inertia).
    pub m_t: Matrix2<T>,
    /// C_t = J⁻ᵀ [C J⁻¹ − M J⁻¹ J̇ J⁻¹], kg/s.
    pub c_t: Matrix2<T>,
    /// F_st = J⁻ᵀ F_s, N.
    pub f_st: Vector2<T>,
    /// F_act = J⁻ᵀ τ, N.
    pub f_act: Vector2<T>,
}

/// Eq. (2.29) from the joint-space terms M, C, F_s, τ and the task Jacobian J (Ẋ = J q̇) with its
/// time derivative J̇. `None` where J is singular.
pub fn task_space_dynamics<T: Scalar>(
    m: &Matrix2<T>,
    c: &Matrix2<T>,
    j: &Matrix2<T>,
    jdot: &Matrix2<T>,
    f_s: &Vector2<T>,
    tau: &Vector2<T>,
) -> Option<TaskSpaceDynamics<T>> {
    let j_inv = j.try_inverse()?;
    let j_inv_t = j_inv.transpose();
    Some(TaskSpaceDynamics {
        m_t: j_inv_t * m * j_inv,
        c_t: j_inv_t * (c * j_inv - m * j_inv * jdot * j_inv),
        f_st: j_inv_t * f_s,
        f_act: j_inv_t * tau,
    })
}
