//! One sampling period of the digital loop as a map w_k ↦ w_(k+1), through the simulator's own
//! code: the sampled controller ([`sample_command`]), the delay, and the plant under the held
//! torque integrated by the digital loop's DOPRI5 ([`integrate`] on [`plant_rates`]); and its
//! exact derivative by dual numbers (proofs/sampled_data.md).

use nalgebra::{DMatrix, Vector2};
use num_dual::DualSVec64;

use super::layout::{ModeAt, NOISE, SAMPLED, W_D, W_F, W_S, W_U, W_X, W_XD, W_Z};
use super::SampledError;
use crate::analysis::stability::{joint_state, task_point, OperatingPoint};
use crate::control::INTEGRATORS;
use crate::model::contour::task_state;
use crate::model::robot::Scara;
use crate::model::scalar::Scalar;
use crate::model::sensor::{SensorFilter, SENSOR_STATES};
use crate::sim::digital::controller::sample_command;
use crate::sim::digital::integrate::{integrate_measured, StepControl, StepStats};
use crate::sim::digital::plant::{plant_rates, PLANT, PLANT_SCALE, PLANT_SENSOR, PLANT_WRIST};
use crate::sim::digital::run::smooth;
use crate::sim::{ClosedLoop, Drive, Implementation};

/// Step control of the period's integration: tight, so that the dual part (the derivative of
/// the numerical flow) is the flow's derivative to about 1e-10.
pub const PERIOD_STEPS: StepControl = StepControl {
    rtol: 1e-10,
    max_steps: 20_000_000,
    locate: 1e-10,
};

/// The arm model the implementation's inner loop uses.
pub fn model_of<'a>(cl: &'a ClosedLoop, imp: &'a Implementation) -> &'a Scara {
    imp.model.as_ref().unwrap_or(&cl.arm)
}

/// The sampled state at the operating point in gain mode `mode`: X, Ẋ and z of the operating
/// point, the sensor at its steady state for the force there, and τ_prev the torque the
/// controller computes there; the controller's smoothed reading, where it smooths, at the
/// reading there (a constant reading is its own smoothing's fixed point). With a compliant wrist the wheel takes the operating point's tool
/// position, at rest on its holder under the force there (k_w δ = −F), and X, Ẋ are the
/// flange's, δ behind it.
pub fn sampled_point(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
) -> Result<[f64; SAMPLED], SampledError> {
    let xi = task_point(cl, op);
    let mut w = [0.0; SAMPLED];
    w[..W_S].copy_from_slice(&xi[..W_S]);
    let q = Vector2::new(op.state[0], op.state[1]);
    let qd = Vector2::new(op.state[2], op.state[3]);
    let f = cl.sensed_force(op.t, &q, &qd, Some(at.branch));
    if imp.sensor.is_some() {
        w[W_S..W_U].copy_from_slice(&SensorFilter::steady(&f));
    }
    let (mut q, mut qd) = (q, qd);
    if let Some(wr) = &imp.wrist {
        // The wheel where the rigid tool is, at rest on its holder under the force there
        // (k_w δ = −F, δ̇ = 0); the flange behind it by δ, moving with it.
        use crate::model::contour::TaskMap;
        use crate::model::robot::Manipulator;
        let y = cl.arm.forward_kinematics(&q);
        let (nc, tc) = cl.control_map.frame(&y);
        let delta = -(nc * f[0] + tc * f[1]) / wr.stiffness;
        w[W_D] = delta[0];
        w[W_D + 1] = delta[1];
        let flange = cl.control_map.task_coords(&(y - delta));
        w[W_X] = flange[0];
        w[W_X + 1] = flange[1];
        let xd = Vector2::new(w[W_XD], w[W_XD + 1]);
        (q, qd) =
            joint_state(cl, [q[0], q[1]], &flange, &xd).map_err(|_| SampledError::Singular)?;
    }
    if cl.controller.force_filter().is_some() {
        let reading = match (imp.sensor, &imp.wrist) {
            (Some(_), _) | (None, None) => f,
            (None, Some(wr)) => cl.wrist_reading(
                wr,
                &q,
                &Vector2::new(w[W_D], w[W_D + 1]),
                &Vector2::new(w[W_D + 2], w[W_D + 3]),
            ),
        };
        w[W_F] = reading[0];
        w[W_F + 1] = reading[1];
    }
    let z: [f64; INTEGRATORS] = std::array::from_fn(|i| op.state[W_Z + i]);
    let cmd = sample_command(cl, model_of(cl, imp), op.t, &q, &qd, &f, &z, at.gain_mode)
        .map_err(|_| SampledError::Singular)?;
    w[W_U] = cmd.tau[0];
    w[W_U + 1] = cmd.tau[1];
    Ok(w)
}

/// The controller at a sample from the sampled state w and the measurement noise n:
/// [τ (2, N·m, after saturation), ż (INTEGRATORS)] ([`sample_command`] on q + n_q, q̇ + n_q̇ and the
/// reading + n_F; the reading is the sensor filter's output, or the contact force for an ideal
/// sensor), the reading smoothed by the controller's own filter where it has one
/// (`control::Law::force_filter`, from w's F_f), and that smoothed reading (N; zero without a
/// filter). The joint state of w is found from the operating point's q0.
pub fn sample_output<T: Scalar>(
    cl: &ClosedLoop,
    imp: &Implementation,
    t: f64,
    q0: [f64; 2],
    w: &[T; SAMPLED],
    n: &[T; NOISE],
    at: ModeAt,
) -> Result<SampleOutput<T>, SampledError> {
    let x = Vector2::new(w[W_X], w[W_X + 1]);
    let xd = Vector2::new(w[W_XD], w[W_XD + 1]);
    let (q, qd) = joint_state(cl, q0, &x, &xd).map_err(|_| SampledError::Singular)?;
    let reading = match (imp.sensor, &imp.wrist) {
        (Some(_), _) => {
            let s: [T; SENSOR_STATES] = std::array::from_fn(|i| w[W_S + i]);
            SensorFilter::output(&s)
        }
        (None, None) => cl.sensed_force(t, &q, &qd, Some(at.branch)),
        (None, Some(wr)) => cl.wrist_reading(
            wr,
            &q,
            &Vector2::new(w[W_D], w[W_D + 1]),
            &Vector2::new(w[W_D + 2], w[W_D + 3]),
        ),
    };
    let qm = q + Vector2::new(n[0], n[1]);
    let qdm = qd + Vector2::new(n[2], n[3]);
    let fm = reading + Vector2::new(n[4], n[5]);
    let (fc, smoothed) = match cl.controller.force_filter() {
        Some(alpha) => {
            let s = smooth(alpha, &fm, &Vector2::new(w[W_F], w[W_F + 1]));
            (s, s)
        }
        None => (fm, Vector2::zeros()),
    };
    let z: [T; INTEGRATORS] = std::array::from_fn(|i| w[W_Z + i]);
    let cmd = sample_command(cl, model_of(cl, imp), t, &qm, &qdm, &fc, &z, at.gain_mode)
        .map_err(|_| SampledError::Singular)?;
    Ok(SampleOutput {
        tau: cmd.tau,
        zdot: cmd.zdot,
        smoothed,
        q,
        qd,
    })
}

/// What the controller computes at a sample ([`sample_output`]).
pub struct SampleOutput<T: Scalar> {
    /// τ_k, N·m, after saturation.
    pub tau: Vector2<T>,
    /// ż_k.
    pub zdot: [T; INTEGRATORS],
    /// The smoothed reading F_f,k (N), the next sample's F_f; zero without a filter.
    pub smoothed: Vector2<T>,
    /// The joint state of w, rad and rad/s.
    pub q: Vector2<T>,
    pub qd: Vector2<T>,
}

/// One period: w_(k+1) from w_k and the noise n_k of the measurement at t_k. The controller
/// computes τ_k; the torque applied over [t_k, t_k + T) is τ_k, or τ_prev under a one-sample
/// delay; the plant (arm (2.31), force (2.17), sensor) integrates under it with both joints
/// slipping; the integrators advance by z += T ż; τ_prev becomes τ_k. The reference is frozen at
/// the operating point's time (a frozen-time linearisation, as the continuous one). The step
/// size is controlled on `magnitude` of each state (for dual numbers, one that includes the
/// derivative parts, so that they are integrated as accurately as the values).
pub fn period_map<T: Scalar>(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    w: &[T; SAMPLED],
    n: &[T; NOISE],
    at: ModeAt,
    magnitude: &impl Fn(&T) -> f64,
) -> Result<[T; SAMPLED], SampledError> {
    let q0 = [op.state[0], op.state[1]];
    let SampleOutput {
        tau: tau_k,
        zdot,
        smoothed,
        q,
        qd,
    } = sample_output(cl, imp, op.t, q0, w, n, at)?;
    let tau = if imp.delay_samples == 1 {
        Vector2::new(w[W_U], w[W_U + 1])
    } else {
        tau_k
    };
    let mut p = [T::zero(); PLANT];
    p[0] = q[0];
    p[1] = q[1];
    p[2] = qd[0];
    p[3] = qd[1];
    p[PLANT_SENSOR..PLANT_WRIST].copy_from_slice(&w[W_S..W_U]);
    p[PLANT_WRIST..].copy_from_slice(&w[W_D..W_F]);
    let period = imp.sample_period;
    let sensor = imp.sensor.as_ref();
    let wrist = imp.wrist.as_ref();
    let mut h = period.min(1e-5);
    let mut stats = StepStats::default();
    integrate_measured(
        &mut |_t, x: &[T; PLANT]| {
            plant_rates(
                cl,
                op.t,
                sensor,
                wrist,
                x,
                &Drive::Held(tau),
                [false; 2],
                Some(at.branch),
            )
        },
        0.0,
        period,
        &mut p,
        &mut h,
        &PLANT_SCALE,
        &PERIOD_STEPS,
        &mut stats,
        &mut |_, _| false,
        magnitude,
    )
    .map_err(|e| SampledError::Integration(e.to_string()))?;
    let st = task_state(
        &cl.arm,
        &cl.control_map,
        &Vector2::new(p[0], p[1]),
        &Vector2::new(p[2], p[3]),
    );
    let mut next = [T::zero(); SAMPLED];
    next[W_X] = st.x[0];
    next[W_X + 1] = st.x[1];
    next[W_XD] = st.xd[0];
    next[W_XD + 1] = st.xd[1];
    let z: [T; INTEGRATORS] = std::array::from_fn(|i| w[W_Z + i]);
    next[W_Z..W_Z + INTEGRATORS].copy_from_slice(&cl.controller.step(&z, &zdot, period));
    next[W_S..W_U].copy_from_slice(&p[PLANT_SENSOR..PLANT_WRIST]);
    next[W_D..W_F].copy_from_slice(&p[PLANT_WRIST..]);
    next[W_U] = tau_k[0];
    next[W_U + 1] = tau_k[1];
    next[W_F] = smoothed[0];
    next[W_F + 1] = smoothed[1];
    Ok(next)
}

/// Number of dual directions of [`linearise_period`]: the state and the noise.
const DIRECTIONS: usize = SAMPLED + NOISE;

/// A_d = ∂w_(k+1)/∂w_k and B_w = ∂w_(k+1)/∂n_k at the sampled operating point `w0`, by dual
/// numbers through [`period_map`], the derivative parts under error control (the simulator's
/// route; see [`super::discretise`] for the
/// matrix-exponential route).
pub fn linearise_period(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    w0: &[f64; SAMPLED],
    at: ModeAt,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SampledError> {
    type D = DualSVec64<DIRECTIONS>;
    let w: [D; SAMPLED] = std::array::from_fn(|i| D::from_re(w0[i]).derivative(i));
    let n: [D; NOISE] = std::array::from_fn(|i| D::from_re(0.0).derivative(SAMPLED + i));
    let magnitude = |x: &D| {
        x.eps
            .unwrap_generic(nalgebra::Const::<DIRECTIONS>, nalgebra::U1)
            .amax()
            .max(x.re.abs())
    };
    let next = period_map(cl, imp, op, &w, &n, at, &magnitude)?;
    let d = |i: usize, j: usize| {
        next[i]
            .eps
            .unwrap_generic(nalgebra::Const::<DIRECTIONS>, nalgebra::U1)[j]
    };
    Ok((
        DMatrix::from_fn(SAMPLED, SAMPLED, d),
        DMatrix::from_fn(SAMPLED, NOISE, |i, j| d(i, SAMPLED + j)),
    ))
}
