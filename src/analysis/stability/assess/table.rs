//! Stage 1 of the assessment: each (gain mode, contact mode) of the loop linearised once, the
//! table every later stage reads (docs/stability.md, "Exact linearisation").

use super::CONTACT_MODES;
use crate::analysis::stability::{linearise, LinearModel, OperatingPoint};
use crate::analysis::AnalysisError;
use crate::model::grinding::Branch;
use crate::sim::ClosedLoop;

/// One row of the table.
pub(super) struct Entry {
    /// The gain mode's index.
    pub gain_mode: usize,
    /// The contact mode of (2.17).
    pub contact: &'static str,
    pub branch: Branch,
    /// "plunging", or "force/plunging" when the controller has several gain modes.
    pub name: String,
    pub lin: LinearModel,
}

/// The table over every gain mode of `flat`'s controller and every contact mode, in that order
/// (gain mode outer); an error if a mode cannot be linearised (a singular Jacobian).
pub(super) fn linearisations(
    flat: &ClosedLoop,
    op: &OperatingPoint,
) -> Result<Vec<Entry>, AnalysisError> {
    let gain_modes = flat.controller.mode_names();
    let mut out = Vec::new();
    for (gm, &gname) in gain_modes.iter().enumerate() {
        for (cname, branch) in CONTACT_MODES {
            let lin =
                linearise(flat, op, branch, gm).map_err(|_| AnalysisError::Singular { t: op.t })?;
            out.push(Entry {
                gain_mode: gm,
                contact: cname,
                branch,
                name: if gain_modes.len() > 1 {
                    format!("{gname}/{cname}")
                } else {
                    cname.to_string()
                },
                lin,
            });
        }
    }
    Ok(out)
}
