//! The gains of the outer loops, named: what a critical-gain search scales and a report prints.
//!
//! Every gain is a diagonal entry of a gain matrix of chapter III, on the normal (n) or the
//! tangential (t) axis of the controller's task coordinates (docs/conventions.md).

use super::{Controller, SimultaneousPF};

/// Which gain matrix: the desired impedance M_d, B_d, K_d of (3.7) and (3.17), or a gain of the
/// simultaneous position/force law (3.21).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum GainKind {
    /// M_d, kg.
    Mass,
    /// B_d, N·s/m.
    Damping,
    /// K_d, N/m.
    Stiffness,
    /// K_p, 1/s².
    Kp,
    /// K_d of (3.21), 1/s.
    Kd,
    /// K_i, 1/s³.
    Ki,
    /// K_f, m/(N·s²).
    Kf,
    /// K_fi, m/(N·s³).
    Kfi,
}

/// One diagonal entry: a gain matrix and an axis (0 normal, 1 tangential).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Gain {
    pub kind: GainKind,
    pub axis: usize,
}

impl GainKind {
    /// The matrix's name in reports and claim keys.
    pub fn name(&self) -> &'static str {
        match self {
            GainKind::Mass => "mass",
            GainKind::Damping => "damping",
            GainKind::Stiffness => "stiffness",
            GainKind::Kp => "kp",
            GainKind::Kd => "kd",
            GainKind::Ki => "ki",
            GainKind::Kf => "kf",
            GainKind::Kfi => "kfi",
        }
    }

    /// The gain's unit.
    pub fn unit(&self) -> &'static str {
        match self {
            GainKind::Mass => "kg",
            GainKind::Damping => "N·s/m",
            GainKind::Stiffness => "N/m",
            GainKind::Kp => "1/s²",
            GainKind::Kd => "1/s",
            GainKind::Ki => "1/s³",
            GainKind::Kf => "m/(N·s²)",
            GainKind::Kfi => "m/(N·s³)",
        }
    }
}

impl Gain {
    /// `kp_n`, `damping_t`: the matrix and the axis.
    pub fn name(&self) -> String {
        format!(
            "{}_{}",
            self.kind.name(),
            if self.axis == 0 { "n" } else { "t" }
        )
    }

    const IMPEDANCE: [GainKind; 3] = [GainKind::Mass, GainKind::Damping, GainKind::Stiffness];
    const PF: [GainKind; 5] = [
        GainKind::Kp,
        GainKind::Kd,
        GainKind::Ki,
        GainKind::Kf,
        GainKind::Kfi,
    ];
}

/// The P/F law's entry for a gain, if it is one of (3.21)'s.
fn pf_entry(g: &mut SimultaneousPF, gain: Gain) -> Option<&mut f64> {
    let m = match gain.kind {
        GainKind::Kp => &mut g.kp,
        GainKind::Kd => &mut g.kd,
        GainKind::Ki => &mut g.ki,
        GainKind::Kf => &mut g.kf,
        GainKind::Kfi => &mut g.kfi,
        _ => return None,
    };
    m.get_mut(gain.axis)
}

impl Controller {
    /// The entry of gain `gain` in mode `mode`, mutable; None if the controller has no such gain.
    fn gain_entry(&mut self, mode: usize, gain: Gain) -> Option<&mut f64> {
        let (mass, damping, stiffness) = match self {
            Controller::Impedance(c) => (&mut c.mass, &mut c.damping, &mut c.stiffness),
            Controller::HybridImpedance(c) => (&mut c.mass, &mut c.damping, &mut c.stiffness),
            Controller::Simultaneous(g) => return pf_entry(g, gain),
            Controller::Scheduled(s) => {
                let g = if mode == super::GainSchedule::FORCE {
                    &mut s.force
                } else {
                    &mut s.position
                };
                return pf_entry(g, gain);
            }
        };
        match gain.kind {
            GainKind::Mass => mass.get_mut(gain.axis),
            GainKind::Damping => damping.get_mut(gain.axis),
            GainKind::Stiffness => stiffness.get_mut(gain.axis),
            _ => None,
        }
    }

    /// The gains of mode `mode` that act, with their values: every diagonal entry of the law's
    /// gain matrices that is nonzero (a zero gain scales to zero), except a hybrid impedance's
    /// K_d on a force-controlled axis, which (3.19) multiplies by S = 0.
    pub fn gains(&self, mode: usize) -> Vec<(Gain, f64)> {
        let kinds: &[GainKind] = match self {
            Controller::Impedance(_) | Controller::HybridImpedance(_) => &Gain::IMPEDANCE,
            _ => &Gain::PF,
        };
        let mut c = self.clone();
        let mut out = Vec::new();
        for &kind in kinds {
            for axis in 0..2 {
                let gain = Gain { kind, axis };
                if let Controller::HybridImpedance(h) = self {
                    if kind == GainKind::Stiffness && !h.position_controlled[axis] {
                        continue;
                    }
                }
                if let Some(v) = c.gain_entry(mode, gain) {
                    if *v != 0.0 {
                        out.push((gain, *v));
                    }
                }
            }
        }
        out
    }

    /// The controller with gain `gain` of mode `mode` multiplied by `factor` (unchanged if it has
    /// no such gain).
    pub fn with_gain_scaled(&self, mode: usize, gain: Gain, factor: f64) -> Controller {
        let mut c = self.clone();
        if let Some(v) = c.gain_entry(mode, gain) {
            *v *= factor;
        }
        c
    }
}
