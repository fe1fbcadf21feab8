//! The `[controller]` table: impedance, hybrid impedance, simultaneous P/F and the gain
//! schedule, with their gains and desired forces validated.

use nalgebra::Vector2;

use super::Builder;
use crate::control::{
    planned_normal_force, Adaptation, Controller, GainSchedule, HybridImpedance, Impedance,
    ScheduleRule, SimultaneousPF,
};
use crate::model::grinding::{GrindingParams, KGF};
use crate::model::trajectory::Path;
use crate::scenario::schema::*;
use crate::scenario::ScenarioError;

impl Builder<'_> {
    pub(super) fn force_pair(
        &self,
        field: &str,
        kgf: Option<[f64; 2]>,
        newton: Option<[f64; 2]>,
    ) -> Result<Vector2<f64>, ScenarioError> {
        let v = match (kgf, newton) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(field, "both _kgf and N values", "give one of them"))
            }
            (Some(k), None) => Vector2::new(k[0] * KGF, k[1] * KGF),
            (None, Some(n)) => Vector2::from(n),
            (None, None) => Vector2::zeros(),
        };
        if !v.iter().all(|x| x.is_finite()) {
            return Err(self.invalid(field, format!("{v:?}"), "must be finite"));
        }
        Ok(v)
    }

    fn pair(
        &self,
        field: &str,
        v: [f64; 2],
        positive: bool,
    ) -> Result<Vector2<f64>, ScenarioError> {
        for (i, x) in v.iter().enumerate() {
            let f = format!("{field}[{i}]");
            if positive {
                self.positive(&f, *x)?;
            } else {
                self.non_negative(&f, *x)?;
            }
        }
        Ok(Vector2::from(v))
    }

    /// The gains of a simultaneous controller, its set-point given or planned (`planned`: the
    /// plant's b and μ and the path, for a controller of its own; `None` in a schedule's mode,
    /// which may not plan: the force mode's set-point is the schedule's limit rule).
    fn gains(
        &self,
        sec: &str,
        g: &GainsSpec,
        planned: Option<(&GrindingParams, &Path)>,
    ) -> Result<SimultaneousPF, ScenarioError> {
        let desired_force =
            match (&g.desired_force_plan, planned) {
                (None, _) => self.force_pair(
                    &format!("{sec}.desired_force"),
                    g.desired_force_kgf,
                    g.desired_force,
                )?,
                (Some(_), None) => return Err(self.invalid(
                    &format!("{sec}.desired_force_plan"),
                    "a plan in a schedule's gain mode",
                    "plan the set-point of an impedance or simultaneous controller; a schedule's \
                     force mode holds the fraction of its limit",
                )),
                (Some(plan), Some((grinding, path))) => {
                    if g.desired_force_kgf.is_some() || g.desired_force.is_some() {
                        return Err(self.invalid(
                            &format!("{sec}.desired_force_plan"),
                            "a plan and a desired force",
                            "give one of them",
                        ));
                    }
                    self.planned_force(plan, grinding, path)?
                }
            };
        if planned.is_none() && g.adaptation.is_some() {
            return Err(self.invalid(
                &format!("{sec}.adaptation"),
                "an adaptation in a schedule's gain mode",
                "adapt the plan of an impedance or simultaneous controller (docs/adaptive.md)",
            ));
        }
        Ok(SimultaneousPF {
            kp: self.pair(&format!("{sec}.kp"), g.kp, false)?,
            kd: self.pair(&format!("{sec}.kd"), g.kd, false)?,
            ki: self.pair(&format!("{sec}.ki"), g.ki, false)?,
            kf: self.pair(&format!("{sec}.kf"), g.kf, false)?,
            kfi: self.pair(&format!("{sec}.kfi"), g.kfi, false)?,
            desired_force,
        })
    }

    /// F_d = [b v d/Λm, μ b v d/Λm] of a [`ForcePlanSpec`] (N), with the plant's b and μ; v is
    /// the plan's speed or the path's at t = 0⁺ (its cruise speed for an LSPB).
    fn planned_force(
        &self,
        plan: &ForcePlanSpec,
        grinding: &GrindingParams,
        path: &Path,
    ) -> Result<Vector2<f64>, ScenarioError> {
        let d = self.positive(
            "controller.desired_force_plan.depth_of_cut",
            plan.depth_of_cut,
        )?;
        let lambda = self.positive(
            "controller.desired_force_plan.removal_parameter_kgf",
            plan.removal_parameter_kgf,
        )? / KGF;
        let v = match plan.speed {
            Some(v) => self.positive("controller.desired_force_plan.speed", v)?,
            None => path.cruise_speed(),
        };
        let f_n = planned_normal_force(grinding.width, v, d, lambda);
        Ok(Vector2::new(f_n, grinding.mu * f_n))
    }

    /// The online adaptation of an impedance or simultaneous controller's plan, if it has one.
    pub(super) fn adaptation(
        &self,
        c: &ControllerSpec,
        path: &Path,
        implemented: bool,
    ) -> Result<Option<Adaptation>, ScenarioError> {
        let (a, desired_force_plan) = match c {
            ControllerSpec::Impedance {
                adaptation: Some(a),
                desired_force_plan,
                ..
            } => (a, desired_force_plan),
            ControllerSpec::Simultaneous(GainsSpec {
                adaptation: Some(a),
                desired_force_plan,
                ..
            }) => (a, desired_force_plan),
            _ => return Ok(None),
        };
        let Some(plan) = desired_force_plan else {
            return Err(self.invalid(
                "controller.adaptation",
                "an adaptation without desired_force_plan",
                "an adaptive F_d is a plan: give desired_force_plan (its depth of cut and speed)",
            ));
        };
        if implemented {
            return Err(self.invalid(
                "controller.adaptation",
                "with [implementation]",
                "the adaptation runs in the continuous loop only (docs/adaptive.md)",
            ));
        }
        let forgetting = a.forgetting.unwrap_or(1.0);
        self.positive("controller.adaptation.stock", a.stock)?;
        self.positive("controller.adaptation.forgetting", forgetting)?;
        Ok(Some(Adaptation {
            stock: a.stock,
            forgetting,
            depth_of_cut: plan.depth_of_cut,
            speed: plan.speed.unwrap_or_else(|| path.cruise_speed()),
            force_limit: match a.force_limit_kgf {
                Some(l) => Some(self.positive("controller.adaptation.force_limit_kgf", l)? * KGF),
                None => None,
            },
        }))
    }

    pub(super) fn controller(
        &self,
        c: &ControllerSpec,
        grinding: &GrindingParams,
        path: &Path,
    ) -> Result<Controller, ScenarioError> {
        Ok(match c {
            ControllerSpec::Impedance {
                mass,
                damping,
                stiffness,
                desired_force_kgf,
                desired_force,
                desired_force_plan,
                adaptation: _,
            } => Controller::Impedance(Impedance {
                mass: self.pair("controller.mass", *mass, true)?,
                damping: self.pair("controller.damping", *damping, false)?,
                stiffness: self.pair("controller.stiffness", *stiffness, false)?,
                desired_force: match desired_force_plan {
                    None => self.force_pair(
                        "controller.desired_force",
                        *desired_force_kgf,
                        *desired_force,
                    )?,
                    Some(plan) => {
                        if desired_force_kgf.is_some() || desired_force.is_some() {
                            return Err(self.invalid(
                                "controller.desired_force_plan",
                                "a plan and a desired force",
                                "give one of them",
                            ));
                        }
                        self.planned_force(plan, grinding, path)?
                    }
                },
            }),
            ControllerSpec::HybridImpedance {
                mass,
                damping,
                stiffness,
                position_controlled,
                desired_force_kgf,
                desired_force,
            } => Controller::HybridImpedance(HybridImpedance {
                mass: self.pair("controller.mass", *mass, true)?,
                damping: self.pair("controller.damping", *damping, false)?,
                stiffness: self.pair("controller.stiffness", *stiffness, false)?,
                position_controlled: *position_controlled,
                desired_force: self.force_pair(
                    "controller.desired_force",
                    *desired_force_kgf,
                    *desired_force,
                )?,
            }),
            ControllerSpec::Simultaneous(g) => {
                Controller::Simultaneous(self.gains("controller", g, Some((grinding, path)))?)
            }
            ControllerSpec::Scheduled {
                position,
                force,
                schedule,
            } => {
                let limit = match (schedule.force_limit_kgf, schedule.force_limit) {
                    (Some(k), None) => k * KGF,
                    (None, Some(n)) => n,
                    _ => {
                        return Err(self.invalid(
                            "controller.schedule.force_limit",
                            "none or both of force_limit and force_limit_kgf",
                            "give exactly one of them",
                        ))
                    }
                };
                let rule = ScheduleRule {
                    force_limit: limit,
                    switch_fraction: schedule.switch_fraction,
                    setpoint_fraction: schedule.setpoint_fraction,
                    min_dwell: schedule.min_dwell,
                    return_error: schedule.return_error,
                    reset_integrators: schedule.reset_integrators,
                };
                Controller::Scheduled(
                    GainSchedule::new(
                        self.gains("controller.position", position, None)?,
                        self.gains("controller.force", force, None)?,
                        rule,
                    )
                    .map_err(self.section("controller.schedule"))?,
                )
            }
        })
    }
}
