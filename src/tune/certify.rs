//! The result certified (docs/tuning.md, "Certificates"): at a denser family of instants than
//! the search's, for every contact and gain mode, the A_d of each point of the uncertainty box's
//! 3 × 3 grid (Λm × p̂) gets a discrete Lyapunov certificate verified in exact rationals, and the
//! four corners a common P where the SDP finds one (`analysis::sampled::robust_over_grid`).

use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

use super::evaluate::Problem;
use crate::analysis::exact::{discrete_certificate, DiscreteCertificate};
use crate::analysis::sampled::{kept_discrete, mode_list, robust_over_grid, spectral_radius};
use crate::analysis::stability::OperatingPoint;
use crate::sim::{ClosedLoop, Implementation};

/// One mode at one instant over the box.
#[derive(Debug, Clone, Serialize)]
pub struct PointCertificate {
    pub t_s: f64,
    pub mode: String,
    /// max |z| at the grid's points, [Λm][p̂] (NaN where a point failed).
    pub radii: Vec<Vec<f64>>,
    /// Grid points whose own certificate verified exactly, of 9.
    pub certified: usize,
    /// A common P over the four corners verified exactly at each.
    pub common_verified: bool,
    pub note: String,
}

/// The certificate of the result.
#[derive(Debug, Clone, Serialize)]
pub struct Certification {
    pub points: Vec<PointCertificate>,
    /// Every grid point of every instant and mode certified.
    pub all_certified: bool,
    /// Instants × modes with a verified common P over the corners.
    pub common: usize,
    pub total: usize,
    /// The largest max |z| over everything certified, and where.
    pub worst_radius: f64,
    pub worst_at: String,
    /// The nominal box point's certificates, by mode, one per instant (to write as files).
    #[serde(skip)]
    pub nominal: Vec<(String, Vec<(f64, DiscreteCertificate)>)>,
}

impl Problem<'_> {
    /// Certifies the candidate at `values` over `points` instants of the path and the box.
    pub fn certify(&self, values: &[f64], points: usize) -> Result<Certification, String> {
        let (cl, imp) = self.candidate(values);
        let lambdas = self.settings.uncertainty.lambda_factors();
        let pfs = self.settings.uncertainty.p_factors();
        let families: Vec<(ClosedLoop, Vec<OperatingPoint>)> = self
            .families(&cl, points)?
            .into_iter()
            .map(|f| (f.flat, f.points))
            .collect();
        let imps: Vec<Option<Implementation>> = pfs
            .iter()
            .map(|&pf| self.with_model_factor(&cl, &imp, pf))
            .collect();
        let modes = mode_list(cl.controller().mode_names());
        let n_t = families[0].1.len();
        let jobs: Vec<(usize, usize)> = (0..modes.len())
            .flat_map(|m| (0..n_t).map(move |k| (m, k)))
            .collect();
        let results: Vec<(PointCertificate, Option<DiscreteCertificate>)> = jobs
            .par_iter()
            .map(|&(m, k)| {
                let (name, at) = &modes[m];
                let grid: Vec<Vec<Option<DMatrix<f64>>>> = families
                    .iter()
                    .map(|(flat, pts)| {
                        imps.iter()
                            .map(|i| {
                                i.as_ref()
                                    .and_then(|i| kept_discrete(flat, i, &pts[k], *at).ok())
                            })
                            .collect()
                    })
                    .collect();
                let certs: Vec<Vec<Option<DiscreteCertificate>>> = grid
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|a| a.as_ref().and_then(discrete_certificate))
                            .collect()
                    })
                    .collect();
                let certified = certs.iter().flatten().filter(|c| c.is_some()).count();
                let robust = robust_over_grid(name.clone(), 0.0, 0.0, &grid);
                let radii = grid
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|a| a.as_ref().map_or(f64::NAN, spectral_radius))
                            .collect()
                    })
                    .collect();
                (
                    PointCertificate {
                        t_s: families[1.min(families.len() - 1)].1[k].t,
                        mode: name.clone(),
                        radii,
                        certified,
                        common_verified: robust.common_verified,
                        note: robust.note,
                    },
                    certs[1.min(certs.len() - 1)][1.min(imps.len() - 1)].clone(),
                )
            })
            .collect();
        let mut worst = (f64::NEG_INFINITY, String::new());
        for (p, _) in &results {
            for r in p.radii.iter().flatten() {
                let r = if r.is_nan() { f64::INFINITY } else { *r };
                if r > worst.0 {
                    worst = (r, format!("t = {:.2} s, {}", p.t_s, p.mode));
                }
            }
        }
        let total = results.len();
        let grid_size = lambdas.len() * pfs.len();
        let mut nominal: Vec<(String, Vec<(f64, DiscreteCertificate)>)> =
            modes.iter().map(|(n, _)| (n.clone(), Vec::new())).collect();
        for ((m, _), (p, c)) in jobs.iter().zip(&results) {
            if let Some(c) = c {
                nominal[*m].1.push((p.t_s, c.clone()));
            }
        }
        let points: Vec<PointCertificate> = results.into_iter().map(|(p, _)| p).collect();
        Ok(Certification {
            all_certified: points.iter().all(|p| p.certified == grid_size),
            common: points.iter().filter(|p| p.common_verified).count(),
            total,
            worst_radius: worst.0,
            worst_at: worst.1,
            points,
            nominal,
        })
    }
}
