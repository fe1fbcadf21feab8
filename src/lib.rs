//! deburr: a verification-focused toolkit for robotic deburring and edge grinding, after the
//! thesis *Position/force control of manipulators used for deburring and grinding*.
//!
//! Layout (docs/architecture.md): [`model`] (robot, contours, grinding force, edges,
//! trajectories; scalar-generic) → control → simulation → analysis → records. The command-line
//! interface lives in [`cli`].

pub mod cli;
pub mod error;
pub mod model;

pub use error::ModelError;
