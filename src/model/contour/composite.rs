//! The composite map from joint space to task space, J = J_ct J_c and J̇ of (2.45).

use nalgebra::{Matrix2, Vector2};

use super::TaskMap;
use crate::model::robot::Manipulator;
use crate::model::scalar::Scalar;

/// Positions, velocities and Jacobians of one state (q, q̇) in the reference and task frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskState<T: Scalar> {
    /// Tool point Y = [x, y], m.
    pub y: Vector2<T>,
    /// Ẏ = J_c q̇, m/s (2.44).
    pub yd: Vector2<T>,
    /// X = L_ct(Y) = [n, t], m.
    pub x: Vector2<T>,
    /// Ẋ = J q̇, m/s (2.43)–(2.45).
    pub xd: Vector2<T>,
    /// J_c(q), m/rad.
    pub j_c: Matrix2<T>,
    /// J = J_ct J_c, m/rad (2.45).
    pub j: Matrix2<T>,
    /// J̇ = J̇_ct J_c + J_ct J̇_c, m/(rad·s) (2.45).
    pub jdot: Matrix2<T>,
}

/// Evaluates (2.43)–(2.45) for an arm and a task map at (q, q̇).
pub fn task_state<R: Manipulator, M: TaskMap, T: Scalar>(
    arm: &R,
    map: &M,
    q: &Vector2<T>,
    qd: &Vector2<T>,
) -> TaskState<T> {
    let y = arm.forward_kinematics(q);
    let j_c = arm.jacobian(q);
    let yd = j_c * qd;
    let j_ct = map.jacobian(&y);
    let j = j_ct * j_c;
    let jdot = map.jacobian_dot(&y, &yd) * j_c + j_ct * arm.jacobian_dot(q, qd);
    TaskState {
        y,
        yd,
        x: map.task_coords(&y),
        xd: j * qd,
        j_c,
        j,
        jdot,
    }
}
