//! A fuzzy supervisor above the simultaneous position/force controller (3.21): the thesis'
//! recommendation 4 ("a fuzzy controller … in a hierarchical structure, together with our
//! proposed controller, to generate desired forces and positions"; docs/controllers.md, "Fuzzy
//! supervisor"). A zero-order Takagi–Sugeno rule base, its membership functions and rules as
//! data, plans from the measured normal force and the normal contour error a back-off of the
//! desired contour and the desired force, and (3.21) tracks them.

use nalgebra::Vector2;
use serde::Deserialize;

use super::law::{Law, Setting, StateInfo, PF_STATES};
use super::{Gain, GainKind, GainsTable, Measurement, Reference, SimultaneousPF, INTEGRATORS};
use crate::error::ModelError;
use crate::model::grinding::KGF;
use crate::model::scalar::{c, re, Scalar};

/// A trapezoidal membership function with corners a ≤ b ≤ c ≤ d: 0 outside (a, d), 1 on
/// [b, c], linear on [a, b] and [c, d]. a = b = −∞ makes a left shoulder (1 below c), c = d = +∞
/// a right one (1 above b). A ramp has a positive width, so the grade is continuous.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    pub corners: [f64; 4],
}

impl Trapezoid {
    /// A trapezoid from its corners [a, b, c, d], in the input's unit; `field` names it in errors.
    pub fn new(field: &str, corners: [f64; 4]) -> Result<Self, ModelError> {
        let [a, b, cc, d] = corners;
        let left = (a == f64::NEG_INFINITY && b == f64::NEG_INFINITY) || (a.is_finite() && a < b);
        let right = (cc == f64::INFINITY && d == f64::INFINITY) || (d.is_finite() && cc < d);
        if !(left && right && b <= cc && b < f64::INFINITY && cc > f64::NEG_INFINITY) {
            return Err(ModelError::invalid(
                field,
                format!("{corners:?}"),
                "corners a < b ≤ c < d (a = b = -inf for a left shoulder, c = d = inf for a \
                 right one)",
            ));
        }
        Ok(Trapezoid { corners })
    }

    /// The grade μ(x) ∈ [0, 1] of x.
    pub fn grade<T: Scalar>(&self, x: T) -> T {
        let [a, b, cc, d] = self.corners;
        let v = re(x);
        if v <= a || v >= d {
            T::zero()
        } else if v < b {
            (x - c::<T>(a)) / c::<T>(b - a)
        } else if v <= cc {
            T::one()
        } else {
            (c::<T>(d) - x) / c::<T>(d - cc)
        }
    }
}

/// The rule base's consequents: where the force grade i and the error grade j fire, the rule
/// (i, j) asks for a back-off δ (m, of the desired contour away from the material) and a normal
/// desired force F_dn (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Consequent {
    pub back_off: f64,
    pub force: f64,
}

/// The supervisor and the controller it supervises. The plan, with w_ij = μ_i(F_n) ν_j(e_n)
/// (product AND) over the grid of force sets i and error sets j,
///   δ = Σ w_ij δ_ij / Σ w_ij,   F_dn = Σ w_ij F_ij / Σ w_ij,   F_dt = μ F_dn,
/// with μ the plant's friction as a force plan assumes it; then (3.21) with the desired normal
/// position x_dn − δ and F_d = [F_dn, F_dt]. States and gains are (3.21)'s.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzySupervisor {
    /// (3.21), its F_d replaced by the plan's.
    pub pf: SimultaneousPF,
    /// Membership of the measured normal force, in N.
    pub force_sets: Vec<Trapezoid>,
    /// Membership of the normal contour error e_n = x_dn − x_n, in m.
    pub error_sets: Vec<Trapezoid>,
    /// Rule (i, j) at i × error_sets.len() + j.
    pub rules: Vec<Consequent>,
    /// μ of F_dt = μ F_dn.
    pub mu: f64,
}

/// One fuzzy set of an input: its name and its trapezoid's corners in the input's unit.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetTable {
    pub name: String,
    pub corners: [f64; 4],
}

/// One rule: if the force is `force` and the error is `error` (either omitted: whatever it is),
/// then back off `back_off_mm` and ask for `desired_force_kgf`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleTable {
    pub force: Option<String>,
    pub error: Option<String>,
    pub back_off_mm: f64,
    pub desired_force_kgf: f64,
}

/// `kind = "fuzzy_supervisor"`: (3.21)'s gains, the sets of the measured normal force (kgf) and
/// of the normal error (mm), and the rules, which must give exactly one consequent for every
/// pair of sets.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzySupervisorTable {
    pub kp: [f64; 2],
    pub kd: [f64; 2],
    #[serde(default)]
    pub ki: [f64; 2],
    #[serde(default)]
    pub kf: [f64; 2],
    #[serde(default)]
    pub kfi: [f64; 2],
    /// The measured normal force's sets, kgf.
    pub force: Vec<SetTable>,
    /// The normal contour error's sets, mm.
    pub error: Vec<SetTable>,
    pub rule: Vec<RuleTable>,
}

/// An input's sets in SI (`scale` per table unit), checked: names unique, and the grades'
/// sum positive everywhere (it is piecewise linear with breaks at the corners and constant
/// beyond them, so positive at every corner and beyond both ends suffices).
fn sets(field: &str, t: &[SetTable], scale: f64) -> Result<Vec<Trapezoid>, ModelError> {
    if t.is_empty() {
        return Err(ModelError::invalid(field, "none", "give at least one set"));
    }
    let mut out = Vec::with_capacity(t.len());
    for (k, s) in t.iter().enumerate() {
        if t[..k].iter().any(|o| o.name == s.name) {
            return Err(ModelError::invalid(
                &format!("{field}[{k}].name"),
                &s.name,
                "names must be unique",
            ));
        }
        let tr = Trapezoid::new(&format!("{field}[{k}].corners"), s.corners)?;
        out.push(Trapezoid {
            corners: tr.corners.map(|x| x * scale),
        });
    }
    let finite: Vec<f64> = out
        .iter()
        .flat_map(|s| s.corners)
        .filter(|x| x.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ends = if finite.is_empty() {
        [0.0, 0.0]
    } else {
        [lo - 1.0, hi + 1.0]
    };
    for x in finite.iter().copied().chain(ends) {
        if out.iter().map(|s| s.grade(x)).sum::<f64>() <= 0.0 {
            return Err(ModelError::invalid(
                field,
                format!("{} at {}", "no set", x / scale),
                "the sets must cover every value: some set's grade > 0 everywhere",
            ));
        }
    }
    Ok(out)
}

impl FuzzySupervisor {
    /// δ (m) and F_dn (N) at normal force F_n (N) and normal error e_n (m), as the rules plan
    /// them (the weighted mean of the consequents).
    pub fn plan<T: Scalar>(&self, f_n: T, e_n: T) -> (T, T) {
        let ne = self.error_sets.len();
        let (mut w_sum, mut d_sum, mut f_sum) = (T::zero(), T::zero(), T::zero());
        for (i, fs) in self.force_sets.iter().enumerate() {
            let mi = fs.grade(f_n);
            if re(mi) == 0.0 {
                continue;
            }
            for (j, es) in self.error_sets.iter().enumerate() {
                let w = mi * es.grade(e_n);
                let r = &self.rules[i * ne + j];
                w_sum += w;
                d_sum += w * c::<T>(r.back_off);
                f_sum += w * c::<T>(r.force);
            }
        }
        (d_sum / w_sum, f_sum / w_sum)
    }
}

impl Law for FuzzySupervisor {
    type Table = FuzzySupervisorTable;
    const MODES: &'static [&'static str] = &["supervised"];
    const STATES: [StateInfo; INTEGRATORS] = PF_STATES;
    const GAINS: &'static [GainKind] = <SimultaneousPF as Law>::GAINS;

    fn from_table(t: &FuzzySupervisorTable, at: &Setting) -> Result<Self, ModelError> {
        // (3.21)'s gains, checked as a simultaneous controller's are; its F_d is the plan's.
        let gains = GainsTable {
            kp: t.kp,
            kd: t.kd,
            ki: t.ki,
            kf: t.kf,
            kfi: t.kfi,
            desired_force_kgf: None,
            desired_force: None,
            desired_force_plan: None,
            adaptation: None,
            anti_windup_time: None,
        };
        let pf = SimultaneousPF::from_gains(&gains, Some(at))?;
        let force_sets = sets("force", &t.force, KGF)?;
        let error_sets = sets("error", &t.error, 1e-3)?;
        let index = |field: &str, names: &[SetTable], name: &Option<String>| match name {
            None => Ok(None),
            Some(n) => names
                .iter()
                .position(|s| &s.name == n)
                .map(Some)
                .ok_or_else(|| ModelError::invalid(field, n, "names no set of that input")),
        };
        let (nf, ne) = (t.force.len(), t.error.len());
        let mut rules: Vec<Option<(usize, Consequent)>> = vec![None; nf * ne];
        for (k, r) in t.rule.iter().enumerate() {
            let fi = index(&format!("rule[{k}].force"), &t.force, &r.force)?;
            let ej = index(&format!("rule[{k}].error"), &t.error, &r.error)?;
            let back =
                crate::error::require_finite(&format!("rule[{k}].back_off_mm"), r.back_off_mm)?;
            let fd = crate::error::require_finite(
                &format!("rule[{k}].desired_force_kgf"),
                r.desired_force_kgf,
            )?;
            let cons = Consequent {
                back_off: back * 1e-3,
                force: fd * KGF,
            };
            for i in (0..nf).filter(|i| fi.is_none_or(|f| f == *i)) {
                for j in (0..ne).filter(|j| ej.is_none_or(|e| e == *j)) {
                    if let Some((other, _)) = rules[i * ne + j] {
                        return Err(ModelError::invalid(
                            &format!("rule[{k}]"),
                            format!("force {} and error {}", t.force[i].name, t.error[j].name),
                            format!("rule[{other}] already covers them: one rule per pair"),
                        ));
                    }
                    rules[i * ne + j] = Some((k, cons));
                }
            }
        }
        let rules = rules
            .iter()
            .enumerate()
            .map(|(cell, r)| {
                r.map(|(_, c)| c).ok_or_else(|| {
                    ModelError::invalid(
                        "rule",
                        format!(
                            "force {} and error {}",
                            t.force[cell / ne].name,
                            t.error[cell % ne].name
                        ),
                        "no rule covers them: give one rule for every pair of sets",
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FuzzySupervisor {
            pf,
            force_sets,
            error_sets,
            rules,
            mu: at.grinding.mu,
        })
    }

    /// (3.21) at the planned x_dn − δ and F_d = [F_dn, μ F_dn].
    fn command<T: Scalar>(
        &self,
        _mode: usize,
        r: &Reference<T>,
        m: &Measurement<T>,
        z: &[T; INTEGRATORS],
    ) -> (Vector2<T>, [T; INTEGRATORS]) {
        let (back_off, f_dn) = self.plan(m.f[0], r.x[0] - m.x[0]);
        let planned = Reference {
            x: Vector2::new(r.x[0] - back_off, r.x[1]),
            f_d: Some(Vector2::new(f_dn, c::<T>(self.mu) * f_dn)),
            ..*r
        };
        self.pf.law(&planned, m, z)
    }

    fn gain_mut(&mut self, _mode: usize, gain: Gain) -> Option<&mut f64> {
        self.pf.entry(gain)
    }

    fn absorber(&self, _mode: usize, axis: usize) -> Option<(usize, f64)> {
        self.pf.integrator(axis)
    }
}
