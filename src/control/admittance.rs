//! Admittance control as ros2_control's `admittance_controller` computes it
//! (ros-controls/ros2_controllers, `admittance_controller/include/admittance_controller/
//! admittance_rule_impl.hpp`, `calculate_admittance_rule`), on the thesis' computed-torque
//! inner loop through a task-space position servo (docs/controllers.md, "Admittance").

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{self, Actuation, Law, Setting, StateInfo};
use super::{Gain, GainKind, Measurement, Reference, INTEGRATORS};
use crate::error::{require_non_negative, ModelError};
use crate::model::scalar::{c, Scalar};

/// Per task axis i ∈ {n, t}, the admittance M ẍ_a + D ẋ_a + K (x − x_r) = s (F_ext − F_ref),
/// with F_ext = −F the force the environment exerts on the tool (F is the force on the
/// environment, docs/conventions.md), so that
///
/// a_i = [−s_i (F_i − F_d,i) − D_i w_i − K_i (x_i − x_r,i)] / M_i − c_v,i w_i,
///
/// D_i = 2 ζ_i √(M_i K_i) (so D = 0 where K = 0, as ros2_control has it), s_i = 1 on a selected
/// axis and 0 elsewhere, x the measured position, x_r the reference and c_v the velocity
/// damping (ros2_control's `joint_damping`, applied there in joint space, here on the task
/// axis). States z = [p_n, p_t, w_n, w_t]: the admittance offset p (m) and its rate w (m/s),
/// ż = [w, a]. The offset reference x_c = x_r + p, ẋ_c = ẋ_r + w, ẍ_c = ẍ_r + a goes, by
/// [`AdmittanceOutput`], to a task-space position servo v = ẍ_c + k_p (x_c − x) + k_d (ẋ_c − ẋ)
/// on the computed-torque loop (3.5), or, as ros2_control sends it, as a joint position and
/// velocity reference to the arm's joint servo. The force F the law reads is, in the digital
/// loop, the reading after ros2_control's exponential smoothing ([`Law::force_filter`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Admittance {
    /// M, kg.
    pub mass: Vector2<f64>,
    /// ζ, dimensionless.
    pub damping_ratio: Vector2<f64>,
    /// K, N/m.
    pub stiffness: Vector2<f64>,
    /// c_v, 1/s.
    pub velocity_damping: Vector2<f64>,
    /// s: true where the measured force enters.
    pub selected_axes: [bool; 2],
    /// F_d, N (the force the tool should exert, the wrench reference's negative).
    pub desired_force: Vector2<f64>,
    /// The position servo's k_p (1/s²) and k_d (1/s).
    pub servo_kp: Vector2<f64>,
    pub servo_kd: Vector2<f64>,
    /// Where the offset reference goes.
    pub output: AdmittanceOutput,
    /// α of the force reading's exponential smoothing at each sample, in (0, 1]; 1, none.
    pub filter_coefficient: f64,
}

/// Where the admittance's offset reference x_c goes (`output` in the table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AdmittanceOutput {
    /// A task-space PD (`servo_kp`, `servo_kd`) on the thesis' computed-torque inner loop
    /// (3.5), (3.4) (the default).
    ComputedTorque,
    /// ros2_control's: a joint position and velocity reference, q_c = q + J⁻¹ (x_c − x),
    /// q̇_c = J⁻¹ ẋ_c, for the arm's joint servo (`[robot.servo]`, docs/controllers.md, "Joint
    /// servo").
    JointServo,
}

/// `kind = "admittance"`: ros2_control's admittance parameters on the two task axes (n, t),
/// with their defaults where ros2_control has one.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdmittanceTable {
    /// `admittance.mass`, kg (ros2_control's bounds: 1e-4 to 1e6).
    pub mass: [f64; 2],
    /// `admittance.damping_ratio` ζ = D / (2 √(M K)).
    pub damping_ratio: [f64; 2],
    /// `admittance.stiffness`, N/m.
    pub stiffness: [f64; 2],
    /// `admittance.selected_axes`.
    #[serde(default = "both")]
    pub selected_axes: [bool; 2],
    /// `admittance.joint_damping`, here on the task axes, 1/s (ros2_control's default 5).
    #[serde(default = "joint_damping")]
    pub velocity_damping: f64,
    pub desired_force_kgf: Option<[f64; 2]>,
    pub desired_force: Option<[f64; 2]>,
    /// The position servo under the admittance, 1/s² and 1/s (default: simulation 5's
    /// position loop, 400 and 40, critically damped at 20 rad/s).
    #[serde(default = "servo_kp")]
    pub servo_kp: [f64; 2],
    #[serde(default = "servo_kd")]
    pub servo_kd: [f64; 2],
    /// `output`: "computed_torque" (default) or "joint_servo" (ros2_control's).
    #[serde(default = "computed_torque")]
    pub output: AdmittanceOutput,
    /// `ft_sensor.filter_coefficient` α, in (0, 1] (ros2_control's default 0.05; 1, no filter).
    #[serde(default = "filter_coefficient")]
    pub filter_coefficient: f64,
}

fn computed_torque() -> AdmittanceOutput {
    AdmittanceOutput::ComputedTorque
}
fn filter_coefficient() -> f64 {
    0.05
}

fn both() -> [bool; 2] {
    [true, true]
}
fn joint_damping() -> f64 {
    5.0
}
fn servo_kp() -> [f64; 2] {
    [400.0, 400.0]
}
fn servo_kd() -> [f64; 2] {
    [40.0, 40.0]
}

/// ros2_control's bounds on `admittance.mass`, kg.
const MASS_BOUNDS: (f64, f64) = (1e-4, 1e6);

impl Admittance {
    /// M, kg.
    pub const MASS: GainKind = GainKind::new("mass", "kg");
    /// ζ.
    pub const DAMPING_RATIO: GainKind = GainKind::new("damping_ratio", "1");
    /// K, N/m.
    pub const STIFFNESS: GainKind = GainKind::new("stiffness", "N/m");
    /// c_v, 1/s.
    pub const VELOCITY_DAMPING: GainKind = GainKind::new("velocity_damping", "1/s");
    /// The servo's k_p, 1/s².
    pub const SERVO_KP: GainKind = GainKind::new("servo_kp", "1/s²");
    /// The servo's k_d, 1/s.
    pub const SERVO_KD: GainKind = GainKind::new("servo_kd", "1/s");

    /// D_i = 2 ζ_i √(M_i K_i), N·s/m.
    pub fn damping(&self) -> Vector2<f64> {
        Vector2::from_fn(|i, _| {
            2.0 * self.damping_ratio[i] * (self.mass[i] * self.stiffness[i]).sqrt()
        })
    }

    /// The joint commands of [`AdmittanceOutput::JointServo`]: q_c = q + J⁻¹ (x_c − x) (rad),
    /// the first Newton step of the inverse kinematics of x_c = x_r + p from the measured q, and
    /// q̇_c = J⁻¹ (ẋ_r + w) (rad/s), with J = ∂X/∂q the task Jacobian at the measured q (m/rad).
    /// **Reading:** ros2_control integrates the offset in joint space and adds it to the
    /// reference's joint positions; to first order in the offset the two agree, and at rest
    /// (x = x_c) q_c = q exactly.
    pub fn joint_commands<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, Vector2<T>) {
        // J is regular wherever the path is (the scenario's workspace check keeps it off the
        // arm's singularity); a singular J commands no offset (q_c = q, q̇_c = 0).
        let j_inv = m.j.try_inverse().unwrap_or_else(nalgebra::Matrix2::zeros);
        let dx = Vector2::new(r.x[0] + z[0] - m.x[0], r.x[1] + z[1] - m.x[1]);
        let xd_c = Vector2::new(r.xd[0] + z[2], r.xd[1] + z[3]);
        (m.q + j_inv * dx, j_inv * xd_c)
    }

    /// The admittance's acceleration a (m/s²) from the reference, the measurement and the
    /// states z = [p, w].
    pub fn acceleration<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> Vector2<T> {
        let fd = r.desired_force(&self.desired_force);
        let d = self.damping();
        Vector2::from_fn(|i, _| {
            let w = z[2 + i];
            let force = if self.selected_axes[i] {
                -(m.f[i] - fd[i])
            } else {
                T::zero()
            };
            (force - c::<T>(d[i]) * w - c::<T>(self.stiffness[i]) * (m.x[i] - r.x[i]))
                / c(self.mass[i])
                - c::<T>(self.velocity_damping[i]) * w
        })
    }
}

impl Law for Admittance {
    type Table = AdmittanceTable;
    const MODES: &'static [&'static str] = &["admittance"];
    const STATES: [StateInfo; INTEGRATORS] = [
        StateInfo {
            name: "p_an",
            unit: "m",
            scale: 1e-5,
        },
        StateInfo {
            name: "p_at",
            unit: "m",
            scale: 1e-5,
        },
        StateInfo {
            name: "w_an",
            unit: "m/s",
            scale: 1e-5,
        },
        StateInfo {
            name: "w_at",
            unit: "m/s",
            scale: 1e-5,
        },
    ];
    const GAINS: &'static [GainKind] = &[
        Self::MASS,
        Self::DAMPING_RATIO,
        Self::STIFFNESS,
        Self::VELOCITY_DAMPING,
        Self::SERVO_KP,
        Self::SERVO_KD,
    ];

    fn from_table(t: &AdmittanceTable, _at: &Setting) -> Result<Self, ModelError> {
        let mass = law::pair("mass", t.mass, true)?;
        for (i, m) in mass.iter().enumerate() {
            if !(MASS_BOUNDS.0..=MASS_BOUNDS.1).contains(m) {
                return Err(ModelError::invalid(
                    format!("mass[{i}]"),
                    m,
                    "must lie in [1e-4, 1e6] kg (ros2_control's bounds)",
                ));
            }
        }
        let c_v = require_non_negative("velocity_damping", t.velocity_damping)?;
        let alpha = t.filter_coefficient;
        if !(alpha > 0.0 && alpha <= 1.0) {
            return Err(ModelError::invalid(
                "filter_coefficient",
                alpha,
                "must lie in (0, 1]: the weight of the new reading (1, no filter)",
            ));
        }
        Ok(Admittance {
            mass,
            damping_ratio: law::pair("damping_ratio", t.damping_ratio, false)?,
            stiffness: law::pair("stiffness", t.stiffness, false)?,
            velocity_damping: Vector2::new(c_v, c_v),
            selected_axes: t.selected_axes,
            desired_force: law::force_pair("desired_force", t.desired_force_kgf, t.desired_force)?,
            servo_kp: law::pair("servo_kp", t.servo_kp, true)?,
            servo_kd: law::pair("servo_kd", t.servo_kd, true)?,
            output: t.output,
            filter_coefficient: alpha,
        })
    }

    fn actuation(&self) -> Actuation {
        match self.output {
            AdmittanceOutput::ComputedTorque => Actuation::ComputedTorque,
            AdmittanceOutput::JointServo => Actuation::JointServo,
        }
    }

    fn force_filter(&self) -> Option<f64> {
        (self.filter_coefficient < 1.0).then_some(self.filter_coefficient)
    }

    /// The output u and ż = [w, a]: u the servo's v on the offset reference, or the joint
    /// position command q_c ([`Admittance::joint_commands`]).
    fn command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let a = self.acceleration(r, m, z);
        let zdot = [z[2], z[3], a[0], a[1]];
        if self.output == AdmittanceOutput::JointServo {
            return (self.joint_commands(r, m, z).0, zdot);
        }
        let v = Vector2::from_fn(|i, _| {
            let (p, w) = (z[i], z[2 + i]);
            r.xdd[i]
                + a[i]
                + c::<T>(self.servo_kp[i]) * (r.x[i] + p - m.x[i])
                + c::<T>(self.servo_kd[i]) * (r.xd[i] + w - m.xd[i])
        });
        (v, zdot)
    }

    /// q̇_c of [`AdmittanceOutput::JointServo`].
    fn joint_velocity_command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> Vector2<T> {
        self.joint_commands(r, m, z).1
    }

    fn desired_force(&self, _mode: usize) -> Vector2<f64> {
        self.desired_force
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        let m = match gain.kind {
            Self::MASS => &mut self.mass,
            Self::DAMPING_RATIO => &mut self.damping_ratio,
            Self::STIFFNESS => &mut self.stiffness,
            Self::VELOCITY_DAMPING => &mut self.velocity_damping,
            Self::SERVO_KP => &mut self.servo_kp,
            Self::SERVO_KD => &mut self.servo_kd,
            _ => return None,
        };
        m.get_mut(gain.axis)
    }

    /// ζ does not act on an axis without stiffness: D = 2ζ√(MK) = 0 there whatever ζ is; the
    /// task servo's gains do not act when the output goes to the joint servo.
    fn acts(&self, gain: Gain) -> bool {
        let servo = gain.kind == Self::SERVO_KP || gain.kind == Self::SERVO_KD;
        !(gain.kind == Self::DAMPING_RATIO && self.stiffness[gain.axis] == 0.0
            || servo && self.output == AdmittanceOutput::JointServo)
    }

    /// The table gives `velocity_damping` once for both axes: no per-axis key.
    fn gain_key(_mode: usize, gain: Gain) -> Option<String> {
        (gain.kind != Self::VELOCITY_DAMPING)
            .then(|| format!("{}[{}]", gain.kind.name(), gain.axis))
    }

    fn with_desired_force(&self, fd: Vector2<f64>) -> Self {
        Admittance {
            desired_force: fd,
            ..*self
        }
    }

    /// The offset p absorbs a change of the servo's v: ∂v/∂p = k_p; none on the joint servo,
    /// whose command is not a task acceleration.
    fn absorber(&self, _mode: usize, axis: usize) -> Option<(usize, f64)> {
        (self.output == AdmittanceOutput::ComputedTorque).then(|| (axis, self.servo_kp[axis]))
    }

    /// ros2_control's semi-implicit Euler over one period T: w ← w + T a, then p ← p + T w
    /// with the new w, i.e. p ← p + T ṗ + T² a (ṗ = w at the sample).
    fn step<T: Scalar>(
        &self,
        z: &[T; INTEGRATORS],
        zdot: &[T; INTEGRATORS],
        period: f64,
    ) -> [T; INTEGRATORS] {
        let h = c::<T>(period);
        let w = [z[2] + h * zdot[2], z[3] + h * zdot[3]];
        [z[0] + h * w[0], z[1] + h * w[1], w[0], w[1]]
    }
}
