//! The grinding process as an environment at the port: Z_e(s) = K_e/s + B_e of (2.21).

use nalgebra::Complex;
use num_dual::DualSVec64;

use super::super::OperatingPoint;
use super::*;
use crate::model::grinding::Branch;
use crate::sim::ClosedLoop;

/// The grinding process seen from the same port: its linearised impedance from the tool's
/// velocity deviation to the force it meets, Z_e(s) = K_e/s + B_e (N·s/m), eq. (2.21) with the
/// exact coefficients of one branch of (2.17) at the operating point (by dual numbers).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvironmentPassivity {
    pub branch: String,
    /// K_e (N/m) and B_e (N·s/m), rows (F_n, F_t), columns (n, t).
    pub k_e: [[f64; 2]; 2],
    pub b_e: [[f64; 2]; 2],
    /// det of the symmetric part of B_e, (N·s/m)²: −(k_vt − μ k_vn)²/4 for (2.17).
    pub det_sym_b: f64,
    /// ½λ_min(Z_e(jω) + Z_e(jω)ᴴ) at ω = 1, 10, 100, 1000 rad/s, N·s/m.
    pub floor: Vec<[f64; 2]>,
    pub passive: bool,
    pub note: String,
}

/// ½λ_min(Z + Zᴴ) of Z = K/(jω) + B.
pub fn impedance_floor(k: &nalgebra::Matrix2<f64>, b: &nalgebra::Matrix2<f64>, omega: f64) -> f64 {
    let z = k.map(|v| Complex::new(0.0, -v / omega)) + b.map(|v| Complex::new(v, 0.0));
    let h = (z + z.adjoint()) * Complex::new(0.5, 0.0);
    nalgebra::SymmetricEigen::new(h).eigenvalues.min()
}

/// Whether the linearised grinding process on `branch` is passive at the operating point.
pub fn environment_passivity(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    branch: Branch,
    name: &str,
) -> EnvironmentPassivity {
    use crate::model::grinding::force_on_branch;
    let x = nalgebra::Vector3::new(op.depth.max(0.0), op.v_n, op.v_t);
    let (_, jac) = num_dual::jacobian(
        |v: nalgebra::Vector3<DualSVec64<3>>| {
            force_on_branch(&flat.grinding, branch, v[0], v[1], v[2])
        },
        &x,
    );
    let k = nalgebra::Matrix2::new(jac[(0, 0)], 0.0, jac[(1, 0)], 0.0);
    let b = nalgebra::Matrix2::new(jac[(0, 1)], jac[(0, 2)], jac[(1, 1)], jac[(1, 2)]);
    let sym = (b + b.transpose()) * 0.5;
    let det_sym_b = sym.determinant();
    let floor: Vec<[f64; 2]> = [1.0, 10.0, 100.0, 1000.0]
        .iter()
        .map(|&w| [w, impedance_floor(&k, &b, w)])
        .collect();
    let passive = floor.iter().all(|f| f[1] >= -TOL * b.amax());
    let note = if passive {
        format!("{name}: the linearised process is passive at the sampled frequencies")
    } else {
        format!(
            "{name}: the linearised grinding process is NOT passive: F_t = μ F_n makes the \
             tangential force follow the normal motion (a circulatory coupling), so the symmetric \
             part of B_e has determinant {det_sym_b:.3e} (N·s/m)² < 0 and ½λ_min(Z_e + Z_eᴴ) = \
             {:.3e} N·s/m at 10 rad/s; Colgate and Hogan's guarantee (a positive-real port is \
             stable against every passive environment) does not cover it",
            floor[1][1]
        )
    };
    let rows = |m: &nalgebra::Matrix2<f64>| [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]];
    EnvironmentPassivity {
        branch: name.to_string(),
        k_e: rows(&k),
        b_e: rows(&b),
        det_sym_b,
        floor,
        passive,
        note,
    }
}
