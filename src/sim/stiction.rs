//! Joints at rest in the continuous loop: each joint's phase, its root function for the solver's
//! event location and what happens at its events; the continuous counterpart of the digital
//! loop's events (`sim/digital/run.rs`), so that the two agree as the sample period T → 0
//! (docs/deployment.md, "Friction"). Two rules say when a joint at rest stays there:
//!
//! - [`Rule::Threshold`], [`FrictionModel::StickSlip`]'s: it sticks while its holding torque is
//!   within th_i, and breaks away beyond it;
//! - [`Rule::Filippov`], [`FrictionModel::Thesis`]'s: friction and its compensation cancel, so a
//!   joint passes through q̇_i = 0, except where the torque on it saturates and cuts the
//!   compensation off. Then q̈_i can point back at q̇_i = 0 from both sides (Filippov's sliding
//!   condition, q̈_i(0⁺) < 0 < q̈_i(0⁻)), and the solution slides along q̇_i = 0: the joint is
//!   held, as (2.31)'s case at q̇ = 0 says, until one side's q̈_i points away.
//!
//! [`FrictionModel::StickSlip`]: crate::model::robot::FrictionModel::StickSlip
//! [`FrictionModel::Thesis`]: crate::model::robot::FrictionModel::Thesis

use std::cell::Cell;

use nalgebra::Vector2;

use super::closed_loop::QD;

/// A slipping joint whose speed falls to this (rad/s) has come to rest (as in the digital loop,
/// where a sliding motion approaches q̇ = 0 without crossing it): stiction then holds it, or it
/// leaves rest the other way.
pub const STILL: f64 = 1e-9;

/// The speed (rad/s) a joint leaving rest is given, in the direction of the torque that breaks
/// it away or reverses it: 2 × [`STILL`], so that it is slipping at once, its compensation
/// th·sign(q̇) set, and not hovering at q̇ = 0 where sign(q̇) flips at every Newton iterate. The
/// jump is 1e-9 rad/s beyond the rest band, 1e-10 m/s at the tool.
pub const KICK: f64 = 2.0 * STILL;

/// When a joint at rest stays at rest (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Held while |F_si| ≤ th_i ([`crate::model::robot::stick_slip`]).
    Threshold,
    /// Held while q̈_i points back at q̇_i = 0 from both sides (a Filippov sliding mode); watched
    /// only while a torque saturates, since otherwise friction cancels and the joint crosses.
    Filippov,
}

/// What one evaluation of the closed loop tells the rule: the friction torques F_s (N·m), q̈
/// (rad/s²) and, per joint, whether its commanded torque is within reach of its limit: within
/// 2 th_i, the swing of its compensation th_i·sign(q̇_i) across q̇_i = 0 ([`near_limit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    pub friction: Vector2<f64>,
    pub qdd: Vector2<f64>,
    pub near_limit: [bool; 2],
}

/// What the root functions read of the evaluation at the current state: the friction torques
/// F_s (N·m) and which joints' commanded torques are near their limit ([`near_limit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Now {
    pub friction: Vector2<f64>,
    pub near_limit: [bool; 2],
}

impl Probe {
    /// The part of the probe the root functions read.
    pub fn now(&self) -> Now {
        Now {
            friction: self.friction,
            near_limit: self.near_limit,
        }
    }
}

/// Whether each joint's commanded torque `tau_cmd` (N·m, before saturation) is within 2 th_i of
/// its limit, so that the flip of its compensation at q̇_i = 0 can meet the limit on one side:
/// the only place the thesis' friction can hold a joint (see [`Rule::Filippov`]).
pub fn near_limit(tau_cmd: &Vector2<f64>, limits: [f64; 2], th: [f64; 2]) -> [bool; 2] {
    std::array::from_fn(|i| tau_cmd[i].abs() + 2.0 * th[i] >= limits[i])
}

/// Filippov's rule at q̇_i = 0 from q̈_i just above (`up`) and just below (`down`) it, rad/s²:
/// `None` where both point back at rest (a sliding mode: the joint is held, its friction what
/// keeps q̈_i = 0); else the direction the joint takes, the way both sides point, or, where
/// both point away (a repelling surface), the way it was `going` (+1 from rest).
pub fn filippov_way(up: f64, down: f64, going: Option<f64>) -> Option<f64> {
    match (up > 0.0, down < 0.0) {
        (true, false) => Some(1.0),
        (false, true) => Some(-1.0),
        (true, true) => Some(going.unwrap_or(1.0)),
        (false, false) => None,
    }
}

/// Where a joint is in its stick–slip cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointPhase {
    /// Held by stiction: q̇_i = 0 until the holding torque exceeds th_i.
    Stuck,
    /// Slipping in this direction (±1), watched for its speed falling to [`STILL`].
    Slipping(f64),
}

/// The closed loop's [`Probe`] at a state with the joints marked `true` held; `None` where it
/// cannot be evaluated.
pub type ProbeAt<'a> = &'a dyn Fn(&[f64], [bool; 2]) -> Option<Probe>;

/// The joints' phases and the velocities the next reset sets (interior-mutable, as the solver's
/// closures share it).
#[derive(Debug)]
pub struct Stiction {
    rule: Rule,
    /// Friction magnitudes th_1, th_2, N·m.
    th: [f64; 2],
    phases: Cell<[JointPhase; 2]>,
    /// q̇_i (rad/s) the next reset gives joint i: 0 as it sticks, ±[`KICK`] as it leaves rest.
    set_velocity: Cell<[Option<f64>; 2]>,
}

impl Stiction {
    /// Every joint slipping in the direction of its velocity; [`Stiction::settle`] then holds
    /// or starts the joints at rest.
    pub fn new(rule: Rule, th: [f64; 2], x: &[f64]) -> Self {
        Stiction {
            rule,
            th,
            phases: Cell::new(std::array::from_fn(|i| {
                JointPhase::Slipping(if x[QD + i] < 0.0 { -1.0 } else { 1.0 })
            })),
            set_velocity: Cell::new([None; 2]),
        }
    }

    /// The joints stiction holds now.
    pub fn stuck(&self) -> [bool; 2] {
        self.phases.get().map(|p| p == JointPhase::Stuck)
    }

    /// q̈_i just above and just below q̇_i = 0 (at ±[`STILL`], joint i slipping, the other as it
    /// is), rad/s²: Filippov's sliding condition is `a⁺ < 0 < a⁻`.
    fn sides(&self, x: &[f64], i: usize, probe: ProbeAt<'_>) -> Option<(f64, f64)> {
        let mut stuck = self.stuck();
        stuck[i] = false;
        let mut y = x.to_vec();
        let mut side = |v: f64| {
            y[QD + i] = v;
            probe(&y, stuck).map(|p| p.qdd[i])
        };
        Some((side(STILL)?, side(-STILL)?))
    }

    /// The root functions at state `x` with its evaluation `now`, each positive while its joint
    /// stays in its phase. Stuck: th_i − |F_si| (threshold; it breaks away at 0), or
    /// min(−a⁺, a⁻) (Filippov; it leaves at 0). Slipping: its speed above [`STILL`] (at rest at
    /// 0); under the Filippov rule that only while its torque is near its limit and q̈_i would
    /// point back at rest from both sides, else 1, so that a joint crossing q̇_i = 0 is no event at all
    /// (nor a restart of the solver).
    pub fn roots(&self, x: &[f64], now: &Now, probe: ProbeAt<'_>) -> [f64; 2] {
        let p = self.phases.get();
        std::array::from_fn(|i| match (p[i], self.rule) {
            (JointPhase::Stuck, Rule::Threshold) => self.th[i] - now.friction[i].abs(),
            (JointPhase::Stuck, Rule::Filippov) => self
                .sides(x, i, probe)
                .map_or(1.0, |(up, down)| (-up).min(down)),
            (JointPhase::Slipping(_), Rule::Filippov) => {
                let slides = now.near_limit[i]
                    && self
                        .sides(x, i, probe)
                        .is_some_and(|(up, down)| filippov_way(up, down, None).is_none());
                if slides {
                    x[QD + i].abs() - STILL
                } else {
                    1.0
                }
            }
            (JointPhase::Slipping(dir), Rule::Threshold) => dir * x[QD + i] - STILL,
        })
    }

    /// Joint `i`'s event at state `x`. Threshold rule: a stuck joint whose holding torque passed
    /// th_i breaks away in its direction; a slipping joint at rest sticks if stiction can hold
    /// it (|F_si| ≤ th_i with the joint held, [`crate::model::robot::stick_slip`]), else it
    /// leaves rest in the direction of that torque. Filippov rule: a slipping joint at rest
    /// sticks if q̈_i points back at rest from both sides, else it goes on the way q̈_i takes
    /// it; a stuck joint leaves the way one side's q̈_i points away.
    pub fn event(&self, x: &[f64], i: usize, probe: ProbeAt<'_>) {
        let mut p = self.phases.get();
        if matches!(p[i], JointPhase::Slipping(_)) && x[QD + i].abs() > STILL * (1.0 + 1e-6) {
            // Not at rest: the root fired because the watched direction was stale (under the
            // Filippov rule a joint is watched only from the moment a torque saturates). The
            // direction is refreshed; the state is left alone.
            p[i] = JointPhase::Slipping(x[QD + i].signum());
            self.phases.set(p);
            return;
        }
        let mut stuck = self.stuck();
        let mut y = x.to_vec();
        let leave = |dir: f64| (JointPhase::Slipping(dir), dir * KICK);
        let sign = |f: f64| if f < 0.0 { -1.0 } else { 1.0 };
        let (phase, v) = match (p[i], self.rule) {
            (JointPhase::Stuck, Rule::Threshold) => {
                leave(sign(probe(&y, stuck).map_or(0.0, |q| q.friction[i])))
            }
            (JointPhase::Slipping(_), Rule::Threshold) => {
                y[QD + i] = 0.0;
                stuck[i] = true;
                match probe(&y, stuck) {
                    Some(q) if q.friction[i].abs() <= self.th[i] => (JointPhase::Stuck, 0.0),
                    Some(q) => leave(sign(q.friction[i])),
                    None => (p[i], x[QD + i]),
                }
            }
            (phase, Rule::Filippov) => match self.sides(x, i, probe) {
                Some((up, down)) => {
                    let going = match phase {
                        JointPhase::Slipping(d) => Some(d),
                        JointPhase::Stuck => None,
                    };
                    match filippov_way(up, down, going) {
                        Some(dir) => leave(dir),
                        None => (JointPhase::Stuck, 0.0),
                    }
                }
                None => (p[i], x[QD + i]),
            },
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
    pub fn settle(&self, x: &[f64], probe: ProbeAt<'_>) -> Vec<f64> {
        let mut y = x.to_vec();
        for _ in 0..4 {
            self.apply(&mut y);
            let Some(now) = probe(&y, self.stuck()) else {
                break;
            };
            let g = self.roots(&y, &now.now(), probe);
            let Some(i) = (0..2).find(|&i| g[i] <= 0.0) else {
                break;
            };
            self.event(&y, i, probe);
        }
        self.apply(&mut y);
        y
    }

    /// Sets the velocities the events asked for in the state `y` (the solver's reset).
    pub fn apply(&self, y: &mut [f64]) {
        for (i, v) in self.set_velocity.get().into_iter().enumerate() {
            if let Some(v) = v {
                y[QD + i] = v;
            }
        }
    }

    /// Forgets the velocities set, once the reset has applied them.
    pub fn clear(&self) {
        self.set_velocity.set([None; 2]);
    }
}
