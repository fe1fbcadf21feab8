//! Convergence: the largest difference of each output between two runs of one scenario.

use serde::Serialize;

use super::column;
use crate::sim::Trace;

/// The largest difference of one output column between two traces on the same time grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnDifference {
    pub column: String,
    /// max |a − b| in the column's unit.
    pub max_abs: f64,
    /// max |b| of the reference run.
    pub scale: f64,
    /// max_abs / scale.
    pub relative: f64,
    /// The absolute floor, in the column's unit: a difference at most this is round-off,
    /// whatever the scale (a column that is zero to round-off has no scale to be relative to).
    pub floor: f64,
}

impl ColumnDifference {
    /// Whether the column converged: max_abs ≤ max(tolerance × scale, floor).
    pub fn passes(&self, tolerance: f64) -> bool {
        self.max_abs <= (tolerance * self.scale).max(self.floor)
    }
}

/// The absolute floor of each compared column: 1 nm for the errors (m), 1 µN for the forces
/// (N), 1 µN·m for the torques (N·m), each far below what the model resolves.
pub fn absolute_floor(column: &str) -> f64 {
    match column {
        "e_n" | "e_t" => 1e-9,
        _ => 1e-6,
    }
}

/// Differences of e_n, e_t, f_n, f_t, tau1, tau2 between `a` and the reference `b`.
pub fn compare_traces(a: &Trace, b: &Trace) -> Vec<ColumnDifference> {
    ["e_n", "e_t", "f_n", "f_t", "tau1", "tau2"]
        .iter()
        .map(|c| {
            let (mut d, mut scale) = (0.0_f64, 0.0_f64);
            for (x, y) in a.samples.iter().zip(b.samples.iter()) {
                let (u, v) = (column(x, c).unwrap(), column(y, c).unwrap());
                d = d.max((u - v).abs());
                scale = scale.max(v.abs());
            }
            ColumnDifference {
                column: c.to_string(),
                max_abs: d,
                scale,
                relative: if scale > 0.0 { d / scale } else { d },
                floor: absolute_floor(c),
            }
        })
        .collect()
}
