//! Online estimation of the arm's inertia constants p1, p2, p3 of (2.31) (and with them a
//! tool's mass) and of the joints' Coulomb friction magnitudes th1, th2, for the computed-torque
//! inner loop (3.4): the thesis' recommendation 3 for the arm (docs/controllers.md, "Inertial
//! adaptation"; the derivation in proofs/inertia_estimation.md).
//!
//! (2.31) is linear in θ = [p1, p2, p3, th1, th2]. With the Christoffel C, Ṁ = C + Cᵀ, so for a
//! slipping arm
//!
//!   τ − τ_F = M q̈ + C q̇ + F_s = d/dt(W θ_p) − V θ_p + S θ_f,
//!
//! with the momentum W θ_p = M q̇, V θ_p = Cᵀ q̇ and S θ_f = F_s = [th1 sgn q̇1, th2 sgn q̇2]. No
//! acceleration is needed: over one sample of a zero-order hold,
//! (W_k − W_(k−1)) θ_p / T − V̄ θ_p + S θ_f = τ_held − τ̄_F, and one first-order low-pass filter
//! of cut-off f_c applied to both sides in its exact discrete form gives a regression
//! y_k = Φ_k θ that a recursive least-squares (a Kalman filter for a constant θ) solves.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use crate::error::{require_positive, ModelError};

/// The number of estimated constants, θ = [p1, p2, p3 (kg·m²), th1, th2 (N·m)].
pub const INERTIA_PARAMETERS: usize = 5;

/// θ = [p1, p2, p3, th1, th2].
pub type InertiaVector = SVector<f64, INERTIA_PARAMETERS>;

type Regressor = SMatrix<f64, 2, INERTIA_PARAMETERS>;
type Covariance = SMatrix<f64, INERTIA_PARAMETERS, INERTIA_PARAMETERS>;
type Lumped = SMatrix<f64, 2, 3>;

/// The generalised momentum's regressor of (2.31): M(q) q̇ = W(q, q̇) [p1, p2, p3]ᵀ with
/// W = [[q̇1, cos q2 (2 q̇1 + q̇2), q̇2], [0, cos q2 q̇1, q̇1 + q̇2]]; q in rad, q̇ in rad/s, so
/// W θ_p is in kg·m²/s.
pub fn momentum_regressor(q: &Vector2<f64>, qd: &Vector2<f64>) -> SMatrix<f64, 2, 3> {
    let c2 = q[1].cos();
    SMatrix::<f64, 2, 3>::new(
        qd[0],
        c2 * (2.0 * qd[0] + qd[1]),
        qd[1],
        0.0,
        c2 * qd[0],
        qd[0] + qd[1],
    )
}

/// Cᵀ(q, q̇) q̇ = V(q, q̇) [p1, p2, p3]ᵀ with the Christoffel C of (2.31) (h = −p2 sin q2):
/// V = [[0, 0, 0], [0, −sin q2 q̇1 (q̇1 + q̇2), 0]], N·m per unit p.
pub fn coriolis_transpose_regressor(q: &Vector2<f64>, qd: &Vector2<f64>) -> SMatrix<f64, 2, 3> {
    let mut v = SMatrix::<f64, 2, 3>::zeros();
    v[(1, 1)] = -q[1].sin() * qd[0] * (qd[0] + qd[1]);
    v
}

/// The joint-torque regressor of (2.31): M(q) q̈ + C(q, q̇) q̇ = Y(q, q̇, q̈) [p1, p2, p3]ᵀ with
/// Y = [[q̈1, cos q2 (2 q̈1 + q̈2) − sin q2 (2 q̇1 q̇2 + q̇2²), q̈2],
///      [0, cos q2 q̈1 + sin q2 q̇1², q̈1 + q̈2]], N·m per unit p (q̈ in rad/s²).
pub fn dynamics_regressor(
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    qdd: &Vector2<f64>,
) -> SMatrix<f64, 2, 3> {
    let (s2, c2) = q[1].sin_cos();
    SMatrix::<f64, 2, 3>::new(
        qdd[0],
        c2 * (2.0 * qdd[0] + qdd[1]) - s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
        qdd[1],
        0.0,
        c2 * qdd[0] + s2 * qd[0] * qd[0],
        qdd[0] + qdd[1],
    )
}

/// Whether p1, p2, p3 (kg·m²) make M(q) of (2.31) positive definite for every q2: p3 > 0 and
/// p2² < p3 (p1 − p3) (the determinant p3 (p1 − p3) − p2² cos² q2 is least at cos² q2 = 1).
pub fn inertia_is_physical(p: [f64; 3]) -> bool {
    crate::model::robot::Scara::mass_matrix_is_positive_definite(p[0], p[1], p[2])
}

/// The estimator's settings, validated at construction ([`InertiaEstimation::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaEstimation {
    /// Cut-off f_c of the regression's low-pass filter, Hz.
    pub filter_hz: f64,
    /// Forgetting time constant, s; `None`, no forgetting (θ constant over the run).
    pub forgetting: Option<f64>,
    /// The prior's standard deviation of each constant relative to the model's value.
    pub prior_relative: f64,
    /// The standard deviation of the filtered torque residual the filter expects, N·m.
    pub torque_noise: f64,
    /// Below this joint speed (rad/s) a joint may be held by stiction and the sample is not
    /// used: the friction regressor sgn q̇ needs a slipping joint.
    pub min_speed: f64,
    /// An update is rejected if it would move a constant farther than `bound` prior standard
    /// deviations from the model's value or make M̂ indefinite.
    pub bound: f64,
}

impl InertiaEstimation {
    /// Settings with every value finite and > 0 (the forgetting time where given), each named in
    /// an error.
    pub fn new(
        filter_hz: f64,
        forgetting: Option<f64>,
        prior_relative: f64,
        torque_noise: f64,
        min_speed: f64,
        bound: f64,
    ) -> Result<Self, ModelError> {
        if let Some(f) = forgetting {
            require_positive("forgetting", f)?;
        }
        Ok(InertiaEstimation {
            filter_hz: require_positive("filter_hz", filter_hz)?,
            forgetting,
            prior_relative: require_positive("prior_relative", prior_relative)?,
            torque_noise: require_positive("torque_noise", torque_noise)?,
            min_speed: require_positive("min_speed", min_speed)?,
            bound: require_positive("bound", bound)?,
        })
    }
}

/// What the estimator keeps of the last sample used.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Last {
    v: Lumped,
    sign: Vector2<f64>,
    contact: Vector2<f64>,
}

/// The estimator's state: θ̂, its covariance P and the regression's filters. Fixed-size
/// matrices only: no allocation per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaEstimator {
    settings: InertiaEstimation,
    /// Sample period T, s.
    period: f64,
    /// The filter's decay per sample, a = e^(−2π f_c T).
    decay: f64,
    /// The forgetting factor per sample, λ = e^(−T/T_f) (1 without forgetting).
    lambda: f64,
    prior: InertiaVector,
    sigma: InertiaVector,
    p0_trace: f64,
    theta: InertiaVector,
    cov: Covariance,
    w_f: Lumped,
    v_f: Lumped,
    s_f: Vector2<f64>,
    y_f: Vector2<f64>,
    last: Option<Last>,
    /// Samples whose regression updated θ̂.
    pub updates: usize,
    /// Updates refused because θ̂ would have left the bound or made M̂ indefinite.
    pub rejected: usize,
}

impl InertiaEstimator {
    /// An estimator at sample period T (s) starting from the model's constants `prior`
    /// = [p̂1, p̂2, p̂3, tĥ1, tĥ2] (kg·m², N·m), each with standard deviation
    /// `prior_relative` × its value. Fails if the prior is not physical.
    pub fn new(
        settings: InertiaEstimation,
        period: f64,
        prior: [f64; INERTIA_PARAMETERS],
    ) -> Result<Self, ModelError> {
        require_positive("sample_period", period)?;
        if !inertia_is_physical([prior[0], prior[1], prior[2]]) {
            return Err(ModelError::invalid(
                "p",
                format!("{:?}", &prior[..3]),
                "the model's M(q) must be positive definite",
            ));
        }
        let prior = InertiaVector::from(prior);
        let sigma = prior.map(|p| settings.prior_relative * p.abs());
        let cov = Covariance::from_diagonal(&sigma.component_mul(&sigma));
        Ok(InertiaEstimator {
            settings,
            period,
            decay: (-2.0 * std::f64::consts::PI * settings.filter_hz * period).exp(),
            lambda: settings.forgetting.map_or(1.0, |tf| (-period / tf).exp()),
            prior,
            sigma,
            p0_trace: cov.trace(),
            theta: prior,
            cov,
            w_f: Lumped::zeros(),
            v_f: Lumped::zeros(),
            s_f: Vector2::zeros(),
            y_f: Vector2::zeros(),
            last: None,
            updates: 0,
            rejected: 0,
        })
    }

    /// θ̂ = [p̂1, p̂2, p̂3 (kg·m²), tĥ1, tĥ2 (N·m)].
    pub fn estimate(&self) -> [f64; INERTIA_PARAMETERS] {
        self.theta.into()
    }

    /// The estimate's standard deviations √P_ii, in θ's units.
    pub fn standard_deviations(&self) -> [f64; INERTIA_PARAMETERS] {
        std::array::from_fn(|i| self.cov[(i, i)].max(0.0).sqrt())
    }

    /// One sample: the measured joint angles q (rad) and velocities q̇ (rad/s) at t_k, the
    /// torque the actuators held over (t_(k−1), t_k] (N·m, after saturation), and the contact
    /// torque τ_F = J_cᵀ F measured at t_k (N·m). Returns whether θ̂ was updated. A sample where
    /// a joint is slower than `min_speed` or has reversed restarts the filters from this sample.
    pub fn update(
        &mut self,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        held: &Vector2<f64>,
        contact: &Vector2<f64>,
    ) -> bool {
        let w = momentum_regressor(q, qd);
        let v = coriolis_transpose_regressor(q, qd);
        let sign = qd.map(f64::signum);
        let slipping = qd.iter().all(|s| s.abs() >= self.settings.min_speed);
        let here = slipping.then_some(Last {
            v,
            sign,
            contact: *contact,
        });
        let last = match self.last {
            Some(l) if slipping && l.sign == sign => l,
            _ => {
                // Restart: the filters start from this sample (filter states zero, the
                // momentum's at W_k), which keeps the discrete identity exact.
                self.w_f = w;
                self.v_f = Lumped::zeros();
                self.s_f = Vector2::zeros();
                self.y_f = Vector2::zeros();
                self.last = here;
                return false;
            }
        };
        let (a, b) = (self.decay, 1.0 - self.decay);
        // The filtered difference quotient of W: (1 − a)/T (W_k − W_f,(k−1)).
        let dw = (w - self.w_f) * (b / self.period);
        self.w_f = self.w_f * a + w * b;
        self.v_f = self.v_f * a + (v + last.v) * (0.5 * b);
        self.s_f = self.s_f * a + sign * b;
        self.y_f = self.y_f * a + (held - (contact + last.contact) * 0.5) * b;
        self.last = here;

        let mut phi = Regressor::zeros();
        phi.fixed_view_mut::<2, 3>(0, 0).copy_from(&(dw - self.v_f));
        phi[(0, 3)] = self.s_f[0];
        phi[(1, 4)] = self.s_f[1];
        self.correct(&phi)
    }

    /// The recursive least-squares step on y = Φ θ: K = P Φᵀ (r² I + Φ P Φᵀ)⁻¹,
    /// θ̂ ← θ̂ + K (y − Φ θ̂), P ← (P − K Φ P)/λ, forgetting only while tr P stays below its
    /// prior's. An update that leaves the bound or makes M̂ indefinite is refused.
    fn correct(&mut self, phi: &Regressor) -> bool {
        let r2 = self.settings.torque_noise * self.settings.torque_noise;
        let s: Matrix2<f64> = Matrix2::identity() * r2 + phi * self.cov * phi.transpose();
        let Some(s_inv) = s.try_inverse() else {
            return false;
        };
        let gain = self.cov * phi.transpose() * s_inv;
        let theta = self.theta + gain * (self.y_f - phi * self.theta);
        let within = (0..INERTIA_PARAMETERS)
            .all(|i| (theta[i] - self.prior[i]).abs() <= self.settings.bound * self.sigma[i]);
        if !within
            || !inertia_is_physical([theta[0], theta[1], theta[2]])
            || theta[3] < 0.0
            || theta[4] < 0.0
        {
            self.rejected += 1;
            return false;
        }
        let mut cov = self.cov - gain * phi * self.cov;
        cov = (cov + cov.transpose()) * 0.5;
        if cov.trace() / self.lambda <= self.p0_trace {
            cov /= self.lambda;
        }
        self.theta = theta;
        self.cov = cov;
        self.updates += 1;
        true
    }
}

/// The tool (payload) mass change a change of p2 implies, kg: p2 = l1 l2c m4 + l1 l2 mp, so
/// Δmp = Δp2/(l1 l2) for a point mass at the tool (l1, l2 in m, p2 in kg·m²).
pub fn payload_change(delta_p2: f64, l1: f64, l2: f64) -> f64 {
    delta_p2 / (l1 * l2)
}
