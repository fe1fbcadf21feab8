//! Gain scheduling between position-dominated and force-dominated simultaneous position/force
//! control (simulations 7, 8), with the default switching rule of docs/conventions.md.

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, GainsTable, Measurement, Reference, SimultaneousPF, INTEGRATORS};
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::model::grinding::KGF;
use crate::model::scalar::Scalar;

/// When to switch (docs/conventions.md, every threshold settable): to force mode when
/// F_n ≥ `switch_fraction`·F_limit; back to position mode once force mode has lasted at least
/// `min_dwell` and the tool is back on the desired contour, e_n = n_d − n ≤ `return_error`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleRule {
    /// F_limit, N.
    pub force_limit: f64,
    /// Switch to force mode at this fraction of F_limit (0.9).
    pub switch_fraction: f64,
    /// Force mode's set-point F_nd as a fraction of F_limit (0.8).
    pub setpoint_fraction: f64,
    /// Minimum time in force mode before returning, s (0.1).
    pub min_dwell: f64,
    /// Return when e_n ≤ this, m (0).
    pub return_error: f64,
    /// Reset the integrator states at each switch (true).
    pub reset_integrators: bool,
}

impl ScheduleRule {
    /// The default rule (docs/conventions.md) for a force limit in N.
    pub fn spec(force_limit: f64) -> Self {
        ScheduleRule {
            force_limit,
            switch_fraction: 0.9,
            setpoint_fraction: 0.8,
            min_dwell: 0.1,
            return_error: 0.0,
            reset_integrators: true,
        }
    }

    /// The switching threshold switch_fraction·F_limit, N.
    pub fn threshold(&self) -> f64 {
        self.switch_fraction * self.force_limit
    }

    /// Validates the thresholds (F_limit > 0, fractions in (0, 1], dwell ≥ 0).
    pub fn validate(&self) -> Result<(), ModelError> {
        require_positive("force_limit", self.force_limit)?;
        for (field, v) in [
            ("switch_fraction", self.switch_fraction),
            ("setpoint_fraction", self.setpoint_fraction),
        ] {
            if !(v > 0.0 && v <= 1.0) {
                return Err(ModelError::invalid(field, v, "must lie in (0, 1]"));
            }
        }
        require_non_negative("min_dwell", self.min_dwell)?;
        if !self.return_error.is_finite() {
            return Err(ModelError::invalid(
                "return_error",
                self.return_error,
                "must be finite",
            ));
        }
        Ok(())
    }
}

/// Two gain sets and the rule that switches between them. Mode 0 is position, mode 1 force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainSchedule {
    pub position: SimultaneousPF,
    pub force: SimultaneousPF,
    pub rule: ScheduleRule,
}

impl GainSchedule {
    /// Mode index of position mode.
    pub const POSITION: usize = 0;
    /// Mode index of force mode.
    pub const FORCE: usize = 1;

    /// A schedule; the force mode's normal set-point becomes setpoint_fraction·F_limit.
    pub fn new(
        position: SimultaneousPF,
        mut force: SimultaneousPF,
        rule: ScheduleRule,
    ) -> Result<Self, ModelError> {
        rule.validate()?;
        force.desired_force[0] = rule.setpoint_fraction * rule.force_limit;
        Ok(GainSchedule {
            position,
            force,
            rule,
        })
    }

    /// The gains of a mode.
    pub fn mode(&self, mode: usize) -> &SimultaneousPF {
        if mode == Self::FORCE {
            &self.force
        } else {
            &self.position
        }
    }

    /// The mode to switch to, if any, given the time spent in the current mode (s), the normal
    /// force F_n (N) and the normal error e_n (m).
    pub fn next_mode(&self, mode: usize, time_in_mode: f64, f_n: f64, e_n: f64) -> Option<usize> {
        match mode {
            Self::POSITION if f_n >= self.rule.threshold() => Some(Self::FORCE),
            Self::FORCE if time_in_mode >= self.rule.min_dwell && e_n <= self.rule.return_error => {
                Some(Self::POSITION)
            }
            _ => None,
        }
    }
}

/// `kind = "scheduled"`: (3.21) with gain switching between `position` and `force` gains
/// (simulations 7, 8), and the switching rule.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduledTable {
    pub position: GainsTable,
    pub force: GainsTable,
    pub schedule: ScheduleTable,
}

/// The switching rule (docs/conventions.md defaults); F_limit in kgf or N, exactly one.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleTable {
    pub force_limit_kgf: Option<f64>,
    pub force_limit: Option<f64>,
    #[serde(default = "switch_fraction")]
    pub switch_fraction: f64,
    #[serde(default = "setpoint_fraction")]
    pub setpoint_fraction: f64,
    #[serde(default = "min_dwell")]
    pub min_dwell: f64,
    #[serde(default)]
    pub return_error: f64,
    #[serde(default = "yes")]
    pub reset_integrators: bool,
}

fn switch_fraction() -> f64 {
    0.9
}
fn setpoint_fraction() -> f64 {
    0.8
}
fn min_dwell() -> f64 {
    0.1
}
fn yes() -> bool {
    true
}

impl Law for GainSchedule {
    type Table = ScheduledTable;
    const MODES: &'static [&'static str] = &["position", "force"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = <SimultaneousPF as Law>::GAINS;

    fn from_table(t: &ScheduledTable, _at: &Setting) -> Result<Self, ModelError> {
        let s = &t.schedule;
        let limit = match (s.force_limit_kgf, s.force_limit) {
            (Some(k), None) => k * KGF,
            (None, Some(n)) => n,
            _ => {
                return Err(ModelError::invalid(
                    "schedule.force_limit",
                    "none or both of force_limit and force_limit_kgf",
                    "give exactly one of them",
                ))
            }
        };
        let rule = ScheduleRule {
            force_limit: limit,
            switch_fraction: s.switch_fraction,
            setpoint_fraction: s.setpoint_fraction,
            min_dwell: s.min_dwell,
            return_error: s.return_error,
            reset_integrators: s.reset_integrators,
        };
        GainSchedule::new(
            SimultaneousPF::from_gains(&t.position, None).map_err(|e| e.within("position"))?,
            SimultaneousPF::from_gains(&t.force, None).map_err(|e| e.within("force"))?,
            rule,
        )
        .map_err(|e| e.within("schedule"))
    }

    /// (3.21) with the gains of mode `mode`.
    fn command<T: Scalar>(
        &self,
        mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        self.mode(mode).law(r, m, z)
    }

    fn gain_mut(&mut self, mode: usize, gain: Gain) -> Option<&mut f64> {
        if mode == Self::FORCE {
            self.force.entry(gain)
        } else {
            self.position.entry(gain)
        }
    }

    fn desired_force(&self, mode: usize) -> Vector2<f64> {
        self.mode(mode).desired_force
    }

    fn absorber(&self, mode: usize, axis: usize) -> Option<(usize, f64)> {
        self.mode(mode).integrator(axis)
    }

    fn schedule(&self) -> Option<&GainSchedule> {
        Some(self)
    }

    fn with_anti_windup(&self, tau: f64) -> Option<Self> {
        let mut s = self.clone();
        s.position = s.position.bleeding(tau);
        s.force = s.force.bleeding(tau);
        Some(s)
    }

    fn anti_windup_keys() -> &'static [&'static str] {
        &["position.anti_windup_time", "force.anti_windup_time"]
    }
}
