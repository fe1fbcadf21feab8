//! Parallel force/position control (Chiaverini and Sciavicco, "The parallel approach to
//! force/position control of robotic manipulators", IEEE Trans. Robotics and Automation 9(4),
//! 1993; in the form of Siciliano and Villani, *Robot Force Control*, 1999): a position loop and a
//! PI force loop in parallel, the force loop's output a position offset, on the computed-torque
//! inner loop (docs/controllers.md, "Parallel force/position").

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{self, Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, Measurement, Reference, INTEGRATORS};
use crate::error::ModelError;
use crate::model::scalar::{c, Scalar};

/// Per task axis i, v_i = ẍ_d + K_D (ẋ_d − ẋ) + K_P (x_d − x + x_F), with the force loop's
/// position offset x_F = K_F (F_d − F) + K_I ∫(F_d − F) dt (m). With K_I > 0 on an axis the
/// force wins there at rest (F = F_d, the position error whatever x_F needs); on an axis with
/// K_F = K_I = 0 it is a PD position loop. It is (3.21) with k_i = 0, k_f = K_P K_F and
/// k_fi = K_P K_I. States z = [0, 0, ∫e_fn, ∫e_ft] (N·s), the layout of (3.21)'s. With
/// `anti_windup_time` τ (s) the force integrators bleed out of contact, ż_f = −z_f/τ while the
/// measured F_n ≤ 0, as (3.21)'s do (docs/controllers.md, "Anti-windup"; not in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parallel {
    /// K_P, 1/s².
    pub kp: Vector2<f64>,
    /// K_D, 1/s.
    pub kd: Vector2<f64>,
    /// K_F, m/N.
    pub kf: Vector2<f64>,
    /// K_I, m/(N·s).
    pub ki: Vector2<f64>,
    /// F_d, N.
    pub desired_force: Vector2<f64>,
    /// τ of the anti-windup bleed, s; `None`: none (the paper's law).
    pub anti_windup_time: Option<f64>,
}

/// `kind = "parallel"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParallelTable {
    /// K_P, 1/s² (> 0).
    pub kp: [f64; 2],
    /// K_D, 1/s (> 0).
    pub kd: [f64; 2],
    /// K_F, m/N (default 0).
    #[serde(default)]
    pub kf: [f64; 2],
    /// K_I, m/(N·s) (default 0).
    #[serde(default)]
    pub ki: [f64; 2],
    pub desired_force_kgf: Option<[f64; 2]>,
    pub desired_force: Option<[f64; 2]>,
    /// τ of the force integrators' anti-windup bleed out of contact, s (default: none).
    pub anti_windup_time: Option<f64>,
}

impl Parallel {
    /// K_P, 1/s².
    pub const KP: GainKind = GainKind::new("kp", "1/s²");
    /// K_D, 1/s.
    pub const KD: GainKind = GainKind::new("kd", "1/s");
    /// K_F, m/N.
    pub const KF: GainKind = GainKind::new("kf", "m/N");
    /// K_I, m/(N·s).
    pub const KI: GainKind = GainKind::new("ki", "m/(N·s)");
}

impl Law for Parallel {
    type Table = ParallelTable;
    const MODES: &'static [&'static str] = &["parallel"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = &[Self::KP, Self::KD, Self::KF, Self::KI];

    fn from_table(t: &ParallelTable, _at: &Setting) -> Result<Self, ModelError> {
        Ok(Parallel {
            kp: law::pair("kp", t.kp, true)?,
            kd: law::pair("kd", t.kd, true)?,
            kf: law::pair("kf", t.kf, false)?,
            ki: law::pair("ki", t.ki, false)?,
            desired_force: law::force_pair("desired_force", t.desired_force_kgf, t.desired_force)?,
            anti_windup_time: t
                .anti_windup_time
                .map(|tau| crate::error::require_positive("anti_windup_time", tau))
                .transpose()?,
        })
    }

    /// v above and ż = [0, 0, F_d − F], or [0, 0, −z_f/τ] out of contact with the bleed.
    fn command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let fd = r.desired_force(&self.desired_force);
        let e_f = fd - m.f;
        let v = Vector2::from_fn(|i, _| {
            let x_f = c::<T>(self.kf[i]) * e_f[i] + c::<T>(self.ki[i]) * z[2 + i];
            r.xdd[i]
                + c::<T>(self.kd[i]) * (r.xd[i] - m.xd[i])
                + c::<T>(self.kp[i]) * (r.x[i] - m.x[i] + x_f)
        });
        let zf = super::simultaneous::force_integrator_rates(self.anti_windup_time, m, &e_f, z);
        (v, [T::zero(), T::zero(), zf[0], zf[1]])
    }

    fn with_anti_windup(&self, tau: f64) -> Option<Self> {
        Some(Parallel {
            anti_windup_time: Some(tau),
            ..*self
        })
    }

    fn anti_windup_keys() -> &'static [&'static str] {
        &["anti_windup_time"]
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        let m = match gain.kind {
            Self::KP => &mut self.kp,
            Self::KD => &mut self.kd,
            Self::KF => &mut self.kf,
            Self::KI => &mut self.ki,
            _ => return None,
        };
        m.get_mut(gain.axis)
    }

    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        self.desired_force
    }

    fn with_desired_force(&self, fd: Vector2<f64>) -> Self {
        Parallel {
            desired_force: fd,
            ..*self
        }
    }

    /// ∫e_f absorbs a change of v on an axis with K_I > 0: ∂v/∂z = K_P K_I.
    fn absorber(&self, _mode: usize, axis: usize) -> Option<(usize, f64)> {
        (self.ki[axis] > 0.0).then(|| (2 + axis, self.kp[axis] * self.ki[axis]))
    }
}
