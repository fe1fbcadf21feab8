//! An adaptive plan inside the solver (docs/adaptive.md): the estimator's three integrals as
//! states after the loop's, and the loop's right-hand side with F_d planned from them.

use std::cell::Cell;

use super::closed_loop::{Aux, ClosedLoop, RhsError, STATES};
use crate::control::{estimator_rates, window_estimates, Adaptation, ESTIMATOR_STATES};
use crate::model::edge::Edge;
use crate::model::Scalar;

/// An adaptive plan in the loop: the estimator's integrals are the states after the loop's
/// [`STATES`] (docs/adaptive.md).
pub(super) struct Adaptive {
    pub(super) plan: Adaptation,
    /// The stock model's nominal surface, a flat edge at `stock` (its depth of cut is d₀).
    pub(super) stock: Edge,
    /// Whether ∫ w F_n has reached [`MIN_IMPULSE`] (a root sets it). From then on F_d is
    /// planned from the estimates; out of contact both integrals decay alike, so the ratio
    /// holds its last value.
    pub(super) ready: Cell<bool>,
}

/// Absolute tolerances of the estimator's integrals, × rtol: ∫ w Z₀ 1e-12 m³, ∫ w F_n and
/// ∫ w F_t 1e-2 N·s, as the impulses' (a 1 s window of a 5 kgf cut holds 2.5e-8 m³ and 50 N·s).
pub(super) const ESTIMATOR_ATOL_SCALE: [f64; ESTIMATOR_STATES] = [1e-12, 1e-2, 1e-2];

/// The loop's rates, the auxiliary quantities, and with an adaptive plan the estimator's
/// rates.
pub(super) type Rates<T> = ([T; STATES], Aux<T>, [T; ESTIMATOR_STATES]);

impl Adaptive {
    /// The loop's rates at the full state `x` (the loop's [`STATES`], then the estimator's) in
    /// gain mode `mode`, with F_d planned from the estimates once they exist, and the
    /// estimator's rates, (7) of proofs/adaptive_estimation.md.
    pub(super) fn rates<T: Scalar>(
        &self,
        cl: &ClosedLoop,
        t: f64,
        x: &[T],
        mode: usize,
        stuck: [bool; 2],
    ) -> Result<Rates<T>, RhsError> {
        let s: [T; STATES] = std::array::from_fn(|i| x[i]);
        let e: [T; ESTIMATOR_STATES] = std::array::from_fn(|i| x[STATES + i]);
        let g = &cl.grinding;
        let f_d = self.ready.get().then(|| {
            let [l, mu] = window_estimates(&e);
            self.plan.plan(g.width, l, mu)
        });
        let at = crate::sim::Eval {
            stuck,
            f_d,
            ..crate::sim::Eval::mode(mode)
        };
        let (dx, aux) = cl.rhs_at(t, &s, &at)?;
        let d0 = self.stock.depth_of_cut(cl.n_contour, aux.n, aux.s);
        let de = estimator_rates(
            &e,
            aux.f[0],
            aux.f[1],
            aux.v_n,
            aux.v_t,
            d0,
            g.width,
            g.wheel_diameter,
            self.plan.forgetting,
        );
        Ok((dx, aux, de))
    }
}
