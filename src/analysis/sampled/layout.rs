//! The state of the sampled-data loop at a sample instant, in the controller's task coordinates,
//! and the measurement noise that enters it.

use crate::control::INTEGRATORS;
use crate::model::sensor::SENSOR_STATES;
use crate::model::wrist::WRIST_STATES;

/// Index of X = [n, t] (m) in the sampled state w.
pub const W_X: usize = 0;
/// Index of Ẋ (m/s).
pub const W_XD: usize = 2;
/// Index of the controller's integrators z.
pub const W_Z: usize = 4;
/// Index of the sensor filter's states [s_n, s_t, ṡ_n, ṡ_t] (N, N/s).
pub const W_S: usize = W_Z + INTEGRATORS;
/// Index of the torque computed at the previous sample (N·m), applied now under a one-sample
/// delay.
pub const W_U: usize = W_S + SENSOR_STATES;
/// Index of the compliant wrist's states [δ, δ̇] (m, m/s, reference frame; zero and dropped
/// without a wrist).
pub const W_D: usize = W_U + 2;
/// Index of the controller's smoothed force reading [F_f,n, F_f,t] (N) of the last sample
/// (`control::Law::force_filter`; zero and dropped for a controller without one).
pub const W_F: usize = W_D + WRIST_STATES;
/// Dimension of w = [X, Ẋ, z, s, τ_prev, δ, δ̇, F_f].
pub const SAMPLED: usize = W_F + 2;
/// Measurement noise inputs: joint angles (2, rad), velocities (2, rad/s), force reading
/// [F_n, F_t] (2, N).
pub const NOISE: usize = 6;
/// The plant's part of w (the states that evolve between samples): X, Ẋ, the sensor and the
/// wrist.
pub const PLANT_PART: [usize; 12] = [
    0,
    1,
    2,
    3,
    W_S,
    W_S + 1,
    W_S + 2,
    W_S + 3,
    W_D,
    W_D + 1,
    W_D + 2,
    W_D + 3,
];

/// Names of the states of w, with the thesis controllers' integrator states; [`sampled_names`]
/// names a controller's own.
pub const SAMPLED_NAMES: [&str; SAMPLED] = [
    "n",
    "t",
    "n_dot",
    "t_dot",
    "int_e_pn",
    "int_e_pt",
    "int_e_fn",
    "int_e_ft",
    "s_n",
    "s_t",
    "s_n_dot",
    "s_t_dot",
    "tau_prev_1",
    "tau_prev_2",
    "delta_x",
    "delta_y",
    "delta_x_dot",
    "delta_y_dot",
    "f_smoothed_n",
    "f_smoothed_t",
];

/// Names of the states of w for `controller`: [`SAMPLED_NAMES`] with its integrator states
/// ([`crate::control::Law::STATES`]).
pub fn sampled_names(controller: &crate::control::Controller) -> [&'static str; SAMPLED] {
    let mut names = SAMPLED_NAMES;
    for (name, s) in names[W_Z..].iter_mut().zip(controller.states()) {
        *name = s.name;
    }
    names
}

/// Which linearisation of the sampled loop: the controller's gain mode and the branch of (2.17)
/// the force law is held on (one contact mode), whatever the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModeAt {
    pub gain_mode: usize,
    pub branch: crate::model::grinding::Branch,
}
