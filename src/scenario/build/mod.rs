//! From a parsed scenario file to a validated closed loop, solver options and initial state.

mod checks;
mod controller;
mod implementation;
mod overrides;

use std::path::Path;

use nalgebra::Vector2;

use super::schema::*;
use super::ScenarioError;
use crate::error::ModelError;
use crate::model::contour::{
    Contour, Ellipse, EllipseNormalMap, EllipseThesisMap, StraightEdge, TaskMap,
};
use crate::model::edge::{Edge, EdgeComponent, LargeBurr, MeasuredProfile, RandomBurrs, Scallops};
use crate::model::grinding::{
    GrindingParams, MaterialSection, ProcessVariation, Wear, DEFAULT_TRANSITION, KGF,
};
use crate::model::robot::{ElbowBranch, Manipulator, Scara, ScaraParams};
use crate::model::trajectory::{
    ConstantSpeed, EllipseConstantSpeed, EllipseConstantVx, Lspb, LspbLine, Path as PathKind,
    Trajectory,
};
use crate::sim::{ClosedLoop, SolverOptions, STATES};

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as read.
    pub(super) file: ScenarioFile,
    /// Where it came from.
    pub(super) origin: String,
    /// The file's text.
    pub(super) source_text: String,
    /// The directory its relative paths (a robot parameter file, a burr profile) start from.
    pub(super) dir: std::path::PathBuf,
    /// The closed loop.
    pub(super) closed_loop: ClosedLoop,
    /// How to integrate it.
    pub(super) options: SolverOptions,
    /// Initial state.
    pub(super) x0: [f64; STATES],
    /// Statistics window start, s.
    pub(super) transient: f64,
    /// Normal force limit for "time above limit", N.
    pub(super) force_limit: Option<f64>,
}

/// |sin q2| below this counts as a singular configuration (det J_c = l1 l2 sin q2).
const MIN_SIN_Q2: f64 = 0.05;

impl Scenario {
    /// Parses and validates a scenario; relative paths are resolved against `dir`.
    pub fn from_toml(text: &str, origin: &str, dir: &Path) -> Result<Self, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: origin.to_string(),
            message: crate::error::located::describe(text, &e),
        })?;
        let mut sc = Builder { origin, dir }.build(file)?;
        sc.source_text = text.to_string();
        Ok(sc)
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }
}

/// The most `[[edge.burrs]]` entries a scenario may have.
pub const MAX_BURRS: usize = 100;

struct Builder<'a> {
    origin: &'a str,
    dir: &'a Path,
}

impl Builder<'_> {
    fn invalid(&self, field: &str, value: impl std::fmt::Display, rule: &str) -> ScenarioError {
        ScenarioError::invalid(
            self.origin.to_string(),
            field.to_string(),
            value.to_string(),
            rule.to_string(),
        )
    }

    /// A value that breaks a rule, in this file.
    fn in_file(&self, invalid: crate::error::Invalid) -> ScenarioError {
        ScenarioError::Invalid {
            origin: self.origin.to_string(),
            invalid,
        }
    }

    fn section(&self, section: &str) -> impl Fn(ModelError) -> ScenarioError + '_ {
        let section = section.to_string();
        move |e| ScenarioError::in_section(self.origin, &section, e)
    }

    fn positive(&self, field: &str, v: f64) -> Result<f64, ScenarioError> {
        crate::error::require_positive(field, v).map_err(self.section(""))
    }

    fn build(&self, f: ScenarioFile) -> Result<Scenario, ScenarioError> {
        self.name(&f.name)?;
        let duration = self.positive("duration", f.duration)?;
        let arm = self.robot(&f.robot)?;
        let (control_map, physics_map, n_contour, ellipse) = self.contour(&f)?;
        let (path, s0) = self.trajectory(&f.trajectory, ellipse, duration, &physics_map)?;
        let edge = self.edge(&f.edge, s0)?;
        let grinding = self.grinding(&f.grinding)?;
        self.check_stock(&edge, &grinding)?;
        let process = self.process(&f.grinding)?;
        let controller = self.controller(&f.controller, &grinding, &path, &arm)?;
        let adaptation = self.adaptation(&f.controller, &path, f.implementation.is_some())?;
        let mut options = self.solver(&f.solver, duration)?;
        // The controller's integrator states get the tolerance scales it gives them.
        for (scale, state) in options.atol_scale[crate::sim::Z..crate::sim::IMPULSE]
            .iter_mut()
            .zip(controller.states())
        {
            *scale = state.scale;
        }
        let implementation = self.implementation(&f, &arm)?;
        let servo = self.servo(&f.robot, &controller)?;
        let closed_loop = ClosedLoop {
            arm,
            control_map,
            physics_map,
            n_contour,
            edge,
            grinding,
            process,
            path,
            controller,
            friction_compensation: f.robot.friction_compensation,
            friction: f.robot.friction,
            implementation,
            adaptation,
            servo,
        };
        if let Some(i) = &closed_loop.implementation {
            crate::sim::digital::implementation::check_samples(i, duration)
                .map_err(|e| self.in_file(e))?;
        }
        self.check_workspace(&closed_loop, duration)?;
        self.check_friction(&closed_loop)?;
        self.check_inertia_estimation(&closed_loop)?;
        let x0 = self.initial_state(&closed_loop, &f.initial)?;
        let transient = f.outputs.transient;
        if !(transient.is_finite() && (0.0..duration).contains(&transient)) {
            return Err(self.invalid("outputs.transient", transient, "must lie in [0, duration)"));
        }
        let force_limit = match f.outputs.force_limit_kgf {
            Some(v) => Some(self.positive("outputs.force_limit_kgf", v)? * KGF),
            None => closed_loop
                .controller
                .schedule()
                .map(|s| s.rule.force_limit),
        };
        Ok(Scenario {
            origin: self.origin.to_string(),
            source_text: String::new(),
            dir: self.dir.to_path_buf(),
            file: f,
            closed_loop,
            options,
            x0,
            transient,
            force_limit,
        })
    }

    /// The joint servo of `[robot.servo]`; required by a controller that commands joint
    /// positions, refused for one that does not (it would be ignored).
    fn servo(
        &self,
        r: &RobotSpec,
        controller: &crate::control::Controller,
    ) -> Result<Option<crate::model::robot::JointServo>, ScenarioError> {
        let needs = controller.actuation() == crate::control::Actuation::JointServo;
        match (&r.servo, needs) {
            (Some(s), true) => crate::model::robot::JointServo::new(s.kp, s.kd)
                .map(Some)
                .map_err(self.section("robot.servo")),
            (None, false) => Ok(None),
            (None, true) => Err(self.invalid(
                "robot.servo",
                "missing",
                &format!(
                    "the controller `{}` commands joint positions: give the joints' servo",
                    controller.kind()
                ),
            )),
            (Some(_), false) => Err(self.invalid(
                "robot.servo",
                "given",
                &format!(
                    "the controller `{}` commands torques through its own inner loop; only a \
                     controller that commands joint positions drives a servo",
                    controller.kind()
                ),
            )),
        }
    }

    fn robot(&self, r: &RobotSpec) -> Result<Scara, ScenarioError> {
        let params = if r.parameters == "berkeley" {
            ScaraParams::berkeley()
        } else {
            let path = self.dir.join(&r.parameters);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                self.invalid(
                    "robot.parameters",
                    &r.parameters,
                    &format!("cannot read: {e}"),
                )
            })?;
            ScaraParams::from_toml_str(&text, &path.display().to_string())
                .map_err(self.section("robot"))?
        };
        let arm = Scara::new(params);
        // Otherwise (a massless arm) the dynamics (2.31) have no q̈ to solve for.
        let (p1, p2, p3) = arm.p();
        if !Scara::mass_matrix_is_positive_definite(p1, p2, p3) {
            return Err(self.invalid(
                "robot.parameters",
                format!(
                    "{} (p1, p2, p3 = {p1:.6}, {p2:.6}, {p3:.6} kg·m²)",
                    r.parameters
                ),
                "the arm's mass matrix M(q) of (2.31) must be positive definite at every q2 \
                 (p3 > 0 and p2² < p3 (p1 − p3)): its masses and inertias are too small",
            ));
        }
        Ok(arm)
    }

    fn contour(
        &self,
        f: &ScenarioFile,
    ) -> Result<(Contour, Contour, f64, Option<Ellipse>), ScenarioError> {
        match &f.contour {
            ContourSpec::Straight { y0 } => {
                crate::error::require_finite("y0", *y0).map_err(self.section("contour"))?;
                let m = Contour::Straight(StraightEdge { y0: *y0 });
                Ok((m.clone(), m, *y0, None))
            }
            ContourSpec::Ellipse {
                a,
                b,
                g,
                h,
                coordinates,
            } => {
                let e = Ellipse::new(*a, *b, *g, *h).map_err(self.section("contour"))?;
                let x_start =
                    match &f.trajectory {
                        TrajectorySpec::EllipseVx { start, .. }
                        | TrajectorySpec::EllipseSpeed { start, .. } => *start,
                        _ => return Err(self.invalid(
                            "trajectory.kind",
                            "a straight-edge trajectory",
                            "an ellipse contour needs kind = \"ellipse_vx\" or \"ellipse_speed\"",
                        )),
                    };
                let normal =
                    EllipseNormalMap::new(e, x_start).map_err(self.section("trajectory"))?;
                let control = match coordinates {
                    EllipseCoordinates::Normal => Contour::EllipseNormal(normal),
                    EllipseCoordinates::Thesis => {
                        Contour::EllipseThesis(EllipseThesisMap { ellipse: e })
                    }
                };
                Ok((control, Contour::EllipseNormal(normal), 0.0, Some(e)))
            }
        }
    }

    /// The desired path, traversed `time_scale` times as fast as given: Y_d(k t), built by
    /// [`PathKind::retimed`]. Y_d(k t) over the run is Y_d over k times the duration, so the
    /// path as given is checked over that span.
    fn trajectory(
        &self,
        t: &TrajectorySpec,
        ellipse: Option<Ellipse>,
        duration: f64,
        physics: &Contour,
    ) -> Result<(PathKind, f64), ScenarioError> {
        let k = self.positive("trajectory.time_scale", t.time_scale())?;
        let (path, s0) = self.path_as_given(t, ellipse, duration * k, physics)?;
        if k == 1.0 {
            return Ok((path, s0));
        }
        let retimed = path.retimed(k).ok_or_else(|| {
            self.invalid(
                "trajectory.time_scale",
                k,
                "must keep the LSPB's speed k·speed and final time final_time/k finite",
            )
        })?;
        Ok((retimed, s0))
    }

    /// The path as the file gives it, checked over `duration` seconds (the run's, times k).
    fn path_as_given(
        &self,
        t: &TrajectorySpec,
        ellipse: Option<Ellipse>,
        duration: f64,
        physics: &Contour,
    ) -> Result<(PathKind, f64), ScenarioError> {
        let y0 = match physics {
            Contour::Straight(s) => s.y0,
            _ => 0.0,
        };
        let need_straight = |kind: &str| {
            if ellipse.is_some() {
                Err(self.invalid(
                    "trajectory.kind",
                    kind,
                    "a straight-edge trajectory needs contour kind = \"straight\"",
                ))
            } else {
                Ok(())
            }
        };
        match t {
            TrajectorySpec::Constant { start, speed, .. } => {
                need_straight("constant")?;
                crate::error::require_finite("start", *start)
                    .map_err(self.section("trajectory"))?;
                self.positive("trajectory.speed", *speed)?;
                Ok((
                    PathKind::Constant(ConstantSpeed {
                        start: Vector2::new(*start, y0),
                        velocity: Vector2::new(*speed, 0.0),
                    }),
                    *start,
                ))
            }
            TrajectorySpec::Lspb {
                start,
                end,
                speed,
                final_time,
                ..
            } => {
                need_straight("lspb")?;
                let profile = Lspb::new(*start, *end, *speed, *final_time)
                    .map_err(self.section("trajectory"))?;
                Ok((PathKind::Lspb(LspbLine { profile, y0 }), *start))
            }
            TrajectorySpec::EllipseVx { start, vx, .. } => {
                let e = ellipse.ok_or_else(|| {
                    self.invalid(
                        "trajectory.kind",
                        "ellipse_vx",
                        "needs contour kind = \"ellipse\"",
                    )
                })?;
                let p = EllipseConstantVx::new(e, *start, *vx, duration)
                    .map_err(self.section("trajectory"))?;
                Ok((PathKind::EllipseVx(p), 0.0))
            }
            TrajectorySpec::EllipseSpeed { start, speed, .. } => {
                let e = ellipse.ok_or_else(|| {
                    self.invalid(
                        "trajectory.kind",
                        "ellipse_speed",
                        "needs contour kind = \"ellipse\"",
                    )
                })?;
                self.positive("trajectory.speed", *speed)?;
                let map = EllipseNormalMap::new(e, *start).map_err(self.section("trajectory"))?;
                let end = map.theta_at_arc_length(speed * duration);
                if !(end > 0.0 && end < std::f64::consts::PI) {
                    return Err(self.invalid(
                        "trajectory.speed",
                        speed,
                        "the path leaves the ellipse's upper arc within the duration",
                    ));
                }
                Ok((
                    PathKind::EllipseSpeed(EllipseConstantSpeed { map, speed: *speed }),
                    0.0,
                ))
            }
        }
    }

    fn edge(&self, e: &EdgeSpec, s0: f64) -> Result<Edge, ScenarioError> {
        if e.burrs.len() > MAX_BURRS {
            return Err(self.invalid(
                "edge.burrs",
                format!("{} entries", e.burrs.len()),
                &format!(
                    "at most {MAX_BURRS} (each is evaluated at every step; a measured edge \
                     belongs in one `kind = \"profile\"` file, docs/edges.md)"
                ),
            ));
        }
        let mut comps = Vec::new();
        for (i, b) in e.burrs.iter().enumerate() {
            let sec = format!("edge.burrs[{i}]");
            let comp = match b {
                BurrSpec::Random {
                    max_height,
                    frequency,
                    seed,
                    start,
                } => EdgeComponent::Random(
                    RandomBurrs::new(*max_height, *frequency, start.unwrap_or(s0), *seed)
                        .map_err(self.section(&sec))?,
                ),
                BurrSpec::Scallops {
                    period,
                    cusp_height,
                    start,
                } => EdgeComponent::Scallops(
                    Scallops::new(*period, *cusp_height, start.unwrap_or(s0))
                        .map_err(self.section(&sec))?,
                ),
                BurrSpec::Rectangle { start, end, height } => EdgeComponent::Large(
                    LargeBurr::rectangle(*start, *end, *height).map_err(self.section(&sec))?,
                ),
                BurrSpec::Trapezoid {
                    start,
                    plateau_start,
                    plateau_end,
                    end,
                    height,
                } => EdgeComponent::Large(
                    LargeBurr::trapezoid(*start, *plateau_start, *plateau_end, *end, *height)
                        .map_err(self.section(&sec))?,
                ),
                BurrSpec::Profile { file } => EdgeComponent::Measured(
                    MeasuredProfile::from_csv_file(&self.dir.join(file))
                        .map_err(self.section(&sec))?,
                ),
            };
            comps.push(comp);
        }
        Edge::new(e.cut_layer, comps).map_err(self.section("edge"))
    }

    fn grinding(&self, g: &GrindingSpec) -> Result<GrindingParams, ScenarioError> {
        let lambda = match (g.removal_parameter_kgf, g.removal_parameter) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "grinding.removal_parameter",
                    "both removal_parameter and removal_parameter_kgf",
                    "give one of them",
                ))
            }
            (Some(k), None) => self.positive("grinding.removal_parameter_kgf", k)? / KGF,
            (None, Some(n)) => n,
            (None, None) => GrindingParams::thesis().removal_parameter,
        };
        let mut p = GrindingParams::new(g.width, g.wheel_diameter, g.mu, lambda)
            .map_err(self.section("grinding"))?;
        p.law = g.law;
        Ok(p)
    }

    /// The process' variation: `[grinding.wear]` and `[[grinding.sections]]`.
    fn process(&self, g: &GrindingSpec) -> Result<ProcessVariation, ScenarioError> {
        let wear = g.wear.map(|w| match w {
            WearSpec::Linear { rate, floor } => Wear::Linear { rate, floor },
            WearSpec::Exponential {
                time_constant,
                floor,
            } => Wear::Exponential {
                time_constant,
                floor,
            },
        });
        let sections = g
            .sections
            .iter()
            .map(|s| MaterialSection {
                start: s.start,
                end: s.end,
                removal_factor: s.removal_factor,
                mu: s.mu,
                transition: s.transition.unwrap_or(DEFAULT_TRANSITION),
            })
            .collect();
        ProcessVariation::new(wear, sections).map_err(self.section("grinding"))
    }

    fn solver(&self, s: &SolverSpec, duration: f64) -> Result<SolverOptions, ScenarioError> {
        self.checked_options(s.method, s.rtol, duration, s.output_interval)
    }

    /// `SolverOptions::new`, its error named in the file: `duration` at the top level, the
    /// rest in `[solver]`.
    fn checked_options(
        &self,
        method: crate::sim::Method,
        rtol: f64,
        duration: f64,
        output_interval: f64,
    ) -> Result<SolverOptions, ScenarioError> {
        SolverOptions::new(method, rtol, duration, output_interval).map_err(|e| {
            let section = if e.field == "duration" { "" } else { "solver" };
            self.in_file(e.within(section))
        })
    }

    /// At rest at the path's start on the desired contour, or `clearance` outside the edge.
    fn initial_state(
        &self,
        cl: &ClosedLoop,
        init: &InitialSpec,
    ) -> Result<[f64; STATES], ScenarioError> {
        let mut y = cl.path.sample(0.0).pos;
        if let Some(c) = init.clearance_from_edge {
            let c = self.positive("initial.clearance_from_edge", c)?;
            let x = cl.physics_map.task_coords(&y);
            let surface = cl.edge.surface(cl.n_contour, x[1]);
            let (n_hat, _) = cl.physics_map.frame(&y);
            y += n_hat * (surface - c - x[0]);
        }
        let q = cl
            .arm
            .inverse_kinematics(&y, ElbowBranch::Positive)
            .ok_or_else(|| {
                let at = format!("({:.4}, {:.4}) m", y[0], y[1]);
                match init.clearance_from_edge {
                    Some(c) => self.invalid(
                        "initial.clearance_from_edge",
                        crate::number::Num(c),
                        &format!(
                            "puts the start point at {at}, out of the arm's reach (the clearance \
                             is the start's distance outside the edge along its normal, m)"
                        ),
                    ),
                    None => self.invalid(
                        "trajectory",
                        at,
                        "the path's start point is out of the arm's reach",
                    ),
                }
            })?;
        Ok(ClosedLoop::rest_state(q))
    }
}
