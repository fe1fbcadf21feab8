//! Robustness maps: stability of the linearised loop over a grid of process parameters, the
//! operating point re-solved (the flat-edge run repeated) at every grid point. A map is a sweep
//! over scenario fields (docs/sweeps.md, "Stability sweeps") whose points are evaluated by
//! [`stability_point`]; this module holds the evaluation and the map it makes.

use super::{eigen_analysis, linearise, operating_point};
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, SolverOptions, STATES};

/// A map: at every grid point, the spectral abscissa (1/s) of each cutting mode at the operating
/// point found there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RobustnessMap {
    /// What the axes are, with units.
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// [mode][iy][ix]: largest real part (1/s; exactly 0 where marginal, [`map_abscissa`]), for
    /// plunging and retracting; NaN where the
    /// operating point could not be found (the run failed, e.g. chattering on the contact
    /// surface, or the Jacobian was singular). Each point's run: [`grid_operating_point`].
    pub abscissa: Vec<Vec<Vec<f64>>>,
    /// [iy][ix]: whether the re-solved operating point is in contact (d > 0).
    pub in_contact: Vec<Vec<bool>>,
    /// [iy][ix]: whether a joint torque is at its limit there.
    pub saturated: Vec<Vec<bool>>,
    pub modes: Vec<String>,
    /// The scenario's own value on each axis (marked on the map).
    pub nominal: (f64, f64),
}

/// How an operating point is found: the run's options, initial state, time and the span of s
/// over which the burrs are averaged (see [`operating_point`]).
#[derive(Debug, Clone, Copy)]
pub struct OperatingPointSpec<'a> {
    pub options: &'a SolverOptions,
    pub x0: [f64; STATES],
    pub t: f64,
    pub s_range: (f64, f64),
    pub gain_mode: usize,
}

const MODES: [(&str, Branch); 2] = [
    ("plunging", Branch::PLUNGING),
    ("retracting", Branch::RETRACTING),
];

/// The solver options a grid point's run tries, in order: BDF with a budget of 200 000 steps
/// (at the hard end of the Λm range the plunge damping b/Λm reaches ~1e7 N·s/m and an explicit
/// method needs millions of steps), then the scenario's own method with 300 000 (where torques
/// saturate on and off, BDF's restarts can stall while DOPRI5 passes). Event budgets let a
/// chattering run fail fast.
pub fn grid_attempts(o: &SolverOptions) -> [SolverOptions; 2] {
    [
        SolverOptions {
            method: crate::sim::Method::Bdf,
            max_steps: 200_000,
            max_events: 20_000,
            ..*o
        },
        SolverOptions {
            max_steps: 300_000,
            max_events: 20_000,
            ..*o
        },
    ]
}

/// The operating point of a grid point: the first of [`grid_attempts`] whose run succeeds.
pub fn grid_operating_point(
    cl: &ClosedLoop,
    spec: &OperatingPointSpec<'_>,
) -> Result<(ClosedLoop, super::OperatingPoint), crate::sim::SimError> {
    let mut last = None;
    for opts in grid_attempts(spec.options) {
        match operating_point(cl, &opts, spec.x0, spec.t, spec.s_range) {
            Ok(r) => return Ok(r),
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("at least one attempt"))
}

/// What a point of a robustness map measures, in this order ([`stability_point`]): the
/// spectral abscissa (largest real part of the linearised loop's eigenvalues, 1/s) while plunging
/// and while retracting, whether the operating point is in contact (1) or not (0), and whether a
/// joint torque is at its limit there (1) or not (0).
pub const STABILITY_METRICS: [&str; 4] = [
    "spectral_abscissa_plunging",
    "spectral_abscissa_retracting",
    "in_contact",
    "saturated",
];

impl<'a> OperatingPointSpec<'a> {
    /// The operating point of a scenario's run as [`super::assess`] finds it: at `time` (clamped
    /// to the run's end) on the flat edge averaged over the first 0.1 m of the path, in gain
    /// mode 0.
    pub fn of_run(
        cl: &ClosedLoop,
        options: &'a SolverOptions,
        x0: [f64; STATES],
        time: f64,
    ) -> Self {
        let s0 = cl.physics_map_start();
        OperatingPointSpec {
            options,
            x0,
            t: time.min(options.t_end),
            s_range: (s0, s0 + 0.1),
            gain_mode: 0,
        }
    }
}

/// Relative size, against the spectral radius, below which a spectral abscissa is an exact zero
/// eigenvalue seen through rounding (a saturated torque or an open integrator leaves a state that
/// nothing feeds back: its eigenvalue is 0, and the QR iteration returns ±1e-13).
pub const MARGINAL: f64 = 1e-10;

/// The spectral abscissa of A for a map, 1/s: the largest real part of its eigenvalues, or
/// exactly 0 (marginal) where it is within [`MARGINAL`] × max(1, spectral radius) of 0; NaN
/// (no answer, grey on a map) if the eigenvalues cannot be computed.
pub fn map_abscissa(a: &nalgebra::DMatrix<f64>) -> f64 {
    let Ok(poles) = eigen_analysis(a) else {
        return f64::NAN;
    };
    let abscissa = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    let radius = poles.iter().map(|p| p.re.hypot(p.im)).fold(1.0, f64::max);
    if abscissa.abs() <= MARGINAL * radius {
        0.0
    } else {
        abscissa
    }
}

/// One point of a robustness map, [`STABILITY_METRICS`] in order: the operating point of the
/// ideal (continuous) loop found by [`grid_operating_point`], and the spectral abscissa of the
/// linearisation (2.19)–(2.21) in each contact mode by [`map_abscissa`] (`None` where it cannot
/// be linearised, e.g. a singular Jacobian). An operating point whose state is not finite is a
/// solver failure.
pub fn stability_point(
    cl: &ClosedLoop,
    spec: &OperatingPointSpec<'_>,
) -> Result<[Option<f64>; 4], crate::sim::SimError> {
    let mut ideal = cl.clone();
    ideal.implementation = None;
    let (flat, op) = grid_operating_point(&ideal, spec)?;
    if !op.state.iter().all(|v| v.is_finite()) {
        return Err(crate::sim::SimError::Solver {
            t: op.t,
            message: "the operating point's state is not finite".into(),
        });
    }
    let mut out = [None; 4];
    for (k, (_, b)) in MODES.iter().enumerate() {
        out[k] = linearise(&flat, &op, *b, spec.gain_mode)
            .ok()
            .map(|l| map_abscissa(&l.a));
    }
    let saturated = {
        let mut x = [0.0; STATES];
        x[..op.state.len()].copy_from_slice(&op.state);
        flat.rhs(op.t, &x, spec.gain_mode)
            .map(|(_, aux)| aux.saturated())
            .unwrap_or(false)
    };
    out[2] = Some(if op.depth > 0.0 { 1.0 } else { 0.0 });
    out[3] = Some(if saturated { 1.0 } else { 0.0 });
    Ok(out)
}

impl RobustnessMap {
    /// A map from its points' [`STABILITY_METRICS`] (`None` for a failed point), in grid order:
    /// x varies fastest. A missing abscissa is NaN; a failed point is neither in contact nor
    /// saturated.
    pub fn from_points(
        labels: (&str, &str),
        x: Vec<f64>,
        y: Vec<f64>,
        nominal: (f64, f64),
        points: &[[Option<f64>; 4]],
    ) -> Self {
        assert_eq!(points.len(), x.len() * y.len(), "one point per grid cell");
        let at = |iy: usize, ix: usize| &points[iy * x.len() + ix];
        let grid = |k: usize, f: &dyn Fn(Option<f64>) -> bool| -> Vec<Vec<bool>> {
            (0..y.len())
                .map(|iy| (0..x.len()).map(|ix| f(at(iy, ix)[k])).collect())
                .collect()
        };
        RobustnessMap {
            x_label: labels.0.to_string(),
            y_label: labels.1.to_string(),
            abscissa: (0..MODES.len())
                .map(|k| {
                    (0..y.len())
                        .map(|iy| {
                            (0..x.len())
                                .map(|ix| at(iy, ix)[k].unwrap_or(f64::NAN))
                                .collect()
                        })
                        .collect()
                })
                .collect(),
            in_contact: grid(2, &|v| v == Some(1.0)),
            saturated: grid(3, &|v| v == Some(1.0)),
            modes: MODES.iter().map(|m| m.0.to_string()).collect(),
            nominal,
            x,
            y,
        }
    }
}

/// Λm range of Hahn and Lindsay (docs/conventions.md), m³/(s·kgf).
pub const LAMBDA_RANGE: (f64, f64) = (2e-10, 1e-8);
