//! The nonlinear grinding-force law, eq. (2.17).

use nalgebra::Vector2;

use super::{ForceLaw, GrindingParams, PLUNGE_COEFFICIENT};
use crate::model::scalar::{c, re, Scalar};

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
/// steps and σ_n d = l(d) b/Λm with the contact arc l of [`plunge_arc`]: the thesis'
/// (0.285 D + d), finite as d → 0⁺, so the plunge term jumps from 0.285 D v_n b/Λm to 0 at
/// d = 0 (docs/errata.md E9); the exact arc's vanishes there.
pub fn force_on_branch<T: Scalar>(
    p: &GrindingParams,
    branch: Branch,
    d: T,
    v_n: T,
    v_t: T,
) -> Vector2<T> {
    force_with_leading_depth(p, branch, d, d, v_n, v_t)
}

/// [`force_on_branch`] with the traverse removing the depth `d_lead` (m) instead of the tip's d:
/// F_n = [τ σ_t v_t d_ℓ + π σ_n v_n d]; under the `round_wheel` law the plunge term acts only
/// while the tip is in the stock (d > 0), and d_ℓ is [`super::leading_depth`]; the others have
/// d_ℓ = d.
pub fn force_with_leading_depth<T: Scalar>(
    p: &GrindingParams,
    branch: Branch,
    d: T,
    d_lead: T,
    v_n: T,
    v_t: T,
) -> Vector2<T> {
    if !branch.contact {
        return Vector2::zeros();
    }
    let inv_lambda: T = c(p.width / p.removal_parameter);
    let mut f_n = T::zero();
    if branch.traversing {
        f_n += v_t * d_lead;
    }
    if branch.plunging && (p.law != ForceLaw::RoundWheel || re(d) > 0.0) {
        f_n += plunge_arc(p, d) * v_n;
    }
    f_n *= inv_lambda;
    Vector2::new(f_n, f_n * c(p.mu))
}

/// The contact arc l (m) over which the plunge feeds material, (2.9) Γ_mn = l v_n b, at depth
/// d (m): the thesis' l = 0.285 D + d of (2.12)–(2.15) (from the expansion (2.11)), or the exact
/// l = (D/2) θ with θ = arccos(1 − 2d/D) of (2.10) (docs/model-variants.md). The exact arc's
/// argument is held in [−1, 1] (d ≤ D).
pub fn plunge_arc<T: Scalar>(p: &GrindingParams, d: T) -> T {
    match p.law {
        ForceLaw::Thesis => c::<T>(PLUNGE_COEFFICIENT * p.wheel_diameter) + d,
        ForceLaw::ExactArc | ForceLaw::RoundWheel => {
            let x = T::one() - d * c::<T>(2.0 / p.wheel_diameter);
            let x = if re(x) < -1.0 { c(-1.0) } else { x };
            c::<T>(0.5 * p.wheel_diameter) * x.acos()
        }
    }
}

/// Normal and tangential grinding force [F_n, F_t] in N, eq. (2.17):
/// F_n = u(d)[u(v_t) σ_t v_t + u(v_n) σ_n v_n] d, F_t = μ F_n; d the depth of cut (m), v_n the
/// tool's speed into the material, v_t its speed along the edge (m/s).
pub fn force<T: Scalar>(p: &GrindingParams, d: T, v_n: T, v_t: T) -> Vector2<T> {
    force_on_branch(p, Branch::of(d, v_n, v_t), d, v_n, v_t)
}
