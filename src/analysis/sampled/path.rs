//! The sampled loop along the path (docs/deployment.md, "Along the path"): the frozen
//! linearisation of every contact and gain mode at a family of operating points covering the
//! run, not at one instant. The arm's configuration changes what the contact sees (the task-space
//! inertia Λ(q) and the Jacobian that maps the held torque), so a loop stable at t = 5 s can be
//! unstable at t = 9.5 s of the same run.

use rayon::prelude::*;
use serde::Serialize;

use super::layout::ModeAt;
use super::limits::sampled_class;
use crate::analysis::stability::{operating_points, Class, OperatingPoint, CONTACT_MODES};
use crate::analysis::AnalysisError;
use crate::sim::{ClosedLoop, Implementation, SolverOptions, STATES};

/// One contact and gain mode along the path.
#[derive(Debug, Clone, Serialize)]
pub struct PathMode {
    /// As in the sampled analysis' modes: `plunging`, or `position/plunging` with gain modes.
    pub name: String,
    /// max |z| at each of the family's points, in the order of [`AlongPath::times_s`].
    pub radii: Vec<f64>,
    /// The point (s) of the largest max |z|, and that max |z|.
    pub worst_t_s: f64,
    pub worst_radius: f64,
    /// The class of the worst point (stable, marginal, unstable).
    pub class: Class,
}

/// The sampled loop's verdict along the path.
#[derive(Debug, Clone, Serialize)]
pub struct AlongPath {
    /// The family's instants, s: the flat-edge run's output samples nearest them.
    pub times_s: Vec<f64>,
    pub modes: Vec<PathMode>,
    /// The worst class of the cutting modes (plunging, retracting) over the family.
    pub cutting: Class,
    /// The worst class over every mode.
    pub overall: Class,
    pub definition: String,
}

impl AlongPath {
    /// The largest max |z| of the cutting modes (plunging, retracting) over the family.
    pub fn worst_cutting_radius(&self) -> f64 {
        self.modes
            .iter()
            .filter(|m| !m.name.ends_with("out_of_contact"))
            .map(|m| m.worst_radius)
            .fold(0.0, f64::max)
    }
}

/// `n` instants evenly from `t0` (the end of the start-up transient, s) to `t_end` (s); one
/// instant, `t_end`, if `n` is 1 or `t0` is not before `t_end`.
pub fn path_times(t0: f64, t_end: f64, n: usize) -> Vec<f64> {
    if n <= 1 || !(t0 < t_end) {
        return vec![t_end];
    }
    (0..n)
        .map(|k| t0 + (t_end - t0) * k as f64 / (n - 1) as f64)
        .collect()
}

/// The start of the path family when no transient is given: 1 s (the summaries' default
/// transient), or half the run if that is shorter.
pub fn default_path_start(t_end: f64) -> f64 {
    1.0f64.min(0.5 * t_end)
}

/// The modes of a controller with `gain_modes` gain modes, named as the sampled analysis names
/// them, with where each is linearised.
pub fn mode_list(gain_modes: &[&str]) -> Vec<(String, ModeAt)> {
    (0..gain_modes.len())
        .flat_map(|gm| {
            CONTACT_MODES.iter().map(move |&(c, branch)| {
                let name = if gain_modes.len() > 1 {
                    format!("{}/{c}", gain_modes[gm])
                } else {
                    c.to_string()
                };
                (
                    name,
                    ModeAt {
                        gain_mode: gm,
                        branch,
                    },
                )
            })
        })
        .collect()
}

/// max |z| of the implementation `imp` of the flat-edge loop `flat` at each operating point of
/// `points` in each mode of `modes`: [mode][point]. A point whose linearisation fails counts as
/// unstable (infinite radius), never as stable.
pub fn radii_along(
    flat: &ClosedLoop,
    imp: &Implementation,
    points: &[OperatingPoint],
    modes: &[(String, ModeAt)],
) -> Vec<Vec<f64>> {
    saturation_along(flat, imp, points, modes)
        .into_iter()
        .map(|m| m.into_iter().map(|(r, _)| r).collect())
        .collect()
}

/// [`radii_along`] with, per point, whether a held torque is at its limit there
/// ([`super::limits::radius_saturation_with`]); a failed linearisation is (∞, false).
pub fn saturation_along(
    flat: &ClosedLoop,
    imp: &Implementation,
    points: &[OperatingPoint],
    modes: &[(String, ModeAt)],
) -> Vec<Vec<(f64, bool)>> {
    modes
        .par_iter()
        .map(|(_, at)| {
            points
                .iter()
                .map(|op| {
                    super::limits::radius_saturation_with(flat, imp, op, *at)
                        .unwrap_or((f64::INFINITY, false))
                })
                .collect()
        })
        .collect()
}

/// The sampled loop of `imp` along the path of the closed loop `cl` (its own controller, the
/// burrs as their mean height over the first 0.1 m as in the one-point analysis) at the instants
/// `times` (s).
pub fn along_path(
    cl: &ClosedLoop,
    imp: &Implementation,
    opts: &SolverOptions,
    x0: [f64; STATES],
    times: &[f64],
) -> Result<AlongPath, AnalysisError> {
    let mut continuous = cl.clone();
    continuous.implementation = None;
    let s0 = continuous.physics_map_start();
    let (flat, points, _) = operating_points(&continuous, opts, x0, times, (s0, s0 + 0.1))?;
    let modes = mode_list(cl.controller.mode_names());
    let radii = radii_along(&flat, imp, &points, &modes);
    let times_s: Vec<f64> = points.iter().map(|p| p.t).collect();
    let modes: Vec<PathMode> = modes
        .into_iter()
        .zip(radii)
        .map(|((name, _), radii)| {
            let (k, worst) =
                radii
                    .iter()
                    .enumerate()
                    .fold((0, f64::NEG_INFINITY), |(bk, bw), (k, &r)| {
                        if r > bw {
                            (k, r)
                        } else {
                            (bk, bw)
                        }
                    });
            PathMode {
                name,
                worst_t_s: times_s[k],
                worst_radius: worst,
                class: sampled_class(worst),
                radii,
            }
        })
        .collect();
    let worst = |cutting: bool| {
        modes
            .iter()
            .filter(|m| !cutting || !m.name.ends_with("out_of_contact"))
            .map(|m| m.class)
            .max()
            .unwrap_or(Class::Stable)
    };
    Ok(AlongPath {
        definition: format!(
            "the frozen linearisation at {} instants of the flat-edge run, {:.3} s to {:.3} s",
            times_s.len(),
            times_s.first().copied().unwrap_or(0.0),
            times_s.last().copied().unwrap_or(0.0)
        ),
        cutting: worst(true),
        overall: worst(false),
        times_s,
        modes,
    })
}
