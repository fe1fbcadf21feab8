//! The JSON of `deburr analyze`: the continuous analysis, the sampled one if any, a schema
//! version and the unit of every numeric field (docs/stability.md, "JSON").

use serde::Serialize;

use crate::analysis::sampled::{SampledAnalysis, SimulatedNoise};
use crate::analysis::stability::Analysis;

/// The schema's name and version: raised when a field changes meaning or is removed.
pub const ANALYSIS_SCHEMA: &str = "deburr.analysis/2";

/// The unit of every numeric field, by its path (`[]` an array's elements). "1": a pure number.
/// State vectors and matrices over states are in the states' units: n, t in m; n_dot, t_dot in
/// m/s; the controller's integrator states in the units it gives them (`control::Law::STATES`:
/// int_e_pn, int_e_pt in m·s and int_e_fn, int_e_ft in N·s for the thesis' controllers; p_a in
/// m and w_a in m/s for the admittance).
pub const ANALYSIS_UNITS: &[(&str, &str)] = &[
    ("verdict.task_duration_s", "s"),
    ("verdict.modes[].abscissa_per_s", "1/s"),
    ("verdict.modes[].slowest_time_constant_s", "s"),
    ("verdict.margins.gain.margin_db", "dB"),
    ("verdict.margins.gain.factor", "1 (× the scenario's gain)"),
    ("verdict.margins.passivity[].nu", "(m/s)/N"),
    ("verdict.margins.passivity[].certified_nu", "(m/s)/N"),
    ("verdict.margins.sampling.period_s", "s"),
    ("verdict.margins.sampling.delay_samples", "samples"),
    ("operating_point.t", "s"),
    ("operating_point.depth", "m"),
    ("operating_point.edge_layer", "m"),
    ("operating_point.v_n", "m/s"),
    ("operating_point.v_t", "m/s"),
    ("operating_point.f_n", "N"),
    ("operating_point.f_t", "N"),
    ("operating_point.state[]", "the states' units"),
    ("modes[].a_matrix[][]", "1/s in the states' units"),
    ("modes[].eigenvalues[][]", "1/s"),
    ("modes[].poles[].re", "1/s"),
    ("modes[].poles[].im", "rad/s"),
    ("modes[].poles[].damping", "1"),
    ("modes[].poles[].natural_frequency", "rad/s"),
    ("modes[].poles[].time_constant", "s"),
    ("modes[].stiffness_ratio", "1"),
    (
        "modes[].lyapunov_p[][]",
        "the inverse squared states' units",
    ),
    ("modes[].certified_decay_rate", "1/s"),
    ("modes[].critical_gains[].value", "the gain's `unit`"),
    (
        "modes[].critical_gains[].critical_value",
        "the gain's `unit`",
    ),
    (
        "modes[].critical_gains[].lower_critical_value",
        "the gain's `unit`",
    ),
    ("modes[].critical_gains[].scale.upper", "1 (× value)"),
    ("modes[].critical_gains[].scale.lower", "1 (× value)"),
    ("modes[].critical_gains[].scale.searched[]", "1 (× value)"),
    ("common_lyapunov_p[][]", "the inverse squared states' units"),
    (
        "common_by_gain_mode[].p[][]",
        "the inverse squared states' units",
    ),
    ("dwell_time_s", "s"),
    ("common_by_gain_mode[].dwell_time_s", "s"),
    ("passivity[].minimal_order", "states"),
    ("passivity[].poles[][]", "1/s"),
    ("passivity[].sweep.omega[]", "rad/s"),
    ("passivity[].sweep.floor[]", "(m/s)/N"),
    ("passivity[].sweep.ceiling[]", "(m/s)/N"),
    ("passivity[].sweep.min", "(m/s)/N"),
    ("passivity[].sweep.omega_at_min", "rad/s"),
    ("passivity[].sweep.peak_gain", "(m/s)/N"),
    ("passivity[].nu_sdp", "(m/s)/N"),
    ("passivity[].certified_nu", "(m/s)/N"),
    ("environment[].k_e[][]", "N/m"),
    ("environment[].b_e[][]", "N·s/m"),
    ("environment[].det_sym_b", "(N·s/m)²"),
    ("environment[].floor[][]", "[rad/s, N·s/m]"),
    ("adaptive.ratios[]", "1 (× the plant's Λm)"),
    ("adaptive.decay_rate", "1/s"),
    ("adaptive.slowest_model", "1/s"),
    ("sampled.implementation.sample_period_s", "s"),
    ("sampled.implementation.delay_samples", "samples"),
    ("sampled.implementation.force_std_n", "N"),
    ("sampled.implementation.q_std_rad", "rad"),
    ("sampled.implementation.qd_std_rad_s", "rad/s"),
    ("sampled.operating_point.t", "s"),
    ("sampled.operating_point.depth", "m"),
    ("sampled.operating_point.edge_layer", "m"),
    ("sampled.operating_point.v_n", "m/s"),
    ("sampled.operating_point.v_t", "m/s"),
    ("sampled.operating_point.f_n", "N"),
    ("sampled.operating_point.f_t", "N"),
    ("sampled.operating_point.state[]", "the states' units"),
    ("sampled.modes[].a_d[][]", "1 in the states' units"),
    ("sampled.modes[].poles[].re", "1"),
    ("sampled.modes[].poles[].im", "1"),
    ("sampled.modes[].poles[].modulus", "1"),
    ("sampled.modes[].poles[].s_re", "1/s"),
    ("sampled.modes[].poles[].s_im", "rad/s"),
    ("sampled.modes[].poles[].damping", "1"),
    ("sampled.modes[].poles[].time_constant", "s"),
    ("sampled.modes[].spectral_radius", "1"),
    ("sampled.modes[].radius_no_delay", "1"),
    ("sampled.modes[].radius_delayed", "1"),
    ("sampled.modes[].certified_contraction", "1"),
    ("sampled.modes[].largest_period_s.value", "s"),
    ("sampled.modes[].largest_period_delayed_s.value", "s"),
    ("sampled.modes[].period_bands[].lo", "s"),
    ("sampled.modes[].period_bands[].hi", "s"),
    ("sampled.modes[].period_bands_delayed[].lo", "s"),
    ("sampled.modes[].period_bands_delayed[].hi", "s"),
    ("sampled.modes[].cutoff_bands[].lo", "Hz"),
    ("sampled.modes[].cutoff_bands[].hi", "Hz"),
    (
        "sampled.modes[].model_error_over.value",
        "1 (relative error on p̂)",
    ),
    (
        "sampled.modes[].model_error_under.value",
        "1 (relative error on p̂)",
    ),
    ("sampled.modes[].noise.e_n_per_force_m_per_n", "m/N"),
    ("sampled.modes[].noise.e_n_per_angle_m_per_rad", "m/rad"),
    (
        "sampled.modes[].noise.e_n_per_velocity_m_per_rad_s",
        "m/(rad/s)",
    ),
    ("sampled.modes[].noise.f_n_per_force", "N/N"),
    ("sampled.modes[].noise.e_n_rms_m", "m"),
    ("sampled.modes[].noise.f_n_rms_n", "N"),
    ("sampled.robust[].model_error", "1 (relative error on p̂)"),
    ("sampled.robust[].lambda_factor", "1 (× Λm)"),
    ("sampled.robust[].vertex_radii[]", "1"),
    ("sampled.robust[].grid_points", "points"),
    ("sampled.robust[].grid_verified", "points"),
    ("sampled.along_path.times_s[]", "s"),
    ("sampled.along_path.modes[].radii[]", "1 (max |z|)"),
    ("sampled.along_path.modes[].worst_t_s", "s"),
    ("sampled.along_path.modes[].worst_radius", "1 (max |z|)"),
    ("sampled_noise_simulated.e_n_rms_m", "m"),
    ("sampled_noise_simulated.f_n_rms_n", "N"),
    ("sampled_noise_simulated.from_s", "s"),
    ("sampled_noise_simulated.seed", "1"),
];

#[derive(Serialize)]
struct Json<'a> {
    schema: &'static str,
    units: std::collections::BTreeMap<&'static str, &'static str>,
    #[serde(flatten)]
    continuous: &'a Analysis,
    #[serde(skip_serializing_if = "Option::is_none")]
    sampled: Option<&'a SampledAnalysis>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sampled_noise_simulated: Option<&'a SimulatedNoise>,
}

/// The analysis as pretty JSON with its schema and units, ending in a newline.
pub fn analysis_json(
    a: &Analysis,
    sampled: Option<&SampledAnalysis>,
    noise: Option<&SimulatedNoise>,
) -> Result<String, serde_json::Error> {
    let json = Json {
        schema: ANALYSIS_SCHEMA,
        units: ANALYSIS_UNITS.iter().copied().collect(),
        continuous: a,
        sampled,
        sampled_noise_simulated: noise,
    };
    Ok(serde_json::to_string_pretty(&json)? + "\n")
}
