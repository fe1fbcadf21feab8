//! The sampled-data loop by the matrix-exponential route: the continuous plant linearised at
//! the operating point (A_p, B_p), discretised under the zero-order hold by Van Loan's block
//! exponential, closed by the linearised sampled controller and the delay (proofs/sampled_data.md).
//! The simulator's route, [`super::period::linearise_period`], must agree with it.

use nalgebra::{DMatrix, Vector2};
use num_dual::DualSVec64;

use super::layout::ModeAt;
use super::layout::{NOISE, PLANT_PART, SAMPLED, W_F, W_U, W_Z};
use super::period::{sample_output, SampleOutput};
use super::SampledError;
use crate::analysis::stability::{joint_state, OperatingPoint};
use crate::control::{Controller, INTEGRATORS};
use crate::model::contour::task_state;
use crate::model::scalar::Scalar;
use crate::model::sensor::SensorFilter;
use crate::model::wrist::Wrist;
use crate::sim::digital::plant::{plant_rates, PLANT, PLANT_SENSOR, PLANT_WRIST};
use crate::sim::{ClosedLoop, Drive, Implementation};

/// The linearised parts of the sampled-data loop at one operating point, contact and gain mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledParts {
    /// ẋ_p = A_p x_p + B_p τ for the plant part x_p = [X, Ẋ, s, δ, δ̇] of w ([`PLANT_PART`]),
    /// 12 × 12.
    pub a_p: DMatrix<f64>,
    /// 12 × 2, per N·m.
    pub b_p: DMatrix<f64>,
    /// [τ_k; ż_k; F_f,k] = K_w w_k + K_n n_k: the sampled controller and its smoothed reading,
    /// (2 + INTEGRATORS + 2) × SAMPLED.
    pub k_w: DMatrix<f64>,
    /// (2 + INTEGRATORS + 2) × NOISE.
    pub k_n: DMatrix<f64>,
    /// The controller, for its sample rule z' = G z + L ż at any period ([`step_matrix`]).
    pub controller: Controller,
}

/// [G, L] of the controller's sample rule z' = G z + L ż over period T (s), from the rule
/// applied to unit vectors (it is linear in (z, ż)).
pub fn step_matrix(controller: &Controller, period: f64) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(INTEGRATORS, 2 * INTEGRATORS);
    for j in 0..2 * INTEGRATORS {
        let mut u = [0.0; 2 * INTEGRATORS];
        u[j] = 1.0;
        let z: [f64; INTEGRATORS] = std::array::from_fn(|i| u[i]);
        let zd: [f64; INTEGRATORS] = std::array::from_fn(|i| u[INTEGRATORS + i]);
        let next = controller.step(&z, &zd, period);
        for i in 0..INTEGRATORS {
            m[(i, j)] = next[i];
        }
    }
    m
}

/// ẋ_p of the plant part x_p = [X, Ẋ, s, δ, δ̇] (m, m/s, N, N/s, m, m/s) under the held torque τ
/// (N·m), both joints slipping: [`plant_rates`] at the joint state of (X, Ẋ), Ẍ = J q̈ + J̇ q̇
/// (2.45).
pub fn plant_task_rates<T: Scalar>(
    cl: &ClosedLoop,
    t: f64,
    sensor: Option<&SensorFilter>,
    wrist: Option<&Wrist>,
    q0: [f64; 2],
    xp: &[T; 12],
    tau: &Vector2<T>,
    branch: crate::model::grinding::Branch,
) -> Result<[T; 12], SampledError> {
    let x = Vector2::new(xp[0], xp[1]);
    let xd = Vector2::new(xp[2], xp[3]);
    let (q, qd) = joint_state(cl, q0, &x, &xd).map_err(|_| SampledError::Singular)?;
    let mut p = [T::zero(); PLANT];
    p[0] = q[0];
    p[1] = q[1];
    p[2] = qd[0];
    p[3] = qd[1];
    p[PLANT_SENSOR..PLANT_WRIST].copy_from_slice(&xp[4..8]);
    p[PLANT_WRIST..].copy_from_slice(&xp[8..]);
    let dp = plant_rates(
        cl,
        t,
        sensor,
        wrist,
        &p,
        &Drive::Held(*tau),
        [false; 2],
        Some(branch),
    );
    let st = task_state(&cl.arm, &cl.control_map, &q, &qd);
    let xdd = st.j * Vector2::new(dp[2], dp[3]) + st.jdot * qd;
    let mut f = [T::zero(); 12];
    f[0] = xd[0];
    f[1] = xd[1];
    f[2] = xdd[0];
    f[3] = xdd[1];
    f[4..8].copy_from_slice(&dp[PLANT_SENSOR..PLANT_WRIST]);
    f[8..].copy_from_slice(&dp[PLANT_WRIST..]);
    Ok(f)
}

/// A_p, B_p and K_w, K_n at the sampled operating point `w0`, by dual numbers through
/// [`plant_task_rates`] and [`sample_output`] (the simulator's plant and controller code).
pub fn sampled_parts(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    w0: &[f64; SAMPLED],
    at: ModeAt,
) -> Result<SampledParts, SampledError> {
    let q0 = [op.state[0], op.state[1]];
    let sensor = imp.sensor.as_ref();
    // Plant: 12 states and 2 torques.
    type P = DualSVec64<14>;
    let xp: [P; 12] = std::array::from_fn(|i| P::from_re(w0[PLANT_PART[i]]).derivative(i));
    let tau = Vector2::new(
        P::from_re(w0[W_U]).derivative(12),
        P::from_re(w0[W_U + 1]).derivative(13),
    );
    let dp = plant_task_rates(
        cl,
        op.t,
        sensor,
        imp.wrist.as_ref(),
        q0,
        &xp,
        &tau,
        at.branch,
    )?;
    let dpe = |i: usize, j: usize| {
        dp[i]
            .eps
            .unwrap_generic(nalgebra::Const::<14>, nalgebra::U1)[j]
    };
    let a_p = DMatrix::from_fn(12, 12, dpe);
    let b_p = DMatrix::from_fn(12, 2, |i, j| dpe(i, 12 + j));
    // Controller: w (SAMPLED) and noise (NOISE).
    const K: usize = SAMPLED + NOISE;
    type Q = DualSVec64<K>;
    let w: [Q; SAMPLED] = std::array::from_fn(|i| Q::from_re(w0[i]).derivative(i));
    let n: [Q; NOISE] = std::array::from_fn(|i| Q::from_re(0.0).derivative(SAMPLED + i));
    let SampleOutput {
        tau,
        zdot,
        smoothed,
        ..
    } = sample_output(cl, imp, op.t, q0, &w, &n, at)?;
    let out: Vec<Q> = tau
        .iter()
        .copied()
        .chain(zdot)
        .chain(smoothed.iter().copied())
        .collect();
    let ke = |i: usize, j: usize| {
        out[i]
            .eps
            .unwrap_generic(nalgebra::Const::<K>, nalgebra::U1)[j]
    };
    Ok(SampledParts {
        a_p,
        b_p,
        k_w: DMatrix::from_fn(OUTPUTS, SAMPLED, ke),
        k_n: DMatrix::from_fn(OUTPUTS, NOISE, |i, j| ke(i, SAMPLED + j)),
        controller: cl.controller.clone(),
    })
}

/// Rows of [`SampledParts::k_w`]: τ (2), ż (INTEGRATORS), F_f (2).
const OUTPUTS: usize = 2 + INTEGRATORS + 2;

/// The zero-order-hold discretisation of ẋ = A x + B u over T (Van Loan 1978): the block
/// exponential exp([[A, B], [0, 0]] T) = [[Φ, Γ], [0, I]], Φ = e^(AT), Γ = ∫₀ᵀ e^(As) ds B.
pub fn van_loan(a: &DMatrix<f64>, b: &DMatrix<f64>, period: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut blk = DMatrix::zeros(n + m, n + m);
    blk.view_mut((0, 0), (n, n)).copy_from(&(a * period));
    blk.view_mut((0, n), (n, m)).copy_from(&(b * period));
    let e = blk.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// The closed sampled-data loop over one period T (s): A_d (SAMPLED × SAMPLED) and B_w
/// (SAMPLED × NOISE) with w_(k+1) = A_d w_k + B_w n_k, from the parts, with a computation
/// delay of `delay` samples (0 or 1):
/// x_p' = Φ x_p + Γ τ_applied, z' = G z + L ż (the controller's rule, [`step_matrix`]),
/// τ_prev' = τ_k, τ_applied = τ_k or τ_prev, F_f' = F_f,k (the controller's smoothed reading).
pub fn discrete_model(
    parts: &SampledParts,
    period: f64,
    delay: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (phi, gamma) = van_loan(&parts.a_p, &parts.b_p, period);
    discrete_model_from(parts, &phi, &gamma, period, delay)
}

/// [`discrete_model`] from the plant's ZOH (Φ, Γ) = [`van_loan`]`(A_p, B_p, T)` already made:
/// the same matrices, for scans that need one T at several delays.
pub fn discrete_model_from(
    parts: &SampledParts,
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    period: f64,
    delay: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let k_tau_w = parts.k_w.rows(0, 2);
    let k_tau_n = parts.k_n.rows(0, 2);
    let mut a = DMatrix::zeros(SAMPLED, SAMPLED);
    let mut b = DMatrix::zeros(SAMPLED, NOISE);
    for (i, &pi) in PLANT_PART.iter().enumerate() {
        for (j, &pj) in PLANT_PART.iter().enumerate() {
            a[(pi, pj)] = phi[(i, j)];
        }
        for u in 0..2 {
            if delay == 1 {
                a[(pi, W_U + u)] += gamma[(i, u)];
            } else {
                for j in 0..SAMPLED {
                    a[(pi, j)] += gamma[(i, u)] * k_tau_w[(u, j)];
                }
                for j in 0..NOISE {
                    b[(pi, j)] += gamma[(i, u)] * k_tau_n[(u, j)];
                }
            }
        }
    }
    let step = step_matrix(&parts.controller, period);
    let (g, l) = (
        step.columns(0, INTEGRATORS),
        step.columns(INTEGRATORS, INTEGRATORS),
    );
    for i in 0..INTEGRATORS {
        for m in 0..INTEGRATORS {
            a[(W_Z + i, W_Z + m)] += g[(i, m)];
            for j in 0..SAMPLED {
                a[(W_Z + i, j)] += l[(i, m)] * parts.k_w[(2 + m, j)];
            }
            for j in 0..NOISE {
                b[(W_Z + i, j)] += l[(i, m)] * parts.k_n[(2 + m, j)];
            }
        }
    }
    for u in 0..2 {
        for j in 0..SAMPLED {
            a[(W_U + u, j)] = k_tau_w[(u, j)];
            a[(W_F + u, j)] = parts.k_w[(2 + INTEGRATORS + u, j)];
        }
        for j in 0..NOISE {
            b[(W_U + u, j)] = k_tau_n[(u, j)];
            b[(W_F + u, j)] = parts.k_n[(2 + INTEGRATORS + u, j)];
        }
    }
    (a, b)
}

/// The states of w that matter: drop, repeatedly, a state j ≥ 4 whose column among the kept
/// rows is zero (nothing depends on it and it forgets itself: τ_prev without a delay) or the
/// unit vector e_j (nothing depends on it and it holds: an integrator no gain feeds back, the
/// sensor states of an ideal sensor), an eigenvalue 0 or 1 that is neither controllable nor
/// observable in the loop.
pub fn reduce_sampled(a: &DMatrix<f64>) -> Vec<usize> {
    let mut kept: Vec<usize> = (0..a.nrows()).collect();
    loop {
        let drop = kept.iter().copied().find(|&j| {
            j >= 4
                && (kept.iter().all(|&i| a[(i, j)] == 0.0)
                    || kept
                        .iter()
                        .all(|&i| a[(i, j)] == if i == j { 1.0 } else { 0.0 }))
        });
        match drop {
            Some(j) => kept.retain(|&k| k != j),
            None => return kept,
        }
    }
}
