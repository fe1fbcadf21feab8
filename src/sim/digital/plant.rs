//! The continuous part of the digital loop: the arm (2.31) under a held torque, the grinding
//! force (2.17), the force sensor's filter and a compliant wrist, one ODE between two samples.

use nalgebra::Vector2;

use crate::model::grinding::Branch;
use crate::model::scalar::Scalar;
use crate::model::sensor::{SensorFilter, SENSOR_STATES};
use crate::model::wrist::{Wrist, WRIST_STATES};
use crate::sim::{ClosedLoop, Drive};

/// Number of plant states: q (2, rad), q̇ (2, rad/s), impulses ∫F_n, ∫F_t (2, N·s), sensor
/// filter [s_n, s_t, ṡ_n, ṡ_t] (4, N and N/s), wrist [δ, δ̇] (4, m and m/s, reference frame).
pub const PLANT: usize = 6 + SENSOR_STATES + WRIST_STATES;
/// Index of the impulses in the plant state.
pub const PLANT_IMPULSE: usize = 4;
/// Index of the sensor states in the plant state.
pub const PLANT_SENSOR: usize = 6;
/// Index of the wrist states in the plant state.
pub const PLANT_WRIST: usize = PLANT_SENSOR + SENSOR_STATES;

/// Absolute-tolerance scales of the plant states (× rtol): q 1e-4 rad, q̇ 1e-5 rad/s, impulses
/// 1e-2 N·s (as the continuous loop's), sensor 1e-2 N and 1e2 N/s, wrist 1e-6 m and 1e-5 m/s.
pub const PLANT_SCALE: [f64; PLANT] = [
    1e-4, 1e-4, 1e-5, 1e-5, 1e-2, 1e-2, 1e-2, 1e-2, 1e2, 1e2, 1e-6, 1e-6, 1e-5, 1e-5,
];

/// ẋ of the plant under the actuators' torque of `drive` (N·m), the force law held on `branch`
/// if one is given (a contact mode's linearisation; `None` in simulation), the joints in `stuck` held by
/// stiction:
/// [q̇, q̈ (2.31), F_n, F_t, sensor rates, δ̇, δ̈]. Without a sensor filter the sensor states stay
/// where they are (zero), and without a wrist the wrist states.
#[inline(always)]
pub fn plant_rates<T: Scalar>(
    cl: &ClosedLoop,
    t: f64,
    sensor: Option<&SensorFilter>,
    wrist: Option<&Wrist>,
    x: &[T; PLANT],
    drive: &Drive<T>,
    stuck: [bool; 2],
    branch: Option<Branch>,
) -> [T; PLANT] {
    let q = Vector2::new(x[0], x[1]);
    let qd = Vector2::new(x[2], x[3]);
    let tau = &cl.drive_torque(drive, &qd).1;
    let mut dx = [T::zero(); PLANT];
    let r = match wrist {
        None => cl.plant_response(t, &q, &qd, tau, stuck, branch),
        Some(w) => {
            let delta = Vector2::new(x[PLANT_WRIST], x[PLANT_WRIST + 1]);
            let delta_dot = Vector2::new(x[PLANT_WRIST + 2], x[PLANT_WRIST + 3]);
            let (r, dd) =
                cl.plant_response_wrist(t, w, &q, &qd, &delta, &delta_dot, tau, stuck, branch);
            dx[PLANT_WRIST] = delta_dot[0];
            dx[PLANT_WRIST + 1] = delta_dot[1];
            dx[PLANT_WRIST + 2] = dd[0];
            dx[PLANT_WRIST + 3] = dd[1];
            r
        }
    };
    dx[0] = qd[0];
    dx[1] = qd[1];
    dx[2] = r.qdd[0];
    dx[3] = r.qdd[1];
    dx[PLANT_IMPULSE] = r.f[0];
    dx[PLANT_IMPULSE + 1] = r.f[1];
    if let Some(filter) = sensor {
        let s: [T; SENSOR_STATES] = std::array::from_fn(|i| x[PLANT_SENSOR + i]);
        let ds = filter.rates(&s, &r.measured);
        dx[PLANT_SENSOR..PLANT_WRIST].copy_from_slice(&ds);
    }
    dx
}
