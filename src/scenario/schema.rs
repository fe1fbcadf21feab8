//! The scenario file's TOML schema, read with serde. Every table rejects unknown keys.
//! Units are SI unless a field's name says otherwise (`_kgf`: kilogram-force, docs/conventions.md).

use serde::Deserialize;

use super::tagged;

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name, e.g. "sim5".
    pub name: String,
    /// One-line description.
    pub title: String,
    /// Total simulated time, s.
    pub duration: f64,
    #[serde(default)]
    pub robot: RobotSpec,
    #[serde(deserialize_with = "tagged::one")]
    pub contour: ContourSpec,
    pub edge: EdgeSpec,
    #[serde(default)]
    pub grinding: GrindingSpec,
    #[serde(deserialize_with = "tagged::one")]
    pub trajectory: TrajectorySpec,
    #[serde(default)]
    pub initial: InitialSpec,
    #[serde(deserialize_with = "tagged::one")]
    pub controller: crate::control::ControllerTable,
    #[serde(default)]
    pub solver: SolverSpec,
    /// How the controller is implemented (docs/deployment.md); absent, the thesis' ideal loop.
    pub implementation: Option<ImplementationSpec>,
    #[serde(default)]
    pub outputs: OutputSpec,
}

/// The real implementation of the controller: every part optional.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImplementationSpec {
    /// Sample period T of the digital controller, s (zero-order hold). Absent: continuous
    /// control, which admits only `model_error`.
    pub sample_period: Option<f64>,
    /// Computation delay, 0 or 1 samples.
    #[serde(default)]
    pub delay_samples: usize,
    /// Encoder counts per revolution quantising the measured joint angles.
    pub encoder_counts_per_rev: Option<u64>,
    pub force_sensor: Option<ForceSensorSpec>,
    pub noise: Option<NoiseSpec>,
    pub model_error: Option<ModelErrorSpec>,
    pub wrist: Option<WristSpec>,
    pub inertia_estimation: Option<InertiaEstimationSpec>,
}

/// The inner loop's online estimation of p1…p3 and the friction magnitudes
/// (docs/controllers.md, "Inertial adaptation"); every key optional, its default in
/// [`InertiaEstimationSpec::default`].
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InertiaEstimationSpec {
    /// Cut-off of the regression's low-pass, Hz.
    pub filter_hz: f64,
    /// Forgetting time constant, s (none: the constants do not change in a run).
    pub forgetting: Option<f64>,
    /// The prior's standard deviation relative to the model's values.
    pub prior_relative: f64,
    /// The filtered torque residual's standard deviation, N·m.
    pub torque_noise: f64,
    /// The slowest joint speed a sample is used at, rad/s.
    pub min_speed: f64,
    /// How many prior standard deviations an estimate may move.
    pub bound: f64,
}

impl Default for InertiaEstimationSpec {
    /// 2 Hz, no forgetting, the prior σ the model's values, 0.5 N·m, 1 mrad/s, 3 σ.
    fn default() -> Self {
        InertiaEstimationSpec {
            filter_hz: 2.0,
            forgetting: None,
            prior_relative: 1.0,
            torque_noise: 0.5,
            min_speed: 1e-3,
            bound: 3.0,
        }
    }
}

/// A compliant wrist (tool holder) between the flange and the wheel.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WristSpec {
    /// Stiffness k_w, N/m (isotropic in the plane).
    pub stiffness: f64,
    /// Damping b_w, N·s/m.
    #[serde(default)]
    pub damping: f64,
    /// Mass of the wheel and the holder's moving part, kg.
    pub mass: f64,
}

/// The force sensor's low-pass.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceSensorSpec {
    /// 1 or 2.
    pub order: u32,
    /// Cut-off (first order) or natural frequency (second order), Hz.
    pub cutoff_hz: f64,
    /// Damping ratio ζ (second order only).
    pub damping: Option<f64>,
}

/// Gaussian white measurement noise, one draw per sample.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// N, per direction of the controller's frame.
    #[serde(default)]
    pub force_std: f64,
    /// rad, per joint.
    #[serde(default)]
    pub q_std: f64,
    /// rad/s, per joint.
    #[serde(default)]
    pub qd_std: f64,
    #[serde(default = "one")]
    pub seed: u64,
}

/// The inner loop's own arm model: another parameter file and/or relative errors.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelErrorSpec {
    /// A robot parameter file (relative to the scenario file) the controller believes in.
    pub parameters: Option<String>,
    /// Relative errors of p̂1, p̂2, p̂3 (0.05 = 5 % too large).
    #[serde(default)]
    pub p1: f64,
    #[serde(default)]
    pub p2: f64,
    #[serde(default)]
    pub p3: f64,
    /// Relative error of the friction magnitudes th1, th2.
    #[serde(default)]
    pub friction: f64,
    /// The model's payload mass minus the plant's, kg.
    #[serde(default)]
    pub payload_kg: f64,
}

/// The arm.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// "berkeley" or a parameter file's path (relative to the scenario file).
    #[serde(default = "berkeley")]
    pub parameters: String,
    /// Compensate kinetic friction in the inner loop.
    #[serde(default = "yes")]
    pub friction_compensation: bool,
    /// The joints' friction, the same in the continuous and the digital loop: "thesis"
    /// (default; cancelled exactly by the inner loop, no joint sticks) or "stick_slip"
    /// (Coulomb friction with stiction; docs/deployment.md, "Friction").
    #[serde(default)]
    pub friction: crate::model::robot::FrictionModel,
    /// The joints' position servo, for a controller that commands joint positions
    /// (docs/controllers.md, "Joint servo").
    pub servo: Option<ServoSpec>,
}

/// `[robot.servo]`: a PD position loop per joint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// k_p per joint, N·m/rad.
    pub kp: [f64; 2],
    /// k_d per joint, N·m·s/rad.
    pub kd: [f64; 2],
}

impl Default for RobotSpec {
    fn default() -> Self {
        RobotSpec {
            parameters: berkeley(),
            friction_compensation: true,
            friction: Default::default(),
            servo: None,
        }
    }
}

fn berkeley() -> String {
    "berkeley".to_string()
}
fn yes() -> bool {
    true
}

/// The desired contour and the controller's task coordinates.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum ContourSpec {
    /// y = y0, material at larger y.
    Straight { y0: f64 },
    /// The ellipse (2.35), upper arc, material outside.
    Ellipse {
        a: f64,
        b: f64,
        g: f64,
        h: f64,
        /// "normal" (distance along the normal, arc length; default) or "thesis" ((2.36)–(2.42)).
        #[serde(default)]
        coordinates: EllipseCoordinates,
    },
}

/// Which task coordinates the controller uses on the ellipse.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EllipseCoordinates {
    #[default]
    Normal,
    Thesis,
}

/// The rough edge.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeSpec {
    /// Desired cut h_c, m.
    pub cut_layer: f64,
    #[serde(default, deserialize_with = "tagged::many")]
    pub burrs: Vec<BurrSpec>,
}

/// One burr component.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum BurrSpec {
    /// Random half-sine burrs; `start` defaults to the trajectory's start.
    Random {
        max_height: f64,
        frequency: f64,
        #[serde(default = "one")]
        seed: u64,
        start: Option<f64>,
    },
    /// Circular scallops; `start` (a valley) defaults to the trajectory's start.
    Scallops {
        period: f64,
        cusp_height: f64,
        start: Option<f64>,
    },
    /// A rectangular burr.
    Rectangle { start: f64, end: f64, height: f64 },
    /// A trapezoidal burr.
    Trapezoid {
        start: f64,
        plateau_start: f64,
        plateau_end: f64,
        end: f64,
        height: f64,
    },
    /// A measured profile (CSV of s, height), path relative to the scenario file.
    Profile { file: String },
}

fn one() -> u64 {
    1
}

/// The grinding process; defaults are the thesis' values.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrindingSpec {
    /// b, m.
    #[serde(default = "width")]
    pub width: f64,
    /// D, m.
    #[serde(default = "diameter")]
    pub wheel_diameter: f64,
    /// μ.
    #[serde(default = "mu")]
    pub mu: f64,
    /// Λm in m³/(s·kgf) (the thesis' unit, per second: docs/conventions.md).
    pub removal_parameter_kgf: Option<f64>,
    /// Λm in m³/(s·N).
    pub removal_parameter: Option<f64>,
    /// The force law's contact arc: "thesis" (default) or "exact_arc" (docs/model-variants.md).
    #[serde(default)]
    pub law: crate::model::grinding::ForceLaw,
    /// The wheel wearing along the run (Λm falling in time); none by default.
    #[serde(default, deserialize_with = "tagged::optional")]
    pub wear: Option<WearSpec>,
    /// Sections of other material along the edge.
    #[serde(default)]
    pub sections: Vec<SectionSpec>,
}

/// Wheel wear in time: the fraction of the fresh wheel's Λm left (docs/scenarios.md).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum WearSpec {
    /// max(1 − rate·t, floor): `rate` in 1/s.
    Linear { rate: f64, floor: f64 },
    /// floor + (1 − floor)·exp(−t/time_constant): `time_constant` in s.
    Exponential { time_constant: f64, floor: f64 },
}

/// A section from `start` to `end` (m along the edge) of other material: Λm × `removal_factor`,
/// and μ there if given, blended in over `transition` (m, default 5 mm, the wheel's contact
/// length) centred on each end.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    pub start: f64,
    pub end: f64,
    pub removal_factor: f64,
    pub mu: Option<f64>,
    pub transition: Option<f64>,
}

impl Default for GrindingSpec {
    fn default() -> Self {
        GrindingSpec {
            width: width(),
            wheel_diameter: diameter(),
            mu: mu(),
            removal_parameter_kgf: None,
            removal_parameter: None,
            law: Default::default(),
            wear: None,
            sections: Vec::new(),
        }
    }
}

fn width() -> f64 {
    0.010
}
fn diameter() -> f64 {
    0.0508
}
fn mu() -> f64 {
    0.7
}

/// The desired motion.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TrajectorySpec {
    /// Constant speed along +x on the straight edge from (start, y0).
    Constant {
        start: f64,
        speed: f64,
        #[serde(default = "unit_scale")]
        time_scale: f64,
    },
    /// LSPB (4.1) from `start` to `end` in `final_time` at cruise `speed`.
    Lspb {
        start: f64,
        end: f64,
        speed: f64,
        final_time: f64,
        #[serde(default = "unit_scale")]
        time_scale: f64,
    },
    /// The ellipse's upper arc from x = `start` at constant V_x = `vx` (the thesis' choice).
    EllipseVx {
        start: f64,
        vx: f64,
        #[serde(default = "unit_scale")]
        time_scale: f64,
    },
    /// The ellipse's upper arc from x = `start` at constant speed along the arc.
    EllipseSpeed {
        start: f64,
        speed: f64,
        #[serde(default = "unit_scale")]
        time_scale: f64,
    },
}

fn unit_scale() -> f64 {
    1.0
}

impl TrajectorySpec {
    /// `time_scale` k (default 1): the path is traversed k times as fast, Y_d(k t), so every
    /// speed is k times the one given and an LSPB's final time 1/k times (docs/scenarios.md).
    pub fn time_scale(&self) -> f64 {
        match *self {
            TrajectorySpec::Constant { time_scale, .. }
            | TrajectorySpec::Lspb { time_scale, .. }
            | TrajectorySpec::EllipseVx { time_scale, .. }
            | TrajectorySpec::EllipseSpeed { time_scale, .. } => time_scale,
        }
    }
}

/// The initial state: at rest, on the desired contour unless offset.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Start this far outside the rough edge's surface at the start point (m, > 0), instead of
    /// on the desired contour (`sim4-approach`: 1 mm).
    pub clearance_from_edge: Option<f64>,
}

/// Integration.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    #[serde(default = "method")]
    pub method: crate::sim::Method,
    #[serde(default = "rtol")]
    pub rtol: f64,
    /// Output interval, s.
    #[serde(default = "interval")]
    pub output_interval: f64,
    /// Zero-order hold period of the controller, s (continuous control if absent).
    pub sample_period: Option<f64>,
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            method: method(),
            rtol: rtol(),
            output_interval: interval(),
            sample_period: None,
        }
    }
}

fn method() -> crate::sim::Method {
    crate::sim::Method::Dopri5
}
fn rtol() -> f64 {
    1e-6
}
fn interval() -> f64 {
    1e-3
}

/// What the summary reports.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Statistics are taken after this time, s.
    #[serde(default = "transient")]
    pub transient: f64,
    /// The normal force limit the summary measures time above, kgf.
    pub force_limit_kgf: Option<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            transient: transient(),
            force_limit_kgf: None,
        }
    }
}

fn transient() -> f64 {
    1.0
}
