//! The straight edge of simulations 1–9.

use nalgebra::{Matrix2, Vector2};

use super::TaskMap;
use crate::model::scalar::Scalar;

/// The straight edge y = y0 (m), the material on the side of larger y: n = y, t = x, so the
/// desired contour is n = y0 (docs/conventions.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightEdge {
    /// The desired contour's height y0 in m (0.4 m in the thesis).
    pub y0: f64,
}

impl TaskMap for StraightEdge {
    /// X = [n, t] = [y, x].
    fn task_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T> {
        Vector2::new(y[1], y[0])
    }
    /// J_ct = [[0, 1], [1, 0]].
    fn jacobian<T: Scalar>(&self, _y: &Vector2<T>) -> Matrix2<T> {
        Matrix2::new(T::zero(), T::one(), T::one(), T::zero())
    }
    /// J̇_ct = 0.
    fn jacobian_dot<T: Scalar>(&self, _y: &Vector2<T>, _yd: &Vector2<T>) -> Matrix2<T> {
        Matrix2::zeros()
    }
    /// n̂ = +y, t̂ = +x.
    fn frame<T: Scalar>(&self, _y: &Vector2<T>) -> (Vector2<T>, Vector2<T>) {
        (
            Vector2::new(T::zero(), T::one()),
            Vector2::new(T::one(), T::zero()),
        )
    }
}
