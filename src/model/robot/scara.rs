//! The two-link SCARA arm of chapter II: eqs. (2.31), (2.33)–(2.34) and the p1…p3 of chapter II.

use nalgebra::{Matrix2, Vector2};

use super::{coulomb_friction, Manipulator, ScaraParams};
use crate::model::scalar::{c, Scalar};

/// Which solution of the inverse kinematics: the sign of q2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElbowBranch {
    /// q2 > 0 (the branch of the thesis' start point, docs/conventions.md).
    Positive,
    /// q2 < 0.
    Negative,
}

/// The two-link SCARA arm with base at the origin of the reference frame.
///
/// Model/data split: this struct holds only constants; every method is a pure function of the
/// state, generic over the scalar type.
#[derive(Debug, Clone, PartialEq)]
pub struct Scara {
    params: ScaraParams,
    p1: f64,
    p2: f64,
    p3: f64,
}

impl Scara {
    /// An arm from validated parameters, with the corrected p2 (docs/errata.md E3).
    pub fn new(params: ScaraParams) -> Self {
        let (p1, p2, p3) = (params.p1(), params.p2(), params.p3());
        Scara { params, p1, p2, p3 }
    }

    /// The Berkeley SCARA of the thesis, from `reference-data/berkeley_scara.toml`.
    pub fn berkeley() -> Self {
        Self::new(ScaraParams::berkeley())
    }

    /// The arm as a controller's model of it (model error, docs/deployment.md): the payload
    /// mass changed by `payload_kg` (kg; p1…p3 recomputed), then p̂_i = (1 + rel_p[i]) p_i and the
    /// friction magnitudes tĥ_i = (1 + rel_friction) th_i. Fails if the payload or the friction
    /// becomes negative or M̂(q) is not positive definite (p̂2² < p̂3 (p̂1 − p̂3), p̂3 > 0).
    pub fn perturbed(
        &self,
        rel_p: [f64; 3],
        rel_friction: f64,
        payload_kg: f64,
    ) -> Result<Scara, crate::error::ModelError> {
        use crate::error::ModelError;
        let mut params = self.params.clone();
        params.mass.mp += payload_kg;
        if !(params.mass.mp >= 0.0) {
            return Err(ModelError::invalid(
                "payload_kg",
                payload_kg,
                format!("the model's payload {} kg must be ≥ 0", params.mass.mp),
            ));
        }
        params.friction.th1 *= 1.0 + rel_friction;
        params.friction.th2 *= 1.0 + rel_friction;
        if !(params.friction.th1 >= 0.0 && params.friction.th2 >= 0.0) {
            return Err(ModelError::invalid(
                "friction",
                rel_friction,
                "the relative friction error must be ≥ −1 (friction ≥ 0)",
            ));
        }
        let base = Scara::new(params);
        let (p1, p2, p3) = (
            base.p1 * (1.0 + rel_p[0]),
            base.p2 * (1.0 + rel_p[1]),
            base.p3 * (1.0 + rel_p[2]),
        );
        if !Self::mass_matrix_is_positive_definite(p1, p2, p3) {
            return Err(ModelError::invalid(
                "p1, p2, p3",
                format!("{p1:.6}, {p2:.6}, {p3:.6} kg·m²"),
                "the model's M(q) must be positive definite: p3 > 0 and p2² < p3 (p1 − p3)",
            ));
        }
        Ok(Scara {
            params: base.params,
            p1,
            p2,
            p3,
        })
    }

    /// The same arm with the lumped constants p1, p2, p3 (kg·m²) and the friction magnitudes
    /// th1, th2 (N·m) replaced by estimates θ̂ = [p̂1, p̂2, p̂3, tĥ1, tĥ2], in place (an inner
    /// loop's identified model, `control::InertiaEstimator`). The masses and inertias of
    /// [`Scara::params`] are left as they were: p1…p3 no longer follow from them.
    pub fn set_identified(&mut self, theta: [f64; 5]) {
        (self.p1, self.p2, self.p3) = (theta[0], theta[1], theta[2]);
        self.params.friction.th1 = theta[3];
        self.params.friction.th2 = theta[4];
    }

    /// The parameters this arm was built from.
    pub fn params(&self) -> &ScaraParams {
        &self.params
    }

    /// The lumped inertia constants (p1, p2, p3) in kg·m².
    pub fn p(&self) -> (f64, f64, f64) {
        (self.p1, self.p2, self.p3)
    }

    /// Whether M(q) of (2.31) with constants p1, p2, p3 (kg·m²) is positive definite at every
    /// q2: p3 > 0 and det M = p3 (p1 − p3) − p2² cos² q2 > 0 for all q2, i.e. p2² < p3 (p1 − p3).
    pub fn mass_matrix_is_positive_definite(p1: f64, p2: f64, p3: f64) -> bool {
        p3 > 0.0 && p2 * p2 < p3 * (p1 - p3)
    }

    /// M(q) of (2.31) for arbitrary constants p1, p2, p3 (kg·m²):
    /// [[p1 + 2 p2 cos q2, p3 + p2 cos q2], [p3 + p2 cos q2, p3]].
    pub fn mass_matrix_with<T: Scalar>(q: &Vector2<T>, p1: f64, p2: f64, p3: f64) -> Matrix2<T> {
        let c2 = q[1].cos();
        let (p1, p2, p3): (T, T, T) = (c(p1), c(p2), c(p3));
        let m12 = p3 + p2 * c2;
        Matrix2::new(p1 + (p2 + p2) * c2, m12, m12, p3)
    }

    /// The printed (2.33) "Y = L_c q", a matrix times q: a typo (docs/errata.md E5), kept so the
    /// test can show it differs from the forward kinematics.
    pub fn printed_lc_times_q<T: Scalar>(&self, q: &Vector2<T>) -> Vector2<T> {
        let l = &self.params.length;
        let (l1, l2): (T, T) = (c(l.l1), c(l.l2));
        let q12 = q[0] + q[1];
        Matrix2::new(
            l1 * q[0].cos(),
            l2 * q12.cos(),
            l1 * q[0].sin(),
            l2 * q12.sin(),
        ) * q
    }
}

/// The Coriolis matrix as printed under (2.31), with q̇ read for the printed q and the second
/// "c11" read as c22: c11 = −2 p2 sin q2 q̇2, c12 = −p2 sin q2 q̇2, c21 = p2 sin q2 q̇1, c22 = 0.
/// Its product with q̇ is right; Ṁ − 2C is not skew-symmetric (docs/errata.md E4).
pub fn printed_coriolis<T: Scalar>(p2: f64, q: &Vector2<T>, qd: &Vector2<T>) -> Matrix2<T> {
    let h = c::<T>(p2) * q[1].sin();
    Matrix2::new(-(h + h) * qd[1], -h * qd[1], h * qd[0], T::zero())
}

impl Manipulator for Scara {
    /// Forward kinematics x = l1 cos q1 + l2 cos(q1 + q2), y = l1 sin q1 + l2 sin(q1 + q2)
    /// (what (2.33) means; docs/conventions.md), in m.
    fn forward_kinematics<T: Scalar>(&self, q: &Vector2<T>) -> Vector2<T> {
        let l = &self.params.length;
        let (l1, l2): (T, T) = (c(l.l1), c(l.l2));
        let q12 = q[0] + q[1];
        Vector2::new(
            l1 * q[0].cos() + l2 * q12.cos(),
            l1 * q[0].sin() + l2 * q12.sin(),
        )
    }

    /// J_c(q), eq. (2.34): [[−l1 s1 − l2 s12, −l2 s12], [l1 c1 + l2 c12, l2 c12]], m/rad.
    fn jacobian<T: Scalar>(&self, q: &Vector2<T>) -> Matrix2<T> {
        let l = &self.params.length;
        let (l1, l2): (T, T) = (c(l.l1), c(l.l2));
        let q12 = q[0] + q[1];
        let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), q12.sin(), q12.cos());
        Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)
    }

    /// J̇_c = d/dt of (2.34): [[−l1 c1 q̇1 − l2 c12 q̇12, −l2 c12 q̇12],
    /// [−l1 s1 q̇1 − l2 s12 q̇12, −l2 s12 q̇12]] with q̇12 = q̇1 + q̇2.
    fn jacobian_dot<T: Scalar>(&self, q: &Vector2<T>, qd: &Vector2<T>) -> Matrix2<T> {
        let l = &self.params.length;
        let (l1, l2): (T, T) = (c(l.l1), c(l.l2));
        let q12 = q[0] + q[1];
        let qd12 = qd[0] + qd[1];
        let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), q12.sin(), q12.cos());
        Matrix2::new(
            -l1 * c1 * qd[0] - l2 * c12 * qd12,
            -l2 * c12 * qd12,
            -l1 * s1 * qd[0] - l2 * s12 * qd12,
            -l2 * s12 * qd12,
        )
    }

    /// M(q) of (2.31) with the corrected p2, kg·m².
    fn mass_matrix<T: Scalar>(&self, q: &Vector2<T>) -> Matrix2<T> {
        Self::mass_matrix_with(q, self.p1, self.p2, self.p3)
    }

    /// C(q, q̇) in Christoffel form, h = −p2 sin q2: [[h q̇2, h (q̇1 + q̇2)], [−h q̇1, 0]]
    /// (docs/conventions.md; C q̇ equals that of the printed C under (2.31)), kg·m²/s.
    fn coriolis<T: Scalar>(&self, q: &Vector2<T>, qd: &Vector2<T>) -> Matrix2<T> {
        let h = -c::<T>(self.p2) * q[1].sin();
        Matrix2::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], T::zero())
    }

    /// Coulomb friction with stiction of chapter II with th1, th2 of chapter IV.
    fn friction<T: Scalar>(&self, qd: &Vector2<T>, tau_applied: &Vector2<T>) -> Vector2<T> {
        let f = &self.params.friction;
        Vector2::new(
            coulomb_friction(qd[0], tau_applied[0], f.th1),
            coulomb_friction(qd[1], tau_applied[1], f.th2),
        )
    }

    fn torque_limits(&self) -> Vector2<f64> {
        let t = &self.params.torque_limit;
        Vector2::new(t.tau1, t.tau2)
    }

    /// Closed-form inverse kinematics of the two-link arm: cos q2 = (x² + y² − l1² − l2²)/(2 l1 l2),
    /// q1 = atan2(y, x) − atan2(l2 sin q2, l1 + l2 cos q2).
    fn inverse_kinematics(&self, y: &Vector2<f64>, branch: ElbowBranch) -> Option<Vector2<f64>> {
        let l = &self.params.length;
        let c2 = (y.norm_squared() - l.l1 * l.l1 - l.l2 * l.l2) / (2.0 * l.l1 * l.l2);
        if !c2.is_finite() || !(-1.0..=1.0).contains(&c2) {
            return None;
        }
        let q2 = match branch {
            ElbowBranch::Positive => c2.acos(),
            ElbowBranch::Negative => -c2.acos(),
        };
        let q1 = y[1].atan2(y[0]) - (l.l2 * q2.sin()).atan2(l.l1 + l.l2 * q2.cos());
        Some(Vector2::new(q1, q2))
    }
}
