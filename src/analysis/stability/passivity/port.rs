//! The port model at the contact: the exact linearisation with the contact port, its minimal
//! realisation (balancing, reachable then observable subspace), Y(jω).

use nalgebra::{Complex, DMatrix, Vector2};
use num_dual::DualSVec64;

use super::super::linearise::{task_point, task_rhs_port};
use super::super::OperatingPoint;
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, RhsError, IMPULSE};

/// A linear port model ẋ = A x + B u, y = C x + D u: u = F_env (N) in (n̂, t̂), y the tool
/// velocity (m/s) in (n̂, t̂).
#[derive(Debug, Clone, PartialEq)]
pub struct PortModel {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
}

pub(super) const NU: usize = IMPULSE + 2;

/// The port input at the operating point: the grinding force there, as the force the
/// environment exerts on the tool in the controller's frame, F_env* = −[n̂_c·F, t̂_c·F] (N).
pub fn port_force_at(flat: &ClosedLoop, op: &OperatingPoint) -> Vector2<f64> {
    use crate::model::contour::TaskMap;
    use crate::model::robot::Manipulator;
    let q = Vector2::new(op.state[0], op.state[1]);
    let y = flat.arm.forward_kinematics(&q);
    let (n_p, t_p) = flat.physics_map.frame(&y);
    let (n_c, t_c) = flat.control_map.frame(&y);
    let f = n_p * op.f_n + t_p * op.f_t;
    -Vector2::new(n_c.dot(&f), t_c.dot(&f))
}

/// Sets to zero the entries of each row of `m` below `REL_NOISE` × the row's largest magnitude:
/// the round-off of the floating-point operations the dual numbers differentiate (for instance
/// ∂Ẍ_n/∂X_n ~ 1e-15 where the exact value is 0), which would otherwise pass as a coupling.
pub(super) fn clean_rows(m: &mut DMatrix<f64>) {
    for i in 0..m.nrows() {
        let big = m.row(i).amax();
        for j in 0..m.ncols() {
            if m[(i, j)].abs() < REL_NOISE * big {
                m[(i, j)] = 0.0;
            }
        }
    }
}

/// Relative size below which an entry of the port model counts as round-off.
pub const REL_NOISE: f64 = 1e-12;

/// The port model of gain mode `mode` at the operating point, by dual numbers through
/// [`task_rhs_port`] (states ξ = [X, Ẋ, z] of the task-space linearisation): the force law is
/// switched off and the environment's force supplied through the port instead, at its operating
/// value ([`port_force_at`]), so that the arm, its torques and the controller sit where they are
/// in the cut; u and y are deviations from there.
pub fn port_model(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    mode: usize,
) -> Result<PortModel, RhsError> {
    let xi0 = task_point(flat, op);
    let u0 = port_force_at(flat, op);
    let xi: [DualSVec64<NU>; IMPULSE] =
        std::array::from_fn(|i| DualSVec64::from_re(xi0[i]).derivative(i));
    let u = Vector2::new(
        DualSVec64::from_re(u0[0]).derivative(IMPULSE),
        DualSVec64::from_re(u0[1]).derivative(IMPULSE + 1),
    );
    let at = crate::sim::Eval {
        f_env: u,
        ..crate::sim::Eval::on_branch(mode, Branch::OUT_OF_CONTACT)
    };
    let (dx, y) = task_rhs_port(flat, op, &xi, &at)?;
    let grad = |v: &DualSVec64<NU>| v.eps.unwrap_generic(nalgebra::Const::<NU>, nalgebra::U1);
    let mut ab = DMatrix::from_fn(IMPULSE, NU, |i, j| grad(&dx[i])[j]);
    let mut cd = DMatrix::from_fn(2, NU, |i, j| grad(&y[i])[j]);
    clean_rows(&mut ab);
    clean_rows(&mut cd);
    Ok(PortModel {
        a: ab.columns(0, IMPULSE).into(),
        b: ab.columns(IMPULSE, 2).into(),
        c: cd.columns(0, IMPULSE).into(),
        d: cd.columns(IMPULSE, 2).into(),
    })
}

/// An orthonormal basis of the smallest A-invariant subspace containing the columns of `b`
/// (the reachable subspace of (A, B)), by block Krylov steps with twice-repeated Gram–Schmidt;
/// a direction is new when its residual exceeds `tol` × ‖A‖_F (for a column of B: × its own
/// norm). The operators are balanced first, so that this relative test is meaningful.
pub(super) fn reachable_basis(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> DMatrix<f64> {
    let n = a.nrows();
    let scale = a.norm();
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    let mut frontier: Vec<nalgebra::DVector<f64>> =
        (0..b.ncols()).map(|j| b.column(j).into()).collect();
    let mut first = true;
    while !frontier.is_empty() && basis.len() < n {
        let mut next = Vec::new();
        for v in frontier {
            let mut w = if first { v } else { a * v };
            // a column of B is measured against itself, a Krylov step against ‖A‖ (v is unit)
            let size = if first { w.norm() } else { scale };
            for _ in 0..2 {
                for q in &basis {
                    let h = q.dot(&w);
                    w -= q * h;
                }
            }
            if w.norm() > tol * size && w.norm() > 0.0 {
                let q = w.normalize();
                basis.push(q.clone());
                next.push(q);
            }
        }
        first = false;
        frontier = next;
    }
    if basis.is_empty() {
        return DMatrix::zeros(n, 0);
    }
    DMatrix::from_columns(&basis)
}

/// Diagonal similarity D (powers of two) that balances A's rows against its columns (Osborne):
/// exact in floating point, it leaves the transfer function unchanged.
pub(super) fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    let mut m = a.clone();
    for _ in 0..50 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let f = 2f64.powi(((r / c).log2() / 2.0).round() as i32);
            if f != 1.0 {
                changed = true;
                d[i] *= f;
                for k in 0..n {
                    m[(k, i)] *= f;
                    m[(i, k)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}

impl PortModel {
    /// The number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The same transfer function on a minimal realisation: the model balanced, restricted to
    /// its reachable subspace, then to the orthogonal complement of its unobservable subspace.
    /// (Both subspaces are A-invariant, so each restriction is exact: Y(s) is unchanged.)
    pub fn minimal(&self) -> PortModel {
        let d = balance(&self.a);
        let n = self.order();
        let a = DMatrix::from_fn(n, n, |i, j| self.a[(i, j)] * d[j] / d[i]);
        let b = DMatrix::from_fn(n, self.b.ncols(), |i, j| self.b[(i, j)] / d[i]);
        let c = DMatrix::from_fn(self.c.nrows(), n, |i, j| self.c[(i, j)] * d[j]);
        let tol = 1e-10;
        let u = reachable_basis(&a, &b, tol);
        let (a1, b1, c1) = (u.transpose() * &a * &u, u.transpose() * &b, &c * &u);
        let w = reachable_basis(&a1.transpose(), &c1.transpose(), tol);
        PortModel {
            a: w.transpose() * &a1 * &w,
            b: w.transpose() * &b1,
            c: &c1 * &w,
            d: self.d.clone(),
        }
    }

    /// Y(jω) = C (jωI − A)⁻¹ B + D.
    pub fn response(&self, omega: f64) -> DMatrix<Complex<f64>> {
        let n = self.order();
        let cx = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let d = cx(&self.d);
        if n == 0 {
            return d;
        }
        let s = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, omega) - cx(&self.a);
        let x = s.lu().solve(&cx(&self.b)).unwrap_or_else(|| {
            DMatrix::from_element(n, self.b.ncols(), Complex::new(f64::NAN, 0.0))
        });
        cx(&self.c) * x + d
    }

    /// ½ λ_min(Y(jω) + Y(jω)ᴴ), (m/s)/N.
    pub fn hermitian_floor(&self, omega: f64) -> f64 {
        self.hermitian_range(omega).0
    }

    /// ½ λ_min and ½ λ_max of Y(jω) + Y(jω)ᴴ, (m/s)/N.
    pub fn hermitian_range(&self, omega: f64) -> (f64, f64) {
        let g = self.response(omega);
        let h = (&g + g.adjoint()) * Complex::new(0.5, 0.0);
        let ev = nalgebra::SymmetricEigen::new(h).eigenvalues;
        (ev.min(), ev.max())
    }

    /// max_ω σ_max(Y(jω)) over the sweep's grid, (m/s)/N.
    pub(super) fn peak_gain(&self, omegas: &[f64]) -> f64 {
        omegas
            .iter()
            .map(|&w| {
                let g = self.response(w);
                g.singular_values().max()
            })
            .fold(0.0, f64::max)
    }
}
