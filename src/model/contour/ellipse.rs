//! The ellipse (2.35) and its geometry on the upper arc.

use nalgebra::Vector2;

use crate::error::{require_finite, require_positive, ModelError};
use crate::model::scalar::{c, Scalar};

/// The ellipse (x − g)²/a² + (y − h)²/b² = 1 of (2.35), axes along x and y; all in m.
/// Parametrised as P(θ) = (g + a cos θ, h + b sin θ); the upper arc is 0 < θ < π.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Semi-axis along x, m.
    pub a: f64,
    /// Semi-axis along y, m.
    pub b: f64,
    /// Centre's x, m.
    pub g: f64,
    /// Centre's y, m.
    pub h: f64,
}

/// The tightest radius of curvature an ellipse contour may have, m (the thesis' ellipse: 0.1 m).
pub const MIN_BEND_RADIUS: f64 = 1e-3;

impl Ellipse {
    /// Simulation 10's ellipse: a = 0.4, b = 0.2, g = 0, h = 0.25 m (docs/conventions.md).
    pub const THESIS: Ellipse = Ellipse {
        a: 0.4,
        b: 0.2,
        g: 0.0,
        h: 0.25,
    };

    /// An ellipse with a, b > 0, g, h finite and no bend tighter than [`MIN_BEND_RADIUS`].
    pub fn new(a: f64, b: f64, g: f64, h: f64) -> Result<Self, ModelError> {
        for (field, v) in [("a", a), ("b", b)] {
            require_positive(field, v)?;
        }
        for (field, v) in [("g", g), ("h", h)] {
            require_finite(field, v)?;
        }
        // The sharpest bend, at the ends of the longer axis: radius of curvature min(a²/b, b²/a).
        let sharpest = (a * a / b).min(b * b / a);
        if !(sharpest >= MIN_BEND_RADIUS) {
            let (field, v) = if a >= b { ("b", b) } else { ("a", a) };
            return Err(ModelError::invalid(
                field,
                v,
                format!(
                    "the ellipse's sharpest bend, min(a²/b, b²/a) = {} m, must be at least {} m \
                     (a tighter bend is below what the force law resolves: the wheel's contact \
                     is 5 mm long)",
                    crate::number::Sig(sharpest, 3),
                    MIN_BEND_RADIUS
                ),
            ));
        }
        Ok(Ellipse { a, b, g, h })
    }

    /// f(x, y) = (x − g)²/a² + (y − h)²/b² − 1, eq. (2.37): < 0 inside, > 0 outside.
    pub fn implicit<T: Scalar>(&self, y: &Vector2<T>) -> T {
        let xi = (y[0] - c(self.g)) / c(self.a);
        let eta = (y[1] - c(self.h)) / c(self.b);
        xi * xi + eta * eta - T::one()
    }

    /// P(θ), m.
    pub fn point<T: Scalar>(&self, theta: T) -> Vector2<T> {
        Vector2::new(
            c::<T>(self.g) + c::<T>(self.a) * theta.cos(),
            c::<T>(self.h) + c::<T>(self.b) * theta.sin(),
        )
    }

    /// P′(θ) = dP/dθ, m/rad.
    pub fn point_d<T: Scalar>(&self, theta: T) -> Vector2<T> {
        Vector2::new(-c::<T>(self.a) * theta.sin(), c::<T>(self.b) * theta.cos())
    }

    /// σ(θ) = |P′(θ)| = √(a² sin²θ + b² cos²θ), m/rad.
    pub fn speed<T: Scalar>(&self, theta: T) -> T {
        let (s, co) = (theta.sin(), theta.cos());
        let (a, b): (T, T) = (c(self.a), c(self.b));
        (a * a * s * s + b * b * co * co).sqrt()
    }

    /// Outward unit normal N̂(θ) = (b cos θ, a sin θ)/σ(θ).
    pub fn normal<T: Scalar>(&self, theta: T) -> Vector2<T> {
        let sigma = self.speed(theta);
        Vector2::new(
            c::<T>(self.b) * theta.cos() / sigma,
            c::<T>(self.a) * theta.sin() / sigma,
        )
    }

    /// Curvature κ(θ) = a b / σ³ in 1/m (positive: the ellipse is convex).
    pub fn curvature<T: Scalar>(&self, theta: T) -> T {
        let sigma = self.speed(theta);
        c::<T>(self.a * self.b) / (sigma * sigma * sigma)
    }

    /// dκ/dθ = −3 a b (a² − b²) sin θ cos θ / σ⁵, in 1/(m·rad).
    pub fn curvature_d<T: Scalar>(&self, theta: T) -> T {
        let sigma = self.speed(theta);
        let s2 = sigma * sigma;
        c::<T>(-3.0 * self.a * self.b * (self.a * self.a - self.b * self.b))
            * theta.sin()
            * theta.cos()
            / (s2 * s2 * sigma)
    }

    /// The parameter θ of the point of the upper arc at abscissa x (|x − g| < a), rad.
    pub fn theta_at_x(&self, x: f64) -> Option<f64> {
        let u = (x - self.g) / self.a;
        if u.abs() < 1.0 {
            Some(u.acos())
        } else {
            None
        }
    }

    /// The foot point of Y on the ellipse: θ with (Y − P(θ))·P′(θ) = 0, by Newton's method from
    /// the parametric angle of the scaled point. Converges for points off the contour by less
    /// than its smallest radius of curvature b²/a. After the real part has converged, one more
    /// step makes the derivative part of a dual number exact (implicit function theorem).
    pub fn foot_parameter<T: Scalar>(&self, y: &Vector2<T>) -> T {
        let xi = (y[0] - c(self.g)) / c(self.a);
        let eta = (y[1] - c(self.h)) / c(self.b);
        let mut theta = eta.atan2(xi);
        let mut converged = false;
        for _ in 0..50 {
            let p = self.point(theta);
            let pd = self.point_d(theta);
            let pdd = Vector2::new(-c::<T>(self.a) * theta.cos(), -c::<T>(self.b) * theta.sin());
            let r = y - p;
            let g = r.dot(&pd);
            let gd = r.dot(&pdd) - pd.dot(&pd);
            let step = g / gd;
            theta -= step;
            if converged {
                break;
            }
            if crate::model::scalar::re(step).abs() < 1e-15 {
                converged = true;
            }
        }
        theta
    }
}
