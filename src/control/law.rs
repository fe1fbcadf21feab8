//! The extension point: what a controller is. A controller is one file in control/ that
//! implements [`Law`] (its law, its gains by name with units, its integrator states, its
//! scenario table) and one line in `registry.rs`; the scenario schema and builder, the gain
//! searches and the stability assessment find it there (docs/controllers.md, "Adding a
//! controller").

use nalgebra::Vector2;
use serde::de::DeserializeOwned;

use super::{Gain, GainKind, GainSchedule, Measurement, Reference, INTEGRATORS};
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::model::grinding::{GrindingParams, KGF};
use crate::model::scalar::Scalar;
use crate::model::trajectory::Path;

/// One integrator state of a controller: its name in the linearisation's reports, its unit and
/// the absolute-tolerance scale the continuous solver gives it (absolute tolerance = rtol ×
/// scale, in `unit`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub scale: f64,
}

/// The integrator states of the thesis' controllers, z = [∫e_pn, ∫e_pt, ∫e_fn, ∫e_ft] of
/// (3.21); the impedance laws leave them at rest.
pub const PF_STATES: [StateInfo; INTEGRATORS] = [
    StateInfo {
        name: "int_e_pn",
        unit: "m·s",
        scale: 1e-5,
    },
    StateInfo {
        name: "int_e_pt",
        unit: "m·s",
        scale: 1e-5,
    },
    StateInfo {
        name: "int_e_fn",
        unit: "N·s",
        scale: 1e-2,
    },
    StateInfo {
        name: "int_e_ft",
        unit: "N·s",
        scale: 1e-2,
    },
];

/// How a controller's output u reaches the joints (`sim::ClosedLoop::command`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actuation {
    /// u is the task acceleration v (m/s²) of the computed-torque inner loop (3.4):
    /// τ = M̂ J⁻¹ (v − J̇ q̇) + Ĉ q̇ + F̂_s + Jᵀ F.
    ComputedTorque,
    /// u is a force (N) in the controller's task coordinates, applied through the transposed
    /// task Jacobian with the model's Coriolis and friction compensation and nothing else:
    /// τ = Jᵀ u + Ĉ q̇ + F̂_s (Franka's Cartesian impedance, docs/controllers.md).
    JacobianTranspose,
    /// u is a joint position command q_c (rad), with the velocity command q̇_c of
    /// [`Law::joint_velocity_command`], for the arm's joint servo (`model::robot::JointServo`):
    /// τ = K_p (q_c − q) + K_d (q̇_c − q̇) + F̂_s, a position-controlled arm (FZI's controllers).
    JointServo,
}

/// What a controller's table may need besides itself: the plant's grinding parameters (b, μ)
/// and the desired path, for a force set-point planned from them, and the arm (its link
/// lengths, for a law with a virtual model of it).
#[derive(Debug, Clone, Copy)]
pub struct Setting<'a> {
    pub grinding: &'a GrindingParams,
    pub path: &'a Path,
    pub arm: &'a crate::model::robot::Scara,
}

/// A controller: an outer loop that, from reference, measurement and its integrator states z,
/// chooses the task acceleration v (3.5) for the computed-torque inner loop (3.4) and the rates
/// ż. Every method is plain data in, plain data out; `command` is generic over the scalar so
/// that the closed loop can be linearised with dual numbers.
pub trait Law: Clone + PartialEq + std::fmt::Debug + Sized {
    /// The scenario's `[controller]` table (without its `kind`), read by serde; every table
    /// rejects unknown keys.
    type Table: DeserializeOwned + Clone + std::fmt::Debug;

    /// Names of the controller's modes; the mode index selects one.
    const MODES: &'static [&'static str];

    /// Its integrator states, in the order of z.
    const STATES: [StateInfo; INTEGRATORS];

    /// Its gain matrices, each diagonal (normal, tangential).
    const GAINS: &'static [GainKind];

    /// How its output reaches the joints: a task acceleration for the computed-torque inner
    /// loop (3.4), the thesis' (the default), or a task force through Jᵀ.
    const ACTUATION: Actuation = Actuation::ComputedTorque;

    /// The controller a table describes, every value checked; an error names the field within
    /// the table (`mass[0]`), its value and the rule.
    fn from_table(table: &Self::Table, at: &Setting) -> Result<Self, ModelError>;

    /// The output u in mode `mode` and ż: u = v (m/s²) for [`Actuation::ComputedTorque`], the
    /// task force (N) for [`Actuation::JacobianTranspose`].
    fn command<T: Scalar>(
        &self,
        mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]);

    /// The entry of gain `gain` in mode `mode`, mutable; `None` if the controller has no such
    /// gain.
    fn gain_mut(&mut self, mode: usize, gain: Gain) -> Option<&mut f64>;

    /// Whether a gain acts on the loop (a hybrid impedance's K_d on a force-controlled axis does
    /// not); every gain by default.
    fn acts(&self, _gain: Gain) -> bool {
        true
    }

    /// The same controller with its desired force F_d (N) replaced (an adaptive plan's); the
    /// controller unchanged if it has none.
    fn with_desired_force(&self, _fd: Vector2<f64>) -> Self {
        self.clone()
    }

    /// The desired force F_d (N, normal and tangential) of mode `mode`: (3.14), (3.19),
    /// (3.21)'s; zero for a law without one.
    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        Vector2::zeros()
    }

    /// The integrator state that absorbs a change of v on axis `axis` in mode `mode`, and
    /// ∂v_axis/∂z there: how a gain search keeps the operating point when it scales a gain
    /// (`analysis::stability::assess::gains::rebalanced`). `None`: no integrator on that axis.
    fn absorber(&self, _mode: usize, _axis: usize) -> Option<(usize, f64)> {
        None
    }

    /// The integrator states after one sample of period T (s) of a digital implementation,
    /// from z and the rates ż at the sample. Default the rectangle rule z + T ż; a controller
    /// that integrates otherwise (semi-implicit Euler) says so. It must be linear in (z, ż) and
    /// tend to the continuous law as T → 0.
    fn step<T: Scalar>(
        &self,
        z: &[T; INTEGRATORS],
        zdot: &[T; INTEGRATORS],
        period: f64,
    ) -> [T; INTEGRATORS] {
        std::array::from_fn(|i| z[i] + crate::model::scalar::c::<T>(period) * zdot[i])
    }

    /// The gain's key in the scenario's `[controller]` table, as a dotted path below it
    /// (`mass[0]`; `force.kfi[1]` for a controller with one table per mode): where `deburr tune`
    /// writes a tuned value. `None`: the table holds no such entry (a gain the controller derives,
    /// or one the table gives once for both axes). Default: the matrix's name and the axis, under
    /// the mode's name when the law has several modes.
    fn gain_key(mode: usize, gain: Gain) -> Option<String> {
        let entry = format!("{}[{}]", gain.kind.name(), gain.axis);
        Some(if Self::MODES.len() > 1 {
            format!("{}.{entry}", Self::MODES[mode])
        } else {
            entry
        })
    }

    /// The same controller with its force integrators' anti-windup bleed of time constant τ (s)
    /// (docs/controllers.md, "Anti-windup"); `None` for a law without force integrators.
    fn with_anti_windup(&self, _tau: f64) -> Option<Self> {
        None
    }

    /// Where the scenario's `[controller]` table holds the anti-windup's τ, one key per gain
    /// mode; empty for a law without it.
    fn anti_windup_keys() -> &'static [&'static str] {
        &[]
    }

    /// A gain schedule's switching rule, for a controller that switches modes.
    fn schedule(&self) -> Option<&GainSchedule> {
        None
    }

    /// The joint velocity command q̇_c (rad/s) beside the position command u of a law with
    /// [`Actuation::JointServo`], from the same inputs as `command`; zero by default.
    fn joint_velocity_command<T: Scalar>(
        &self,
        _mode: usize,
        _r: &Reference<T>,
        _m: &Measurement<T>,
        _z: &[T; INTEGRATORS],
    ) -> Vector2<T> {
        Vector2::zeros()
    }

    /// How this controller's output reaches the joints: [`Law::ACTUATION`] unless its table
    /// chooses (the admittance's `output`).
    fn actuation(&self) -> Actuation {
        Self::ACTUATION
    }

    /// The coefficient α ∈ (0, 1] of an exponential smoothing of the force reading that the
    /// controller applies at each of its samples, F_f,k = α F_k + (1 − α) F_f,k−1 (ros2_control's
    /// `ft_sensor.filter_coefficient`), applied by the digital loop; `None`, none. It is the
    /// backward-Euler form of a first-order low-pass of time constant T (1 − α)/α, so it has no
    /// continuous form: as T → 0 it passes the reading unchanged.
    fn force_filter(&self) -> Option<f64> {
        None
    }

    /// The most the commanded torque may change from one sample to the next, N·m per sample
    /// (Franka's `saturateTorqueRate`), applied by the digital loop; `None`, no limit. It has
    /// no continuous form: as T → 0 the rate it allows grows without bound.
    fn torque_step_limit(&self) -> Option<f64> {
        None
    }

    /// The table's online adaptation of a planned set-point, if it has one (docs/adaptive.md).
    fn adaptation(_table: &Self::Table) -> Option<(&AdaptationTable, Option<&ForcePlanTable>)> {
        None
    }
}

/// F_d planned as simulation 2 plans it, from (2.6) and (2.15) at steady traverse:
/// F_d = [b v d/Λm, μ b v d/Λm], with the depth of cut d (m), the wheel the controller assumes
/// (Λm in m³/(s·kgf), which may differ from the plant's: an unknown wheel) and the traverse speed
/// v (m/s; default the trajectory's speed). b and μ are the scenario's.
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcePlanTable {
    pub depth_of_cut: f64,
    pub removal_parameter_kgf: f64,
    pub speed: Option<f64>,
}

/// The force plan adapted online (docs/adaptive.md): the stock's nominal surface `stock` (m
/// beyond the desired contour: h_c plus the burrs' mean height) and the estimator's forgetting
/// time constant (s, default 1).
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptationTable {
    pub stock: f64,
    pub forgetting: Option<f64>,
    /// The most normal force the plan may ask for, kgf.
    pub force_limit_kgf: Option<f64>,
}

impl ForcePlanTable {
    /// F_d = [b v d/Λm, μ b v d/Λm] (N) with the plant's b and μ; v is the plan's speed or the
    /// path's at t = 0⁺ (its cruise speed for an LSPB). Fields named within the plan.
    pub fn force(&self, at: &Setting) -> Result<Vector2<f64>, ModelError> {
        let d = require_positive("depth_of_cut", self.depth_of_cut)?;
        let lambda = require_positive("removal_parameter_kgf", self.removal_parameter_kgf)? / KGF;
        let v = match self.speed {
            Some(v) => require_positive("speed", v)?,
            None => at.path.cruise_speed(),
        };
        let f_n = super::planned_normal_force(at.grinding.width, v, d, lambda);
        Ok(Vector2::new(f_n, at.grinding.mu * f_n))
    }
}

/// A diagonal gain pair from a table, each entry finite and > 0 (`positive`) or ≥ 0; an error
/// names `field[i]`.
pub fn pair(field: &str, v: [f64; 2], positive: bool) -> Result<Vector2<f64>, ModelError> {
    for (i, x) in v.iter().enumerate() {
        let f = format!("{field}[{i}]");
        if positive {
            require_positive(&f, *x)?;
        } else {
            require_non_negative(&f, *x)?;
        }
    }
    Ok(Vector2::from(v))
}

/// A force pair given in kgf (`{field}_kgf`) or in N (`{field}`), at most one of them, finite;
/// zero if neither is given.
pub fn force_pair(
    field: &str,
    kgf: Option<[f64; 2]>,
    newton: Option<[f64; 2]>,
) -> Result<Vector2<f64>, ModelError> {
    let v = match (kgf, newton) {
        (Some(_), Some(_)) => {
            return Err(ModelError::invalid(
                field,
                "both _kgf and N values",
                "give one of them",
            ))
        }
        (Some(k), None) => Vector2::new(k[0] * KGF, k[1] * KGF),
        (None, Some(n)) => Vector2::from(n),
        (None, None) => Vector2::zeros(),
    };
    if !v.iter().all(|x| x.is_finite()) {
        return Err(ModelError::invalid(
            field,
            format!("{v:?}"),
            "must be finite",
        ));
    }
    Ok(v)
}

/// A desired force given (kgf or N) or planned ([`ForcePlanTable`]), not both.
pub fn desired_force(
    kgf: Option<[f64; 2]>,
    newton: Option<[f64; 2]>,
    plan: Option<&ForcePlanTable>,
    at: &Setting,
) -> Result<Vector2<f64>, ModelError> {
    match plan {
        None => force_pair("desired_force", kgf, newton),
        Some(plan) => {
            if kgf.is_some() || newton.is_some() {
                return Err(ModelError::invalid(
                    "desired_force_plan",
                    "a plan and a desired force",
                    "give one of them",
                ));
            }
            plan.force(at).map_err(|e| e.within("desired_force_plan"))
        }
    }
}
