//! Rerun recordings of a run: the arm, the edge being ground, time series of errors, forces,
//! torques, mode and contact, and the scenario with its claims' verdicts, on the `sim_time`
//! timeline, with a blueprint that lays out the views.

use std::path::Path;

use rerun::blueprint::{
    Blueprint, BlueprintActivation, Horizontal, Spatial2DView, TextDocumentView, TimeSeriesView,
    Vertical,
};
use rerun::{Arrows2D, Color, LineStrips2D, Points2D, RecordingStream, Scalars, TextDocument};

use super::geometry::{edge_profiles, frame_at, reference_point};
use crate::model::contour::TaskMap;
use crate::model::grinding::KGF;
use crate::model::robot::Manipulator;
use crate::sim::{ClosedLoop, Trace};

/// Where a recording goes.
#[derive(Debug, Clone)]
pub enum RerunSink<'a> {
    /// A `.rrd` file.
    File(&'a Path),
    /// A running viewer (gRPC at the default address).
    Connect,
}

/// An error writing a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("rerun: {0}")]
    Rerun(String),
}

fn err(e: impl std::fmt::Display) -> RecordError {
    RecordError::Rerun(e.to_string())
}

/// Entity paths, for the viewer and for read-back tests.
pub mod entity {
    pub const ARM_LINKS: &str = "world/arm/links";
    pub const ARM_JOINTS: &str = "world/arm/joints";
    pub const TOOL_TRAIL: &str = "world/tool/trail";
    pub const TASK_FRAME: &str = "world/tool/frame";
    pub const DESIRED: &str = "world/contour";
    pub const ROUGH: &str = "world/edge/rough";
    pub const GROUND: &str = "world/edge/ground";
    pub const ZOOM_DESIRED: &str = "edge_mm/desired";
    pub const ZOOM_ROUGH: &str = "edge_mm/rough";
    pub const ZOOM_GROUND: &str = "edge_mm/ground";
    pub const ZOOM_TOOL: &str = "edge_mm/tool";
    pub const E_N: &str = "errors/e_n";
    pub const E_T: &str = "errors/e_t";
    pub const F_N: &str = "forces/f_n";
    pub const F_T: &str = "forces/f_t";
    pub const F_LIMIT: &str = "forces/limit";
    /// The force sensor's filtered reading of F_n (digital loop with a sensor filter only).
    pub const F_N_SENSOR: &str = "forces/f_n_sensor";
    pub const TAU1: &str = "torques/tau1";
    pub const TAU2: &str = "torques/tau2";
    pub const TAU1_LIMIT: &str = "torques/tau1_limit";
    pub const TAU2_LIMIT: &str = "torques/tau2_limit";
    pub const MODE: &str = "state/mode";
    pub const CONTACT: &str = "state/contact";
    pub const SCENARIO: &str = "scenario";
    /// With an adaptive plan: the estimate Λ̂m and the plant's Λm, m³/(s·kgf), and μ̂ and μ
    /// (docs/adaptive.md).
    pub const LAMBDA_HAT: &str = "estimates/lambda_hat";
    pub const LAMBDA_TRUE: &str = "estimates/lambda_true";
    pub const MU_HAT: &str = "estimates/mu_hat";
    pub const MU_TRUE: &str = "estimates/mu_true";
}

/// Every how many output samples the arm and task frame are drawn.
const ARM_EVERY: usize = 10;
/// Every how many output samples the trail and the ground edge are redrawn.
const TRAIL_EVERY: usize = 100;
/// Cell size of the edge profiles, m.
const EDGE_CELL: f64 = 2.5e-5;

fn strip(points: impl Iterator<Item = (f64, f64)>) -> Vec<[f32; 2]> {
    points.map(|(x, y)| [x as f32, y as f32]).collect()
}

/// Records one run. `text` is the Markdown shown in the scenario view (parameters, verdicts).
pub fn record_run(
    sink: RerunSink<'_>,
    name: &str,
    cl: &ClosedLoop,
    trace: &Trace,
    force_limit: Option<f64>,
    text: &str,
) -> Result<(), RecordError> {
    let _ = name;
    let builder = rerun::RecordingStreamBuilder::new("deburr");
    let rec: RecordingStream = match sink {
        RerunSink::File(p) => builder.save(p).map_err(err)?,
        RerunSink::Connect => builder.connect_grpc().map_err(err)?,
    };
    write(&rec, cl, trace, force_limit, text)?;
    rec.flush_blocking().map_err(err)?;
    Ok(())
}

fn write(
    rec: &RecordingStream,
    cl: &ClosedLoop,
    trace: &Trace,
    force_limit: Option<f64>,
    text: &str,
) -> Result<(), RecordError> {
    use entity::*;
    // The adaptive plan's estimates, as the loop planned with them.
    let estimates = crate::analysis::estimation::loop_estimates(cl, trace);
    blueprint(rec, estimates.is_some())?;
    rec.log_static(SCENARIO, &TextDocument::from_markdown(text))
        .map_err(err)?;

    // Static geometry: the desired contour and the rough edge, in the reference frame and
    // magnified (s and n − n_contour in mm).
    let end = trace.samples.last().map(|s| s.t).unwrap_or(0.0);
    let full = edge_profiles(cl, trace, EDGE_CELL, end);
    let world = |n: f64, s: f64| {
        let p = reference_point(cl, n, s);
        (p[0], p[1])
    };
    let grey = Color::from_rgb(150, 150, 150);
    let brown = Color::from_rgb(170, 110, 40);
    let blue = Color::from_rgb(40, 110, 220);
    rec.log_static(
        DESIRED,
        &LineStrips2D::new([strip(full.s.iter().map(|&s| world(cl.n_contour, s)))])
            .with_colors([grey]),
    )
    .map_err(err)?;
    rec.log_static(
        ROUGH,
        &LineStrips2D::new([strip(
            full.s.iter().zip(&full.rough).map(|(&s, &n)| world(n, s)),
        )])
        .with_colors([brown]),
    )
    .map_err(err)?;
    let mm = |s: f64, n: f64| ((s * 1e3), (n - cl.n_contour) * 1e3);
    rec.log_static(
        ZOOM_DESIRED,
        &LineStrips2D::new([strip(full.s.iter().map(|&s| mm(s, cl.n_contour)))])
            .with_colors([grey]),
    )
    .map_err(err)?;
    rec.log_static(
        ZOOM_ROUGH,
        &LineStrips2D::new([strip(
            full.s.iter().zip(&full.rough).map(|(&s, &n)| mm(s, n)),
        )])
        .with_colors([brown]),
    )
    .map_err(err)?;
    if let Some(l) = force_limit {
        rec.log_static(
            F_LIMIT,
            &rerun::SeriesLines::new().with_colors([Color::from_rgb(220, 40, 40)]),
        )
        .map_err(err)?;
        let _ = l;
    }

    let lim = cl.arm.torque_limits();
    let l1 = cl.arm.params().length.l1;
    let has_sensor = cl
        .implementation
        .as_ref()
        .is_some_and(|imp| imp.sensor.is_some());
    let mut trail: Vec<(f64, f64)> = Vec::with_capacity(trace.samples.len() / ARM_EVERY + 1);
    for (i, p) in trace.samples.iter().enumerate() {
        rec.set_duration_secs("sim_time", p.t);
        rec.log(E_N, &Scalars::new([p.e_n])).map_err(err)?;
        rec.log(E_T, &Scalars::new([p.e_t])).map_err(err)?;
        rec.log(F_N, &Scalars::new([p.f_n])).map_err(err)?;
        rec.log(F_T, &Scalars::new([p.f_t])).map_err(err)?;
        if has_sensor {
            rec.log(F_N_SENSOR, &Scalars::new([p.f_sensor[0]]))
                .map_err(err)?;
        }
        // The limits are constants: logged at the run's first and last sample only, which draws
        // the same line across the plot as a row per sample would (two rows, not 10 001).
        let ends = i == 0 || i + 1 == trace.samples.len();
        if let (Some(l), true) = (force_limit, ends) {
            rec.log(F_LIMIT, &Scalars::new([l])).map_err(err)?;
        }
        rec.log(TAU1, &Scalars::new([p.tau1])).map_err(err)?;
        rec.log(TAU2, &Scalars::new([p.tau2])).map_err(err)?;
        if ends {
            rec.log(TAU1_LIMIT, &Scalars::new([lim[0], -lim[0]]))
                .map_err(err)?;
            rec.log(TAU2_LIMIT, &Scalars::new([lim[1], -lim[1]]))
                .map_err(err)?;
        }
        rec.log(MODE, &Scalars::new([p.mode as f64])).map_err(err)?;
        if let Some(e) = estimates.as_ref().map(|v| &v[i]) {
            if let (Some(l), Some(mu)) = (e.removal_parameter, e.mu) {
                rec.log(LAMBDA_HAT, &Scalars::new([l * KGF])).map_err(err)?;
                rec.log(MU_HAT, &Scalars::new([mu])).map_err(err)?;
            }
            rec.log(LAMBDA_TRUE, &Scalars::new([e.true_removal_parameter * KGF]))
                .map_err(err)?;
            rec.log(MU_TRUE, &Scalars::new([e.true_mu])).map_err(err)?;
        }
        rec.log(CONTACT, &Scalars::new([f64::from(u8::from(p.depth > 0.0))]))
            .map_err(err)?;

        if i % ARM_EVERY == 0 {
            let elbow = (l1 * p.q[0].cos(), l1 * p.q[0].sin());
            let pts = [(0.0, 0.0), elbow, (p.x, p.y)];
            rec.log(
                ARM_LINKS,
                &LineStrips2D::new([strip(pts.into_iter())]).with_radii([0.004]),
            )
            .map_err(err)?;
            rec.log(
                ARM_JOINTS,
                &Points2D::new(strip(pts.into_iter())).with_radii([0.008]),
            )
            .map_err(err)?;
            let y = nalgebra::Vector2::new(p.x, p.y);
            let (n, t) = frame_at(cl, &y);
            let len = 0.03;
            rec.log(
                TASK_FRAME,
                &Arrows2D::from_vectors([
                    [(n[0] * len) as f32, (n[1] * len) as f32],
                    [(t[0] * len) as f32, (t[1] * len) as f32],
                ])
                .with_origins([[p.x as f32, p.y as f32], [p.x as f32, p.y as f32]])
                .with_labels(["n", "t"])
                .with_colors([Color::from_rgb(220, 40, 40), Color::from_rgb(40, 170, 40)]),
            )
            .map_err(err)?;
            trail.push((p.x, p.y));
        }
        if i % TRAIL_EVERY == 0 || i + 1 == trace.samples.len() {
            rec.log(
                TOOL_TRAIL,
                &LineStrips2D::new([strip(trail.iter().copied())]).with_colors([blue]),
            )
            .map_err(err)?;
            let g = edge_profiles(cl, trace, EDGE_CELL, p.t);
            rec.log(
                GROUND,
                &LineStrips2D::new([strip(g.s.iter().zip(&g.ground).map(|(&s, &n)| world(n, s)))])
                    .with_colors([Color::from_rgb(60, 60, 60)]),
            )
            .map_err(err)?;
            rec.log(
                ZOOM_GROUND,
                &LineStrips2D::new([strip(g.s.iter().zip(&g.ground).map(|(&s, &n)| mm(s, n)))])
                    .with_colors([Color::from_rgb(60, 60, 60)]),
            )
            .map_err(err)?;
            let x = cl
                .physics_map
                .task_coords(&nalgebra::Vector2::new(p.x, p.y));
            rec.log(
                ZOOM_TOOL,
                &Points2D::new([[(x[1] * 1e3) as f32, ((x[0] - cl.n_contour) * 1e3) as f32]])
                    .with_radii([0.02])
                    .with_colors([blue]),
            )
            .map_err(err)?;
        }
    }
    Ok(())
}

fn blueprint(rec: &RecordingStream, estimates: bool) -> Result<(), RecordError> {
    let mut series: Vec<rerun::blueprint::ContainerLike> = vec![
        TimeSeriesView::new("Position errors e = desired − actual (m)")
            .with_origin("errors")
            .into(),
        TimeSeriesView::new("Grinding forces (N)")
            .with_origin("forces")
            .into(),
        TimeSeriesView::new("Joint torques (N·m)")
            .with_origin("torques")
            .into(),
        TimeSeriesView::new("Mode and contact")
            .with_origin("state")
            .into(),
    ];
    if estimates {
        series.push(
            TimeSeriesView::new("Λm (m³/(s·kgf)) and μ: estimate and plant")
                .with_origin("estimates")
                .into(),
        );
    }
    let bp = Blueprint::new(Horizontal::new([
        Vertical::new([
            Spatial2DView::new("Arm and edge (m)")
                .with_origin("world")
                .into(),
            Spatial2DView::new("Edge, magnified (mm along s, mm along n)")
                .with_origin("edge_mm")
                .into(),
        ])
        .into(),
        Vertical::new(series).into(),
        TextDocumentView::new("Scenario")
            .with_origin("scenario")
            .into(),
    ]));
    bp.send(
        rec,
        BlueprintActivation {
            make_active: true,
            make_default: true,
        },
    )
    .map_err(err)
}
