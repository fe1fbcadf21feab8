//! Stability of the closed loop: exact linearisation by dual numbers through the simulator's own
//! right-hand side, eigen analysis (faer), Lyapunov certificates verified in exact rational
//! arithmetic, common Lyapunov functions (clarabel), passivity at the contact port (KYP lemma),
//! critical gains and robustness maps, gathered by [`assess`].

mod assess;
mod blas;
mod common;
mod critical;
mod eigen;
mod frozen;
mod linearise;
mod passivity;
mod robustness;
mod sdp;
mod verdict;

pub use crate::analysis::exact::{
    lyapunov_certificate, verify_certificate, Certificate, CertificateError,
};
pub use assess::{
    assess, rebalanced, Analysis, Certificates, CommonReport, CriticalGain, ModeReport,
    CONTACT_MODES,
};
pub use blas::release_idle_threads;
pub use common::{
    common_discrete_lyapunov, common_lyapunov, dwell_time, verify_common, verify_common_decay,
    Common,
};
pub use critical::{critical_scale, spectral_abscissa, GainScale};
pub use eigen::{eigen_analysis, Pole};
pub use frozen::{
    common_decay, frozen_estimates, frozen_report, FrozenError, FrozenEstimate, FrozenFamily,
    FrozenReport, REPORT_RATIOS,
};
pub use linearise::{
    flat_edge, joint_state, linearise, operating_point, operating_points, reduce, state_names,
    task_point, task_rhs, task_rhs_port, LinearModel, OperatingPoint,
};
pub use passivity::{
    environment_passivity, impedance_floor, kyp, passivity, port_force_at, port_model, sweep,
    verify_passivity, EnvironmentPassivity, FrequencySweep, Passivity, PassivityCertificate,
    PortModel,
};
pub use robustness::{
    grid_attempts, grid_operating_point, map_abscissa, stability_point, OperatingPointSpec,
    RobustnessMap, LAMBDA_RANGE, MARGINAL, STABILITY_METRICS,
};
pub use verdict::{
    classify, overall, Class, GainMargin, Margins, ModeVerdict, PortMargin, SamplingMargin,
    StabilityVerdict,
};
