//! The noise-to-error gain of a sampled loop: the stationary covariance of w under white
//! measurement noise from the discrete Lyapunov equation, and the RMS of e_n and F_n at the
//! samples it implies, an H2 norm (proofs/sampled_data.md).

use nalgebra::{DMatrix, DVector, Vector2};
use num_dual::DualSVec64;
use serde::Serialize;

use super::layout::{NOISE, SAMPLED, W_D, W_X, W_XD};
use super::SampledError;
use crate::analysis::stability::{joint_state, OperatingPoint};
use crate::sim::{ClosedLoop, Implementation, Noise};

/// Stationary RMS at the samples of the normal tracking error e_n (m) and the normal grinding
/// force F_n (N) under the measurement noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseGain {
    /// Under the implementation's own noise.
    pub e_n_rms_m: f64,
    pub f_n_rms_n: f64,
    /// Per unit standard deviation of each channel alone: force reading (per N), joint angle
    /// (per rad, both joints), joint velocity (per rad/s, both joints).
    pub e_n_per_force_m_per_n: f64,
    pub f_n_per_force: f64,
    pub e_n_per_angle_m_per_rad: f64,
    pub e_n_per_velocity_m_per_rad_s: f64,
}

/// Σ = A Σ Aᵀ + Q for a Schur-stable A, by the Kronecker form (I − A ⊗ A) vec Σ = vec Q.
pub fn discrete_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let mut k = DMatrix::identity(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            for kk in 0..n {
                for l in 0..n {
                    // (A Σ Aᵀ)_ij = Σ_kl A_ik Σ_kl A_jl, vec index i + j n.
                    k[(i + j * n, kk + l * n)] -= a[(i, kk)] * a[(j, l)];
                }
            }
        }
    }
    let rhs = DVector::from_fn(n * n, |idx, _| q[(idx % n, idx / n)]);
    let v = k.lu().solve(&rhs)?;
    Some(DMatrix::from_fn(n, n, |i, j| {
        0.5 * (v[i + j * n] + v[j + i * n])
    }))
}

/// F_n of (2.17) (N) at time t (s) and the joint state (q, q̇) (rad, rad/s) under zero torque,
/// on `branch`: the rigid tool's, or with a wrist the wheel's at the offset (δ, δ̇) beyond the
/// flange (m, m/s, reference frame).
#[allow(clippy::too_many_arguments)]
pub(super) fn normal_force<T: crate::model::scalar::Scalar>(
    cl: &ClosedLoop,
    imp: &Implementation,
    t: f64,
    q: &Vector2<T>,
    qd: &Vector2<T>,
    d: &Vector2<T>,
    dd: &Vector2<T>,
    branch: crate::model::grinding::Branch,
) -> T {
    match &imp.wrist {
        None => {
            cl.plant_response(t, q, qd, &Vector2::zeros(), [false; 2], Some(branch))
                .f[0]
        }
        Some(wr) => {
            cl.plant_response_wrist(
                t,
                wr,
                q,
                qd,
                d,
                dd,
                &Vector2::zeros(),
                [false; 2],
                Some(branch),
            )
            .0
            .f[0]
        }
    }
}

/// The output rows on w: e_n = n_d − n of the tool, so ∂e_n/∂w = −e_(W_X) (with a wrist, the
/// wheel's n, δ beyond the flange, by dual numbers); F_n of (2.17) at the sample, by dual numbers through the plant's response at
/// the joint state of (X, Ẋ) (with a wrist, at the wheel's offset (δ, δ̇)).
pub fn output_rows(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    w0: &[f64; SAMPLED],
    branch: crate::model::grinding::Branch,
) -> Result<(DVector<f64>, DVector<f64>), SampledError> {
    let mut e_n = DVector::zeros(SAMPLED);
    e_n[W_X] = -1.0;
    type D = DualSVec64<8>;
    let x = Vector2::new(
        D::from_re(w0[W_X]).derivative(0),
        D::from_re(w0[W_X + 1]).derivative(1),
    );
    let xd = Vector2::new(
        D::from_re(w0[W_XD]).derivative(2),
        D::from_re(w0[W_XD + 1]).derivative(3),
    );
    let d = Vector2::new(
        D::from_re(w0[W_D]).derivative(4),
        D::from_re(w0[W_D + 1]).derivative(5),
    );
    let dd = Vector2::new(
        D::from_re(w0[W_D + 2]).derivative(6),
        D::from_re(w0[W_D + 3]).derivative(7),
    );
    let (q, qd) =
        joint_state(cl, [op.state[0], op.state[1]], &x, &xd).map_err(|_| SampledError::Singular)?;
    let f = normal_force(cl, imp, op.t, &q, &qd, &d, &dd, branch);
    let mut f_n = DVector::zeros(SAMPLED);
    let cols = [W_X, W_X + 1, W_XD, W_XD + 1, W_D, W_D + 1, W_D + 2, W_D + 3];
    for (j, &col) in cols.iter().enumerate() {
        f_n[col] = f.eps.unwrap_generic(nalgebra::Const::<8>, nalgebra::U1)[j];
    }
    if imp.wrist.is_some() {
        // The tool is the wheel: its n in the controller's coordinates, δ beyond the flange.
        use crate::model::contour::TaskMap;
        use crate::model::robot::Manipulator;
        let wheel = cl
            .control_map
            .task_coords(&(cl.arm.forward_kinematics(&q) + d))[0];
        for (j, &col) in cols.iter().enumerate() {
            e_n[col] = -wheel.eps.unwrap_generic(nalgebra::Const::<8>, nalgebra::U1)[j];
        }
    }
    Ok((e_n, f_n))
}

/// The RMS of c·w under noise of covariance diag(σ²) entering through B_w, on the kept states.
fn rms(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DVector<f64>, var: &[f64; NOISE]) -> Option<f64> {
    let w = DMatrix::from_diagonal(&DVector::from_column_slice(var));
    let sigma = discrete_lyapunov(a, &(b * w * b.transpose()))?;
    Some((c.transpose() * sigma * c)[(0, 0)].max(0.0).sqrt())
}

/// The noise gains of the sampled loop A_d, B_w (both on the kept states `kept` of w) with the
/// output rows of [`output_rows`], for the noise `noise`; `None` if A_d is not Schur-stable.
pub fn noise_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    kept: &[usize],
    rows: &(DVector<f64>, DVector<f64>),
    noise: &Noise,
) -> Option<NoiseGain> {
    let pick = |v: &DVector<f64>| DVector::from_fn(kept.len(), |i, _| v[kept[i]]);
    let (e_n, f_n) = (pick(&rows.0), pick(&rows.1));
    let (sq, sqd, sf) = (
        noise.q_std.powi(2),
        noise.qd_std.powi(2),
        noise.force_std.powi(2),
    );
    let own = [sq, sq, sqd, sqd, sf, sf];
    let force = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
    let angle = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let velocity = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0];
    Some(NoiseGain {
        e_n_rms_m: rms(a, b, &e_n, &own)?,
        f_n_rms_n: rms(a, b, &f_n, &own)?,
        e_n_per_force_m_per_n: rms(a, b, &e_n, &force)?,
        f_n_per_force: rms(a, b, &f_n, &force)?,
        e_n_per_angle_m_per_rad: rms(a, b, &e_n, &angle)?,
        e_n_per_velocity_m_per_rad_s: rms(a, b, &e_n, &velocity)?,
    })
}

/// The noise gains of the implementation `imp` at the operating point `op` in a mode, as the
/// sampled assessment computes them (exponential route); `None` if the loop is not
/// Schur-stable there or cannot be linearised.
pub fn noise_at(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: super::layout::ModeAt,
) -> Option<NoiseGain> {
    let w0 = super::period::sampled_point(cl, imp, op, at).ok()?;
    let parts = super::discretise::sampled_parts(cl, imp, op, &w0, at).ok()?;
    let (a_full, b_full) =
        super::discretise::discrete_model(&parts, imp.sample_period, imp.delay_samples);
    let (kept, a) = super::limits::kept_matrix(&a_full);
    if !super::limits::is_stable(super::poles::spectral_radius(&a)) {
        return None;
    }
    let b = DMatrix::from_fn(kept.len(), b_full.ncols(), |i, j| b_full[(kept[i], j)]);
    let rows = output_rows(cl, imp, op, &w0, at.branch).ok()?;
    noise_gain(&a, &b, &kept, &rows, &imp.noise)
}
