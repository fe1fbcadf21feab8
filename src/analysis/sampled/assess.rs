//! The whole sampled-data assessment of one implementation: per contact and gain mode, A_d, its
//! z-plane poles, a discrete Lyapunov certificate, the stability limits and the noise gains,
//! gathered in [`SampledAnalysis`].

use rayon::prelude::*;
use serde::Serialize;

use super::discretise::{discrete_model, sampled_parts};
use super::layout::sampled_names;
use super::layout::ModeAt;
use super::limits::{
    cutoff_bands, is_stable, kept_matrix, largest_period_of, model_error_margin, period_bands_of,
    Band, Limit, Radii,
};
use super::noise::{noise_gain, output_rows, NoiseGain};
use super::period::sampled_point;
use super::poles::{z_poles, ZPole};
use super::robust::{box_operating_points, robust_box_at, RobustBox};
use crate::analysis::exact::{discrete_certificate, DiscreteCertificate};
use crate::analysis::stability::{
    operating_point, OperatingPoint, OperatingPointSpec, CONTACT_MODES,
};
use crate::analysis::AnalysisError;
use crate::model::grinding::Branch;
use crate::model::sensor::SensorFilter;
use crate::sim::{ClosedLoop, Implementation, SolverOptions, STATES};

/// One contact and gain mode of the sampled loop.
#[derive(Debug, Clone, Serialize)]
pub struct SampledModeReport {
    pub name: String,
    /// The states of w kept (those that influence the others).
    pub states: Vec<&'static str>,
    pub a_d: Vec<Vec<f64>>,
    pub poles: Vec<ZPole>,
    /// max |z|.
    pub spectral_radius: f64,
    pub stable: bool,
    /// max |z| at the implementation's T without and with the one-sample delay (the rest as
    /// given).
    pub radius_no_delay: f64,
    pub radius_delayed: f64,
    /// ρ with A_dᵀ P A_d ≺ ρ² P, verified exactly.
    pub certified_contraction: Option<f64>,
    /// The largest stable sample period (s), without and with the one-sample delay, the rest
    /// of the implementation as given.
    pub largest_period_s: Limit,
    pub largest_period_delayed_s: Limit,
    /// All the sample periods (s) at which it is stable, as bands over 10 µs … 0.5 s, without and
    /// with the delay.
    pub period_bands: Vec<Band>,
    pub period_bands_delayed: Vec<Band>,
    /// The force-sensor cut-offs (Hz) that keep it stable, as bands over 1 Hz … 10 kHz.
    pub cutoff_bands: Vec<Band>,
    /// The largest uniform error on p̂ (fraction): over-estimated, under-estimated.
    pub model_error_over: Limit,
    pub model_error_under: Limit,
    /// Stationary noise RMS at the samples; `None` if unstable.
    pub noise: Option<NoiseGain>,
}

/// The implementation analysed, in words and numbers.
#[derive(Debug, Clone, Serialize)]
pub struct ImplementationSummary {
    pub sample_period_s: f64,
    pub delay_samples: usize,
    /// "ideal", or the filter with its cut-off (Hz) and damping.
    pub sensor: String,
    pub force_std_n: f64,
    pub q_std_rad: f64,
    pub qd_std_rad_s: f64,
    pub model_error: bool,
    /// "rigid", or the compliant wrist's k_w, b_w, m_w.
    pub wrist: String,
}

/// The sampled-data assessment.
#[derive(Debug, Clone, Serialize)]
pub struct SampledAnalysis {
    pub scenario: String,
    pub implementation: ImplementationSummary,
    pub operating_point: OperatingPoint,
    pub modes: Vec<SampledModeReport>,
    /// Robust stability over p̂ error ±[`BOX_MODEL_ERROR`] × Λm ×/÷ [`BOX_LAMBDA_FACTOR`], per
    /// gain mode and cutting branch.
    pub robust: Vec<RobustBox>,
    /// Every mode at [`PATH_POINTS`] instants of the path, not only at the operating point:
    /// filled by `deburr analyze` (`study::analyze_sampled`, [`super::along_path`]); `None` where
    /// not asked for (the verdict's sampling margin) or the flat-edge run to them failed.
    pub along_path: Option<super::path::AlongPath>,
}

/// The instants of the path the sampled assessment checks besides its operating point.
pub const PATH_POINTS: usize = 21;

/// The robust box's half-width in relative p̂ error.
pub const BOX_MODEL_ERROR: f64 = 0.05;
/// The robust box's factor on Λm.
pub const BOX_LAMBDA_FACTOR: f64 = 1.25;

fn summary(imp: &Implementation) -> ImplementationSummary {
    ImplementationSummary {
        sample_period_s: imp.sample_period,
        delay_samples: imp.delay_samples,
        sensor: match imp.sensor {
            None => "ideal".into(),
            Some(SensorFilter::FirstOrder { cutoff_hz }) => {
                format!("first order, {cutoff_hz} Hz")
            }
            Some(SensorFilter::SecondOrder { cutoff_hz, damping }) => {
                format!("second order, {cutoff_hz} Hz, ζ = {damping}")
            }
        },
        force_std_n: imp.noise.force_std,
        q_std_rad: imp.noise.q_std,
        qd_std_rad_s: imp.noise.qd_std,
        model_error: imp.model.is_some(),
        wrist: match &imp.wrist {
            None => "rigid".into(),
            Some(w) => format!(
                "k_w = {} N/m, b_w = {} N·s/m, m_w = {} kg",
                w.stiffness, w.damping, w.mass
            ),
        },
    }
}

/// Assesses the implementation `imp` of the closed loop `cl` at the operating point of the
/// continuous loop (its state at `time` s on the flat edge, as [`crate::analysis::stability::assess`]),
/// per contact mode of (2.17) and gain mode, and its robust boxes. Returns the analysis and the
/// verified discrete certificates by mode name.
pub fn assess_sampled(
    name: &str,
    cl: &ClosedLoop,
    imp: &Implementation,
    opts: &SolverOptions,
    x0: [f64; STATES],
    time: f64,
) -> Result<(SampledAnalysis, Vec<(String, DiscreteCertificate)>), AnalysisError> {
    assess_sampled_scoped(name, cl, imp, opts, x0, time, true)
}

/// [`assess_sampled`] without the robust boxes (`robust` is empty): each mode's A_d, poles,
/// certificate, limits and noise gains, the same as there, bit for bit. They are what the
/// verdict's sampling margin and the claims' facts read; the boxes, each three operating points
/// and an SDP, are most of the assessment's cost (benches/README.md).
pub fn assess_sampled_modes(
    name: &str,
    cl: &ClosedLoop,
    imp: &Implementation,
    opts: &SolverOptions,
    x0: [f64; STATES],
    time: f64,
) -> Result<(SampledAnalysis, Vec<(String, DiscreteCertificate)>), AnalysisError> {
    assess_sampled_scoped(name, cl, imp, opts, x0, time, false)
}

fn assess_sampled_scoped(
    name: &str,
    cl: &ClosedLoop,
    imp: &Implementation,
    opts: &SolverOptions,
    x0: [f64; STATES],
    time: f64,
    with_boxes: bool,
) -> Result<(SampledAnalysis, Vec<(String, DiscreteCertificate)>), AnalysisError> {
    let mut continuous = cl.clone();
    continuous.implementation = None;
    let at = OperatingPointSpec::of_run(&continuous, opts, x0, time);
    let (flat, op) = operating_point(&continuous, opts, x0, at.t, at.s_range)?;
    let gain_modes = cl.controller.mode_names();
    // Each (gain mode, contact mode) is independent: on all cores, collected in order.
    let jobs: Vec<(usize, &str, Branch)> = (0..gain_modes.len())
        .flat_map(|gm| CONTACT_MODES.iter().map(move |&(c, b)| (gm, c, b)))
        .collect();
    let spec = |gm| {
        let mut s = at;
        s.gain_mode = gm;
        s
    };
    let boxes: Vec<(usize, &str, Branch)> = (0..gain_modes.len())
        .flat_map(|gm| CONTACT_MODES.iter().take(2).map(move |&(c, b)| (gm, c, b)))
        .collect();
    // The modes and the robust boxes side by side, so that both cores stay busy.
    let (analysed, robust) = rayon::join(
        || -> Result<Vec<(SampledModeReport, Option<DiscreteCertificate>)>, AnalysisError> {
            jobs.par_iter()
                .map(|&(gm, cname, branch)| {
                    let name = if gain_modes.len() > 1 {
                        format!("{}/{cname}", gain_modes[gm])
                    } else {
                        cname.to_string()
                    };
                    let at = ModeAt {
                        gain_mode: gm,
                        branch,
                    };
                    analyse_mode(&flat, imp, &op, at, name)
                })
                .collect()
        },
        || -> Vec<RobustBox> {
            if !with_boxes {
                return Vec::new();
            }
            let ops: Vec<_> = (0..gain_modes.len())
                .into_par_iter()
                .map(|gm| box_operating_points(cl, &spec(gm), BOX_LAMBDA_FACTOR))
                .collect();
            boxes
                .par_iter()
                .map(|&(gm, cname, branch)| {
                    let mut b = robust_box_at(
                        cl,
                        imp,
                        &ops[gm],
                        gm,
                        (cname, branch),
                        BOX_MODEL_ERROR,
                        BOX_LAMBDA_FACTOR,
                    );
                    if gain_modes.len() > 1 {
                        b.mode = format!("{}/{cname}", gain_modes[gm]);
                    }
                    b
                })
                .collect()
        },
    );
    let analysed = analysed?;
    let mut modes = Vec::new();
    let mut certs = Vec::new();
    for (report, cert) in analysed {
        if let Some(cert) = cert {
            certs.push((format!("sampled-{}", report.name.replace('/', "-")), cert));
        }
        modes.push(report);
    }
    Ok((
        SampledAnalysis {
            scenario: name.to_string(),
            implementation: summary(imp),
            operating_point: op,
            modes,
            robust,
            along_path: None,
        },
        certs,
    ))
}

/// One (gain mode, contact mode) of the sampled loop on the flat edge `c`, the force law held on
/// the contact mode's branch: A_d, poles, certificate, limits, noise gains.
fn analyse_mode(
    c: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    at: ModeAt,
    name: String,
) -> Result<(SampledModeReport, Option<DiscreteCertificate>), AnalysisError> {
    let singular = |_| AnalysisError::Singular { t: op.t };
    let w0 = sampled_point(c, imp, op, at).map_err(singular)?;
    let parts = sampled_parts(c, imp, op, &w0, at).map_err(singular)?;
    let (a_full, b_full) = discrete_model(&parts, imp.sample_period, imp.delay_samples);
    let (kept, a) = kept_matrix(&a_full);
    let b = nalgebra::DMatrix::from_fn(kept.len(), b_full.ncols(), |i, j| b_full[(kept[i], j)]);
    let poles = z_poles(&a, imp.sample_period)?;
    let radius = poles.first().map_or(0.0, |p| p.modulus);
    let stable = is_stable(radius);
    let cert = if stable {
        discrete_certificate(&a)
    } else {
        None
    };
    let certified_contraction = cert
        .as_ref()
        .and_then(|c| num_traits::ToPrimitive::to_f64(&c.rho));
    let rows = output_rows(c, imp, op, &w0, at.branch).map_err(singular)?;
    let noise = if stable {
        noise_gain(&a, &b, &kept, &rows, &imp.noise)
    } else {
        None
    };
    let (over, under) = model_error_margin(c, imp, op, at).map_err(singular)?;
    let mut radii = Radii::new(&parts);
    let report = SampledModeReport {
        name,
        states: {
            let names = sampled_names(&c.controller);
            kept.iter().map(|&k| names[k]).collect()
        },
        a_d: (0..a.nrows())
            .map(|i| (0..a.ncols()).map(|j| a[(i, j)]).collect())
            .collect(),
        spectral_radius: radius,
        stable,
        radius_no_delay: radii.at(imp.sample_period, 0),
        radius_delayed: radii.at(imp.sample_period, 1),
        certified_contraction,
        largest_period_s: largest_period_of(&mut radii, 0),
        largest_period_delayed_s: largest_period_of(&mut radii, 1),
        period_bands: period_bands_of(&mut radii, 0),
        period_bands_delayed: period_bands_of(&mut radii, 1),
        cutoff_bands: cutoff_bands(c, imp, op, at).map_err(singular)?,
        model_error_over: over,
        model_error_under: under,
        noise,
        poles,
    };
    Ok((report, cert))
}
