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
            }
        })
        .collect()
}
