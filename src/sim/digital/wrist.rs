//! The plant with a compliant wrist (model::wrist): the wheel on its holder is the tool that
//! cuts, the arm carries the holder's force, the sensor between flange and holder reads it.

use nalgebra::Vector2;

use crate::model::contour::{task_state, TaskMap};
use crate::model::grinding::Branch;
use crate::model::robot::Manipulator;
use crate::model::scalar::{c, Scalar};
use crate::model::wrist::Wrist;
use crate::sim::{ClosedLoop, PlantResponse};

impl ClosedLoop {
    /// What a force sensor between flange and holder reads with the wheel at offset (δ, δ̇): the
    /// holder's force −S = −(k_w δ + b_w δ̇) resolved in the controller's frame at the flange, N.
    pub fn wrist_reading<T: Scalar>(
        &self,
        wrist: &Wrist,
        q: &Vector2<T>,
        delta: &Vector2<T>,
        delta_dot: &Vector2<T>,
    ) -> Vector2<T> {
        let hold = wrist.force(delta, delta_dot);
        let (nc, tc) = self.control_map.frame(&self.arm.forward_kinematics(q));
        Vector2::new(-hold.dot(&nc), -hold.dot(&tc))
    }

    /// The plant's response to an applied torque τ (N·m) with a compliant wrist, at joint state
    /// (q, q̇) and wheel offset (δ, δ̇) from the flange (m, m/s, reference frame): q̈ from
    /// M q̈ + C q̇ + F_s = τ + J_cᵀ S (2.31) with the holder's force S = k_w δ + b_w δ̇, the wheel's
    /// δ̈ = (−F − S)/m_w − J_c q̈ − J̇_c q̇, the force (2.17) at the wheel (its depth of cut and
    /// speeds), and the sensor's reading −S in the controller's frame. The response's `y`, `x`
    /// are the wheel's.
    #[allow(clippy::too_many_arguments)]
    pub fn plant_response_wrist<T: Scalar>(
        &self,
        t: f64,
        wrist: &Wrist,
        q: &Vector2<T>,
        qd: &Vector2<T>,
        delta: &Vector2<T>,
        delta_dot: &Vector2<T>,
        tau: &Vector2<T>,
        stuck: [bool; 2],
        branch: Option<Branch>,
    ) -> (PlantResponse<T>, Vector2<T>) {
        let flange = task_state(&self.arm, &self.control_map, q, qd);
        let y = flange.y + delta;
        let yd = flange.yd + delta_dot;
        let ph = self.physics_map.task_coords(&y);
        let phd = self.physics_map.jacobian(&y) * yd;
        let (n, s, v_n, v_t) = (ph[0], ph[1], phd[0], phd[1]);
        let (n_hat, t_hat) = self.physics_map.frame(&y);
        let (depth, lead) = self.depths(n, s);
        let branch = self.branch_at(depth, lead, v_n, v_t, branch);
        let f = self.grinding_force(t, s, branch, depth, lead, v_n, v_t);
        let f_vec = n_hat * f[0] + t_hat * f[1];
        let hold = wrist.force(delta, delta_dot);
        let m = self.arm.mass_matrix(q);
        let cor = self.arm.coriolis(q, qd);
        let arm_torque = -(flange.j_c.transpose() * hold);
        let (qdd, friction) = self.plant(qd, &m, &cor, tau, &arm_torque, stuck);
        let flange_acc = flange.j_c * qdd + self.arm.jacobian_dot(q, qd) * qd;
        let dd = (-f_vec - hold) / c::<T>(wrist.mass) - flange_acc;
        let response = PlantResponse {
            qdd,
            friction,
            f,
            measured: self.wrist_reading(wrist, q, delta, delta_dot),
            y,
            x: self.control_map.task_coords(&y),
            s,
            depth,
            v_n,
            v_t,
        };
        (response, dd)
    }
}
