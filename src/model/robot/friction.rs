//! Coulomb friction with stiction, the F_s of (2.23) and (2.31).

use crate::model::scalar::{c, sign, Scalar};

/// The plant's joint friction and how the inner loop (3.4) meets it, `[robot] friction` in a
/// scenario file: one model for the continuous and the digital loop, so that the digital loop
/// tends to the continuous one as its sample period T → 0 (docs/deployment.md, "Friction").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// (3.4) as the thesis assumes it: the dynamics known exactly, so the inner loop's F̂_s is the
    /// plant's own F_s of (2.31) at every instant and the two cancel. No joint sticks. In the
    /// continuous loop F̂_s = th·sign(q̇) at the true q̇; in the digital loop the plant's friction
    /// is the compensation the held torque carries, so the held F̂_s cancels too.
    #[default]
    Thesis,
    /// Coulomb friction with stiction as a physical joint has it: a joint whose velocity reaches
    /// zero sticks while the friction can hold it ([`stick_slip`]) and breaks away when the
    /// holding torque exceeds th_i, in both loops. The inner loop compensates tĥ·sign(q̇) of the
    /// measured velocity, which is zero at rest: a stuck joint gets none (model-based
    /// compensation on the measured velocity, one of the schemes surveyed by Armstrong-Hélouvry,
    /// Dupont and Canudas de Wit, Automatica 30(7), 1994; docs/deployment.md, "Friction").
    StickSlip,
}

impl std::str::FromStr for FrictionModel {
    type Err = String;

    /// The model of a scenario file's name ([`FrictionModel::name`]); the error is the rule.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [FrictionModel::Thesis, FrictionModel::StickSlip]
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| "must be \"thesis\" or \"stick_slip\"".to_string())
    }
}

impl FrictionModel {
    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            FrictionModel::Thesis => "thesis",
            FrictionModel::StickSlip => "stick_slip",
        }
    }
}

/// Friction torque of one joint (N·m), chapter II's f_si with the erratum
/// docs/errata.md E6: at zero velocity the cases test the applied torque, not q.
///
/// - q̇ ≠ 0: th · sign(q̇) (kinetic friction opposes the motion: it enters (2.31) on the left);
/// - q̇ = 0 and |τ| > th: th · sign(τ) (the joint breaks away);
/// - q̇ = 0 and |τ| ≤ th: τ (stiction holds the joint: the net torque is zero).
///
/// `tau_applied` is the torque that would act on the joint without friction, `th` the friction
/// magnitude th_i ≥ 0.
pub fn coulomb_friction<T: Scalar>(qd: T, tau_applied: T, th: f64) -> T {
    let th_t: T = c(th);
    if qd != T::zero() {
        th_t * sign(qd)
    } else if tau_applied.abs() > th_t {
        th_t * sign(tau_applied)
    } else {
        tau_applied
    }
}

/// q̈ = M⁻¹ b for the 2 × 2 inertia matrix M (kg·m², positive definite) and a net torque b
/// (N·m), by Cramer's rule: rad/s².
pub fn solve_mass<T: Scalar>(
    m: &nalgebra::Matrix2<T>,
    b: &nalgebra::Vector2<T>,
) -> nalgebra::Vector2<T> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    nalgebra::Vector2::new(
        (m[(1, 1)] * b[0] - m[(0, 1)] * b[1]) / det,
        (m[(0, 0)] * b[1] - m[(1, 0)] * b[0]) / det,
    )
}

/// Joint accelerations and friction torques of the arm with Coulomb friction and stiction,
/// the joints that stick held by constraint: M q̈ = τ_net − F_s with, per joint i,
///
/// - slipping (`stuck[i]` false): F_si = [`coulomb_friction`](q̇_i, τ_net,i, th_i);
/// - sticking (`stuck[i]` true): q̈_i = 0 and F_si is the torque that holds the joint, what
///   row i of M q̈ = τ_net − F_s leaves once the other joint's q̈ is known.
///
/// With both joints stuck F_s = τ_net, as [`coulomb_friction`] gives at q̇ = 0. With one stuck
/// the holding torque includes the inertial coupling M_ij q̈_j, which the per-joint law of
/// (2.31) leaves out (docs/deployment.md, "Stick–slip"). The joint stays stuck while
/// |F_si| ≤ th_i. `m` is M(q) (kg·m²), `tau_net` τ − C q̇ − Jᵀ F (N·m), `th` the magnitudes.
/// Returns (q̈ in rad/s², F_s in N·m).
#[inline(always)]
pub fn stick_slip<T: Scalar>(
    m: &nalgebra::Matrix2<T>,
    tau_net: &nalgebra::Vector2<T>,
    qd: &nalgebra::Vector2<T>,
    stuck: [bool; 2],
    th: [f64; 2],
) -> (nalgebra::Vector2<T>, nalgebra::Vector2<T>) {
    use nalgebra::Vector2;
    let slip = |i: usize| coulomb_friction(qd[i], tau_net[i], th[i]);
    match stuck {
        [false, false] => {
            let f = Vector2::new(slip(0), slip(1));
            (solve_mass(m, &(tau_net - f)), f)
        }
        [true, true] => (Vector2::zeros(), *tau_net),
        [true, false] => {
            let f1 = slip(1);
            let a1 = (tau_net[1] - f1) / m[(1, 1)];
            (
                Vector2::new(T::zero(), a1),
                Vector2::new(tau_net[0] - m[(0, 1)] * a1, f1),
            )
        }
        [false, true] => {
            let f0 = slip(0);
            let a0 = (tau_net[0] - f0) / m[(0, 0)];
            (
                Vector2::new(a0, T::zero()),
                Vector2::new(f0, tau_net[1] - m[(1, 0)] * a0),
            )
        }
    }
}
