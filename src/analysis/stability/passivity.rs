//! Passivity of the controlled manipulator at the contact port (Colgate and Hogan, cited in
//! chapter I): is the port admittance Y(s), from the force F_env the environment exerts on the
//! tool to the tool's velocity, positive real?
//!
//! Y(s) = C (sI − A)⁻¹ B + D comes from the exact linearisation out of contact (the grinding
//! force removed, the environment replaced by the port input). Its passivity index
//! ν = ½ min_ω λ_min(Y(jω) + Y(jω)ᴴ) ((m/s)/N) is found twice: by a frequency sweep, and by the
//! KYP lemma as an SDP (clarabel's PSD cone),
//!   maximise ν subject to [AᵀP + PA, PB − Cᵀ; BᵀP − C, 2νI − (D + Dᵀ)] ⪯ 0,  P ⪰ 0.
//! The port is passive iff ν ≥ 0 (with A stable). A certificate fixes a rational ν_c just below ν
//! and a rational P for which the matrix above is negative definite, verified exactly: it proves
//! Y(jω) + Y(jω)ᴴ ⪰ 2ν_c I at every frequency.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{Complex, DMatrix, Vector2};
use num_dual::DualSVec64;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

use super::certificate::{
    first_nonpositive_pivot, rat, rational_from_json, rationals_from_json, rationals_to_json,
    round_bits,
};
use super::common::{svec, svec_index};
use super::linearise::{task_point, task_rhs_port};
use super::{eigen_analysis, CertificateError, OperatingPoint, STATE_NAMES};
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

const NU: usize = IMPULSE + 2;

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
fn clean_rows(m: &mut DMatrix<f64>) {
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
    let mut cl = flat.clone();
    cl.forced_branch = Some(Branch::OUT_OF_CONTACT);
    let xi0 = task_point(&cl, op);
    let u0 = port_force_at(flat, op);
    let xi: [DualSVec64<NU>; IMPULSE] =
        std::array::from_fn(|i| DualSVec64::from_re(xi0[i]).derivative(i));
    let u = Vector2::new(
        DualSVec64::from_re(u0[0]).derivative(IMPULSE),
        DualSVec64::from_re(u0[1]).derivative(IMPULSE + 1),
    );
    let (dx, y) = task_rhs_port(&cl, op, &xi, mode, &u)?;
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
fn reachable_basis(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> DMatrix<f64> {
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
fn balance(a: &DMatrix<f64>) -> Vec<f64> {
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
    fn peak_gain(&self, omegas: &[f64]) -> f64 {
        omegas
            .iter()
            .map(|&w| {
                let g = self.response(w);
                g.singular_values().max()
            })
            .fold(0.0, f64::max)
    }
}

/// The frequency sweep: ν(ω) = ½ λ_min(Y(jω) + Y(jω)ᴴ) on a log grid, and its minimum refined by
/// golden-section search on log ω.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sweep {
    /// rad/s.
    pub omega: Vec<f64>,
    /// ½λ_min and ½λ_max of Y + Yᴴ at each ω, (m/s)/N.
    pub floor: Vec<f64>,
    pub ceiling: Vec<f64>,
    /// min ν(ω), (m/s)/N, and where, rad/s.
    pub min: f64,
    pub omega_at_min: f64,
    /// max_ω σ_max(Y(jω)), (m/s)/N: the scale the verdict's tolerance is relative to.
    pub peak_gain: f64,
}

/// The frequency range of a sweep: four decades beyond the slowest and fastest poles.
fn sweep_range(m: &PortModel) -> (f64, f64) {
    let mags: Vec<f64> = eigen_analysis(&m.a)
        .iter()
        .map(|p| p.natural_frequency)
        .filter(|w| *w > 0.0)
        .collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().copied().fold(0.0, f64::max);
    if lo.is_finite() && hi > 0.0 {
        (lo * 1e-4, hi * 1e4)
    } else {
        (1e-3, 1e3)
    }
}

/// Sweeps ν(ω) with `per_decade` points per decade.
pub fn sweep(m: &PortModel, per_decade: usize) -> Sweep {
    let (lo, hi) = sweep_range(m);
    let decades = (hi / lo).log10();
    let n = (decades * per_decade as f64).ceil() as usize + 1;
    let omega: Vec<f64> = (0..n)
        .map(|i| lo * 10f64.powf(decades * i as f64 / (n - 1) as f64))
        .collect();
    let range: Vec<(f64, f64)> = omega.iter().map(|&w| m.hermitian_range(w)).collect();
    let floor: Vec<f64> = range.iter().map(|r| r.0).collect();
    let ceiling: Vec<f64> = range.iter().map(|r| r.1).collect();
    let k = (0..n)
        .min_by(|&i, &j| floor[i].total_cmp(&floor[j]))
        .expect("a non-empty grid");
    // golden section on log ω between the neighbours of the grid minimum
    let (mut a, mut b) = (
        omega[k.saturating_sub(1)].ln(),
        omega[(k + 1).min(n - 1)].ln(),
    );
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let f = |x: f64| m.hermitian_floor(x.exp());
    for _ in 0..60 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if f(x1) < f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    let x = 0.5 * (a + b);
    let (min, omega_at_min) = if f(x) < floor[k] {
        (f(x), x.exp())
    } else {
        (floor[k], omega[k])
    };
    Sweep {
        peak_gain: m.peak_gain(&omega),
        omega,
        floor,
        ceiling,
        min,
        omega_at_min,
    }
}

/// The port model scaled for the SDP: time by ω0 and gain by σ, both powers of four, so that
/// Y_s(s) = Y(ω0 s)/σ exactly in floating point: A_s = A/ω0, B_s = B/√(ω0 σ), C_s = C/√(ω0 σ),
/// D_s = D/σ, and ν = σ ν_s.
fn scaled(m: &PortModel, peak: f64) -> (PortModel, f64, f64) {
    let pow4 = |x: f64| 4f64.powi((x.log2() / 2.0).round() as i32);
    let mags: Vec<f64> = eigen_analysis(&m.a)
        .iter()
        .map(|p| p.natural_frequency)
        .filter(|w| *w > 0.0)
        .collect();
    let w0 = if mags.is_empty() {
        1.0
    } else {
        pow4((mags.iter().map(|w| w.ln()).sum::<f64>() / mags.len() as f64).exp())
    };
    let sigma = if peak > 0.0 { pow4(peak) } else { 1.0 };
    let r = (w0 * sigma).sqrt();
    (
        PortModel {
            a: &m.a / w0,
            b: &m.b / r,
            c: &m.c / r,
            d: &m.d / sigma,
        },
        w0,
        sigma,
    )
}

/// The SDP's constraint data for variables x = [svec P, extra]: the KYP block
/// −[AᵀP + PA, PB − Cᵀ; BᵀP − C, 2νI − (D + Dᵀ)] ⪰ t_kyp·I and P ⪰ t_p·I, assembled as
/// s = b − G x in clarabel's svec order. `nu_fixed`: ν given (the extra variable is then a margin
/// t in both blocks); otherwise the extra variable is ν and t = 0.
fn kyp_problem(
    m: &PortModel,
    nu_fixed: Option<f64>,
) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>, usize) {
    let n = m.order();
    let k = m.b.ncols();
    let big = n + k;
    let vars = svec_index(n);
    let nv = vars.len() + 1;
    let embed = |top: &DMatrix<f64>, off: &DMatrix<f64>, low: &DMatrix<f64>| {
        let mut x = DMatrix::zeros(big, big);
        x.view_mut((0, 0), (n, n)).copy_from(top);
        x.view_mut((0, n), (n, k)).copy_from(off);
        x.view_mut((n, 0), (k, n)).copy_from(&off.transpose());
        x.view_mut((n, n), (k, k)).copy_from(low);
        x
    };
    let mut cols_p: Vec<Vec<f64>> = Vec::new(); // P ⪰ t I block, columns of G
    let mut cols_k: Vec<Vec<f64>> = Vec::new(); // KYP block
    for &(r, c) in &vars {
        let mut e = DMatrix::zeros(n, n);
        e[(r, c)] = 1.0;
        e[(c, r)] = 1.0;
        // s_P = svec(P) − t svec(I): G column = −svec(E)
        cols_p.push(svec(&e).iter().map(|v| -v).collect());
        // s_K = −M(P) − ...: M's linear part in P is [AᵀE + EA, EB; BᵀE, 0]; G column = +svec
        let lin = embed(
            &(m.a.transpose() * &e + &e * &m.a),
            &(&e * &m.b),
            &DMatrix::zeros(k, k),
        );
        cols_k.push(svec(&lin));
    }
    let eye_n = DMatrix::<f64>::identity(n, n);
    let eye_big = DMatrix::<f64>::identity(big, big);
    let (extra_p, extra_k, b_k): (Vec<f64>, Vec<f64>, Vec<f64>) = match nu_fixed {
        Some(nu) => {
            // margin t: s_P = svec(P) − t svec(I), s_K = −M(P, ν) − t svec(I)
            let m0 = embed(
                &DMatrix::zeros(n, n),
                &m.c.transpose(),
                &(&m.d + m.d.transpose() - DMatrix::identity(k, k) * (2.0 * nu)),
            );
            (svec(&eye_n), svec(&eye_big), svec(&m0))
        }
        None => {
            // ν: s_K = −M(P, ν): the ν column of M is [0, 0; 0, 2I]
            let m0 = embed(
                &DMatrix::zeros(n, n),
                &m.c.transpose(),
                &(&m.d + m.d.transpose()),
            );
            let nu_col = embed(
                &DMatrix::zeros(n, n),
                &DMatrix::zeros(n, k),
                &(DMatrix::identity(k, k) * 2.0),
            );
            (vec![0.0; svec(&eye_n).len()], svec(&nu_col), svec(&m0))
        }
    };
    cols_p.push(extra_p);
    cols_k.push(extra_k);
    let rows_p = svec(&eye_n).len();
    let rows_k = svec(&eye_big).len();
    let mut b = vec![0.0; rows_p];
    b.extend(b_k);
    let mut cones = vec![
        SupportedConeT::PSDTriangleConeT(n),
        SupportedConeT::PSDTriangleConeT(big),
    ];
    let mut extra_rows = 0;
    if nu_fixed.is_some() {
        // t ≤ 1: s = 1 − t ≥ 0
        cones.push(SupportedConeT::NonnegativeConeT(1));
        b.push(1.0);
        extra_rows = 1;
    }
    let m_rows = rows_p + rows_k + extra_rows;
    let mut colptr = vec![0usize];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for j in 0..nv {
        for (r, v) in cols_p[j].iter().enumerate() {
            if *v != 0.0 {
                rowval.push(r);
                nzval.push(*v);
            }
        }
        for (r, v) in cols_k[j].iter().enumerate() {
            if *v != 0.0 {
                rowval.push(rows_p + r);
                nzval.push(*v);
            }
        }
        if j == nv - 1 && extra_rows == 1 {
            rowval.push(rows_p + rows_k);
            nzval.push(1.0);
        }
        colptr.push(rowval.len());
    }
    (
        CscMatrix::new(m_rows, nv, colptr, rowval, nzval),
        b,
        cones,
        nv,
    )
}

fn solve(m: &PortModel, nu_fixed: Option<f64>) -> Result<(DMatrix<f64>, f64), String> {
    let n = m.order();
    let (g, b, cones, nv) = kyp_problem(m, nu_fixed);
    let mut q = vec![0.0; nv];
    q[nv - 1] = -1.0; // maximise ν (or the margin t)
    let p0 = CscMatrix::zeros((nv, nv));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(500)
        .build()
        .expect("valid settings");
    let mut solver =
        DefaultSolver::new(&p0, &q, &g, &b, &cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = &solver.solution.x;
            let mut p = DMatrix::zeros(n, n);
            for (k, &(r, c)) in svec_index(n).iter().enumerate() {
                p[(r, c)] = x[k];
                p[(c, r)] = x[k];
            }
            Ok((p, x[nv - 1]))
        }
        other => Err(format!("{other:?}")),
    }
}

/// A passivity certificate: the (scaled, rational) realisation, P and ν_c, such that
/// P ≻ 0 and [AᵀP + PA, PB − Cᵀ; BᵀP − C, 2ν_c I − (D + Dᵀ)] ≺ 0. With the scales ω0 (rad/s)
/// and σ ((m/s)/N) it proves Y(jω) + Y(jω)ᴴ ⪰ 2σν_c I for every ω.
#[derive(Debug, Clone, PartialEq)]
pub struct PassivityCertificate {
    pub a: Vec<Vec<BigRational>>,
    pub b: Vec<Vec<BigRational>>,
    pub c: Vec<Vec<BigRational>>,
    pub d: Vec<Vec<BigRational>>,
    pub p: Vec<Vec<BigRational>>,
    pub nu: BigRational,
    pub omega0: f64,
    pub sigma: f64,
}

fn rat_rows(m: &DMatrix<f64>) -> Vec<Vec<BigRational>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| rat(m[(i, j)])).collect())
        .collect()
}

/// Verifies a passivity certificate exactly (LDLᵀ pivots of P and of −M).
pub fn verify_passivity(c: &PassivityCertificate) -> Result<(), CertificateError> {
    let n = c.a.len();
    let k = c.d.len();
    let shape = |m: &Vec<Vec<BigRational>>, r: usize, cols: usize| {
        m.len() == r && m.iter().all(|row| row.len() == cols)
    };
    if !(shape(&c.a, n, n)
        && shape(&c.b, n, k)
        && shape(&c.c, k, n)
        && shape(&c.d, k, k)
        && shape(&c.p, n, n))
    {
        return Err(CertificateError::Shape);
    }
    for i in 0..n {
        for j in 0..i {
            if c.p[i][j] != c.p[j][i] {
                return Err(CertificateError::NotSymmetric);
            }
        }
    }
    if let Some(i) = first_nonpositive_pivot(&c.p) {
        return Err(CertificateError::PNotPositive(i));
    }
    let big = n + k;
    let mut neg_m = vec![vec![BigRational::zero(); big]; big];
    for i in 0..n {
        for j in 0..n {
            let mut s = BigRational::zero();
            for l in 0..n {
                s += &c.a[l][i] * &c.p[l][j] + &c.p[i][l] * &c.a[l][j];
            }
            neg_m[i][j] = -s;
        }
        for j in 0..k {
            let mut s = BigRational::zero();
            for l in 0..n {
                s += &c.p[i][l] * &c.b[l][j];
            }
            s -= &c.c[j][i];
            neg_m[i][n + j] = -s.clone();
            neg_m[n + j][i] = -s;
        }
    }
    let two = BigRational::from_integer(2.into());
    for i in 0..k {
        for j in 0..k {
            let mut s = -(&c.d[i][j] + &c.d[j][i]);
            if i == j {
                s += &two * &c.nu;
            }
            neg_m[n + i][n + j] = -s;
        }
    }
    if let Some(i) = first_nonpositive_pivot(&neg_m) {
        return Err(CertificateError::NotDecreasing(i));
    }
    Ok(())
}

impl PassivityCertificate {
    /// ν_c in physical units, (m/s)/N: Y(jω) + Y(jω)ᴴ ⪰ 2 ν I.
    pub fn nu_physical(&self) -> f64 {
        self.nu.to_f64().unwrap_or(f64::NAN) * self.sigma
    }

    /// As JSON: rationals as "p/q" strings.
    pub fn to_json(&self) -> serde_json::Value {
        let m = rationals_to_json;
        serde_json::json!({
            "kind": "passivity (KYP)",
            "a": m(&self.a), "b": m(&self.b), "c": m(&self.c), "d": m(&self.d),
            "p": m(&self.p), "nu": self.nu.to_string(),
            "omega0_rad_per_s": self.omega0, "sigma_m_per_s_per_n": self.sigma,
        })
    }

    /// From the JSON of [`PassivityCertificate::to_json`].
    pub fn from_json(v: &serde_json::Value) -> Result<Self, CertificateError> {
        let mat = rationals_from_json;
        let num = |k: &str| v[k].as_f64().ok_or(CertificateError::Shape);
        Ok(PassivityCertificate {
            a: mat(&v["a"])?,
            b: mat(&v["b"])?,
            c: mat(&v["c"])?,
            d: mat(&v["d"])?,
            p: mat(&v["p"])?,
            nu: rational_from_json(&v["nu"])?,
            omega0: num("omega0_rad_per_s")?,
            sigma: num("sigma_m_per_s_per_n")?,
        })
    }
}

/// The passivity assessment of one gain mode's port.
#[derive(Debug, Clone, Serialize)]
pub struct Passivity {
    pub gain_mode: String,
    /// States of the minimal realisation (a linear combination of these task-space states).
    pub full_states: Vec<&'static str>,
    pub minimal_order: usize,
    /// Eigenvalues of the minimal realisation, [re, im] (1/s).
    pub poles: Vec<[f64; 2]>,
    /// The sweep: ν(ω) and its minimum.
    pub sweep: Sweep,
    /// ν from the KYP SDP, (m/s)/N; None if the SDP did not solve.
    pub nu_sdp: Option<f64>,
    /// The exactly verified bound: Y(jω) + Y(jω)ᴴ ⪰ 2ν_c I, (m/s)/N.
    pub certified_nu: Option<f64>,
    /// |ν_sdp − ν_sweep| ≤ 1e-3 · peak gain.
    pub sdp_agrees_with_sweep: bool,
    pub passive: bool,
    pub note: String,
}

use serde::Serialize;

/// Relative tolerance of the verdict: ν ≥ −TOL · peak gain counts as passive (round-off).
pub const TOL: f64 = 1e-9;

/// The SDP's ν and a certificate, on a minimal realisation `m` with sweep `sw`.
pub fn kyp(m: &PortModel, sw: &Sweep) -> (Option<f64>, Option<PassivityCertificate>) {
    if m.order() == 0 {
        return (None, None);
    }
    let (ms, w0, sigma) = scaled(m, sw.peak_gain);
    let Ok((_, nu_s)) = solve(&ms, None) else {
        return (None, None);
    };
    let mut cert = None;
    for back_off in [1e-6, 1e-5, 1e-4, 1e-3, 1e-2] {
        let nu_c = rat(nu_s.min(0.0) - back_off);
        let nu_c_f = nu_c.to_f64().unwrap_or(f64::NAN);
        let Ok((p, t)) = solve(&ms, Some(nu_c_f)) else {
            continue;
        };
        if !(t > 0.0) {
            continue;
        }
        for bits in [30, 40, 52] {
            let pr = DMatrix::from_fn(p.nrows(), p.ncols(), |i, j| {
                round_bits(0.5 * (p[(i, j)] + p[(j, i)]), bits)
            });
            let c = PassivityCertificate {
                a: rat_rows(&ms.a),
                b: rat_rows(&ms.b),
                c: rat_rows(&ms.c),
                d: rat_rows(&ms.d),
                p: rat_rows(&pr),
                nu: nu_c.clone(),
                omega0: w0,
                sigma,
            };
            if verify_passivity(&c).is_ok() {
                cert = Some(c);
                break;
            }
        }
        if cert.is_some() {
            break;
        }
    }
    (Some(nu_s * sigma), cert)
}

/// Assesses the port of gain mode `mode` (named `name`) at the operating point.
pub fn passivity(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    mode: usize,
    name: &str,
) -> Result<(Passivity, Option<PassivityCertificate>), RhsError> {
    let full = port_model(flat, op, mode)?;
    let m = full.minimal();
    let poles = eigen_analysis(&m.a);
    let stable = poles.iter().all(|p| p.re < 0.0);
    let sw = sweep(&m, 100);
    let (nu_sdp, cert) = if stable { kyp(&m, &sw) } else { (None, None) };
    let tol = TOL * sw.peak_gain;
    let passive = stable && sw.min >= -tol && nu_sdp.is_none_or(|v| v >= -1e-6 * sw.peak_gain);
    let agrees = nu_sdp.is_some_and(|v| (v - sw.min.min(0.0)).abs() <= 1e-3 * sw.peak_gain);
    let note = if m.order() == 0 && m.d.iter().all(|v| *v == 0.0) {
        format!(
            "{name}: the port admittance is identically zero: with ideal force compensation in the \
             inner loop and no force feedback, a contact force does not move the tool (an \
             infinitely stiff, lossless port): passive, trivially"
        )
    } else if !stable {
        format!(
            "{name}: the port model (out of contact) is not asymptotically stable \
             (largest Re λ = {:.4e} 1/s): not passive in the strict sense the KYP certificate needs",
            poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
        )
    } else if passive {
        format!(
            "{name}: the port admittance is positive real: min_ω ½λ_min(Y + Yᴴ) = {:.3e} (m/s)/N \
             (sweep), {} (KYP SDP); the manipulator is stable in contact with any passive \
             environment (Colgate and Hogan)",
            sw.min,
            nu_sdp.map(|v| format!("{v:.3e}")).unwrap_or("—".into())
        )
    } else {
        format!(
            "{name}: NOT passive: ½λ_min(Y(jω) + Y(jω)ᴴ) = {:.3e} (m/s)/N at ω = {:.4e} rad/s \
             (sweep; KYP SDP: {}): at that frequency the port returns energy, so some passive \
             environment destabilises the loop",
            sw.min,
            sw.omega_at_min,
            nu_sdp.map(|v| format!("{v:.3e}")).unwrap_or("—".into())
        )
    };
    Ok((
        Passivity {
            gain_mode: name.to_string(),
            full_states: STATE_NAMES.to_vec(),
            minimal_order: m.order(),
            poles: poles.iter().map(|p| [p.re, p.im]).collect(),
            nu_sdp,
            certified_nu: cert.as_ref().map(|c| c.nu_physical()),
            sdp_agrees_with_sweep: agrees,
            passive,
            note,
            sweep: sw,
        },
        cert,
    ))
}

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
