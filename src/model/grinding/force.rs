//! The nonlinear grinding-force law, eq. (2.17).

use nalgebra::Vector2;

use super::{GrindingParams, PLUNGE_COEFFICIENT};
use crate::model::scalar::{c, Scalar};

/// Which smooth piece of (2.17) applies: the unit steps u(d), u(v_t), u(v_n).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Branch {
    /// d > 0: the wheel is in the material.
    pub contact: bool,
    /// v_t > 0: the traverse term σ_t v_t d acts.
    pub traversing: bool,
    /// v_n > 0: the plunge term σ_n v_n d acts.
    pub plunging: bool,
}

impl Branch {
    /// The branch (2.17) selects at depth d (m), normal speed v_n and tangential speed v_t (m/s).
    pub fn of<T: Scalar>(d: T, v_n: T, v_t: T) -> Branch {
        Branch {
            contact: d > T::zero(),
            traversing: v_t > T::zero(),
            plunging: v_n > T::zero(),
        }
    }

    /// Cutting while plunging: d > 0, v_t > 0, v_n > 0.
    pub const PLUNGING: Branch = Branch {
        contact: true,
        traversing: true,
        plunging: true,
    };
    /// Cutting while retracting: d > 0, v_t > 0, v_n ≤ 0.
    pub const RETRACTING: Branch = Branch {
        contact: true,
        traversing: true,
        plunging: false,
    };
    /// Out of contact: d ≤ 0.
    pub const OUT_OF_CONTACT: Branch = Branch {
        contact: false,
        traversing: true,
        plunging: false,
    };
}

/// The grinding force [F_n, F_t] in N on a given branch of (2.17), a smooth function of
/// (d, v_n, v_t): F_n = [τ σ_t v_t + π σ_n v_n] d, F_t = μ F_n, with τ, π ∈ {0, 1} the branch's
/// steps and σ_n d = (0.285 D + d) b/Λm (no division by d, so the plunge term is finite as
/// d → 0⁺: it jumps from 0.285 D v_n b/Λm to 0 at d = 0; docs/errata.md E9).
pub fn force_on_branch<T: Scalar>(
    p: &GrindingParams,
    branch: Branch,
    d: T,
    v_n: T,
    v_t: T,
) -> Vector2<T> {
    if !branch.contact {
        return Vector2::zeros();
    }
    let inv_lambda: T = c(p.width / p.removal_parameter);
    let mut f_n = T::zero();
    if branch.traversing {
        f_n += v_t * d;
    }
    if branch.plunging {
        f_n += (c::<T>(PLUNGE_COEFFICIENT * p.wheel_diameter) + d) * v_n;
    }
    f_n *= inv_lambda;
    Vector2::new(f_n, f_n * c(p.mu))
}

/// Normal and tangential grinding force [F_n, F_t] in N, eq. (2.17):
/// F_n = u(d)[u(v_t) σ_t v_t + u(v_n) σ_n v_n] d, F_t = μ F_n; d the depth of cut (m), v_n the
/// tool's speed into the material, v_t its speed along the edge (m/s).
pub fn force<T: Scalar>(p: &GrindingParams, d: T, v_n: T, v_t: T) -> Vector2<T> {
    force_on_branch(p, Branch::of(d, v_n, v_t), d, v_n, v_t)
}
