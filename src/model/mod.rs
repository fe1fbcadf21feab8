//! The physical model: pure functions of the state, generic over the scalar type.
//!
//! robot (joint space) → contour (task frames) → grinding (force law) ← edge (burrs);
//! trajectory gives the desired motion. Nothing here knows about control or simulation.

pub mod contour;
pub mod edge;
pub mod grinding;
pub mod robot;
pub mod scalar;
pub mod sensor;
pub mod trajectory;
pub mod wrist;

pub use scalar::Scalar;
