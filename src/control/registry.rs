//! The registration: every controller a scenario can choose, one line each. The macro makes
//! from the list the [`Controller`] enum (static dispatch, so that `command` stays generic
//! over the scalar) and the [`ControllerTable`] enum the scenario file's `[controller]` table
//! is read into, keyed by `kind`.

use nalgebra::Vector2;

use super::law::{Actuation, AdaptationTable, ForcePlanTable, Law, Setting, StateInfo};
use super::{
    Admittance, CartesianImpedance, ForceTracking, ForwardDynamics, FuzzySupervisor, Gain,
    GainKind, GainSchedule, HybridImpedance, Impedance, Measurement, Parallel, Reference,
    SimultaneousPF, INTEGRATORS,
};
use crate::error::ModelError;
use crate::model::scalar::Scalar;

macro_rules! controllers {
    ($($(#[$doc:meta])* $variant:ident($law:ty) = $kind:literal,)+) => {
        /// The outer loops a scenario can choose.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Controller {
            $($(#[$doc])* $variant($law),)+
        }

        /// The scenario's `[controller]` table, by its `kind` (docs/scenarios.md).
        #[derive(Debug, Clone, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub enum ControllerTable {
            $($(#[$doc])* #[serde(rename = $kind)] $variant(<$law as Law>::Table),)+
        }

        impl ControllerTable {
            /// The controller the table describes, every value checked; an error names the
            /// field within `[controller]`.
            pub fn build(&self, at: &Setting) -> Result<Controller, ModelError> {
                Ok(match self {
                    $(ControllerTable::$variant(t) => Controller::$variant(<$law>::from_table(t, at)?),)+
                })
            }

            /// The table's online adaptation of a planned set-point, if it has one.
            pub fn adaptation(&self) -> Option<(&AdaptationTable, Option<&ForcePlanTable>)> {
                match self {
                    $(ControllerTable::$variant(t) => <$law>::adaptation(t),)+
                }
            }
        }

        impl Controller {
            /// The scenario's `kind` of the controller.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(Controller::$variant(_) => $kind,)+
                }
            }

            /// Names of the controller's modes; the mode index selects one.
            pub fn mode_names(&self) -> &'static [&'static str] {
                match self {
                    $(Controller::$variant(_) => <$law>::MODES,)+
                }
            }

            /// Its integrator states z, in order ([`Law::STATES`]).
            pub fn states(&self) -> &'static [StateInfo; INTEGRATORS] {
                match self {
                    $(Controller::$variant(_) => &<$law>::STATES,)+
                }
            }

            /// How its output reaches the joints ([`Law::actuation`]).
            pub fn actuation(&self) -> Actuation {
                match self {
                    $(Controller::$variant(c) => c.actuation(),)+
                }
            }

            /// The exponential smoothing of the force reading at each sample, α
            /// ([`Law::force_filter`]).
            pub fn force_filter(&self) -> Option<f64> {
                match self {
                    $(Controller::$variant(c) => c.force_filter(),)+
                }
            }

            /// The most τ may change per sample, N·m ([`Law::torque_step_limit`]).
            pub fn torque_step_limit(&self) -> Option<f64> {
                match self {
                    $(Controller::$variant(c) => c.torque_step_limit(),)+
                }
            }

            /// Its gain matrices ([`Law::GAINS`]).
            pub fn gain_kinds(&self) -> &'static [GainKind] {
                match self {
                    $(Controller::$variant(_) => <$law>::GAINS,)+
                }
            }

            /// The output u (v in m/s², or a task force in N: [`Controller::actuation`]) and ż in
            /// mode `mode`.
            pub fn command<T: Scalar>(
                &self,
                mode: usize,
                r: &Reference<T>,
                m: &Measurement<T>,
                z: &[T; INTEGRATORS],
            ) -> (Vector2<T>, [T; INTEGRATORS]) {
                match self {
                    $(Controller::$variant(c) => c.command(mode, r, m, z),)+
                }
            }

            /// q̇_c (rad/s) of a law on the joint servo ([`Law::joint_velocity_command`]).
            pub fn joint_velocity_command<T: Scalar>(
                &self,
                mode: usize,
                r: &Reference<T>,
                m: &Measurement<T>,
                z: &[T; INTEGRATORS],
            ) -> Vector2<T> {
                match self {
                    $(Controller::$variant(c) => c.joint_velocity_command(mode, r, m, z),)+
                }
            }

            /// The states after one sample of period T, s ([`Law::step`]).
            pub fn step<T: Scalar>(
                &self,
                z: &[T; INTEGRATORS],
                zdot: &[T; INTEGRATORS],
                period: f64,
            ) -> [T; INTEGRATORS] {
                match self {
                    $(Controller::$variant(c) => c.step(z, zdot, period),)+
                }
            }

            fn gain_entry(&mut self, mode: usize, gain: Gain) -> Option<&mut f64> {
                match self {
                    $(Controller::$variant(c) => c.gain_mut(mode, gain),)+
                }
            }

            /// F_d (N) of mode `mode` ([`Law::desired_force`]).
            pub fn desired_force(&self, mode: usize) -> Vector2<f64> {
                match self {
                    $(Controller::$variant(c) => c.desired_force(mode),)+
                }
            }

            /// The controller with the anti-windup bleed τ (s), or `None` if it has no force
            /// integrator ([`Law::with_anti_windup`]).
            pub fn with_anti_windup(&self, tau: f64) -> Option<Controller> {
                match self {
                    $(Controller::$variant(c) => Law::with_anti_windup(c, tau).map(Controller::$variant),)+
                }
            }

            /// The anti-windup's keys under `[controller]` ([`Law::anti_windup_keys`]).
            pub fn anti_windup_keys(&self) -> &'static [&'static str] {
                match self {
                    $(Controller::$variant(_) => <$law>::anti_windup_keys(),)+
                }
            }

            /// The gain's key under the scenario's `[controller]` table ([`Law::gain_key`]).
            pub fn gain_key(&self, mode: usize, gain: Gain) -> Option<String> {
                match self {
                    $(Controller::$variant(_) => <$law>::gain_key(mode, gain),)+
                }
            }

            fn acts(&self, gain: Gain) -> bool {
                match self {
                    $(Controller::$variant(c) => c.acts(gain),)+
                }
            }

            /// The same controller with the desired force F_d (N) replaced: an adaptive plan's
            /// (docs/adaptive.md); unchanged for a controller without one ([`Law::with_desired_force`]).
            /// No allocation: every controller is plain data.
            pub fn with_desired_force(&self, fd: Vector2<f64>) -> Controller {
                match self {
                    $(Controller::$variant(c) => Controller::$variant(c.with_desired_force(fd)),)+
                }
            }

            /// The integrator state that absorbs a change of v on `axis` in mode `mode`, and
            /// ∂v/∂z there ([`Law::absorber`]).
            pub fn absorber(&self, mode: usize, axis: usize) -> Option<(usize, f64)> {
                match self {
                    $(Controller::$variant(c) => c.absorber(mode, axis),)+
                }
            }

            /// The gain schedule, for a controller that switches modes.
            pub fn schedule(&self) -> Option<&GainSchedule> {
                match self {
                    $(Controller::$variant(c) => c.schedule(),)+
                }
            }
        }
    };
}

controllers! {
    /// Impedance control (3.7)/(3.8), or with a desired force (3.14).
    Impedance(Impedance) = "impedance",
    /// Hybrid impedance control (3.17)–(3.19).
    HybridImpedance(HybridImpedance) = "hybrid_impedance",
    /// Simultaneous position/force control (3.20)–(3.21), one set of gains.
    Simultaneous(SimultaneousPF) = "simultaneous",
    /// Simultaneous position/force control with gain switching (simulations 7, 8).
    Scheduled(GainSchedule) = "scheduled",
    /// Admittance control as ros2_control's admittance_controller runs it (docs/controllers.md).
    Admittance(Admittance) = "admittance",
    /// Cartesian impedance without computed torque, as Franka's example runs it (docs/controllers.md).
    CartesianImpedance(CartesianImpedance) = "cartesian_impedance",
    /// FZI's forward-dynamics compliance control on a joint servo (docs/controllers.md).
    ForwardDynamics(ForwardDynamics) = "forward_dynamics",
    /// Force-tracking impedance with an adaptive term (Jung, Hsia and Bonitz 2004; docs/controllers.md).
    ForceTracking(ForceTracking) = "force_tracking",
    /// Parallel force/position control (Chiaverini and Sciavicco 1993; docs/controllers.md).
    Parallel(Parallel) = "parallel",
    /// A fuzzy supervisor planning (3.21)'s desired contour and force (thesis ch. V,
    /// recommendation 4; docs/controllers.md).
    FuzzySupervisor(FuzzySupervisor) = "fuzzy_supervisor",
}

impl Controller {
    /// The gains of mode `mode` that act, with their values: every diagonal entry of the law's
    /// gain matrices that is nonzero (a zero gain scales to zero) and acts ([`Law::acts`]).
    pub fn gains(&self, mode: usize) -> Vec<(Gain, f64)> {
        let mut c = self.clone();
        let mut out = Vec::new();
        for &kind in self.gain_kinds() {
            for axis in 0..2 {
                let gain = Gain { kind, axis };
                if !self.acts(gain) {
                    continue;
                }
                if let Some(v) = c.gain_entry(mode, gain) {
                    if *v != 0.0 {
                        out.push((gain, *v));
                    }
                }
            }
        }
        out
    }

    /// The value of gain `gain` in mode `mode`, whether it acts or not and zero or not; `None` if
    /// the controller has no such gain.
    pub fn gain_value(&self, mode: usize, gain: Gain) -> Option<f64> {
        self.clone().gain_entry(mode, gain).copied()
    }

    /// The controller with gain `gain` of mode `mode` set to `value` (unchanged if it has no such
    /// gain).
    pub fn with_gain(&self, mode: usize, gain: Gain, value: f64) -> Controller {
        let mut c = self.clone();
        if let Some(v) = c.gain_entry(mode, gain) {
            *v = value;
        }
        c
    }

    /// The controller with gain `gain` of mode `mode` multiplied by `factor` (unchanged if it has
    /// no such gain).
    pub fn with_gain_scaled(&self, mode: usize, gain: Gain, factor: f64) -> Controller {
        let mut c = self.clone();
        if let Some(v) = c.gain_entry(mode, gain) {
            *v *= factor;
        }
        c
    }
}
