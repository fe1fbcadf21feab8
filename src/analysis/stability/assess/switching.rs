//! Stage: switching between contact modes. A common quadratic Lyapunov function over one gain
//! mode's contact modes (the SDP, verified exactly), or a dwell time from the modes' own
//! certificates (docs/stability.md, "Common Lyapunov function and dwell time").

use nalgebra::DMatrix;
use serde::Serialize;

use super::rows;
use super::table::Entry;
use crate::analysis::stability::{
    common_lyapunov, dwell_time, lyapunov_certificate, spectral_abscissa, verify_common, Common,
    LinearModel,
};

/// The common-Lyapunov result over the contact modes of one gain mode.
#[derive(Debug, Clone, Serialize)]
pub struct CommonReport {
    pub gain_mode: String,
    pub states: Vec<&'static str>,
    /// P ⪰ I with AᵢᵀP + PAᵢ ⪯ −I for every contact mode, verified exactly; or null.
    pub p: Option<Vec<Vec<f64>>>,
    /// When there is no common P: a dwell time guaranteeing stability under switching, s.
    pub dwell_time_s: Option<f64>,
    pub note: String,
}

/// The SDP over the contact modes of one gain mode (`entries`, the table's rows of gain mode
/// `gname`), on the union of their kept states.
pub(super) fn common_over_contact_modes(entries: &[&Entry], gname: &str) -> CommonReport {
    let lins: Vec<&LinearModel> = entries.iter().map(|e| &e.lin).collect();
    let mut kept: Vec<usize> = lins.iter().flat_map(|l| l.kept.iter().copied()).collect();
    kept.sort();
    kept.dedup();
    let states: Vec<&'static str> = kept.iter().map(|&k| lins[0].names[k]).collect();
    let mats: Vec<DMatrix<f64>> = lins
        .iter()
        .map(|l| DMatrix::from_fn(kept.len(), kept.len(), |i, j| l.full[(kept[i], kept[j])]))
        .collect();
    let unstable: Vec<&str> = mats
        .iter()
        .zip(entries)
        .filter(|(a, _)| spectral_abscissa(a) >= 0.0)
        .map(|(_, e)| e.contact)
        .collect();
    let mut report = CommonReport {
        gain_mode: gname.to_string(),
        states,
        p: None,
        dwell_time_s: None,
        note: String::new(),
    };
    if !unstable.is_empty() {
        report.note = format!(
            "{gname}: no common Lyapunov function and no dwell time: the contact mode(s) {} are not \
             asymptotically stable on their own",
            unstable.join(", ")
        );
        return report;
    }
    match common_lyapunov(&mats) {
        Common::Found(p) if verify_common(&p, &mats) => {
            report.p = Some(rows(&p));
            report.note = format!(
                "{gname}: a common quadratic Lyapunov function over plunging, retracting and out of \
                 contact exists (clarabel SDP, verified exactly for every mode): stable under \
                 arbitrary switching between contact modes"
            );
        }
        other => {
            let certs: Vec<(DMatrix<f64>, f64)> = mats
                .iter()
                .filter_map(|a| lyapunov_certificate(a))
                .map(|c| {
                    let n = c.p.len();
                    let p = DMatrix::from_fn(n, n, |i, j| {
                        num_traits::ToPrimitive::to_f64(&c.p[i][j]).unwrap_or(f64::NAN)
                    });
                    (p, num_traits::ToPrimitive::to_f64(&c.alpha).unwrap_or(0.0))
                })
                .collect();
            report.dwell_time_s = if certs.len() == mats.len() {
                dwell_time(&certs)
            } else {
                None
            };
            report.note = format!(
                "{gname}: the SDP for a common quadratic Lyapunov function is {}; {}",
                match other {
                    Common::Infeasible => "infeasible".to_string(),
                    Common::Found(_) => "solved but its P does not verify exactly".to_string(),
                    Common::Unresolved(s) => format!("unresolved ({s})"),
                },
                match report.dwell_time_s {
                    Some(t) => format!("switching between contact modes no faster than every {t:.4e} s is stable (dwell time from the modes' certificates)"),
                    None => "no dwell time could be computed".to_string(),
                }
            );
        }
    }
    report
}
