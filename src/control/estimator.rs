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
//! and μ̂ = ∫ w F_t F_n / ∫ w F_n², the least-squares fit of F_t = μ F_n with the same weights.
//! The ratio is exact where d = d₀ (a flat edge and an exact stock model). With burrs
//! β = d − d₀ its error is −b ∫ w (v_t⁺ + v_n⁺) β / ∫ w Z: the burrs' weighted mean against the
//! cut's.

use crate::error::{require_positive, ModelError};
use crate::model::grinding::PLUNGE_COEFFICIENT;

/// The estimator's state: four exponentially weighted integrals. Constants and four numbers:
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
    /// ∫ w F_t F_n dt, N²·s.
    cross: f64,
    /// ∫ w F_n² dt, N²·s.
    square: f64,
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
            cross: 0.0,
            square: 0.0,
        })
    }

    /// The nominal removal rate Z₀ = b [v_t⁺ d₀ + (0.285 D + d₀) v_n⁺] of (2.17), m³/s, for
    /// the nominal depth d₀ (m) and the tool's speeds v_n into the material and v_t along the
    /// edge (m/s).
    pub fn nominal_removal_rate(&self, d0: f64, v_n: f64, v_t: f64) -> f64 {
        self.width
            * (v_t.max(0.0) * d0 + (PLUNGE_COEFFICIENT * self.wheel_diameter + d0) * v_n.max(0.0))
    }

    /// One sample of length dt (s): the measured forces F_n, F_t (N), the speeds v_n, v_t (m/s)
    /// and the nominal depth d₀ (m). A sample out of contact (F_n ≤ 0) adds nothing and only
    /// forgets. The integrals use the rectangle rule at the sample.
    pub fn update(&mut self, dt: f64, f_n: f64, f_t: f64, v_n: f64, v_t: f64, d0: f64) {
        let decay = (-dt / self.forgetting).exp();
        self.removal *= decay;
        self.impulse *= decay;
        self.cross *= decay;
        self.square *= decay;
        if f_n > 0.0 {
            self.removal += self.nominal_removal_rate(d0, v_n, v_t) * dt;
            self.impulse += f_n * dt;
            self.cross += f_t * f_n * dt;
            self.square += f_n * f_n * dt;
        }
    }

    /// Λ̂m, m³/(s·N); `None` until the window holds [`MIN_IMPULSE`] of cutting.
    pub fn removal_parameter(&self) -> Option<f64> {
        (self.impulse >= MIN_IMPULSE).then(|| self.removal / self.impulse)
    }

    /// μ̂; `None` until the window holds [`MIN_IMPULSE`] of cutting.
    pub fn mu(&self) -> Option<f64> {
        (self.impulse >= MIN_IMPULSE).then(|| self.cross / self.square)
    }
}

/// The force plan adapted online (docs/adaptive.md): every `period` (s) the estimator takes
/// the loop's measurements, with the stock's nominal surface `stock` (m beyond the desired
/// contour) and forgetting `forgetting` (s), and F_d is planned again from its estimates,
/// F_d = [b v d/Λ̂m, μ̂ b v d/Λ̂m] for the plan's depth of cut d (m) and speed v (m/s), its
/// normal part held at most at `force_limit` (N) where one is given. Until the estimate exists,
/// the scenario's own plan holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptation {
    pub stock: f64,
    pub forgetting: f64,
    pub period: f64,
    pub depth_of_cut: f64,
    pub speed: f64,
    pub force_limit: Option<f64>,
}

/// The normal force that removes depth d (m) at traverse speed v (m/s) with width b (m) and
/// removal parameter Λm (m³/(s·N)) in steady traverse, chapter IV's plan from (2.6) and (2.15):
/// F_n = b v d/Λm, N.
pub fn planned_normal_force(width: f64, speed: f64, depth: f64, removal_parameter: f64) -> f64 {
    width * speed * depth / removal_parameter
}

impl Adaptation {
    /// F_d (N) planned for the width b (m), the removal parameter Λm (m³/(s·N)) and the friction μ.
    pub fn plan(&self, width: f64, removal_parameter: f64, mu: f64) -> nalgebra::Vector2<f64> {
        let planned = planned_normal_force(width, self.speed, self.depth_of_cut, removal_parameter);
        let f_n = self.force_limit.map_or(planned, |l| planned.min(l));
        nalgebra::Vector2::new(f_n, mu * f_n)
    }
}
