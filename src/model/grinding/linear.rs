//! The linearised grinding force, eqs. (2.18)–(2.21).

use nalgebra::{Matrix2, Vector2, Vector3};
use num_dual::DualSVec64;

use super::{force_on_branch, Branch, GrindingParams};
use crate::error::{require_non_negative, require_positive, ModelError};

/// A nominal operating point of (2.18): desired tangential speed ẋ_td > 0 and normal speed
/// ẋ_nd ≥ 0 (m/s), desired depth of cut d0 = x_nd − x_e > 0 (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal {
    /// ẋ_td, m/s.
    pub v_t: f64,
    /// ẋ_nd, m/s.
    pub v_n: f64,
    /// d0, m.
    pub d0: f64,
}

impl Nominal {
    /// A nominal with v_t > 0, v_n ≥ 0, d0 > 0, all finite (the conditions of (2.19)).
    pub fn new(v_t: f64, v_n: f64, d0: f64) -> Result<Self, ModelError> {
        require_positive("v_t", v_t)?;
        require_non_negative("v_n", v_n)?;
        require_positive("d0", d0)?;
        Ok(Nominal { v_t, v_n, d0 })
    }
}

/// F ≈ F_0 + B_e (Ẋ − Ẋ_d) + K_e (X − X_d), eq. (2.21), X = [n, t], F = [F_n, F_t] in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearForce {
    /// F_0 = [F_n0, μ F_n0], N.
    pub f0: Vector2<f64>,
    /// K_e = [[k_d, 0], [μ k_d, 0]], N/m.
    pub k_e: Matrix2<f64>,
    /// B_e = [[k_vn, k_vt], [μ k_vn, μ k_vt]], N·s/m.
    pub b_e: Matrix2<f64>,
}

impl LinearForce {
    /// The linearisation as printed in (2.19)–(2.21): F_n0 = k_d d0, k_d = σ_t ẋ_td + σ_n ẋ_nd,
    /// k_vn = σ_n d0, k_vt = σ_t d0. Its k_d holds σ_n fixed although σ_n depends on d, so for
    /// ẋ_nd > 0 it is not the derivative of (2.17) (docs/errata.md E10).
    pub fn thesis(p: &GrindingParams, nom: &Nominal) -> Self {
        let (st, sn) = (p.sigma_t(), p.sigma_n(nom.d0));
        let k_d = st * nom.v_t + sn * nom.v_n;
        let f_n0 = k_d * nom.d0;
        Self::from_coefficients(p.mu, f_n0, k_d, sn * nom.d0, st * nom.d0)
    }

    /// The exact first-order expansion of the plunging branch of (2.17) at the nominal, by dual
    /// numbers through [`force_on_branch`]. At ẋ_nd = 0 it is the right derivative in v_n (the
    /// thesis' "assuming nonzero positive values").
    pub fn exact(p: &GrindingParams, nom: &Nominal) -> Self {
        let x = Vector3::new(nom.d0, nom.v_n, nom.v_t);
        let (f, jac) = num_dual::jacobian(
            |v: Vector3<DualSVec64<3>>| force_on_branch(p, Branch::PLUNGING, v[0], v[1], v[2]),
            &x,
        );
        // Columns of jac: ∂/∂d, ∂/∂v_n, ∂/∂v_t; Δd = x_n − x_nd.
        LinearForce {
            f0: f,
            k_e: Matrix2::new(jac[(0, 0)], 0.0, jac[(1, 0)], 0.0),
            b_e: Matrix2::new(jac[(0, 1)], jac[(0, 2)], jac[(1, 1)], jac[(1, 2)]),
        }
    }

    fn from_coefficients(mu: f64, f_n0: f64, k_d: f64, k_vn: f64, k_vt: f64) -> Self {
        LinearForce {
            f0: Vector2::new(f_n0, mu * f_n0),
            k_e: Matrix2::new(k_d, 0.0, mu * k_d, 0.0),
            b_e: Matrix2::new(k_vn, k_vt, mu * k_vn, mu * k_vt),
        }
    }

    /// F_0 + B_e ΔẊ + K_e ΔX for ΔX = X − X_d = [Δd, Δt] and ΔẊ = [Δv_n, Δv_t], N.
    pub fn evaluate(&self, dx: &Vector2<f64>, dxd: &Vector2<f64>) -> Vector2<f64> {
        self.f0 + self.b_e * dxd + self.k_e * dx
    }

    /// The exact remainder F(2.17) − F_linear of the plunging branch: (2.17) is bilinear there,
    /// F_n = (b/Λm)[v_t d + (0.285 D + d) v_n], so the remainder is the second-order term
    /// R_n = (b/Λm)(Δv_t + Δv_n) Δd, R_t = μ R_n (proofs/grinding_linearisation.md).
    pub fn remainder(
        p: &GrindingParams,
        delta_d: f64,
        delta_vn: f64,
        delta_vt: f64,
    ) -> Vector2<f64> {
        let r_n = p.width / p.removal_parameter * (delta_vt + delta_vn) * delta_d;
        Vector2::new(r_n, p.mu * r_n)
    }

    /// Bound on |R|/|F| when every perturbation is at most a fraction ε < 1 of its nominal:
    /// |R_n| ≤ ε² (v_t0 + v_n0) d0 b/Λm and F_n ≥ (1 − ε)² (v_t0 + v_n0) d0 b/Λm, so
    /// |R|/|F| ≤ ε²/(1 − ε)²; for the thesis' ε = 10 %: 1/81 ≈ 1.23 %.
    pub fn relative_remainder_bound(eps: f64) -> f64 {
        eps * eps / ((1.0 - eps) * (1.0 - eps))
    }
}
