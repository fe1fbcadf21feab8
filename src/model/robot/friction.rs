//! Coulomb friction with stiction, the F_s of (2.23) and (2.31).

use crate::model::scalar::{c, sign, Scalar};

/// Friction torque of one joint (N·m), chapter II's f_si with the erratum of SPEC.md
/// (docs/errata.md E6): at zero velocity the cases test the applied torque, not q.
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
