//! How the grinding process varies along a run (docs/adaptive.md): the wheel wearing in time,
//! and sections of other material along the edge. The force law (2.17) holds at every instant
//! with the parameters of that instant and place: Λm(t, s) = Λm₀ · w(t) · m(s), μ(s).

use nalgebra::Vector2;

use super::{force_with_leading_depth, Branch, GrindingParams};
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::model::scalar::{c, re, Scalar};

/// Wheel wear in time: the fraction w(t) of the fresh wheel's Λm left at time t (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wear {
    /// w(t) = max(1 − r t, w_min): Λm falls by the fraction `rate` r (1/s) of its fresh value
    /// every second, down to `floor` w_min.
    Linear { rate: f64, floor: f64 },
    /// w(t) = w_min + (1 − w_min) e^(−t/τ): Λm decays with `time_constant` τ (s) towards
    /// `floor` w_min (a glazing wheel).
    Exponential { time_constant: f64, floor: f64 },
}

impl Wear {
    /// Checked: rate ≥ 0 or τ > 0, and 0 < floor ≤ 1, all finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        let floor = match *self {
            Wear::Linear { rate, floor } => {
                require_non_negative("rate", rate)?;
                floor
            }
            Wear::Exponential {
                time_constant,
                floor,
            } => {
                require_positive("time_constant", time_constant)?;
                floor
            }
        };
        require_positive("floor", floor)?;
        if floor > 1.0 {
            return Err(ModelError::invalid("floor", floor, "must be ≤ 1"));
        }
        Ok(())
    }

    /// w(t), the fraction of the fresh wheel's Λm left at time t (s).
    pub fn factor(&self, t: f64) -> f64 {
        match *self {
            Wear::Linear { rate, floor } => (1.0 - rate * t).max(floor),
            Wear::Exponential {
                time_constant,
                floor,
            } => floor + (1.0 - floor) * (-t / time_constant).exp(),
        }
    }
}

/// A section of other material along the edge, from `start` to `end` (m, the edge parameter the
/// burrs use): Λm there is `removal_factor` m times the wheel's (a harder material: m < 1), and μ
/// is `mu` where given. The wheel meets the change over its contact length, not at a point, so
/// both ramp linearly over `transition` (m) centred on each end: the force stays continuous in s.
/// (A step would be a discontinuity that the tangential force itself pushes the tool back
/// across: the motion would slide along it, Filippov-style, and chatter.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialSection {
    pub start: f64,
    pub end: f64,
    pub removal_factor: f64,
    pub mu: Option<f64>,
    pub transition: f64,
}

/// The default `transition`, m: the wheel's contact length √(D d) = 5.0 mm at D = 50.8 mm and
/// d = 0.5 mm (the geometry of (2.7)–(2.9)).
pub const DEFAULT_TRANSITION: f64 = 5.0e-3;

impl MaterialSection {
    /// Checked: start < end, finite; removal_factor > 0; μ ≥ 0; 0 < transition ≤ end − start.
    pub fn validate(&self) -> Result<(), ModelError> {
        crate::error::require_finite("start", self.start)?;
        crate::error::require_finite("end", self.end)?;
        if self.end <= self.start {
            return Err(ModelError::invalid("end", self.end, "must be > start"));
        }
        require_positive("transition", self.transition)?;
        if self.transition > self.end - self.start {
            return Err(ModelError::invalid(
                "transition",
                self.transition,
                "must be ≤ end − start",
            ));
        }
        require_positive("removal_factor", self.removal_factor)?;
        if let Some(mu) = self.mu {
            super::params::require_friction("mu", mu)?;
        }
        Ok(())
    }

    /// Whether this section lies wholly after `prev` along the edge, transitions included.
    pub fn follows(&self, prev: &MaterialSection) -> bool {
        self.start - 0.5 * self.transition >= prev.end + 0.5 * prev.transition
    }

    /// How far into the section s (m) is, from 0 outside to 1 inside: linear ramps of width
    /// `transition` centred on `start` and `end`.
    pub fn weight<T: Scalar>(&self, s: T) -> T {
        let h = 0.5 * self.transition;
        let sr = re(s);
        if sr <= self.start - h || sr >= self.end + h {
            T::zero()
        } else if sr < self.start + h {
            (s - c(self.start - h)) / c(self.transition)
        } else if sr > self.end - h {
            (c::<T>(self.end + h) - s) / c(self.transition)
        } else {
            T::one()
        }
    }
}

/// The variation of the process over a run; the default is none (the thesis' constant process).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProcessVariation {
    pub wear: Option<Wear>,
    /// Non-overlapping, in order of `start`.
    pub sections: Vec<MaterialSection>,
}

impl ProcessVariation {
    /// Checked: each part's rules, and sections in order without overlap; an error names its
    /// field within `wear` or `sections[k]`.
    pub fn new(wear: Option<Wear>, sections: Vec<MaterialSection>) -> Result<Self, ModelError> {
        if let Some(w) = &wear {
            w.validate().map_err(|e| e.within("wear"))?;
        }
        for (k, s) in sections.iter().enumerate() {
            s.validate()
                .map_err(|e| e.within(&format!("sections[{k}]")))?;
            if k > 0 && !s.follows(&sections[k - 1]) {
                return Err(ModelError::invalid(
                    format!("sections[{k}].start"),
                    s.start,
                    "sections must be in order along the edge and must not overlap, transitions \
                     included",
                ));
            }
        }
        Ok(ProcessVariation { wear, sections })
    }

    /// Whether the process is the same everywhere and always.
    pub fn is_constant(&self) -> bool {
        self.wear.is_none() && self.sections.is_empty()
    }

    /// The wheel's parameters of (2.17) at time t (s): Λm(t) = Λm₀ w(t), from the fresh wheel's
    /// `p`, on the edge's own material.
    pub fn at(&self, p: &GrindingParams, t: f64) -> GrindingParams {
        let mut q = *p;
        if let Some(w) = &self.wear {
            q.removal_parameter *= w.factor(t);
        }
        q
    }

    /// The material at edge position s (m): the factor m(s) on Λm and μ(s), blended linearly
    /// across each section's transition from the edge's own (1, `mu`). Sections do not overlap,
    /// so at most one weighs in.
    pub fn material<T: Scalar>(&self, s: T, mu: f64) -> (T, T) {
        for sec in &self.sections {
            let w = sec.weight(s);
            if re(w) > 0.0 {
                let m = T::one() + w * c(sec.removal_factor - 1.0);
                let mu_s = c::<T>(mu) + w * c(sec.mu.unwrap_or(mu) - mu);
                return (m, mu_s);
            }
        }
        (T::one(), c(mu))
    }

    /// The force (2.17) at time t (s) and edge position s (m) on `branch`, the traverse removing
    /// `d_lead` ([`force_with_leading_depth`]): the worn wheel's
    /// F_n = σ(…)/[w(t) m(s)] and F_t = μ(s) F_n, N.
    pub fn force<T: Scalar>(
        &self,
        p: &GrindingParams,
        t: f64,
        s: T,
        branch: Branch,
        d: T,
        d_lead: T,
        v_n: T,
        v_t: T,
    ) -> Vector2<T> {
        let f = force_with_leading_depth(&self.at(p, t), branch, d, d_lead, v_n, v_t);
        if self.sections.is_empty() {
            return f;
        }
        let (m, mu) = self.material(s, p.mu);
        let f_n = f[0] / m;
        Vector2::new(f_n, mu * f_n)
    }
}
