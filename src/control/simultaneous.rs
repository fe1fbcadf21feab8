//! Simultaneous position/force control, eqs. (3.20)–(3.21).

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{self, AdaptationTable, ForcePlanTable, Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, Measurement, Reference, INTEGRATORS};
use crate::error::ModelError;
use crate::model::scalar::{c, Scalar};

/// v = v_p + v_f with, per direction i ∈ {n, t}, eq. (3.21):
/// v_i = ẍ_di + k_p e_p + k_d ė_p + k_i ∫e_p + k_f e_f + k_fi ∫e_f,
/// e_p = x_d − x, ė_p = ẋ_d − ẋ, e_f = F_d − F. Gains in the thesis' units: k_p 1/s², k_d 1/s,
/// k_i 1/s³, k_f m/(s²·N), k_fi m/(s³·N); desired force F_d in N.
/// Integrator states: z = [∫e_pn, ∫e_pt, ∫e_fn, ∫e_ft].
///
/// Anti-windup (not in the thesis; docs/controllers.md, "Anti-windup"): with
/// `anti_windup_time` τ (s), while the measured normal force is not positive (out of contact)
/// the force integrators bleed to zero, ż_f = −z_f/τ, instead of integrating e_f = F_d, which
/// winds them up without bound (the continuous λ = 0 and the sampled z = 1 of the out-of-contact
/// mode). A frozen integrator (ż_f = 0) would stop the wind-up but leave that pole on the unit
/// circle; the bleed moves it to λ = −1/τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimultaneousPF {
    pub kp: Vector2<f64>,
    pub kd: Vector2<f64>,
    pub ki: Vector2<f64>,
    pub kf: Vector2<f64>,
    pub kfi: Vector2<f64>,
    pub desired_force: Vector2<f64>,
    /// τ of the anti-windup bleed, s; `None`: none (the thesis' law).
    pub anti_windup_time: Option<f64>,
}

/// `kind = "simultaneous"`, and each gain mode of `kind = "scheduled"`: the gains of (3.21),
/// diagonal (normal, tangential), in the thesis' units.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsTable {
    /// 1/s².
    pub kp: [f64; 2],
    /// 1/s.
    pub kd: [f64; 2],
    /// 1/s³.
    #[serde(default)]
    pub ki: [f64; 2],
    /// m/(s²·N).
    #[serde(default)]
    pub kf: [f64; 2],
    /// m/(s³·N).
    #[serde(default)]
    pub kfi: [f64; 2],
    pub desired_force_kgf: Option<[f64; 2]>,
    pub desired_force: Option<[f64; 2]>,
    /// The force set-point planned from the wheel the controller assumes (a simultaneous
    /// controller only, not a schedule's mode).
    pub desired_force_plan: Option<ForcePlanTable>,
    /// Re-plan the set-point online from estimates of Λm and μ (needs `desired_force_plan`).
    pub adaptation: Option<AdaptationTable>,
    /// s: out of contact the force integrators bleed to zero with this time constant
    /// (anti-windup; none by default, as in the thesis).
    pub anti_windup_time: Option<f64>,
}

impl SimultaneousPF {
    /// K_p, 1/s².
    pub const KP: GainKind = GainKind::new("kp", "1/s²");
    /// K_d of (3.21), 1/s.
    pub const KD: GainKind = GainKind::new("kd", "1/s");
    /// K_i, 1/s³.
    pub const KI: GainKind = GainKind::new("ki", "1/s³");
    /// K_f, m/(N·s²).
    pub const KF: GainKind = GainKind::new("kf", "m/(N·s²)");
    /// K_fi, m/(N·s³).
    pub const KFI: GainKind = GainKind::new("kfi", "m/(N·s³)");

    /// The gains of a table, its set-point given or planned (`at`: for a controller of its
    /// own; `None` in a schedule's mode, which may not plan or adapt: the force mode's
    /// set-point is the schedule's limit rule).
    pub fn from_gains(t: &GainsTable, at: Option<&Setting>) -> Result<Self, ModelError> {
        let desired_force = match (&t.desired_force_plan, at) {
            (Some(_), None) => {
                return Err(ModelError::invalid(
                    "desired_force_plan",
                    "a plan in a schedule's gain mode",
                    "plan the set-point of an impedance or simultaneous controller; a schedule's \
                     force mode holds the fraction of its limit",
                ))
            }
            (plan, Some(at)) => {
                law::desired_force(t.desired_force_kgf, t.desired_force, plan.as_ref(), at)?
            }
            (None, None) => law::force_pair("desired_force", t.desired_force_kgf, t.desired_force)?,
        };
        if at.is_none() && t.adaptation.is_some() {
            return Err(ModelError::invalid(
                "adaptation",
                "an adaptation in a schedule's gain mode",
                "adapt the plan of an impedance or simultaneous controller (docs/adaptive.md)",
            ));
        }
        Ok(SimultaneousPF {
            kp: law::pair("kp", t.kp, false)?,
            kd: law::pair("kd", t.kd, false)?,
            ki: law::pair("ki", t.ki, false)?,
            kf: law::pair("kf", t.kf, false)?,
            kfi: law::pair("kfi", t.kfi, false)?,
            desired_force,
            anti_windup_time: t
                .anti_windup_time
                .map(|tau| crate::error::require_positive("anti_windup_time", tau))
                .transpose()?,
        })
    }

    /// (3.21): v and ż = [e_pn, e_pt, e_fn, e_ft] (the force rates −z_f/τ out of contact with
    /// the anti-windup bleed).
    pub fn law<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let ep = r.x - m.x;
        let epd = r.xd - m.xd;
        let ef = r.desired_force(&self.desired_force) - m.f;
        let v = Vector2::from_fn(|i, _| {
            r.xdd[i]
                + c::<T>(self.kp[i]) * ep[i]
                + c::<T>(self.kd[i]) * epd[i]
                + c::<T>(self.ki[i]) * z[i]
                + c::<T>(self.kf[i]) * ef[i]
                + c::<T>(self.kfi[i]) * z[2 + i]
        });
        let zf = force_integrator_rates(self.anti_windup_time, m, &ef, z);
        (v, [ep[0], ep[1], zf[0], zf[1]])
    }

    /// The same gains with the anti-windup bleed's time constant τ (s) set.
    pub fn bleeding(&self, tau: f64) -> Self {
        SimultaneousPF {
            anti_windup_time: Some(tau),
            ..*self
        }
    }

    /// The entry of a gain of (3.21), mutable.
    pub fn entry(&mut self, gain: Gain) -> Option<&mut f64> {
        let m = match gain.kind {
            Self::KP => &mut self.kp,
            Self::KD => &mut self.kd,
            Self::KI => &mut self.ki,
            Self::KF => &mut self.kf,
            Self::KFI => &mut self.kfi,
            _ => return None,
        };
        m.get_mut(gain.axis)
    }

    /// Per axis, ∫e_f absorbs a change of v if its gain is nonzero, else ∫e_p.
    pub fn integrator(&self, axis: usize) -> Option<(usize, f64)> {
        if self.kfi[axis] != 0.0 {
            Some((2 + axis, self.kfi[axis]))
        } else if self.ki[axis] != 0.0 {
            Some((axis, self.ki[axis]))
        } else {
            None
        }
    }
}

impl Law for SimultaneousPF {
    type Table = GainsTable;
    const MODES: &'static [&'static str] = &["position_force"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = &[Self::KP, Self::KD, Self::KI, Self::KF, Self::KFI];

    fn with_anti_windup(&self, tau: f64) -> Option<Self> {
        Some(self.bleeding(tau))
    }

    fn anti_windup_keys() -> &'static [&'static str] {
        &["anti_windup_time"]
    }

    fn from_table(t: &GainsTable, at: &Setting) -> Result<Self, ModelError> {
        Self::from_gains(t, Some(at))
    }

    fn command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        self.law(r, m, z)
    }

    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        self.desired_force
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        self.entry(gain)
    }

    fn with_desired_force(&self, fd: Vector2<f64>) -> Self {
        SimultaneousPF {
            desired_force: fd,
            ..*self
        }
    }

    fn absorber(&self, _mode: usize, axis: usize) -> Option<(usize, f64)> {
        self.integrator(axis)
    }

    fn adaptation(t: &GainsTable) -> Option<(&AdaptationTable, Option<&ForcePlanTable>)> {
        t.adaptation
            .as_ref()
            .map(|a| (a, t.desired_force_plan.as_ref()))
    }
}

/// The force integrators' rates [ż_fn, ż_ft] of a law with force integrators in z[2..4]: e_f in
/// contact, or with the anti-windup bleed τ (s) −z_f/τ while the measured F_n ≤ 0
/// (docs/controllers.md, "Anti-windup").
pub(super) fn force_integrator_rates<T: Scalar>(
    anti_windup_time: Option<f64>,
    m: &Measurement<T>,
    ef: &Vector2<T>,
    z: &[T; INTEGRATORS],
) -> [T; 2] {
    match anti_windup_time {
        Some(tau) if crate::model::scalar::re(m.f[0]) <= 0.0 => {
            let k = c::<T>(-1.0 / tau);
            [k * z[2], k * z[3]]
        }
        _ => [ef[0], ef[1]],
    }
}
