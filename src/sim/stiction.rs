//! Stick–slip in the continuous loop under [`FrictionModel::StickSlip`]: each joint's phase, its
//! root function for the solver's event location and what happens at its events; the
//! continuous counterpart of the digital loop's stick–slip events (`sim/digital/run.rs`), so
//! that the two agree as the sample period T → 0 (docs/deployment.md, "Friction").
//!
//! [`FrictionModel::StickSlip`]: crate::model::robot::FrictionModel::StickSlip

use std::cell::Cell;

use nalgebra::Vector2;

/// A slipping joint whose speed falls to this (rad/s) has come to rest (as in the digital loop,
/// where a sliding motion approaches q̇ = 0 without crossing it): stiction then holds it, or it
/// leaves rest the other way.
pub const STILL: f64 = 1e-9;

/// The speed (rad/s) a joint leaving rest is given, in the direction of the torque that breaks
/// it away or reverses it: 2 × [`STILL`], so that it is slipping at once, its compensation
/// th·sign(q̇) set, and not hovering at q̇ = 0 where sign(q̇) flips at every Newton iterate. The
/// jump is 1e-9 rad/s beyond the rest band, 1e-10 m/s at the tool.
pub const KICK: f64 = 2.0 * STILL;

/// Where a joint is in its stick–slip cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointPhase {
    /// Held by stiction: q̇_i = 0 until the holding torque exceeds th_i.
    Stuck,
    /// Slipping in this direction (±1), watched for its speed falling to [`STILL`].
    Slipping(f64),
}

/// The friction torques F_s (N·m) at a state with the joints marked `true` held, from the
/// closed loop's right-hand side ([`crate::sim::Aux::friction`]); `None` where it cannot be
/// evaluated.
pub type FrictionAt<'a> = &'a dyn Fn(&[f64], [bool; 2]) -> Option<Vector2<f64>>;

/// The joints' phases and the velocities the next reset sets (interior-mutable, as the solver's
/// closures share it).
#[derive(Debug)]
pub struct Stiction {
    /// Friction magnitudes th_1, th_2, N·m.
    th: [f64; 2],
    phases: Cell<[JointPhase; 2]>,
    /// q̇_i (rad/s) the next reset gives joint i: 0 as it sticks, ±[`KICK`] as it leaves rest.
    set_velocity: Cell<[Option<f64>; 2]>,
}

impl Stiction {
    /// Every joint slipping in the direction of its velocity; [`Stiction::settle`] then holds
    /// or starts the joints at rest.
    pub fn new(th: [f64; 2], x: &[f64]) -> Self {
        Stiction {
            th,
            phases: Cell::new(std::array::from_fn(|i| {
                JointPhase::Slipping(if x[2 + i] < 0.0 { -1.0 } else { 1.0 })
            })),
            set_velocity: Cell::new([None; 2]),
        }
    }

    /// The joints stiction holds now.
    pub fn stuck(&self) -> [bool; 2] {
        self.phases.get().map(|p| p == JointPhase::Stuck)
    }

    /// The root functions at state `x` with the friction torques `friction` (N·m) of its
    /// evaluation, each positive while its joint stays in its phase: stuck, th_i − |F_si| (it
    /// breaks away at 0); slipping, its speed above [`STILL`] (at rest at 0).
    pub fn roots(&self, x: &[f64], friction: &Vector2<f64>) -> [f64; 2] {
        let p = self.phases.get();
        std::array::from_fn(|i| match p[i] {
            JointPhase::Stuck => self.th[i] - friction[i].abs(),
            JointPhase::Slipping(dir) => dir * x[2 + i] - STILL,
        })
    }

    /// Joint `i`'s event at state `x`. A stuck joint whose holding torque passed th_i breaks
    /// away in its direction. A slipping joint at rest sticks if stiction can hold it
    /// (|F_si| ≤ th_i with the joint held, [`crate::model::robot::stick_slip`]), else it leaves
    /// rest in the direction of that torque.
    pub fn event(&self, x: &[f64], i: usize, friction: FrictionAt<'_>) {
        let mut p = self.phases.get();
        let mut stuck = self.stuck();
        let mut y = x.to_vec();
        let leave = |f: f64| {
            let dir = if f < 0.0 { -1.0 } else { 1.0 };
            (JointPhase::Slipping(dir), dir * KICK)
        };
        let (phase, v) = match p[i] {
            JointPhase::Stuck => leave(friction(&y, stuck).map_or(0.0, |f| f[i])),
            JointPhase::Slipping(_) => {
                y[2 + i] = 0.0;
                stuck[i] = true;
                match friction(&y, stuck) {
                    Some(f) if f[i].abs() <= self.th[i] => (JointPhase::Stuck, 0.0),
                    Some(f) => leave(f[i]),
                    None => (p[i], x[2 + i]),
                }
            }
        };
        p[i] = phase;
        self.phases.set(p);
        let mut set = self.set_velocity.get();
        set[i] = Some(v);
        self.set_velocity.set(set);
    }

    /// Acts on every joint whose root is already at or past zero at state `x` (two can cross
    /// in one step, and a transition, a mode switch or an integrator reset can put a joint past
    /// its surface, which the solver, seeing no sign change, would never report), until none
    /// is. Returns `x` as the next reset will make it.
    pub fn settle(&self, x: &[f64], friction: FrictionAt<'_>) -> Vec<f64> {
        let mut y = x.to_vec();
        for _ in 0..4 {
            self.apply(&mut y);
            let Some(f) = friction(&y, self.stuck()) else {
                break;
            };
            let g = self.roots(&y, &f);
            let Some(i) = (0..2).find(|&i| g[i] <= 0.0) else {
                break;
            };
            self.event(&y, i, friction);
        }
        self.apply(&mut y);
        y
    }

    /// Sets the velocities the events asked for in the state `y` (the solver's reset).
    pub fn apply(&self, y: &mut [f64]) {
        for (i, v) in self.set_velocity.get().into_iter().enumerate() {
            if let Some(v) = v {
                y[2 + i] = v;
            }
        }
    }

    /// Forgets the velocities set, once the reset has applied them.
    pub fn clear(&self) {
        self.set_velocity.set([None; 2]);
    }
}
