//! Simultaneous position/force control, eqs. (3.20)–(3.21).

use nalgebra::Vector2;

use super::{Measurement, OuterLoop, Reference, INTEGRATORS};
use crate::model::scalar::{c, Scalar};

/// v = v_p + v_f with, per direction i ∈ {n, t}, eq. (3.21):
/// v_i = ẍ_di + k_p e_p + k_d ė_p + k_i ∫e_p + k_f e_f + k_fi ∫e_f,
/// e_p = x_d − x, ė_p = ẋ_d − ẋ, e_f = F_d − F. Gains in the thesis' units: k_p 1/s², k_d 1/s,
/// k_i 1/s³, k_f m/(s²·N), k_fi m/(s³·N); desired force F_d in N.
/// Integrator states: z = [∫e_pn, ∫e_pt, ∫e_fn, ∫e_ft].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimultaneousPF {
    pub kp: Vector2<f64>,
    pub kd: Vector2<f64>,
    pub ki: Vector2<f64>,
    pub kf: Vector2<f64>,
    pub kfi: Vector2<f64>,
    pub desired_force: Vector2<f64>,
}

impl OuterLoop for SimultaneousPF {
    fn command<T: Scalar>(
        &self,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let ep = r.x - m.x;
        let epd = r.xd - m.xd;
        let ef = r.desired_force(&self.desired_force) - m.f;
        let v = Vector2::from_fn(|i, _| {
            r.xdd[i]
                + c::<T>(self.kp[i]) * ep[i]
                + c::<T>(self.kd[i]) * epd[i]
                + c::<T>(self.ki[i]) * z[i]
                + c::<T>(self.kf[i]) * ef[i]
                + c::<T>(self.kfi[i]) * z[2 + i]
        });
        (v, [ep[0], ep[1], ef[0], ef[1]])
    }
}
