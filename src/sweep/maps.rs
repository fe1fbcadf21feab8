//! The robustness maps of `deburr analyze` as sweeps (docs/stability.md, docs/sweeps.md): each
//! map is a sweep file with `evaluate = "stability"` over two scenario fields on a grid, run by
//! the sweeps' own executor ([`super::run::evaluate_points`]), and drawn over the axes a reader
//! wants (the nominal depth of cut rather than the cut layer, the traverse speed rather than the
//! time scale). The same file, written next to the report, runs unchanged under `deburr sweep`,
//! finer or on a cluster.

use super::run::evaluate_points;
use super::{PointError, Sweep, SweepFile};
use crate::analysis::stability::{OperatingPointSpec, RobustnessMap, LAMBDA_RANGE};
use crate::model::grinding::KGF;
use crate::model::trajectory::Trajectory;
use crate::scenario::Scenario;

/// One robustness map as a sweep: its file's text, and how its two axes are drawn.
#[derive(Debug, Clone)]
pub struct MapSweep {
    /// The sweep file (TOML): axis 0 is the map's y, axis 1 its x (x varies fastest).
    pub text: String,
    pub x_label: &'static str,
    pub y_label: &'static str,
    /// The drawn value of a field value, for axis 1 (x) and axis 0 (y).
    x_of: Linear,
    y_of: Linear,
    /// The scenario's own point, drawn.
    pub nominal: (f64, f64),
}

/// A drawn value a·v + b of a field value v.
#[derive(Debug, Clone, Copy)]
struct Linear {
    a: f64,
    b: f64,
}

impl Linear {
    const IDENTITY: Linear = Linear { a: 1.0, b: 0.0 };

    fn at(&self, v: f64) -> f64 {
        self.a * v + self.b
    }
}

/// The removal parameter's field as the base scenario gives it (kgf-based unless it sets the SI
/// one), its Hahn–Lindsay range in that field's unit, and how a value is drawn in m³/(s·kgf).
fn lambda_axis(sc: &Scenario, n: usize) -> (String, Linear, f64) {
    let (lo, hi) = LAMBDA_RANGE;
    let lambda_kgf = sc.closed_loop().grinding.removal_parameter * KGF;
    if sc.file().grinding.removal_parameter.is_some() {
        let axis = format!(
            "path = \"grinding.removal_parameter\"\nlog = {{ from = {:?}, to = {:?}, n = {n} }}\n",
            lo / KGF,
            hi / KGF
        );
        (axis, Linear { a: KGF, b: 0.0 }, lambda_kgf)
    } else {
        let axis = format!(
            "path = \"grinding.removal_parameter_kgf\"\nlog = {{ from = {lo:?}, to = {hi:?}, n = {n} }}\n"
        );
        (axis, Linear::IDENTITY, lambda_kgf)
    }
}

/// The three maps of `deburr analyze` for the scenario `sc` (named `base` as a built-in or a
/// path), `n` points per axis, the operating point `time` seconds into the flat-edge run whose
/// averaged cut layer (h_c + mean burr height, the nominal depth of cut) is `nominal_depth`, m:
/// - Λm (2e-10 … 1e-8 m³/(s·kgf), log) × μ (0.3 … 1.0);
/// - the nominal depth of cut (0.05 … 2 mm: the edge's cut layer moved by the difference, from
///   no less than a zero cut layer) × Λm;
/// - the traverse speed (¼ … 2 × the scenario's at the operating point: `trajectory.time_scale`)
///   × Λm.
pub fn map_sweeps(
    sc: &Scenario,
    base: &str,
    nominal_depth: f64,
    time: f64,
    n: usize,
) -> [MapSweep; 3] {
    let head = format!(
        "# A robustness map of `deburr analyze` (docs/stability.md) as a sweep file: run it with\n\
         # `deburr sweep FILE --out DIR`, with more points, or on a cluster (docs/cluster.md).\n\
         base = {base:?}\nevaluate = \"stability\"\noperating_time = {time:?}\ndesign = \"grid\"\n"
    );
    let (lambda, lambda_of, lambda_kgf) = lambda_axis(sc, n);
    let mu = sc.closed_loop().grinding.mu;
    // Depth of cut d = cut_layer − h_c + nominal_depth, for d from 0.05 mm (or where the cut
    // layer would be 0) to 2 mm.
    let cut0 = sc.closed_loop().edge.cut_layer;
    let (d_lo, d_hi) = (0.05e-3_f64.max(nominal_depth - cut0), 2e-3);
    let depth_of = Linear {
        a: 1.0,
        b: nominal_depth - cut0,
    };
    // Speed v = v0 k / k0 for k from k0/4 to 2 k0, k0 the scenario's own time scale.
    let spec = OperatingPointSpec::of_run(sc.closed_loop(), sc.options(), sc.x0(), time);
    let v0 = sc.closed_loop().path.sample(spec.t).vel.norm();
    let k0 = sc.file().trajectory.time_scale();
    let speed_of = Linear { a: v0 / k0, b: 0.0 };
    [
        MapSweep {
            text: format!(
                "{head}\n[[axis]]\npath = \"grinding.mu\"\nlin = {{ from = 0.3, to = 1.0, n = {n} }}\n\n[[axis]]\n{lambda}"
            ),
            x_label: "Λm (m³/(s·kgf))",
            y_label: "μ",
            x_of: lambda_of,
            y_of: Linear::IDENTITY,
            nominal: (lambda_kgf, mu),
        },
        MapSweep {
            text: format!(
                "{head}\n[[axis]]\n{lambda}\n[[axis]]\npath = \"edge.cut_layer\"\nlin = {{ from = {:?}, to = {:?}, n = {n} }}\n",
                d_lo - depth_of.b,
                d_hi - depth_of.b
            ),
            x_label: "nominal depth of cut (m)",
            y_label: "Λm (m³/(s·kgf))",
            x_of: depth_of,
            y_of: lambda_of,
            nominal: (nominal_depth, lambda_kgf),
        },
        MapSweep {
            text: format!(
                "{head}\n[[axis]]\n{lambda}\n[[axis]]\npath = \"trajectory.time_scale\"\nlin = {{ from = {:?}, to = {:?}, n = {n} }}\n",
                0.25 * k0,
                2.0 * k0
            ),
            x_label: "traverse speed (m/s)",
            y_label: "Λm (m³/(s·kgf))",
            x_of: speed_of,
            y_of: lambda_of,
            nominal: (v0, lambda_kgf),
        },
    ]
}

impl MapSweep {
    /// The sweep over the scenario `sc`, validated (every point built as a scenario).
    pub fn sweep(&self, sc: &Scenario, k: usize) -> Result<Sweep, PointError> {
        let origin = format!("robustness map {} of {}", k + 1, sc.origin());
        let file = SweepFile::from_toml(&self.text, &origin)?;
        Sweep::over(file, &origin, &sc.source_text(), &sc.origin(), &sc.dir())
    }

    /// The map from the sweep's points' results (each a stability point; a failed point is
    /// NaN, out of contact and unsaturated).
    pub fn map(&self, sweep: &Sweep, results: &[super::run::PointResult]) -> RobustnessMap {
        let values = sweep
            .file
            .values(&sweep.origin)
            .expect("validated when the sweep was built");
        let axis = |k: usize| -> Vec<f64> {
            match &values[k] {
                super::Values::List(v) => v
                    .iter()
                    .map(|x| x.as_float().expect("a lin or log axis"))
                    .collect(),
                _ => unreachable!("a grid's axes are lists"),
            }
        };
        let x: Vec<f64> = axis(1).into_iter().map(|v| self.x_of.at(v)).collect();
        let y: Vec<f64> = axis(0).into_iter().map(|v| self.y_of.at(v)).collect();
        let points: Vec<[Option<f64>; 4]> = results
            .iter()
            .map(|r| {
                let mut p = [None; 4];
                for (slot, m) in p.iter_mut().zip(&r.metrics) {
                    *slot = *m;
                }
                p
            })
            .collect();
        RobustnessMap::from_points((self.x_label, self.y_label), x, y, self.nominal, &points)
    }
}

/// The three robustness maps of [`map_sweeps`], each run on all cores; `progress()` once per
/// point. A point whose scenario is invalid (e.g. a retimed path that leaves the ellipse within
/// the duration) is an error naming it, before anything runs.
pub fn robustness_maps(
    sc: &Scenario,
    base: &str,
    nominal_depth: f64,
    time: f64,
    n: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<RobustnessMap>, PointError> {
    run_maps(sc, &map_sweeps(sc, base, nominal_depth, time, n), progress)
}

/// The maps of `maps` (sweeps over the scenario `sc`), each run on all cores; `progress()`
/// once per point.
pub fn run_maps(
    sc: &Scenario,
    maps: &[MapSweep],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<RobustnessMap>, PointError> {
    let sweeps: Vec<Sweep> = maps
        .iter()
        .enumerate()
        .map(|(k, m)| m.sweep(sc, k))
        .collect::<Result<_, _>>()?;
    Ok(maps
        .iter()
        .zip(&sweeps)
        .map(|(m, s)| {
            let all: Vec<usize> = (0..s.points.len()).collect();
            m.map(s, &evaluate_points(s, &all, progress))
        })
        .collect())
}
