//! The convergence study of `deburr run --convergence`: the scenario re-run at rtol/100 and
//! every output compared (analysis::convergence), with the stated tolerance.

use serde::Serialize;

use super::StudyError;
use crate::analysis::{compare_traces, ColumnDifference};
use crate::scenario::Scenario;
use crate::sim::Trace;

/// The stated convergence tolerance, relative to each output's range, as a multiple of rtol:
/// an adaptive method's global error is typically 10–1000 times its local tolerance, and the
/// forces differentiate the state (the plunge term multiplies v_n by 1.5e5 N·s/m).
pub const CONVERGENCE_FACTOR: f64 = 1000.0;

/// How much tighter the reference run's rtol is.
pub const REFERENCE_FACTOR: f64 = 100.0;

/// The convergence report: differences to a run at rtol/100, and the stated tolerance.
#[derive(Debug, Clone, Serialize)]
pub struct Convergence {
    pub rtol: f64,
    pub reference_rtol: f64,
    /// A column passes when its relative difference is at most this (1000 × rtol).
    pub tolerance: f64,
    pub columns: Vec<ColumnDifference>,
    pub passed: bool,
}

impl Convergence {
    /// The verdict on the columns of a run at `rtol` against one at `reference_rtol`: each
    /// passes within [`CONVERGENCE_FACTOR`] × rtol of its scale, or below its absolute floor.
    pub fn of(rtol: f64, reference_rtol: f64, columns: Vec<ColumnDifference>) -> Self {
        let tolerance = CONVERGENCE_FACTOR * rtol;
        let passed = columns.iter().all(|c| c.passes(tolerance));
        Convergence {
            rtol,
            reference_rtol,
            tolerance,
            columns,
            passed,
        }
    }

    /// The columns above the tolerance.
    pub fn failures(&self) -> usize {
        self.columns
            .iter()
            .filter(|c| !c.passes(self.tolerance))
            .count()
    }

    /// The report's text: one line per output, then the verdict.
    pub fn to_text(&self) -> String {
        let mut out = format!(
            "convergence: against rtol = {:.1e}; a column passes when max|diff| ≤ {:.1e} × \
             max|value|, or is below its absolute floor (1 nm, 1 µN, 1 µN·m: round-off)\n",
            self.reference_rtol, self.tolerance
        );
        for c in &self.columns {
            out += &format!(
                "  {:<5} max|diff| = {:.3e}  (scale {:.3e}, relative {:.3e}) {}\n",
                c.column,
                c.max_abs,
                c.scale,
                c.relative,
                if c.passes(self.tolerance) {
                    "ok"
                } else {
                    "ABOVE TOLERANCE"
                }
            );
        }
        out += if self.passed {
            "  all outputs converged within the stated tolerance\n"
        } else {
            "  some outputs differ by more than the stated tolerance\n"
        };
        out
    }
}

/// Re-runs `sc` at rtol/[`REFERENCE_FACTOR`] and compares `trace` (its run at its own rtol)
/// with it, reporting the reference run's simulated time (s) to `progress`.
pub fn convergence(
    sc: &Scenario,
    trace: &Trace,
    progress: &mut dyn FnMut(f64),
) -> Result<Convergence, StudyError> {
    let fine = sc.clone().with_solver(crate::sim::SolverOptions {
        rtol: sc.options().rtol / REFERENCE_FACTOR,
        ..*sc.options()
    })?;
    let (reference, _) = super::run_scenario(&fine, progress)?;
    Ok(Convergence::of(
        sc.options().rtol,
        fine.options().rtol,
        compare_traces(trace, &reference),
    ))
}
