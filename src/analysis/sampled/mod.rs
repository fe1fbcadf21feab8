//! Stability of the sampled-data loop (docs/deployment.md, proofs/sampled_data.md): one sampling
//! period of the digital controller, its delay, the held torque and the continuous plant with
//! its sensor filter, linearised exactly into w_(k+1) = A_d w_k + B_w n_k; z-plane poles,
//! discrete Lyapunov certificates verified in exact rationals, the largest stable sample period,
//! the bands of stable sensor cut-offs, the largest model error, robust stability over a box of
//! model error and Λm (a common P over its vertices), and the noise-to-error gain.
//!
//! A_d is found two ways that must agree: by dual numbers through one period of the
//! simulator's own code ([`linearise_period`]), and by the zero-order-hold matrix exponential of
//! the continuous plant's linearisation closed by the linearised controller ([`discrete_model`]),
//! which the limits' bisections use because it is cheap.

mod assess;
mod common;
mod discretise;
mod edge_response;
mod layout;
mod limits;
mod margin;
mod noise;
mod noise_check;
mod path;
mod period;
mod poles;
mod robust;

pub use crate::analysis::exact::{
    discrete_certificate, verify_discrete, DiscreteCertificate, DiscreteCertificateError,
};
pub use assess::{
    assess_sampled, assess_sampled_modes, ImplementationSummary, SampledAnalysis,
    SampledModeReport, BOX_LAMBDA_FACTOR, BOX_MODEL_ERROR, PATH_POINTS,
};
pub use common::{common_certificate, verifies, CommonOutcome};
pub use discretise::{
    discrete_model, discrete_model_from, plant_task_rates, reduce_sampled, sampled_parts, van_loan,
    SampledParts,
};
pub use edge_response::{
    burr_response, edge_model, edge_model_mixed, edge_place, edge_response, BranchModel, EdgeModel,
    EdgeResponse, HEIGHT_STEP,
};
pub use layout::{
    sampled_names, ModeAt, NOISE, PLANT_PART, SAMPLED, SAMPLED_NAMES, W_D, W_F, W_S, W_U, W_X,
    W_XD, W_Z,
};
pub use limits::{
    bisect, cutoff_bands, is_stable, kept_discrete, kept_matrix, largest_period, largest_period_of,
    model_error_margin, period_bands, period_bands_of, radius, radius_saturation_with, radius_with,
    sampled_class, stable_with, Band, Limit, Radii, CUTOFF_RANGE, PERIOD_RANGE, STABLE_MARGIN,
};
pub use margin::{reference_implementation, sampling_margin};
pub use noise::{discrete_lyapunov, noise_at, noise_gain, output_rows, NoiseGain};
pub use noise_check::{simulated_noise, SimulatedNoise};
pub use path::{
    along_path, default_path_start, mode_list, path_times, radii_along, saturation_along,
    AlongPath, PathMode,
};
pub use period::{linearise_period, model_of, period_map, sample_output, sampled_point};
pub use poles::{spectral_radius, z_poles, ZPole};
pub use robust::{box_operating_points, robust_box, robust_box_at, robust_over_grid, RobustBox};

/// Why the sampled loop could not be linearised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampledError {
    /// The task Jacobian is singular at the operating point.
    #[error("the task Jacobian is singular at the operating point")]
    Singular,
    /// One sampling period could not be integrated.
    #[error("one sampling period could not be integrated: {0}")]
    Integration(String),
}
