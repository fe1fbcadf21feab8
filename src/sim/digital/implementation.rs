//! What a real implementation adds to the thesis' ideal loop (docs/deployment.md): digital
//! control with a zero-order hold and a computation delay, force-sensor dynamics, measurement
//! noise, encoder quantisation and an inner loop whose arm model differs from the plant.

use crate::control::InertiaEstimation;
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::model::robot::Scara;
use crate::model::sensor::SensorFilter;
use crate::model::wrist::Wrist;

/// Gaussian white measurement noise, sampled once per controller sample (so its power spectral
/// density is σ² T), deterministic for a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Standard deviation of the force reading, per direction (n, t), N.
    pub force_std: f64,
    /// Standard deviation of each joint angle, rad.
    pub q_std: f64,
    /// Standard deviation of each joint velocity, rad/s.
    pub qd_std: f64,
    /// Seed of the generator (ChaCha8): the same seed gives the same draws on every machine.
    pub seed: u64,
}

impl Noise {
    /// No noise.
    pub const NONE: Noise = Noise {
        force_std: 0.0,
        q_std: 0.0,
        qd_std: 0.0,
        seed: 1,
    };

    /// Whether any standard deviation is non-zero.
    pub fn is_some(&self) -> bool {
        self.force_std > 0.0 || self.q_std > 0.0 || self.qd_std > 0.0
    }
}

/// A digital implementation of the controller (constants only; validated by [`Implementation::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Implementation {
    /// Sample period T of the controller, s: measurements are read and τ is computed at
    /// t_k = kT and held (zero-order hold) until the next output.
    pub sample_period: f64,
    /// Computation delay in samples (0 or 1): with 1, the τ computed from the measurement at
    /// t_k is applied from t_(k+1).
    pub delay_samples: usize,
    /// The force sensor's low-pass; `None`, an ideal sensor.
    pub sensor: Option<SensorFilter>,
    /// Measurement noise.
    pub noise: Noise,
    /// Encoder resolution (counts per revolution) quantising the measured joint angles;
    /// `None`, exact angles.
    pub encoder_counts: Option<u64>,
    /// The arm model the inner loop (3.4) uses (p̂1…p̂3, friction, payload); `None`, the
    /// plant's own parameters (an exact model).
    pub model: Option<Scara>,
    /// A compliant wrist between the flange and the wheel (model::wrist); `None`, a rigid one.
    pub wrist: Option<Wrist>,
    /// The inner loop's online estimation of its arm model's p1…p3 and friction
    /// (`control::InertiaEstimator`); `None`, the model stays as given.
    pub inertia_estimation: Option<InertiaEstimation>,
    /// An online change of the controller's gains during the run; `None`, none.
    pub gain_change: Option<GainChange>,
}

/// An online change of the controller's gains, as a parameter update of a running controller
/// makes it (ros2_controllers' `enable_parameter_update_without_reactivation`; docs/controllers/
/// gain_change.md): from the first sample at or after `at` (s) every gain of every mode moves
/// linearly from the loop's controller's value to `to`'s over `ramp` (s; 0, a step), and at the
/// ramp's end the controller is `to` (its other parameters change there). The integrator states
/// carry over: `to` must be the same law.
#[derive(Debug, Clone, PartialEq)]
pub struct GainChange {
    pub at: f64,
    pub ramp: f64,
    pub to: crate::control::Controller,
}

impl GainChange {
    /// The controller at sample time t (s), changing from `from`; `None` before the change.
    pub fn controller_at(
        &self,
        from: &crate::control::Controller,
        t: f64,
    ) -> Option<crate::control::Controller> {
        if t < self.at {
            return None;
        }
        let s = if self.ramp > 0.0 {
            (t - self.at) / self.ramp
        } else {
            1.0
        };
        if s >= 1.0 {
            return Some(self.to.clone());
        }
        let mut c = from.clone();
        for mode in 0..from.mode_names().len() {
            for &kind in from.gain_kinds() {
                for axis in 0..2 {
                    let g = crate::control::Gain { kind, axis };
                    if let (Some(a), Some(b)) =
                        (from.gain_value(mode, g), self.to.gain_value(mode, g))
                    {
                        c = c.with_gain(mode, g, a + s * (b - a));
                    }
                }
            }
        }
        Some(c)
    }
}

/// The most controller samples a run may ask for (duration / sample period): 10⁸, a few
/// minutes at today's 1.5–22 µs a sample.
pub const MAX_CONTROLLER_SAMPLES: f64 = 1e8;

/// Whether a run of `t_end` (s) at the implementation's sample period can finish: at most
/// [`MAX_CONTROLLER_SAMPLES`] controller samples; an error names `implementation.sample_period`.
pub fn check_samples(imp: &Implementation, t_end: f64) -> Result<(), crate::error::Invalid> {
    let samples = t_end / imp.sample_period;
    if samples <= MAX_CONTROLLER_SAMPLES {
        return Ok(());
    }
    Err(crate::error::Invalid::new(
        "implementation.sample_period",
        crate::number::Num(imp.sample_period),
        format!(
            "duration / sample_period = {} s / {} s = {samples:.3e} controller samples, at \
             most {MAX_CONTROLLER_SAMPLES:.0e}: raise the sample period or shorten the duration",
            crate::number::Num(t_end),
            crate::number::Num(imp.sample_period)
        ),
    ))
}

/// The shortest sample period a scenario or `--sample-rate` may ask for, s (1 MHz): faster
/// control is continuous for this plant, and a 10 s run would take more than 10⁷ samples.
pub const MIN_SAMPLE_PERIOD: f64 = 1e-6;

impl Implementation {
    /// A validated implementation: T finite and > 0, delay 0 or 1, noise standard deviations
    /// finite and ≥ 0, encoder counts ≥ 4. A sensor filter is validated where it is built.
    pub fn new(
        sample_period: f64,
        delay_samples: usize,
        sensor: Option<SensorFilter>,
        noise: Noise,
        encoder_counts: Option<u64>,
        model: Option<Scara>,
    ) -> Result<Self, ModelError> {
        require_positive("sample_period", sample_period)?;
        if delay_samples > 1 {
            return Err(ModelError::invalid(
                "delay_samples",
                delay_samples,
                "must be 0 or 1 (samples of computation delay)",
            ));
        }
        require_non_negative("noise.force_std", noise.force_std)?;
        require_non_negative("noise.q_std", noise.q_std)?;
        require_non_negative("noise.qd_std", noise.qd_std)?;
        if let Some(n) = encoder_counts {
            if n < 4 {
                return Err(ModelError::invalid(
                    "encoder_counts_per_rev",
                    n,
                    "must be at least 4",
                ));
            }
        }
        Ok(Implementation {
            sample_period,
            delay_samples,
            sensor,
            noise,
            encoder_counts,
            model,
            wrist: None,
            inertia_estimation: None,
            gain_change: None,
        })
    }

    /// The same implementation with a compliant wrist.
    pub fn with_wrist(mut self, wrist: Wrist) -> Self {
        self.wrist = Some(wrist);
        self
    }

    /// The same implementation with the inner loop's arm model estimated online.
    pub fn with_inertia_estimation(mut self, estimation: InertiaEstimation) -> Self {
        self.inertia_estimation = Some(estimation);
        self
    }

    /// The same implementation with an online gain change: `at` and `ramp` finite and ≥ 0.
    pub fn with_gain_change(mut self, change: GainChange) -> Result<Self, ModelError> {
        require_non_negative("gain_change.at", change.at)?;
        require_non_negative("gain_change.ramp", change.ramp)?;
        self.gain_change = Some(change);
        Ok(self)
    }

    /// Sampling alone: a zero-order hold at period T with an ideal sensor, no noise, no delay
    /// and an exact model.
    pub fn sampled(sample_period: f64) -> Result<Self, ModelError> {
        Self::new(sample_period, 0, None, Noise::NONE, None, None)
    }

    /// Encoder quantisation step Δ = 2π / counts (rad), if any.
    pub fn encoder_step(&self) -> Option<f64> {
        self.encoder_counts
            .map(|n| 2.0 * std::f64::consts::PI / n as f64)
    }
}
