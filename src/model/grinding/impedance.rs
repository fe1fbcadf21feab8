//! The environment's impedance, eq. (2.22).

use nalgebra::{Complex, Matrix2};

use super::LinearForce;

/// Z(s) = B_e s + K_e of (2.22) at a complex s (1/s): z_nn = k_vn s + k_d, z_nt = k_vt s,
/// z_tn = μ(k_vn s + k_d), z_tt = μ k_vt s, in N/m.
///
/// Like (1.1)–(1.2), Z maps a displacement ΔX̂ (m) to the force F − F_0 (N). The classes of
/// (1.3) (inertial, resistive, capacitive) are read from the velocity form Z_v = Z/s of (1.4)
/// (N·s/m): z_nn/s = k_vn + k_d/s is capacitive, z_tt/s = μ k_vt resistive, as the thesis says
/// after (2.22).
pub fn impedance(lin: &LinearForce, s: Complex<f64>) -> Matrix2<Complex<f64>> {
    lin.b_e.map(|b| Complex::new(b, 0.0) * s) + lin.k_e.map(|k| Complex::new(k, 0.0))
}
