//! Stability of the closed loop: exact linearisation by dual numbers through the simulator's own
//! right-hand side, eigen analysis (faer), Lyapunov certificates verified in exact rational
//! arithmetic, and critical gains.

mod certificate;
mod common;
mod critical;
mod eigen;
mod linearise;
mod robustness;

pub use certificate::{lyapunov_certificate, verify_certificate, Certificate, CertificateError};
pub use common::{common_lyapunov, dwell_time, verify_common, Common};
pub use critical::{critical_scale, spectral_abscissa, GainScale};
pub use eigen::{eigen_analysis, Pole};
pub use linearise::{
    flat_edge, linearise, operating_point, reduce, task_point, task_rhs, LinearModel,
    OperatingPoint, STATE_NAMES,
};
pub use robustness::{map_depth_lambda, map_lambda_mu, RobustnessMap};
