//! Eigenvalues of A with faer, and what they mean.

use faer::Mat;
use nalgebra::DMatrix;

use crate::analysis::AnalysisError;

/// One eigenvalue λ = re + i·im (1/s) with its damping ratio ζ = −re/|λ| (none for λ = 0, a
/// marginal mode), natural frequency ω_n = |λ| (rad/s) and time constant τ = −1/re (s, for
/// re < 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Pole {
    pub re: f64,
    pub im: f64,
    pub damping: Option<f64>,
    pub natural_frequency: f64,
    pub time_constant: Option<f64>,
}

/// The eigenvalues of a real square matrix, sorted by real part then imaginary part; an error if
/// the matrix holds a non-finite entry or the iteration does not converge.
pub fn eigen_analysis(a: &DMatrix<f64>) -> Result<Vec<Pole>, AnalysisError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::Eigen { n });
    }
    let m = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let ev = m.eigenvalues().map_err(|_| AnalysisError::Eigen { n })?;
    let mut poles: Vec<Pole> = ev
        .iter()
        .map(|z| {
            let (re, im) = (z.re, z.im);
            let w = (re * re + im * im).sqrt();
            Pole {
                re,
                im,
                damping: (w > 0.0).then(|| -re / w),
                natural_frequency: w,
                time_constant: (re < 0.0).then(|| -1.0 / re),
            }
        })
        .collect();
    poles.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    Ok(poles)
}
