//! Force-sensor dynamics: the low-pass a real force/torque sensor (and its conditioning
//! electronics) puts between the contact force and the reading (docs/deployment.md).
//!
//! The thesis assumes an ideal, rigid sensor (ch. II after (2.21)); its recommendations (ch. V)
//! name sensor dynamics as the next step. Here the sensor is a continuous-time filter per
//! direction (n, t) of the controller's frame, driven by the force the tool exerts on the
//! workpiece resolved in that frame:
//!
//! - first order, H(s) = ω_c / (s + ω_c): ṡ = ω_c (F − s);
//! - second order, H(s) = ω_c² / (s² + 2ζω_c s + ω_c²): s̈ = ω_c² (F − s) − 2ζω_c ṡ;
//!
//! with ω_c = 2π f_c (f_c the cut-off in Hz; for the second order the undamped natural
//! frequency). Both have unit DC gain.

use nalgebra::Vector2;

use crate::error::{require_positive, ModelError};
use crate::model::scalar::{c, Scalar};

/// Number of filter states: [s_n, s_t, ṡ_n, ṡ_t] (N, N, N/s, N/s); the first order uses two.
pub const SENSOR_STATES: usize = 4;

/// A force sensor's low-pass, per direction of the controller's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorFilter {
    /// ω_c / (s + ω_c), cut-off `cutoff_hz` (Hz).
    FirstOrder { cutoff_hz: f64 },
    /// ω_c² / (s² + 2ζω_c s + ω_c²), natural frequency `cutoff_hz` (Hz), damping ratio ζ.
    SecondOrder { cutoff_hz: f64, damping: f64 },
}

impl SensorFilter {
    /// A first-order filter; the cut-off must be finite and > 0.
    pub fn first_order(cutoff_hz: f64) -> Result<Self, ModelError> {
        Ok(SensorFilter::FirstOrder {
            cutoff_hz: require_positive("cutoff_hz", cutoff_hz)?,
        })
    }

    /// A second-order filter; cut-off and damping must be finite and > 0.
    pub fn second_order(cutoff_hz: f64, damping: f64) -> Result<Self, ModelError> {
        Ok(SensorFilter::SecondOrder {
            cutoff_hz: require_positive("cutoff_hz", cutoff_hz)?,
            damping: require_positive("damping", damping)?,
        })
    }

    /// ω_c = 2π f_c, rad/s.
    pub fn omega(&self) -> f64 {
        let f = match self {
            SensorFilter::FirstOrder { cutoff_hz } => *cutoff_hz,
            SensorFilter::SecondOrder { cutoff_hz, .. } => *cutoff_hz,
        };
        2.0 * std::f64::consts::PI * f
    }

    /// Rates of the filter states s = [s_n, s_t, ṡ_n, ṡ_t] driven by the force `f` (N):
    /// ṡ = ω_c (F − s) (first order; the last two states stay zero) or
    /// s̈ = ω_c² (F − s) − 2ζω_c ṡ (second order).
    pub fn rates<T: Scalar>(&self, s: &[T; SENSOR_STATES], f: &Vector2<T>) -> [T; SENSOR_STATES] {
        let w: T = c(self.omega());
        match self {
            SensorFilter::FirstOrder { .. } => {
                [w * (f[0] - s[0]), w * (f[1] - s[1]), T::zero(), T::zero()]
            }
            SensorFilter::SecondOrder { damping, .. } => {
                let two_zeta_w = c::<T>(2.0 * damping) * w;
                [
                    s[2],
                    s[3],
                    w * w * (f[0] - s[0]) - two_zeta_w * s[2],
                    w * w * (f[1] - s[1]) - two_zeta_w * s[3],
                ]
            }
        }
    }

    /// The reading [F̃_n, F̃_t] (N): the filter's output.
    pub fn output<T: Scalar>(s: &[T; SENSOR_STATES]) -> Vector2<T> {
        Vector2::new(s[0], s[1])
    }

    /// The filter at rest under a constant force `f`: s = F, ṡ = 0.
    pub fn steady<T: Scalar>(f: &Vector2<T>) -> [T; SENSOR_STATES] {
        [f[0], f[1], T::zero(), T::zero()]
    }

    /// Frequency response H(jω) per direction: (re, im).
    pub fn response(&self, omega: f64) -> (f64, f64) {
        let w = self.omega();
        let (re_d, im_d) = match self {
            SensorFilter::FirstOrder { .. } => (w, omega),
            SensorFilter::SecondOrder { damping, .. } => {
                (w * w - omega * omega, 2.0 * damping * w * omega)
            }
        };
        let num = match self {
            SensorFilter::FirstOrder { .. } => w,
            SensorFilter::SecondOrder { .. } => w * w,
        };
        let den = re_d * re_d + im_d * im_d;
        (num * re_d / den, -num * im_d / den)
    }
}
