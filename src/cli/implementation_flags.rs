//! The flags of `deburr analyze` that describe (or override) a scenario's digital
//! implementation, validated into an [`Implementation`].

use super::CliError;
use deburr::error::Invalid;
use deburr::model::sensor::SensorFilter;
use deburr::sim::{Implementation, Noise};

/// The digital implementation to analyse; each flag overrides the scenario's `[implementation]`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ImplementationFlags {
    /// Controller sample rate, Hz (T = 1/rate); enables the sampled-data analysis.
    #[arg(long, allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
    /// Computation delay in samples: 0 or 1.
    #[arg(long)]
    pub delay: Option<usize>,
    /// Force-sensor low-pass cut-off, Hz (second order unless --sensor-order 1).
    #[arg(long, allow_negative_numbers = true)]
    pub sensor_cutoff: Option<f64>,
    /// Order of the force sensor's low-pass: 1 or 2.
    #[arg(long)]
    pub sensor_order: Option<u8>,
    /// Damping ratio of a second-order sensor (default 0.7).
    #[arg(long, allow_negative_numbers = true)]
    pub sensor_damping: Option<f64>,
    /// Standard deviation of the force reading's noise, N.
    #[arg(long, allow_negative_numbers = true)]
    pub force_noise: Option<f64>,
    /// Standard deviation of the joint angles' noise, rad.
    #[arg(long, allow_negative_numbers = true)]
    pub angle_noise: Option<f64>,
    /// Standard deviation of the joint velocities' noise, rad/s.
    #[arg(long, allow_negative_numbers = true)]
    pub velocity_noise: Option<f64>,
}

fn bad(field: &str, value: impl ToString, rule: &str) -> CliError {
    CliError::Argument(Invalid::new(field, value.to_string(), rule))
}

fn non_negative(field: &str, v: Option<f64>) -> Result<Option<f64>, CliError> {
    match v {
        Some(x) if !(x.is_finite() && x >= 0.0) => Err(bad(field, x, "must be finite and ≥ 0")),
        other => Ok(other),
    }
}

impl ImplementationFlags {
    /// Whether any flag is given.
    pub fn any(&self) -> bool {
        self.sample_rate.is_some()
            || self.delay.is_some()
            || self.sensor_cutoff.is_some()
            || self.sensor_order.is_some()
            || self.sensor_damping.is_some()
            || self.force_noise.is_some()
            || self.angle_noise.is_some()
            || self.velocity_noise.is_some()
    }

    /// The implementation to analyse: the scenario's `base` with the flags applied, or `None`
    /// if there is neither. Every flag is validated (field, value, rule).
    pub fn resolve(
        &self,
        base: Option<&Implementation>,
    ) -> Result<Option<Implementation>, CliError> {
        if !self.any() {
            return Ok(base.cloned());
        }
        let period = match (self.sample_rate, base) {
            (Some(r), _) if !(r.is_finite() && r > 0.0) => {
                return Err(bad("--sample-rate", r, "must be finite and > 0 (Hz)"))
            }
            (Some(r), _) if 1.0 / r < deburr::sim::digital::MIN_SAMPLE_PERIOD => {
                return Err(bad(
                    "--sample-rate",
                    r,
                    "must be at most 1e6 Hz (1 MHz): faster control is continuous for this plant",
                ))
            }
            (Some(r), _) => 1.0 / r,
            (None, Some(b)) => b.sample_period,
            (None, None) => return Err(bad(
                "--sample-rate",
                "(none)",
                "is needed: the scenario has no [implementation] to take the sample period from",
            )),
        };
        let delay = match self.delay {
            Some(d) if d > 1 => return Err(bad("--delay", d, "must be 0 or 1 (samples)")),
            Some(d) => d,
            None => base.map_or(0, |b| b.delay_samples),
        };
        if let Some(o) = self.sensor_order {
            if o != 1 && o != 2 {
                return Err(bad("--sensor-order", o, "must be 1 or 2"));
            }
        }
        if let Some(z) = self.sensor_damping {
            if !(z.is_finite() && z > 0.0) {
                return Err(bad("--sensor-damping", z, "must be finite and > 0"));
            }
        }
        let sensor = match self.sensor_cutoff {
            Some(fc) if !(fc.is_finite() && fc > 0.0) => {
                return Err(bad("--sensor-cutoff", fc, "must be finite and > 0 (Hz)"))
            }
            Some(fc) => Some(match self.sensor_order {
                Some(1) => SensorFilter::first_order(fc),
                _ => SensorFilter::second_order(fc, self.sensor_damping.unwrap_or(0.7)),
            }),
            None if self.sensor_order.is_some() || self.sensor_damping.is_some() => {
                return Err(bad(
                    "--sensor-cutoff",
                    "(none)",
                    "is needed with --sensor-order or --sensor-damping",
                ))
            }
            None => None,
        };
        let sensor = match sensor {
            Some(s) => Some(s.map_err(|e| bad("--sensor-cutoff", "", &e.to_string()))?),
            None => base.and_then(|b| b.sensor),
        };
        let b = base.map_or(Noise::NONE, |b| b.noise);
        let noise = Noise {
            force_std: non_negative("--force-noise", self.force_noise)?.unwrap_or(b.force_std),
            q_std: non_negative("--angle-noise", self.angle_noise)?.unwrap_or(b.q_std),
            qd_std: non_negative("--velocity-noise", self.velocity_noise)?.unwrap_or(b.qd_std),
            seed: b.seed,
        };
        Implementation::new(
            period,
            delay,
            sensor,
            noise,
            base.and_then(|b| b.encoder_counts),
            base.and_then(|b| b.model.clone()),
        )
        .map(Some)
        .map_err(|e| bad("implementation", "", &e.to_string()))
    }
}
