//! Stage: each gain's stability boundaries in one mode, the gain scaled alone and the operating
//! point rebalanced (docs/stability.md, "Critical gains").

use serde::Serialize;

use crate::analysis::stability::{critical_scale, linearise, GainScale, OperatingPoint};
use crate::control::Gain;
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, STATES};

/// A gain's stability boundaries in one mode (the gain scaled alone, the operating point
/// rebalanced: [`rebalanced`]).
#[derive(Debug, Clone, Serialize)]
pub struct CriticalGain {
    /// `kp_n`, `damping_t`: the gain matrix and the axis ([`Gain::name`]).
    pub gain: String,
    /// The gain's unit.
    pub unit: &'static str,
    /// The scenario's value, in `unit`.
    pub value: f64,
    /// The value above which the loop is unstable (None: stable up to `scale.searched[1]` ×).
    pub critical_value: Option<f64>,
    /// The value below which the loop is unstable (None: stable down to `scale.searched[0]` ×).
    pub lower_critical_value: Option<f64>,
    pub scale: GainScale,
}

/// The loop with gain `gain` of mode `mode` scaled by `factor`.
fn scaled(cl: &ClosedLoop, mode: usize, gain: Gain, factor: f64) -> ClosedLoop {
    let mut c = cl.clone();
    c.controller = cl.controller.with_gain_scaled(mode, gain, factor);
    c
}

/// The operating point of the loop with changed gains: the same state, with the integrator
/// states shifted so that the command v at the operating point is unchanged (per direction, the
/// state the controller names, `control::Law::absorber`: for (3.21) the force integral ∫e_f if
/// its gain is nonzero, else ∫e_p). With integral
/// action the steady cut (X, F) does not depend on the gains, only the integrators' values do;
/// without the shift a scaled gain times the old integrator value would drive the torques into
/// saturation and report the saturation as instability. Directions without an integrator keep
/// their state (their command changes).
pub fn rebalanced(
    original: &ClosedLoop,
    changed: &ClosedLoop,
    op: &OperatingPoint,
    branch: Branch,
    gain_mode: usize,
) -> OperatingPoint {
    let command = |cl: &ClosedLoop, state: &[f64]| {
        let mut x = [0.0; STATES];
        x[..state.len()].copy_from_slice(state);
        cl.rhs_at(op.t, &x, &crate::sim::Eval::on_branch(gain_mode, branch))
            .map(|(_, aux)| aux.v)
            .ok()
    };
    let (Some(v0), Some(v1)) = (command(original, &op.state), command(changed, &op.state)) else {
        return op.clone();
    };
    let mut out = op.clone();
    for i in 0..2 {
        if let Some((k, dv_dz)) = changed.controller.absorber(gain_mode, i) {
            out.state[crate::sim::Z + k] -= (v1[i] - v0[i]) / dv_dz;
        }
    }
    out
}

/// The boundaries of every gain of the entry's gain mode in its contact mode (none for a mode
/// that is not stable: it has crossed already). Each trial is the loop with the gain scaled,
/// [`rebalanced`] and linearised on the entry's branch; a trial that cannot be linearised counts
/// as unstable.
pub(super) fn critical_gains(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    entry: &super::table::Entry,
    stable: bool,
) -> Vec<CriticalGain> {
    if !stable {
        return Vec::new();
    }
    let (gm, branch) = (entry.gain_mode, entry.branch);
    flat.controller
        .gains(gm)
        .into_iter()
        .map(|(gain, value)| {
            let scale = critical_scale(
                |f| {
                    let c = scaled(flat, gm, gain, f);
                    let o = rebalanced(flat, &c, op, branch, gm);
                    linearise(&c, &o, branch, gm)
                        .map(|l| l.a)
                        .unwrap_or_else(|_| nalgebra::DMatrix::from_element(1, 1, 1.0))
                },
                1e6,
            );
            CriticalGain {
                gain: gain.name(),
                unit: gain.kind.unit(),
                value,
                critical_value: scale.upper.map(|g| g * value),
                lower_critical_value: scale.lower.map(|g| g * value),
                scale,
            }
        })
        .collect()
}
