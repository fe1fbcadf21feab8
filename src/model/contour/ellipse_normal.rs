//! The project's task coordinates on the ellipse: normal distance and arc length.
//!
//! For a point Y near the contour, θ*(Y) is its foot point on the ellipse,
//! n = (Y − P(θ*))·N̂(θ*) the signed distance along the outward normal (positive into the
//! material, which lies outside this interior contour) and t the arc length from the start point
//! θ_s, positive in the direction of travel (decreasing θ on the upper arc, increasing x).
//! Then Y = P + n N̂, dN̂/ds = κ t̂, dt̂/ds = −κ N̂, and
//! J_ct = [N̂ᵀ; t̂ᵀ/(1 + κ n)] (proofs/task_coordinates.md).

use nalgebra::{Matrix2, Vector2};

use super::{tangent_of_normal, Ellipse, GaussLegendre, TaskMap};
use crate::error::ModelError;
use crate::model::scalar::{c, re, Scalar};

/// Largest θ span of one quadrature panel, rad.
const PANEL: f64 = 0.25;

/// Normal-distance / arc-length coordinates on an ellipse, travelled with decreasing θ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseNormalMap {
    /// The ellipse.
    pub ellipse: Ellipse,
    /// θ of the start point (t = 0), rad.
    pub theta_start: f64,
    rule: GaussLegendre,
}

impl EllipseNormalMap {
    /// Coordinates with t = 0 at the point of the upper arc with abscissa `x_start` (m). An
    /// error names the trajectory's key, `start`.
    pub fn new(ellipse: Ellipse, x_start: f64) -> Result<Self, ModelError> {
        let theta_start = ellipse.theta_at_x(x_start).ok_or_else(|| {
            ModelError::invalid("start", x_start, "must satisfy |x − g| < a on the ellipse")
        })?;
        Ok(EllipseNormalMap {
            ellipse,
            theta_start,
            rule: GaussLegendre::new(),
        })
    }

    /// Arc length (m) from θ_s to θ in the direction of travel: ∫_θ^θs σ(φ) dφ.
    pub fn arc_length<T: Scalar>(&self, theta: T) -> T {
        let span = (self.theta_start - re(theta)).abs();
        let panels = (span / PANEL).ceil() as usize;
        self.rule
            .integrate(theta, c(self.theta_start), panels, |phi| {
                self.ellipse.speed(phi)
            })
    }

    /// θ at arc length s (m) from the start, by Newton's method on t(θ) − s (dt/dθ = −σ).
    pub fn theta_at_arc_length(&self, s: f64) -> f64 {
        let mut theta = self.theta_start - s / self.ellipse.speed(self.theta_start);
        for _ in 0..50 {
            let step = (self.arc_length(theta) - s) / self.ellipse.speed(theta);
            theta += step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        theta
    }

    /// (θ*, n) of Y.
    fn foot<T: Scalar>(&self, y: &Vector2<T>) -> (T, T) {
        let theta = self.ellipse.foot_parameter(y);
        let n = (y - self.ellipse.point(theta)).dot(&self.ellipse.normal(theta));
        (theta, n)
    }
}

impl TaskMap for EllipseNormalMap {
    /// X = [n, t]: signed distance along the outward normal and arc length from the start, m.
    fn task_coords<T: Scalar>(&self, y: &Vector2<T>) -> Vector2<T> {
        let (theta, n) = self.foot(y);
        Vector2::new(n, self.arc_length(theta))
    }

    /// J_ct = [N̂ᵀ; t̂ᵀ/(1 + κ n)].
    fn jacobian<T: Scalar>(&self, y: &Vector2<T>) -> Matrix2<T> {
        let (theta, n) = self.foot(y);
        let nh = self.ellipse.normal(theta);
        let th = tangent_of_normal(&nh);
        let scale = T::one() / (T::one() + self.ellipse.curvature(theta) * n);
        Matrix2::new(nh[0], nh[1], th[0] * scale, th[1] * scale)
    }

    /// J̇_ct from ṅ = N̂·Ẏ, ṡ = t̂·Ẏ/(1 + κn), dκ/ds = −κ′(θ)/σ:
    /// row 1: κ ṡ t̂ᵀ; row 2: −κ ṡ N̂ᵀ/(1 + κn) − t̂ᵀ (κ_s ṡ n + κ ṅ)/(1 + κn)².
    fn jacobian_dot<T: Scalar>(&self, y: &Vector2<T>, yd: &Vector2<T>) -> Matrix2<T> {
        let e = &self.ellipse;
        let (theta, n) = self.foot(y);
        let nh = e.normal(theta);
        let th = tangent_of_normal(&nh);
        let kappa = e.curvature(theta);
        let kappa_s = -e.curvature_d(theta) / e.speed(theta);
        let w = T::one() + kappa * n;
        let nd = nh.dot(yd);
        let sd = th.dot(yd) / w;
        let r1 = th * (kappa * sd);
        let r2 = -nh * (kappa * sd / w) - th * ((kappa_s * sd * n + kappa * nd) / (w * w));
        Matrix2::new(r1[0], r1[1], r2[0], r2[1])
    }

    /// n̂ = N̂(θ*) outward, t̂ = n̂ turned by −90° (the direction of travel).
    fn frame<T: Scalar>(&self, y: &Vector2<T>) -> (Vector2<T>, Vector2<T>) {
        let nh = self.ellipse.normal(self.ellipse.foot_parameter(y));
        (nh, tangent_of_normal(&nh))
    }
}
