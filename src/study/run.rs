//! One scenario's run.

use super::StudyError;
use crate::scenario::Scenario;
use crate::sim::{simulate, SolverStats, Trace};

/// Runs the scenario, reporting the simulated time (s) to `progress` as it goes.
pub fn run_scenario(
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<(Trace, SolverStats), StudyError> {
    simulate(sc.closed_loop(), sc.options(), sc.x0(), progress).map_err(|e| {
        StudyError::Simulation {
            scenario: sc.name().to_string(),
            source: e,
        }
    })
}
