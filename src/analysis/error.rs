//! Why an assessment could not be made (docs/stability.md, docs/deployment.md).

use crate::sim::SimError;

/// An assessment that could not be completed. A loop that is unstable is not an error: it is
/// the verdict's answer; these are the cases where no answer can be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The run to the operating point failed.
    #[error("the run to the operating point failed: {0}")]
    Run(#[from] SimError),
    /// The task Jacobian is singular at the operating point: no linearisation there.
    #[error("the task Jacobian is singular at the operating point (t = {t} s): no linearisation")]
    Singular { t: f64 },
    /// faer's eigenvalue iteration did not converge (or the matrix holds a NaN or infinity).
    #[error("the eigenvalues of a {n}×{n} matrix could not be computed (it holds a non-finite entry, or the iteration did not converge)")]
    Eigen { n: usize },
    /// The sampled loop could not be linearised over one period.
    #[error("the sampled loop: {0}")]
    Sampled(String),
}
