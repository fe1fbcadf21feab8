//! Parameters of the two-link SCARA arm (thesis chapter IV), read from a TOML file.

use serde::Deserialize;

use crate::error::{require_non_negative, require_positive, ModelError};

/// The Berkeley SCARA parameter file shipped in `reference-data/berkeley_scara.toml`.
pub const BERKELEY_SCARA_TOML: &str = include_str!("../../../reference-data/berkeley_scara.toml");

/// Inertias in kg·m², see the parameter file for what each one is.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertias {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub i4: f64,
    pub i3c: f64,
    pub ip: f64,
}

/// Masses in kg.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Masses {
    pub m1: f64,
    pub m2: f64,
    pub m3: f64,
    pub m4: f64,
    pub mp: f64,
}

/// Lengths in m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lengths {
    pub l1: f64,
    pub l2: f64,
    pub l1c: f64,
    pub l2c: f64,
}

/// Coulomb friction magnitudes th_i in N·m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    pub th1: f64,
    pub th2: f64,
}

/// Actuator torque limits in N·m (saturation of τ).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueLimit {
    pub tau1: f64,
    pub tau2: f64,
}

/// All parameters of the arm, as in the file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScaraParams {
    /// Where the numbers come from.
    pub source: String,
    pub inertia: Inertias,
    pub mass: Masses,
    pub length: Lengths,
    pub friction: Friction,
    pub torque_limit: TorqueLimit,
}

impl ScaraParams {
    /// The Berkeley SCARA of the thesis.
    pub fn berkeley() -> Self {
        Self::from_toml_str(BERKELEY_SCARA_TOML, "reference-data/berkeley_scara.toml")
            .expect("the shipped parameter file is valid")
    }

    /// Parses and validates a parameter file; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ModelError> {
        let p: ScaraParams = toml::from_str(text).map_err(|e| ModelError::Parse {
            origin: origin.to_string(),
            message: crate::error::located::describe(text, &e),
        })?;
        p.validate()?;
        Ok(p)
    }

    /// Every inertia, mass and friction magnitude ≥ 0, lengths and limits > 0, the centres of
    /// gravity on their links.
    pub fn validate(&self) -> Result<(), ModelError> {
        let i = &self.inertia;
        let m = &self.mass;
        let l = &self.length;
        let nonneg = [
            ("inertia.i1", i.i1),
            ("inertia.i2", i.i2),
            ("inertia.i3", i.i3),
            ("inertia.i4", i.i4),
            ("inertia.i3c", i.i3c),
            ("inertia.ip", i.ip),
            ("mass.m1", m.m1),
            ("mass.m2", m.m2),
            ("mass.m3", m.m3),
            ("mass.m4", m.m4),
            ("mass.mp", m.mp),
            ("friction.th1", self.friction.th1),
            ("friction.th2", self.friction.th2),
            ("length.l1c", l.l1c),
            ("length.l2c", l.l2c),
        ];
        for (field, v) in nonneg {
            require_non_negative(field, v)?;
        }
        let pos = [
            ("length.l1", l.l1),
            ("length.l2", l.l2),
            ("torque_limit.tau1", self.torque_limit.tau1),
            ("torque_limit.tau2", self.torque_limit.tau2),
        ];
        for (field, v) in pos {
            require_positive(field, v)?;
        }
        if l.l1c > l.l1 {
            return Err(ModelError::invalid(
                "length.l1c",
                l.l1c,
                "must not exceed length.l1",
            ));
        }
        if l.l2c > l.l2 {
            return Err(ModelError::invalid(
                "length.l2c",
                l.l2c,
                "must not exceed length.l2",
            ));
        }
        Ok(())
    }

    /// p1 of chapter II in kg·m²: I1 + I2 + I3c + l1c² m2 + l1² (m3 + m4 + mp) + p3.
    pub fn p1(&self) -> f64 {
        let (i, m, l) = (&self.inertia, &self.mass, &self.length);
        i.i1 + i.i2 + i.i3c + l.l1c * l.l1c * m.m2 + l.l1 * l.l1 * (m.m3 + m.m4 + m.mp) + self.p3()
    }

    /// p2 in kg·m², corrected: l1 l2c m4 + l1 l2 mp (docs/conventions.md; docs/errata.md E3).
    pub fn p2(&self) -> f64 {
        let (m, l) = (&self.mass, &self.length);
        l.l1 * l.l2c * m.m4 + l.l1 * l.l2 * m.mp
    }

    /// p2 as printed in chapter II: l1 l2c m1 + l1 l2 mp, with m1 the base motor's mass.
    /// Kept only to show the erratum: it makes M(q) indefinite.
    pub fn p2_printed(&self) -> f64 {
        let (m, l) = (&self.mass, &self.length);
        l.l1 * l.l2c * m.m1 + l.l1 * l.l2 * m.mp
    }

    /// p3 in kg·m²: I3 + I4 + Ip + l2c² m4 + l2² mp.
    pub fn p3(&self) -> f64 {
        let (i, m, l) = (&self.inertia, &self.mass, &self.length);
        i.i3 + i.i4 + i.ip + l.l2c * l.l2c * m.m4 + l.l2 * l.l2 * m.mp
    }
}
