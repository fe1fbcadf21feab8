//! The digital controller at one sample: from the measured joint state and force reading to
//! the torque it outputs, the same code in the sampled simulation and in its linearisation.

use nalgebra::Vector2;

use crate::control::INTEGRATORS;
use crate::model::contour::{task_state, TaskMap, TaskState};
use crate::model::robot::{Manipulator, Scara};
use crate::model::scalar::Scalar;
use crate::sim::Command;
use crate::sim::{ClosedLoop, RhsError};

/// The controller's output at sample time `t` (s) from the measured joint angles `qm` (rad),
/// velocities `qdm` (rad/s) and force reading `fm` (N, in the controller's frame (n̂, t̂)), with
/// its integrators `z` in gain mode `mode`: the measured task state through the model's
/// kinematics (2.43)–(2.45), the compensated contact torque J_cᵀ(n̂ F_n + t̂ F_t), and the outer
/// and inner loops (3.4) on the model's M̂(q̃), Ĉ(q̃, q̃̇) ([`ClosedLoop::command`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_command<T: Scalar>(
    cl: &ClosedLoop,
    model: &Scara,
    t: f64,
    qm: &Vector2<T>,
    qdm: &Vector2<T>,
    fm: &Vector2<T>,
    z: &[T; INTEGRATORS],
    mode: usize,
) -> Result<Command<T>, RhsError> {
    let meas = task_state(model, &cl.control_map, qm, qdm);
    sample_command_at(cl, model, t, qm, qdm, &meas, fm, z, mode)
}

/// [`sample_command`] with the measured task state `meas` (of `qm`, `qdm` through the model)
/// already at hand.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_command_at<T: Scalar>(
    cl: &ClosedLoop,
    model: &Scara,
    t: f64,
    qm: &Vector2<T>,
    qdm: &Vector2<T>,
    meas: &TaskState<T>,
    fm: &Vector2<T>,
    z: &[T; INTEGRATORS],
    mode: usize,
) -> Result<Command<T>, RhsError> {
    let contact_torque = measured_contact_torque(cl, meas, fm);
    let m_hat = model.mass_matrix(qm);
    let c_hat = model.coriolis(qm, qdm);
    cl.command(
        model,
        t,
        qm,
        qdm,
        meas,
        fm,
        &contact_torque,
        &m_hat,
        &c_hat,
        z,
        mode,
        None,
    )
}

/// The joint torque of the measured contact force, J_cᵀ(n̂ F_n + t̂ F_t) (N·m), through the
/// model's kinematics at the measured task state `meas`, for the force reading `fm` (N, in the
/// controller's frame): the Jᵀ F of (3.4) the inner loop compensates.
pub(crate) fn measured_contact_torque<T: Scalar>(
    cl: &ClosedLoop,
    meas: &TaskState<T>,
    fm: &Vector2<T>,
) -> Vector2<T> {
    let (nc, tc) = cl.control_map.frame(&meas.y);
    meas.j_c.transpose() * (nc * fm[0] + tc * fm[1])
}
