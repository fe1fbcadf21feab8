//! Eigenvalues of A_d in the z-plane (faer) and what they mean for a sampled loop.

use nalgebra::DMatrix;

use crate::analysis::stability::eigen_analysis;
use crate::analysis::AnalysisError;

/// One eigenvalue z = re + i·im of A_d with its modulus |z|, the equivalent continuous pole
/// s = ln(z)/T (1/s), its damping ratio ζ = −Re s/|s| and time constant τ = −T/ln|z| (s, for
/// |z| < 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ZPole {
    pub re: f64,
    pub im: f64,
    pub modulus: f64,
    pub s_re: f64,
    pub s_im: f64,
    pub damping: f64,
    pub time_constant: Option<f64>,
}

/// The eigenvalues of A_d over period T (s), sorted by decreasing modulus.
pub fn z_poles(a: &DMatrix<f64>, period: f64) -> Result<Vec<ZPole>, AnalysisError> {
    let mut poles: Vec<ZPole> = eigen_analysis(a)?
        .iter()
        .map(|p| {
            let modulus = p.re.hypot(p.im);
            let s_re = modulus.ln() / period;
            let s_im = p.im.atan2(p.re) / period;
            let w = s_re.hypot(s_im);
            ZPole {
                re: p.re,
                im: p.im,
                modulus,
                s_re,
                s_im,
                damping: if w > 0.0 && w.is_finite() {
                    -s_re / w
                } else {
                    1.0
                },
                time_constant: (modulus < 1.0 && modulus > 0.0).then(|| -period / modulus.ln()),
            }
        })
        .collect();
    poles.sort_by(|p, q| q.modulus.total_cmp(&p.modulus).then(p.im.total_cmp(&q.im)));
    Ok(poles)
}

/// The spectral radius max |z| of A_d (0 for an empty matrix); the loop is stable if it is < 1.
/// Infinite if the eigenvalues cannot be computed: the limits' scans count that as unstable.
pub fn spectral_radius(a: &DMatrix<f64>) -> f64 {
    eigen_analysis(a).map_or(f64::INFINITY, |poles| {
        poles.iter().map(|p| p.re.hypot(p.im)).fold(0.0, f64::max)
    })
}
