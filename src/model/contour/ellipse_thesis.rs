//! The thesis' task mapping for the ellipse, eqs. (2.36)–(2.42), as printed.
//!
//! The printed closed forms of L_ct and J_ct contain neither g nor h: they are (2.36) with
//! (2.39)–(2.41) for an ellipse centred at the origin. We evaluate them in centred coordinates
//! ξ = x − g, η = y − h (docs/errata.md E12). With r = a²/b² and k = η/ξ:
//! Δ = √(1 + r² k²) (2.40), n0 = (1, r k)/Δ (2.39), t0 = (−r k, 1)/Δ (2.41),
//! L_ct = [(ξ + r η²/ξ)/Δ, (1 − r) η/Δ], and J_ct of (2.42). J_ct depends on k alone, since L_ct
//! is homogeneous of degree one. Both are singular at ξ = 0 (the ellipse's vertex on the y axis).

use nalgebra::{Matrix2, Vector2};

use super::{Ellipse, TaskMap};
use crate::model::scalar::{c, Scalar};

/// The mapping (2.36)–(2.42) on an ellipse (2.35).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseThesisMap {
    /// The ellipse.
    pub ellipse: Ellipse,
}

impl EllipseThesisMap {
    /// ξ = x − g, η = y − h, r = a²/b², k = η/ξ.
    fn centred<T: Scalar>(&self, y: &Vector2<T>) -> (T, T, T, T) {
        let e = &self.ellipse;
        let xi = y[0] - c(e.g);
        let eta = y[1] - c(e.h);
        let r: T = c(e.a * e.a / (e.b * e.b));
        (xi, eta, r, eta / xi)
    }

    /// Δ of (2.40) = √(1 + a⁴ (y − h)² / (b⁴ (x − g)²)).
    pub fn delta<T: Scalar>(&self, y: &Vector2<T>) -> T {
        let (_, _, r, k) = self.centred(y);
        (T::one() + r * r * k * k).sqrt()
    }

    /// The unit vectors n0 (2.39) and t0 (2.41) as printed.
    pub fn printed_unit_vectors<T: Scalar>(&self, y: &Vector2<T>) -> (Vector2<T>, Vector2<T>) {
        let (_, _, r, k) = self.centred(y);
        let d = (T::one() + r * r * k * k).sqrt();
        (
            Vector2::new(T::one() / d, r * k / d),
            Vector2::new(-r * k / d, T::one() / d),
        )
    }

    /// (2.36) read literally: [n0·Y, t0·Y] with Y = [x, y] measured from the origin and n0, t0
    /// of (2.39), (2.41) (which do use g, h). Equals [`TaskMap::task_coords`] only for g = h = 0.
    pub fn literal_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T> {
        let (n0, t0) = self.printed_unit_vectors(y);
        Vector2::new(n0.dot(y), t0.dot(y))
    }

    /// dJ_ct/dk, for J̇_ct = dJ_ct/dk · k̇.
    fn jacobian_dk<T: Scalar>(r: T, k: T) -> Matrix2<T> {
        let d2 = T::one() + r * r * k * k;
        let d = d2.sqrt();
        let d3 = d2 * d;
        let d5 = d3 * d2;
        let three: T = c(3.0);
        let two: T = c(2.0);
        let one = T::one();
        let a11 = one + r * (two * r - one) * k * k;
        let a12 = r * (two - r) * k + r * r * r * k * k * k;
        let a21 = (one - r) * r * r * k * k * k;
        let a22 = one - r;
        let dd = three * r * r * k / d5; // −d(Δ⁻³)/dk
        Matrix2::new(
            two * r * (two * r - one) * k / d3 - dd * a11,
            (r * (two - r) + three * r * r * r * k * k) / d3 - dd * a12,
            three * (one - r) * r * r * k * k / d3 - dd * a21,
            -dd * a22,
        )
    }
}

impl TaskMap for EllipseThesisMap {
    /// L_ct(Y) as printed after (2.41): (1/Δ)[ξ + a² η²/(b² ξ), (1 − a²/b²) η], in m.
    fn task_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T> {
        let (xi, eta, r, k) = self.centred(y);
        let d = (T::one() + r * r * k * k).sqrt();
        Vector2::new((xi + r * eta * eta / xi) / d, (T::one() - r) * eta / d)
    }

    /// J_ct of (2.42) as printed:
    /// j11 = [1 + r(2r − 1)k²]/Δ³, j12 = [r(2 − r)k + r³k³]/Δ³,
    /// j21 = (1 − r) r² k³/Δ³, j22 = (1 − r)/Δ³.
    fn jacobian<T: Scalar>(&self, y: &Vector2<T>) -> Matrix2<T> {
        let (_, _, r, k) = self.centred(y);
        let d2 = T::one() + r * r * k * k;
        let d3 = d2 * d2.sqrt();
        let one = T::one();
        let two: T = c(2.0);
        Matrix2::new(
            (one + r * (two * r - one) * k * k) / d3,
            (r * (two - r) * k + r * r * r * k * k * k) / d3,
            (one - r) * r * r * k * k * k / d3,
            (one - r) / d3,
        )
    }

    /// J̇_ct = dJ_ct/dk · k̇ with k̇ = (η̇ ξ − η ξ̇)/ξ².
    fn jacobian_dot<T: Scalar>(&self, y: &Vector2<T>, yd: &Vector2<T>) -> Matrix2<T> {
        let (xi, eta, r, k) = self.centred(y);
        let kd = (yd[1] * xi - eta * yd[0]) / (xi * xi);
        Self::jacobian_dk(r, k) * kd
    }

    /// The printed n0 and t0 of (2.39), (2.41) (docs/errata.md E13: this t0 points against the
    /// travel of simulation 10).
    fn frame<T: Scalar>(&self, y: &Vector2<T>) -> (Vector2<T>, Vector2<T>) {
        self.printed_unit_vectors(y)
    }
}
