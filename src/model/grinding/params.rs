//! Constants of the grinding process.

use crate::error::{require_positive, ModelError};

/// One kilogram-force in newtons (docs/conventions.md: the thesis quotes forces in "kg").
pub const KGF: f64 = 9.80665;

/// The plunge coefficient 0.285 of (2.14)–(2.17), the thesis' rounding of (π/2 − 1)/2.
pub const PLUNGE_COEFFICIENT: f64 = 0.285;

/// Which contact arc the plunge term of the force law uses (docs/model-variants.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceLaw {
    /// (2.17) as printed: the arc of the expansion (2.11), l = 0.285 D + d, which does not
    /// vanish as d → 0 (docs/errata.md E9).
    #[default]
    Thesis,
    /// The exact arc of (2.10): l = (D/2) arccos(1 − 2d/D), which tends to √(D d) as d → 0.
    ExactArc,
    /// A round wheel: the exact arc, and the traverse removing the stock the wheel meets ahead
    /// of its tip, b v_t d_ℓ ((1) of proofs/force_law_on_a_rough_edge.md), not b v_t d.
    RoundWheel,
}

impl ForceLaw {
    /// Every law, the thesis' first.
    pub const ALL: [ForceLaw; 3] = [ForceLaw::Thesis, ForceLaw::ExactArc, ForceLaw::RoundWheel];

    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            ForceLaw::Thesis => "thesis",
            ForceLaw::ExactArc => "exact_arc",
            ForceLaw::RoundWheel => "round_wheel",
        }
    }
}

/// A name that is not a force law's, and the rule: the names accepted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("must be one of thesis, exact_arc, round_wheel (docs/model-variants.md)")]
pub struct UnknownForceLaw;

impl std::str::FromStr for ForceLaw {
    type Err = UnknownForceLaw;

    /// The law of a scenario file's name ([`ForceLaw::name`]).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ForceLaw::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or(UnknownForceLaw)
    }
}

/// Parameters of the grinding-force law (2.17), SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrindingParams {
    /// Width of cut b (the plate's thickness), m.
    pub width: f64,
    /// Wheel diameter D, m.
    pub wheel_diameter: f64,
    /// Grinding friction μ = F_t/F_n, eq. (2.6).
    pub mu: f64,
    /// Metal removal parameter Λm, m³/(s·N), eq. (2.3).
    pub removal_parameter: f64,
    /// The plunge term's contact arc: the thesis' (default) or the exact one.
    #[serde(default)]
    pub law: ForceLaw,
}

impl GrindingParams {
    /// The thesis' values: b = 10 mm, D = 50.8 mm, μ = 0.7, Λm = 1.0e-8 m³/(s·kgf)
    /// (per second, not per minute as printed: docs/errata.md E1).
    pub fn thesis() -> Self {
        GrindingParams {
            width: 0.010,
            wheel_diameter: 0.0508,
            mu: 0.7,
            removal_parameter: 1.0e-8 / KGF,
            law: ForceLaw::Thesis,
        }
    }

    /// Parameters checked: b, D, Λm finite and > 0, μ finite and ≥ 0.
    pub fn new(
        width: f64,
        wheel_diameter: f64,
        mu: f64,
        removal_parameter: f64,
    ) -> Result<Self, ModelError> {
        let p = GrindingParams {
            width,
            wheel_diameter,
            mu,
            removal_parameter,
            law: ForceLaw::Thesis,
        };
        p.validate()?;
        Ok(p)
    }

    /// The rules of [`GrindingParams::new`].
    pub fn validate(&self) -> Result<(), ModelError> {
        for (field, v) in [
            ("width", self.width),
            ("wheel_diameter", self.wheel_diameter),
            ("removal_parameter", self.removal_parameter),
        ] {
            require_positive(field, v)?;
        }
        require_friction("mu", self.mu)?;
        Ok(())
    }

    /// σ_t = b/Λm of (2.17), N·s/m².
    pub fn sigma_t(&self) -> f64 {
        self.width / self.removal_parameter
    }

    /// σ_n = (0.285 D/d + 1) b/Λm of (2.17) at depth d > 0, N·s/m².
    pub fn sigma_n(&self, d: f64) -> f64 {
        (PLUNGE_COEFFICIENT * self.wheel_diameter / d + 1.0) * self.sigma_t()
    }
}

/// The largest friction coefficient μ = F_t/F_n of grinding a scenario may give (the thesis' is
/// 0.7; a wheel pulling ten times harder along the edge than into it is no grinding process).
pub const MAX_FRICTION: f64 = 10.0;

/// `mu` if 0 ≤ μ ≤ [`MAX_FRICTION`], else an error naming `field`.
pub fn require_friction(field: &str, mu: f64) -> Result<f64, ModelError> {
    if mu.is_finite() && (0.0..=MAX_FRICTION).contains(&mu) {
        Ok(mu)
    } else {
        Err(ModelError::invalid(
            field,
            mu,
            format!("must lie in [0, {MAX_FRICTION}] (F_t/F_n of grinding)"),
        ))
    }
}
