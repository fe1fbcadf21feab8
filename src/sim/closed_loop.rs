//! The closed loop as an ODE: arm (2.31), contact force (2.17), inner loop (3.4), outer loop.
//!
//! State x = [q1, q2, q̇1, q̇2, z1 … z4, ∫F_n, ∫F_t] (rad, rad/s, controller integrators, N·s). The
//! discrete state (the controller's mode) is an argument. One evaluation allocates nothing.

use nalgebra::{Matrix2, Vector2};

use crate::control::{
    computed_torque, jacobian_transpose, Actuation, Controller, Measurement, Reference, INTEGRATORS,
};
use crate::model::contour::{task_state, Contour, TaskMap};
use crate::model::edge::Edge;
use crate::model::grinding::{
    force_with_leading_depth, leading_depth, Branch, ForceLaw, GrindingParams, ProcessVariation,
};
use crate::model::robot::{stick_slip, FrictionModel, Manipulator, Scara};
use crate::model::scalar::{c, sign, Scalar};
use crate::model::trajectory::{Path, Trajectory};

pub use super::state::{StateView, IMPULSE, Q, QD, STATES, Z};

/// Everything that defines one closed-loop simulation (constants only).
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop {
    /// The arm.
    pub(crate) arm: Scara,
    /// The task coordinates the controller works in.
    pub(crate) control_map: Contour,
    /// The true contact geometry (straight edge or normal-distance/arc-length coordinates).
    pub(crate) physics_map: Contour,
    /// The desired contour's n in `physics_map` coordinates, m (0.4 on the straight edge).
    pub(crate) n_contour: f64,
    /// The rough edge.
    pub(crate) edge: Edge,
    /// The grinding process: the fresh wheel on the edge's own material.
    pub(crate) grinding: GrindingParams,
    /// How the process varies along the run (wheel wear, other material along the edge);
    /// none in the thesis.
    pub(crate) process: ProcessVariation,
    /// The desired motion.
    pub(crate) path: Path,
    /// The outer loop.
    pub(crate) controller: Controller,
    /// Compensate kinetic friction th·sign(q̇) in the inner loop (ideal model).
    pub(crate) friction_compensation: bool,
    /// The joints' friction and how the inner loop meets it, the same in the continuous and
    /// the digital loop (`[robot] friction`).
    pub(crate) friction: FrictionModel,
    /// A digital implementation of the controller (sampling, delay, sensor, noise, model
    /// error); `None`, the thesis' continuous, ideal loop.
    pub(crate) implementation: Option<super::digital::Implementation>,
    /// The force plan adapted online from estimates of Λm and μ (continuous loop only);
    /// `None`, the plan fixed.
    pub(crate) adaptation: Option<crate::control::Adaptation>,
    /// The joints' position servo, for a controller that commands joint positions
    /// (`control::Actuation::JointServo`; `[robot.servo]`).
    pub(crate) servo: Option<crate::model::robot::JointServo>,
}

/// What one evaluation computes besides ẋ, for outputs, events and summaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aux<T: Scalar> {
    /// Tool point Y, m.
    pub y: Vector2<T>,
    /// X in the controller's coordinates, m.
    pub x: Vector2<T>,
    /// e = X_d − X, m.
    pub e: Vector2<T>,
    /// Grinding force [F_n, F_t] (2.17), N.
    pub f: Vector2<T>,
    /// The tool's normal coordinate n and position along the edge s in the physics' task
    /// coordinates, m.
    pub n: T,
    pub s: T,
    /// Depth of cut d, m.
    pub depth: T,
    /// Speed into the material v_n and along the edge v_t, m/s.
    pub v_n: T,
    pub v_t: T,
    /// Commanded τ before saturation and applied τ after, N·m.
    pub tau_cmd: Vector2<T>,
    pub tau: Vector2<T>,
    /// The outer loop's output u: the task acceleration command v (m/s²) of the computed-torque
    /// inner loop, or a task force (N) for a law applied through Jᵀ (`control::Actuation`).
    pub v: Vector2<T>,
    /// The joints' friction F_s, N·m: kinetic th·sign(q̇), or the torque that holds a stuck
    /// joint.
    pub friction: Vector2<T>,
}

/// What one evaluation of the closed loop takes besides (t, x): the discrete state and the
/// inputs from outside the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eval<T: Scalar> {
    /// The controller's mode (a gain schedule's gain mode; 0 for the other controllers).
    pub mode: usize,
    /// The joints stiction holds (q̇_i = 0, q̈_i = 0); only under [`FrictionModel::StickSlip`].
    pub stuck: [bool; 2],
    /// A force the environment exerts on the tool besides the grinding force, N, in the
    /// controller's frame (n̂, t̂): it acts through J_cᵀ and the force sensor measures it (the
    /// input of the contact port; zero in simulation).
    pub f_env: Vector2<T>,
    /// The desired force F_d set online (N, controller frame), in place of the controller's
    /// own (an adaptive plan's, docs/adaptive.md); `None`, the controller's.
    pub f_d: Option<Vector2<T>>,
    /// Hold the force law on this branch of (2.17) whatever the state (for linearising one
    /// contact mode); `None`, the branch the state selects.
    pub branch: Option<Branch>,
}

impl<T: Scalar> Eval<T> {
    /// Mode `mode`, no joint held, no port force, the controller's own F_d.
    pub fn mode(mode: usize) -> Self {
        Eval {
            mode,
            stuck: [false; 2],
            f_env: Vector2::zeros(),
            f_d: None,
            branch: None,
        }
    }

    /// Mode `mode` with the force law held on `branch` (a contact mode's linearisation).
    pub fn on_branch(mode: usize, branch: Branch) -> Self {
        Eval {
            branch: Some(branch),
            ..Eval::mode(mode)
        }
    }
}

impl<T: Scalar> Aux<T> {
    /// Whether either joint torque is at its limit.
    pub fn saturated(&self) -> bool {
        self.tau_cmd != self.tau
    }
}

/// Why the right-hand side cannot be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RhsError {
    /// det J = 0.
    #[error("the task Jacobian is singular")]
    SingularJacobian,
    /// A controller that commands joint positions on an arm without a joint servo (the
    /// scenario builder refuses it).
    #[error("the controller commands joint positions and the arm has no joint servo")]
    NoServo,
}

/// The torque the actuators apply between two samples of the digital loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive<T: Scalar> {
    /// τ held from the sample (N·m), saturated there.
    Held(Vector2<T>),
    /// τ = sat(τ_h + th·sign(q̇)) (N·m): the held command τ_h without its friction compensation,
    /// which acts at every instant at the joints' true velocity, as (3.4) assumes under
    /// [`FrictionModel::Thesis`].
    Compensated(Vector2<T>),
}

impl ClosedLoop {
    /// The reference in the controller's coordinates at time t:
    /// X_d = L_ct(Y_d), Ẋ_d = J_ct Ẏ_d, Ẍ_d = J_ct Ÿ_d + J̇_ct Ẏ_d.
    pub fn reference<T: Scalar>(&self, t: f64) -> Reference<T> {
        let sp = self.path.sample(t);
        let (yd, yv, ya) = (sp.pos.map(c::<T>), sp.vel.map(c::<T>), sp.acc.map(c::<T>));
        let j = self.control_map.jacobian(&yd);
        Reference {
            x: self.control_map.task_coords(&yd),
            xd: j * yv,
            xdd: j * ya + self.control_map.jacobian_dot(&yd, &yv) * yv,
            f_d: None,
        }
    }

    /// The contact: the controller's task state, the true geometry, depth of cut, the force
    /// (2.17), the joint torque Jᵀ(F − F_env) of the net force the tool exerts and that force as
    /// measured in the controller's frame. `f_env` (N) is an extra force the environment exerts on
    /// the tool, in the controller's frame (n̂, t̂): the input of the contact port (zero in
    /// simulation).
    fn contact<T: Scalar>(
        &self,
        t: f64,
        q: &Vector2<T>,
        qd: &Vector2<T>,
        f_env: &Vector2<T>,
        branch: Option<Branch>,
    ) -> Contact<T> {
        let ctl = task_state(&self.arm, &self.control_map, q, qd);
        let same = self.physics_map == self.control_map;
        let (n, s, v_n, v_t) = if same {
            (ctl.x[0], ctl.x[1], ctl.xd[0], ctl.xd[1])
        } else {
            let ph = task_state(&self.arm, &self.physics_map, q, qd);
            (ph.x[0], ph.x[1], ph.xd[0], ph.xd[1])
        };
        let (n_hat, t_hat) = self.physics_map.frame(&ctl.y);
        let (depth, lead) = self.depths(n, s);
        let branch = self.branch_at(depth, lead, v_n, v_t, branch);
        let f = self.grinding_force(t, s, branch, depth, lead, v_n, v_t);
        let (nc, tc) = if same {
            (n_hat, t_hat)
        } else {
            self.control_map.frame(&ctl.y)
        };
        let f_vec = n_hat * f[0] + t_hat * f[1] - (nc * f_env[0] + tc * f_env[1]);
        let torque = ctl.j_c.transpose() * f_vec;
        Contact {
            measured: Vector2::new(f_vec.dot(&nc), f_vec.dot(&tc)),
            ctl,
            n,
            s,
            v_n,
            v_t,
            depth,
            f,
            torque,
        }
    }

    /// q̈ of the plant (2.31), M q̈ + C q̇ + F_s = τ − Jᵀ F, for applied torque τ, with the
    /// joints in `stuck` held by stiction ([`stick_slip`]), and the friction torques F_s (N·m).
    #[inline(always)]
    pub(crate) fn plant<T: Scalar>(
        &self,
        qd: &Vector2<T>,
        m: &Matrix2<T>,
        cor: &Matrix2<T>,
        tau: &Vector2<T>,
        contact_torque: &Vector2<T>,
        stuck: [bool; 2],
    ) -> (Vector2<T>, Vector2<T>) {
        let tau_net = tau - cor * qd - contact_torque;
        let th = self.arm.params().friction;
        stick_slip(m, &tau_net, qd, stuck, [th.th1, th.th2])
    }

    /// The friction compensation F̂_s = tĥ·sign(q̇) of the inner loop (3.4) at joint velocity q̇
    /// (rad/s) with the friction magnitudes of `model` (N·m); zero without compensation.
    pub(crate) fn compensation<T: Scalar>(&self, model: &Scara, qd: &Vector2<T>) -> Vector2<T> {
        if !self.friction_compensation {
            return Vector2::zeros();
        }
        let th = model.params().friction;
        Vector2::new(c::<T>(th.th1) * sign(qd[0]), c::<T>(th.th2) * sign(qd[1]))
    }

    /// The torque the actuators apply at joint velocity q̇ (rad/s) under `drive`, before and
    /// after saturation (N·m).
    pub fn drive_torque<T: Scalar>(
        &self,
        drive: &Drive<T>,
        qd: &Vector2<T>,
    ) -> (Vector2<T>, Vector2<T>) {
        match drive {
            Drive::Held(tau) => (*tau, *tau),
            Drive::Compensated(tau_h) => {
                let cmd = tau_h + self.compensation(&self.arm, qd);
                (cmd, self.arm.saturate(&cmd))
            }
        }
    }

    /// ẋ = f(t, x) in the given controller mode, and the auxiliary quantities.
    pub fn rhs<T: Scalar>(
        &self,
        t: f64,
        state: &[T; STATES],
        mode: usize,
    ) -> Result<([T; STATES], Aux<T>), RhsError> {
        self.rhs_at(t, state, &Eval::mode(mode))
    }

    /// ẋ = f(t, x) and the auxiliary quantities in the discrete state and with the inputs of
    /// `at` ([`Eval`]: the controller's mode, the joints stiction holds, a port force, a desired
    /// force set online).
    pub fn rhs_at<T: Scalar>(
        &self,
        t: f64,
        state: &[T; STATES],
        at: &Eval<T>,
    ) -> Result<([T; STATES], Aux<T>), RhsError> {
        let (mode, f_env, f_d) = (at.mode, &at.f_env, at.f_d);
        let view = StateView(&state[..]);
        let q = view.q();
        // A joint stiction holds is at rest exactly: the solver's round-off in its q̇_i (an
        // implicit method leaves 1e-40-sized values) must not reach sign(q̇_i) in the
        // compensation.
        let held = |i: usize| {
            if at.stuck[i] {
                T::zero()
            } else {
                state[QD + i]
            }
        };
        let qd = Vector2::new(held(0), held(1));
        let z = view.z();
        let arm = &self.arm;
        let k = self.contact(t, &q, &qd, f_env, at.branch);
        let m = arm.mass_matrix(&q);
        let cor = arm.coriolis(&q, &qd);
        let cmd = self.command(
            arm,
            t,
            &q,
            &qd,
            &k.ctl,
            &k.measured,
            &k.torque,
            &m,
            &cor,
            &z,
            mode,
            f_d,
        )?;
        let (v, zdot, tau_cmd, tau, r) = (cmd.v, cmd.zdot, cmd.tau_cmd, cmd.tau, cmd.reference);
        let (qdd, friction) = self.plant(&qd, &m, &cor, &tau, &k.torque, at.stuck);

        let mut dx = [T::zero(); STATES];
        dx[Q] = qd[0];
        dx[Q + 1] = qd[1];
        dx[QD] = qdd[0];
        dx[QD + 1] = qdd[1];
        dx[Z..IMPULSE].copy_from_slice(&zdot);
        dx[IMPULSE] = k.f[0];
        dx[IMPULSE + 1] = k.f[1];
        Ok((
            dx,
            Aux {
                y: k.ctl.y,
                x: k.ctl.x,
                e: r.x - k.ctl.x,
                f: k.f,
                n: k.n,
                s: k.s,
                depth: k.depth,
                v_n: k.v_n,
                v_t: k.v_t,
                tau_cmd,
                tau,
                v,
                friction,
            },
        ))
    }

    /// The controller's output from what it measures: the outer loop's u and ż, then the
    /// computed-torque inner loop (3.4) (or, for a law that outputs a task force, Jᵀ u + Ĉ q̇ +
    /// F̂_s: `control::Actuation`) with the controller's own arm model `model` (M̂, Ĉ,
    /// friction F̂_s; the plant's arm in the ideal loop), then the actuators' saturation.
    /// `f_d` is a desired force set online (N), in place of the controller's own.
    /// `ctl` is the measured task state, `f_meas` the force reading in the controller's frame
    /// (N), `contact_torque` the compensated Jᵀ F (N·m), `m` and `cor` the model's M̂(q̃) and
    /// Ĉ(q̃, q̃̇) at the measured joint state.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn command<T: Scalar>(
        &self,
        model: &Scara,
        t: f64,
        q: &Vector2<T>,
        qd: &Vector2<T>,
        ctl: &crate::model::contour::TaskState<T>,
        f_meas: &Vector2<T>,
        contact_torque: &Vector2<T>,
        m: &Matrix2<T>,
        cor: &Matrix2<T>,
        z: &[T; INTEGRATORS],
        mode: usize,
        f_d: Option<Vector2<T>>,
    ) -> Result<Command<T>, RhsError> {
        // Outer loop, inner loop (3.4), saturation.
        let r = Reference {
            f_d,
            ..self.reference::<T>(t)
        };
        let meas = Measurement {
            x: ctl.x,
            xd: ctl.xd,
            f: *f_meas,
            q: *q,
            j: ctl.j,
        };
        let (v, zdot) = self.controller.command(mode, &r, &meas, z);
        let f_hat = self.compensation(model, qd);
        let tau_cmd = match self.controller.actuation() {
            Actuation::ComputedTorque => {
                computed_torque(m, cor, &ctl.j, &ctl.jdot, qd, &v, &f_hat, contact_torque)
                    .ok_or(RhsError::SingularJacobian)?
            }
            Actuation::JacobianTranspose => jacobian_transpose(cor, &ctl.j, qd, &v, &f_hat),
            Actuation::JointServo => {
                let servo = self.servo.as_ref().ok_or(RhsError::NoServo)?;
                let qd_c = self.controller.joint_velocity_command(mode, &r, &meas, z);
                servo.torque(&v, &qd_c, q, qd) + f_hat
            }
        };
        let tau = self.arm.saturate(&tau_cmd);
        Ok(Command {
            v,
            zdot,
            tau_cmd,
            tau,
            friction: f_hat,
            reference: r,
        })
    }

    /// The plant's response to an applied torque τ (N·m) at joint state (q, q̇), with no
    /// controller in the loop (the zero-order hold of digital control): q̈ of (2.31) with the
    /// joints in `stuck` held by stiction ([`stick_slip`]), the grinding force (2.17) and the
    /// contact force resolved in the controller's frame, which is what a force sensor on the
    /// tool measures.
    #[inline(always)]
    pub fn plant_response<T: Scalar>(
        &self,
        t: f64,
        q: &Vector2<T>,
        qd: &Vector2<T>,
        tau: &Vector2<T>,
        stuck: [bool; 2],
        branch: Option<Branch>,
    ) -> PlantResponse<T> {
        let k = self.contact(t, q, qd, &Vector2::zeros(), branch);
        let m = self.arm.mass_matrix(q);
        let cor = self.arm.coriolis(q, qd);
        let (qdd, friction) = self.plant(qd, &m, &cor, tau, &k.torque, stuck);
        PlantResponse {
            qdd,
            friction,
            f: k.f,
            measured: k.measured,
            y: k.ctl.y,
            x: k.ctl.x,
            s: k.s,
            depth: k.depth,
            v_n: k.v_n,
            v_t: k.v_t,
        }
    }

    /// The contact force resolved in the controller's frame (n̂, t̂) at (q, q̇), N: what an ideal
    /// force sensor on the tool reads.
    /// `branch`: the force law held on a branch ([`Eval::branch`]), `None` in simulation.
    pub fn sensed_force<T: Scalar>(
        &self,
        t: f64,
        q: &Vector2<T>,
        qd: &Vector2<T>,
        branch: Option<Branch>,
    ) -> Vector2<T> {
        self.contact(t, q, qd, &Vector2::zeros(), branch).measured
    }

    /// The depth of cut at the tip (n, s), d = n − n_e(s), and the depth the traverse removes:
    /// d itself, or under the `round_wheel` law the stock the wheel meets ahead of its tip
    /// ([`leading_depth`], docs/model-variants.md), m.
    pub fn depths<T: Scalar>(&self, n: T, s: T) -> (T, T) {
        let d = self.edge.depth_of_cut(self.n_contour, n, s);
        let lead = match self.grinding.law {
            ForceLaw::RoundWheel => leading_depth(
                &self.edge,
                self.n_contour,
                0.5 * self.grinding.wheel_diameter,
                n,
                s,
            ),
            _ => d,
        };
        (d, lead)
    }

    /// The branch of (2.17) at tip depth d, leading depth d_ℓ and speeds (m, m/s), or the one
    /// the analysis forces: in contact where the tip or the leading arc is in the stock.
    pub(crate) fn branch_at<T: Scalar>(
        &self,
        d: T,
        lead: T,
        v_n: T,
        v_t: T,
        forced: Option<Branch>,
    ) -> Branch {
        forced.unwrap_or_else(|| {
            let mut b = Branch::of(d, v_n, v_t);
            b.contact = b.contact || lead > T::zero();
            b
        })
    }

    /// The grinding force (2.17) [F_n, F_t] (N) on `branch` at time t (s) and edge position s
    /// (m), the traverse removing `lead` ([`ClosedLoop::depths`]): the thesis' law, or, where
    /// the process varies, the worn wheel on the material there ([`ProcessVariation::force`]).
    #[allow(clippy::too_many_arguments)]
    pub fn grinding_force<T: Scalar>(
        &self,
        t: f64,
        s: T,
        branch: Branch,
        depth: T,
        lead: T,
        v_n: T,
        v_t: T,
    ) -> Vector2<T> {
        if self.process.is_constant() {
            force_with_leading_depth(&self.grinding, branch, depth, lead, v_n, v_t)
        } else {
            self.process
                .force(&self.grinding, t, s, branch, depth, lead, v_n, v_t)
        }
    }

    /// Position s along the edge where the desired path starts, m.
    pub fn physics_map_start(&self) -> f64 {
        let y = self.path.sample(0.0).pos;
        self.physics_map.task_coords(&y)[1]
    }

    /// The state at rest at joint angles q with integrators at zero.
    pub fn rest_state(q: Vector2<f64>) -> [f64; STATES] {
        let mut x = [0.0; STATES];
        x[0] = q[0];
        x[1] = q[1];
        x
    }
}

/// The controller's output at one instant (see [`ClosedLoop::command`]).
pub(crate) struct Command<T: Scalar> {
    /// The outer loop's output u: v (m/s²), or a task force (N) (`control::Actuation`).
    pub v: Vector2<T>,
    /// Rates of the controller's integrators.
    pub zdot: [T; INTEGRATORS],
    /// τ before and after saturation, N·m.
    pub tau_cmd: Vector2<T>,
    pub tau: Vector2<T>,
    /// The friction compensation F̂_s in τ, N·m.
    pub friction: Vector2<T>,
    /// The reference the outer loop tracked.
    pub reference: Reference<T>,
}

/// What the plant does under an applied torque (see [`ClosedLoop::plant_response`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantResponse<T: Scalar> {
    /// q̈, rad/s².
    pub qdd: Vector2<T>,
    /// Joint friction F_s (N·m): kinetic, or the holding torque of a stuck joint.
    pub friction: Vector2<T>,
    /// Grinding force [F_n, F_t] (2.17), N.
    pub f: Vector2<T>,
    /// The net contact force resolved in the controller's frame (n̂, t̂), N: what an ideal force
    /// sensor reads.
    pub measured: Vector2<T>,
    /// Tool point Y and X in the controller's coordinates, m.
    pub y: Vector2<T>,
    pub x: Vector2<T>,
    /// Position along the edge s, depth of cut d (m), speeds v_n, v_t (m/s).
    pub s: T,
    pub depth: T,
    pub v_n: T,
    pub v_t: T,
}

/// The contact at one state.
struct Contact<T: Scalar> {
    ctl: crate::model::contour::TaskState<T>,
    n: T,
    s: T,
    v_n: T,
    v_t: T,
    depth: T,
    f: Vector2<T>,
    torque: Vector2<T>,
    measured: Vector2<T>,
}
