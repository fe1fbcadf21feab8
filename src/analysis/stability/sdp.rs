//! The one semidefinite-programme helper that the common-Lyapunov SDP and the KYP SDP share
//! (clarabel's PSD cone): clarabel's svec order, the constraint matrix, the solve, and P read
//! back from the solution.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

/// The (row, column) of each entry of svec order: the upper triangle by columns.
pub(super) fn svec_index(n: usize) -> Vec<(usize, usize)> {
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for c in 0..n {
        for r in 0..=c {
            v.push((r, c));
        }
    }
    v
}

/// svec of a symmetric matrix (upper triangle by columns, off-diagonals × √2), clarabel's order.
pub(super) fn svec(m: &DMatrix<f64>) -> Vec<f64> {
    svec_index(m.nrows())
        .into_iter()
        .map(|(r, c)| {
            if r == c {
                m[(r, c)]
            } else {
                std::f64::consts::SQRT_2 * m[(r, c)]
            }
        })
        .collect()
}

/// The symmetric n×n matrix whose upper triangle, in svec order without the √2, is `x`'s first
/// n(n+1)/2 entries (how P is read back from a solution).
pub(super) fn symmetric_from(x: &[f64], n: usize) -> DMatrix<f64> {
    let mut p = DMatrix::zeros(n, n);
    for (k, &(r, c)) in svec_index(n).iter().enumerate() {
        p[(r, c)] = x[k];
        p[(c, r)] = x[k];
    }
    p
}

/// A sparse G with `rows` rows from its columns, each a dense column vector (zeros dropped).
pub(super) fn csc_from_columns(rows: usize, columns: &[Vec<f64>]) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for col in columns {
        for (r, v) in col.iter().enumerate() {
            if *v != 0.0 {
                rowval.push(r);
                nzval.push(*v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, columns.len(), colptr, rowval, nzval)
}

/// How an SDP ended.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum SdpOutcome {
    /// Solved (or almost): the primal solution x.
    Solved(Vec<f64>),
    /// Primal infeasible (or almost).
    Infeasible,
    /// Anything else, with clarabel's status or error.
    Unresolved(String),
}

/// Solves minimise qᵀx subject to s = b − Gx in `cones` with clarabel (no quadratic term, 500
/// iterations at most, quiet), OpenBLAS held to one thread (`blas.rs`).
pub(super) fn solve_sdp(
    q: &[f64],
    g: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
) -> SdpOutcome {
    let settings = match DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(500)
        .build()
    {
        Ok(s) => s,
        Err(e) => return SdpOutcome::Unresolved(format!("settings: {e:?}")),
    };
    super::blas::single_threaded();
    let p = CscMatrix::zeros((q.len(), q.len()));
    let mut solver = match DefaultSolver::new(&p, q, g, b, cones, settings) {
        Ok(s) => s,
        Err(e) => return SdpOutcome::Unresolved(format!("{e:?}")),
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            SdpOutcome::Solved(solver.solution.x.clone())
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            SdpOutcome::Infeasible
        }
        other => SdpOutcome::Unresolved(format!("{other:?}")),
    }
}
