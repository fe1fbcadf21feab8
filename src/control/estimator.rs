//! Online estimates of the removal parameter Λm and the friction μ from what a cell measures
//! (docs/adaptive.md, "What an estimator may use"): the force sensor, the tool's motion from
//! the encoders, and a model of the stock (the part's nominal surface before grinding).
//!
//! Λm is not identifiable from force and motion alone: any other Λm′, with a depth history of
//! its own, fits every force. The stock model gives the nominal depth d₀, and the removal
//! identity of (2.17), Z = Λm F_n with Z = b [v_t⁺ d + (0.285 D + d) v_n⁺], averaged over an
//! exponentially forgetting window gives
//!
//!   Λ̂m = ∫ e^(−(t−τ)/T_f) Z₀(τ) dτ / ∫ e^(−(t−τ)/T_f) F_n(τ) dτ,
//!   Z₀ = b [v_t⁺ d₀ + (0.285 D + d₀) v_n⁺]  (in contact),
//!
//! and μ̂ = ∫ w F_t / ∫ w F_n, the same instrument for F_t = μ F_n: the F_n-weighted window mean
//! of μ.
//! The ratio is exact where d = d₀ (a flat edge and an exact stock model). With burrs
//! β = d − d₀ its error is −b ∫ w (v_t⁺ + v_n⁺) β / ∫ w Z: the burrs' weighted mean against the
//! cut's.

use nalgebra::Vector2;

use crate::error::{require_positive, ModelError};
use crate::model::grinding::PLUNGE_COEFFICIENT;
use crate::model::scalar::{c, re, Scalar};

/// The estimator's state: three exponentially weighted integrals. Constants and three numbers:
/// no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RemovalEstimator {
    /// Width of cut b, m.
    width: f64,
    /// Wheel diameter D, m.
    wheel_diameter: f64,
    /// Forgetting time constant T_f, s.
    forgetting: f64,
    /// ∫ w Z₀ dt, m³.
    removal: f64,
    /// ∫ w F_n dt, N·s.
    impulse: f64,
    /// ∫ w F_t dt, N·s.
    tangential: f64,
}

/// Below this weighted normal impulse (N·s) there is too little cutting in the window to
/// estimate from.
pub const MIN_IMPULSE: f64 = 1e-3;

impl RemovalEstimator {
    /// An estimator for a wheel of diameter D (m) cutting a plate of width b (m), forgetting
    /// with time constant T_f (s); all finite and > 0.
    pub fn new(width: f64, wheel_diameter: f64, forgetting: f64) -> Result<Self, ModelError> {
        Ok(RemovalEstimator {
            width: require_positive("width", width)?,
            wheel_diameter: require_positive("wheel_diameter", wheel_diameter)?,
            forgetting: require_positive("forgetting", forgetting)?,
            removal: 0.0,
            impulse: 0.0,
            tangential: 0.0,
        })
    }

    /// The nominal removal rate Z₀ = b [v_t⁺ d₀ + (0.285 D + d₀) v_n⁺] of (2.17), m³/s, for
    /// the nominal depth d₀ (m) and the tool's speeds v_n into the material and v_t along the
    /// edge (m/s).
    pub fn nominal_removal_rate(&self, d0: f64, v_n: f64, v_t: f64) -> f64 {
        nominal_removal_rate(self.width, self.wheel_diameter, d0, v_n, v_t)
    }

    /// One sample of length dt (s): the measured forces F_n, F_t (N), the speeds v_n, v_t (m/s)
    /// and the nominal depth d₀ (m). A sample out of contact (F_n ≤ 0) adds nothing and only
    /// forgets. The integrals use the rectangle rule at the sample.
    pub fn update(&mut self, dt: f64, f_n: f64, f_t: f64, v_n: f64, v_t: f64, d0: f64) {
        let decay = (-dt / self.forgetting).exp();
        self.removal *= decay;
        self.impulse *= decay;
        self.tangential *= decay;
        if f_n > 0.0 {
            self.removal += self.nominal_removal_rate(d0, v_n, v_t) * dt;
            self.impulse += f_n * dt;
            self.tangential += f_t * dt;
        }
    }

    /// Λ̂m, m³/(s·N); `None` until the window holds [`MIN_IMPULSE`] of cutting.
    pub fn removal_parameter(&self) -> Option<f64> {
        (self.impulse >= MIN_IMPULSE).then(|| self.removal / self.impulse)
    }

    /// μ̂; `None` until the window holds [`MIN_IMPULSE`] of cutting.
    pub fn mu(&self) -> Option<f64> {
        (self.impulse >= MIN_IMPULSE).then(|| self.tangential / self.impulse)
    }
}

/// The estimator's three integrals as states of the continuous loop, in the order
/// [∫ w Z₀ (m³), ∫ w F_n (N·s), ∫ w F_t (N·s)] of (4) of proofs/adaptive_estimation.md.
pub const ESTIMATOR_STATES: usize = 3;

/// The integrals' rates, the ODE form of the exponential window w = e^(−(t−τ)/T_f):
/// İ = −I/T_f + g with g = [Z₀, F_n, F_t] in contact (F_n > 0) and 0 out of it
/// (proofs/adaptive_estimation.md (4), (7)). `integrals` as [`ESTIMATOR_STATES`]; forces N,
/// speeds m/s, the nominal depth d₀ m, the width b and diameter D m, T_f s.
#[allow(clippy::too_many_arguments)]
pub fn estimator_rates<T: Scalar>(
    integrals: &[T; ESTIMATOR_STATES],
    f_n: T,
    f_t: T,
    v_n: T,
    v_t: T,
    d0: T,
    width: f64,
    wheel_diameter: f64,
    forgetting: f64,
) -> [T; ESTIMATOR_STATES] {
    let decay = |i: usize| -integrals[i] / c::<T>(forgetting);
    if re(f_n) > 0.0 {
        let z0 = nominal_removal_rate(width, wheel_diameter, d0, v_n, v_t);
        [decay(0) + z0, decay(1) + f_n, decay(2) + f_t]
    } else {
        std::array::from_fn(decay)
    }
}

/// The nominal removal rate Z₀ = b [v_t⁺ d₀ + (0.285 D + d₀) v_n⁺] of (2.17), m³/s, for the
/// width b and wheel diameter D (m), the nominal depth d₀ (m) and the tool's speeds v_n into the
/// material and v_t along the edge (m/s).
pub fn nominal_removal_rate<T: Scalar>(
    width: f64,
    wheel_diameter: f64,
    d0: T,
    v_n: T,
    v_t: T,
) -> T {
    let pos = |v: T| if re(v) > 0.0 { v } else { T::zero() };
    c::<T>(width) * (pos(v_t) * d0 + (c::<T>(PLUNGE_COEFFICIENT * wheel_diameter) + d0) * pos(v_n))
}

/// Λ̂m (m³/(s·N)) and μ̂ from the integrals, eq. (4) of proofs/adaptive_estimation.md:
/// [∫ w Z₀/∫ w F_n, ∫ w F_t/∫ w F_n]. The caller decides when they exist (∫ w F_n ≥
/// [`MIN_IMPULSE`]).
pub fn window_estimates<T: Scalar>(integrals: &[T; ESTIMATOR_STATES]) -> [T; 2] {
    [integrals[0] / integrals[1], integrals[2] / integrals[1]]
}

/// The force plan adapted online (docs/adaptive.md): the estimator's integrals are states of
/// the loop, with the stock's nominal surface `stock` (m beyond the desired contour) and
/// forgetting `forgetting` (s), and F_d is planned at every instant from the estimates,
/// F_d = [b v d/Λ̂m, μ̂ b v d/Λ̂m] for the plan's depth of cut d (m) and speed v (m/s), its
/// normal part held at most at `force_limit` (N) where one is given. Until the estimate exists,
/// the scenario's own plan holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptation {
    pub stock: f64,
    pub forgetting: f64,
    pub depth_of_cut: f64,
    pub speed: f64,
    pub force_limit: Option<f64>,
}

/// The normal force that removes depth d (m) at traverse speed v (m/s) with width b (m) and
/// removal parameter Λm (m³/(s·N)) in steady traverse, chapter IV's plan from (2.6) and (2.15):
/// F_n = b v d/Λm, N.
pub fn planned_normal_force<T: Scalar>(
    width: f64,
    speed: f64,
    depth: f64,
    removal_parameter: T,
) -> T {
    c::<T>(width * speed * depth) / removal_parameter
}

impl Adaptation {
    /// F_d (N) planned for the width b (m), the removal parameter Λm (m³/(s·N)) and the
    /// friction μ: F_n = min(b v d/Λm, limit), F_t = μ F_n.
    pub fn plan<T: Scalar>(&self, width: f64, removal_parameter: T, mu: T) -> Vector2<T> {
        let planned = planned_normal_force(width, self.speed, self.depth_of_cut, removal_parameter);
        let f_n = match self.force_limit {
            Some(l) if re(planned) > l => c(l),
            _ => planned,
        };
        Vector2::new(f_n, mu * f_n)
    }
}
