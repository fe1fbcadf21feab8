//! Whole-scenario studies: what `deburr run`, `reproduce`, `analyze` and `sensitivity` compute,
//! above `scenario` and `sweep` and below `cli`, which only parses their arguments and prints
//! their results (docs/architecture.md). Nothing here writes a file or draws a progress bar: long
//! work reports through a callback.

mod assess;
mod claims;
mod convergence;
mod reproduce;
mod run;
mod sensitivity;

pub use assess::{
    analyze_sampled, analyze_scenario, assess_for_facts, SampledResult, ScenarioAnalysis,
};
pub use claims::{claim_assessments, claim_facts, claim_facts_with_law, own_outcomes};
pub use convergence::{convergence, Convergence, CONVERGENCE_FACTOR, REFERENCE_FACTOR};
pub use reproduce::{reproduce_all, reproduce_with_law, Reproduction};
pub use run::run_scenario;
pub use sensitivity::{sensitivity, sensitivity_table, LAWS};

use crate::analysis::AnalysisError;
use crate::sim::SimError;

/// Why a study could not be completed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A bad parameter or value.
    #[error(transparent)]
    Model(#[from] crate::error::ModelError),
    /// A scenario that does not load.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// A bad sweep point (the robustness maps are sweeps).
    #[error(transparent)]
    Sweep(#[from] crate::sweep::PointError),
    /// A run that failed.
    #[error("{scenario}: {source}")]
    Simulation {
        scenario: String,
        #[source]
        source: SimError,
    },
    /// An assessment that could not be made.
    #[error("{scenario}: {source}")]
    Analysis {
        scenario: String,
        #[source]
        source: AnalysisError,
    },
    /// A figure that could not be drawn.
    #[error("{figure}: {message}")]
    Figure { figure: String, message: String },
    /// A scenario a study needs that is missing from, or failed in, the runs it made.
    #[error("{scenario}: {reason}")]
    Missing { scenario: String, reason: String },
}
