//! The `[implementation]` table (docs/deployment.md): sample period, delay, sensor, noise,
//! quantisation and model error, validated into an [`Implementation`].

use super::Builder;
use crate::model::robot::Scara;
use crate::model::sensor::SensorFilter;
use crate::model::wrist::Wrist;
use crate::scenario::schema::*;
use crate::scenario::ScenarioError;
use crate::sim::{Implementation, Noise};

impl Builder<'_> {
    /// `[implementation]` (and the older `solver.sample_period`, a zero-order hold alone).
    pub(super) fn implementation(
        &self,
        f: &ScenarioFile,
        arm: &Scara,
    ) -> Result<Option<Implementation>, ScenarioError> {
        let spec = match (&f.implementation, f.solver.sample_period) {
            (None, None) => return Ok(None),
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "solver.sample_period",
                    f.solver.sample_period.unwrap_or_default(),
                    "give the sample period once, as implementation.sample_period",
                ))
            }
            (None, Some(h)) => ImplementationSpec {
                sample_period: Some(h),
                ..ImplementationSpec::default()
            },
            (Some(s), None) => s.clone(),
        };
        let field = |name: &str| {
            if f.implementation.is_some() {
                format!("implementation.{name}")
            } else {
                format!("solver.{name}")
            }
        };
        let model = match &spec.model_error {
            None => None,
            Some(m) => {
                let base = match &m.parameters {
                    None => arm.clone(),
                    Some(file) => self
                        .robot(&RobotSpec {
                            parameters: file.clone(),
                            ..RobotSpec::default()
                        })
                        .map_err(|e| match e {
                            ScenarioError::Invalid { invalid, .. } => self.invalid(
                                "implementation.model_error.parameters",
                                invalid.value,
                                &invalid.rule,
                            ),
                            other => other,
                        })?,
                };
                for (name, v) in [
                    ("p1", m.p1),
                    ("p2", m.p2),
                    ("p3", m.p3),
                    ("friction", m.friction),
                    ("payload_kg", m.payload_kg),
                ] {
                    crate::error::require_finite(name, v)
                        .map_err(self.section("implementation.model_error"))?;
                }
                Some(
                    base.perturbed([m.p1, m.p2, m.p3], m.friction, m.payload_kg)
                        .map_err(self.section("implementation.model_error"))?,
                )
            }
        };
        let Some(period) = spec.sample_period else {
            if spec.force_sensor.is_some()
                || spec.noise.is_some()
                || spec.encoder_counts_per_rev.is_some()
                || spec.delay_samples != 0
                || spec.wrist.is_some()
                || spec.inertia_estimation.is_some()
            {
                return Err(self.invalid(
                    "implementation.sample_period",
                    "absent",
                    "a force sensor, noise, quantisation, delay, compliant wrist or inertia \
                     estimation belongs to the digital loop: give its sample period (s)",
                ));
            }
            // Continuous control with a model error: the continuous loop has no such field yet.
            return match model {
                None => Ok(None),
                Some(_) => Err(self.invalid(
                    "implementation.sample_period",
                    "absent",
                    "model error is simulated in the digital loop: give a sample period (s)",
                )),
            };
        };
        self.positive(&field("sample_period"), period)?;
        if period > f.duration {
            return Err(self.invalid(&field("sample_period"), period, "must not exceed duration"));
        }
        if period < crate::sim::digital::MIN_SAMPLE_PERIOD {
            return Err(self.invalid(
                &field("sample_period"),
                period,
                "must be at least 1e-6 s (1 MHz): faster control is continuous for this plant",
            ));
        }
        let sensor = match &spec.force_sensor {
            None => None,
            Some(fs) => {
                let sec = self.section("implementation.force_sensor");
                Some(match (fs.order, fs.damping) {
                    (1, None) => SensorFilter::first_order(fs.cutoff_hz).map_err(sec)?,
                    (1, Some(d)) => {
                        return Err(self.invalid(
                            "implementation.force_sensor.damping",
                            d,
                            "a first-order filter has no damping ratio",
                        ))
                    }
                    (2, d) => {
                        SensorFilter::second_order(fs.cutoff_hz, d.unwrap_or(0.7071067811865476))
                            .map_err(sec)?
                    }
                    (o, _) => {
                        return Err(self.invalid(
                            "implementation.force_sensor.order",
                            o,
                            "must be 1 or 2",
                        ))
                    }
                })
            }
        };
        let noise = match &spec.noise {
            None => Noise::NONE,
            Some(n) => Noise {
                force_std: n.force_std,
                q_std: n.q_std,
                qd_std: n.qd_std,
                seed: n.seed,
            },
        };
        let wrist = match &spec.wrist {
            None => None,
            Some(w) => Some(
                Wrist::new(w.stiffness, w.damping, w.mass)
                    .map_err(self.section("implementation.wrist"))?,
            ),
        };
        let imp = Implementation::new(
            period,
            spec.delay_samples,
            sensor,
            noise,
            spec.encoder_counts_per_rev,
            model,
        )
        .map_err(self.section("implementation"))?;
        let imp = match wrist {
            Some(w) => imp.with_wrist(w),
            None => imp,
        };
        Ok(Some(match &spec.inertia_estimation {
            None => imp,
            Some(e) => {
                if f.robot.friction != crate::model::robot::FrictionModel::StickSlip {
                    return Err(self.invalid(
                        "robot.friction",
                        "thesis",
                        "inertia estimation fits the joints' Coulomb friction, which the \
                         thesis' friction cancels exactly: choose robot.friction = \"stick_slip\"",
                    ));
                }
                let settings = crate::control::InertiaEstimation::new(
                    e.filter_hz,
                    e.forgetting,
                    e.prior_relative,
                    e.torque_noise,
                    e.min_speed,
                    e.bound,
                )
                .map_err(self.section("implementation.inertia_estimation"))?;
                imp.with_inertia_estimation(settings)
            }
        }))
    }
}
