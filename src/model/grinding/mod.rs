//! The grinding-force model of chapter II: the nonlinear law (2.7)–(2.17), its linearisation
//! (2.18)–(2.21) and the environment's impedance (2.22).
//!
//! Task-space vectors are ordered X = [n, t] and F = [F_n, F_t] (docs/conventions.md).

mod force;
mod geometry;
mod impedance;
mod leading;
mod linear;
mod params;
mod process;

pub use force::{force, force_on_branch, force_with_leading_depth, plunge_arc, Branch};
pub use geometry::{contact_angle_exact, contact_angle_thesis, plunge_coefficient_exact};
pub use impedance::impedance;
pub use leading::leading_depth;
pub use linear::{LinearForce, Nominal};
pub use params::{ForceLaw, GrindingParams, UnknownForceLaw, KGF, PLUNGE_COEFFICIENT};
pub use process::{MaterialSection, ProcessVariation, Wear, DEFAULT_TRANSITION};
