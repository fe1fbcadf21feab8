//! Desired contours and the task frames on them, eqs. (2.35)–(2.45).
//!
//! A [`TaskMap`] turns a reference-frame point Y = [x, y] (m) into task coordinates
//! X = [n, t] (m): n along the normal, positive into the material, t along the direction of
//! travel. Three maps: the straight edge of simulations 1–9, the thesis' ellipse mapping
//! (2.36)–(2.42) as printed, and the project's normal-distance/arc-length coordinates on the
//! ellipse (docs/conventions.md, proofs/task_coordinates.md).

mod composite;
mod ellipse;
mod ellipse_normal;
mod ellipse_thesis;
mod gauss_legendre;
mod straight;

pub use composite::{task_state, TaskState};
pub use ellipse::Ellipse;
pub use ellipse_normal::EllipseNormalMap;
pub use ellipse_thesis::EllipseThesisMap;
pub use gauss_legendre::GaussLegendre;
pub use straight::StraightEdge;

use nalgebra::{Matrix2, Vector2};

use crate::model::scalar::Scalar;

/// A map from the reference frame to task coordinates, X = L_ct(Y).
pub trait TaskMap {
    /// X = L_ct(Y) = [n, t], in m.
    fn task_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T>;

    /// J_ct(Y) = ∂L_ct/∂Y (dimensionless), so that Ẋ = J_ct Ẏ, eq. (2.43).
    fn jacobian<T: Scalar>(&self, y: &Vector2<T>) -> Matrix2<T>;

    /// J̇_ct(Y, Ẏ) = Σ_k ∂J_ct/∂Y_k · Ẏ_k, in 1/s, for J̇ of (2.45).
    fn jacobian_dot<T: Scalar>(&self, y: &Vector2<T>, yd: &Vector2<T>) -> Matrix2<T>;

    /// The task frame's unit vectors (n̂, t̂) at Y, in the reference frame.
    fn frame<T: Scalar>(&self, y: &Vector2<T>) -> (Vector2<T>, Vector2<T>);
}

/// The maps a scenario can choose, dispatched without dynamic calls.
#[derive(Debug, Clone, PartialEq)]
pub enum Contour {
    /// Straight edge y = y0, n = y, t = x (simulations 1–9).
    Straight(StraightEdge),
    /// The thesis' ellipse mapping (2.36)–(2.42), as printed.
    EllipseThesis(EllipseThesisMap),
    /// Normal distance and arc length on the ellipse (the project's coordinates).
    EllipseNormal(EllipseNormalMap),
}

impl TaskMap for Contour {
    fn task_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T> {
        match self {
            Contour::Straight(m) => m.task_coords(y),
            Contour::EllipseThesis(m) => m.task_coords(y),
            Contour::EllipseNormal(m) => m.task_coords(y),
        }
    }
    fn jacobian<T: Scalar>(&self, y: &Vector2<T>) -> Matrix2<T> {
        match self {
            Contour::Straight(m) => m.jacobian(y),
            Contour::EllipseThesis(m) => m.jacobian(y),
            Contour::EllipseNormal(m) => m.jacobian(y),
        }
    }
    fn jacobian_dot<T: Scalar>(&self, y: &Vector2<T>, yd: &Vector2<T>) -> Matrix2<T> {
        match self {
            Contour::Straight(m) => m.jacobian_dot(y, yd),
            Contour::EllipseThesis(m) => m.jacobian_dot(y, yd),
            Contour::EllipseNormal(m) => m.jacobian_dot(y, yd),
        }
    }
    fn frame<T: Scalar>(&self, y: &Vector2<T>) -> (Vector2<T>, Vector2<T>) {
        match self {
            Contour::Straight(m) => m.frame(y),
            Contour::EllipseThesis(m) => m.frame(y),
            Contour::EllipseNormal(m) => m.frame(y),
        }
    }
}

/// t̂ from n̂ by a −90° rotation: (n_y, −n_x). With n̂ = +y this gives t̂ = +x, the straight
/// edge's frame, so that (t̂, n̂) is right-handed (docs/conventions.md).
#[inline(always)]
pub fn tangent_of_normal<T: Scalar>(n: &Vector2<T>) -> Vector2<T> {
    Vector2::new(n[1], -n[0])
}
