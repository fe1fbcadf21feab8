//! A scenario's stability assessment: the continuous loop (docs/stability.md) with its
//! robustness maps as sweeps, the sampled-data loop of an implementation (docs/deployment.md),
//! and the verdict's sampling margin.

use super::StudyError;
use crate::analysis::sampled::{
    along_path, assess_sampled, assess_sampled_modes, default_path_start, path_times,
    reference_implementation, sampling_margin, simulated_noise, DiscreteCertificate,
    SampledAnalysis, SimulatedNoise, PATH_POINTS,
};
use crate::analysis::stability::{assess, Analysis, Certificates};
use crate::analysis::AnalysisError;
use crate::scenario::Scenario;
use crate::sim::Implementation;
use crate::sweep::maps;

/// The sampled-data assessment of one scenario, its certificates and the measured noise.
pub struct SampledResult {
    pub analysis: SampledAnalysis,
    pub certificates: Vec<(String, DiscreteCertificate)>,
    pub simulated: Option<SimulatedNoise>,
    /// Why the noise was not measured in simulation, if it was sought and not measured.
    pub simulation_note: Option<String>,
}

/// One scenario's assessment: the continuous loop, its certificates, the sweep files of its
/// robustness maps (empty without maps), and the sampled loop of the implementation asked for.
pub struct ScenarioAnalysis {
    pub analysis: Analysis,
    pub certificates: Certificates,
    pub map_sweeps: Vec<String>,
    pub sampled: Option<SampledResult>,
}

fn analysis_error(sc: &Scenario) -> impl Fn(AnalysisError) -> StudyError + '_ {
    |source| StudyError::Analysis {
        scenario: sc.name().to_string(),
        source,
    }
}

/// Assesses the sampled-data loop of a scenario with the implementation `imp` at the operating
/// point `t` s into its run; with noise, and stable while cutting, also measures the noise RMS in
/// simulation (from 2 s on).
pub fn analyze_sampled(
    sc: &Scenario,
    imp: &Implementation,
    t: f64,
) -> Result<SampledResult, StudyError> {
    let (mut analysis, certificates) =
        assess_sampled(sc.name(), sc.closed_loop(), imp, sc.options(), sc.x0(), t)
            .map_err(analysis_error(sc))?;
    let t_end = sc.options().t_end;
    analysis.along_path = along_path(
        sc.closed_loop(),
        imp,
        sc.options(),
        sc.x0(),
        &path_times(default_path_start(t_end), t_end, PATH_POINTS),
    )
    .ok();
    let cutting_stable = analysis
        .modes
        .iter()
        .filter(|m| m.name.ends_with("plunging") || m.name.ends_with("retracting"))
        .all(|m| m.stable);
    let (simulated, simulation_note) = if !imp.noise.is_some() || sc.options().t_end <= 2.0 {
        (None, None)
    } else if !cutting_stable {
        (
            None,
            Some("noise not simulated: the linearised loop is unstable while cutting".into()),
        )
    } else {
        match simulated_noise(sc.closed_loop(), imp, sc.options(), sc.x0(), 2.0) {
            Ok(s) => (Some(s), None),
            Err(e) => (None, Some(format!("noise not measured: {e}"))),
        }
    };
    Ok(SampledResult {
        analysis,
        certificates,
        simulated,
        simulation_note,
    })
}

/// Assesses the scenario `sc`, named `base` (a built-in's name or a path), at the operating point
/// `t` s into its run: the continuous loop; robustness maps of `grid` points per axis (0: none),
/// each a sweep, `progress` called once per map point; the sampled loop of `imp` if given. The
/// verdict's sampling margin comes from that sampled loop, or, without one, from the loop at
/// [`reference_implementation`] (none if that cannot be linearised). No files are written.
pub fn analyze_scenario(
    sc: &Scenario,
    base: &str,
    t: f64,
    grid: usize,
    imp: Option<&Implementation>,
    progress: &(dyn Fn() + Sync),
) -> Result<ScenarioAnalysis, StudyError> {
    let (mut analysis, certificates) =
        assess(sc.name(), sc.closed_loop(), sc.options(), sc.x0(), t)
            .map_err(analysis_error(sc))?;
    let mut map_sweeps = Vec::new();
    if grid > 0 {
        let sweeps = maps::map_sweeps(sc, base, analysis.operating_point.edge_layer, t, grid);
        analysis.robustness = maps::run_maps(sc, &sweeps, progress)?;
        map_sweeps = sweeps.into_iter().map(|m| m.text).collect();
    }
    let sampled = imp.map(|imp| analyze_sampled(sc, imp, t)).transpose()?;
    analysis.verdict.margins.sampling = match &sampled {
        Some(s) => sampling_margin(&s.analysis, &analysis.verdict),
        None => assess_sampled_modes(
            sc.name(),
            sc.closed_loop(),
            &reference_implementation(),
            sc.options(),
            sc.x0(),
            t,
        )
        .ok()
        .and_then(|(a, _)| sampling_margin(&a, &analysis.verdict)),
    };
    Ok(ScenarioAnalysis {
        analysis,
        certificates,
        map_sweeps,
        sampled,
    })
}

/// What the claims' facts read of the scenario `sc` at the operating point `t` s into its run,
/// the same numbers as [`analyze_scenario`] with no maps and the sampled loop of `imp`: the
/// continuous loop, its certificates and verdict, and the sampled loop's modes
/// ([`assess_sampled_modes`]: no robust boxes, no path, no noise simulated). The verdict's
/// sampling margin is read from those modes, as there.
pub fn assess_for_facts(
    sc: &Scenario,
    t: f64,
    imp: &Implementation,
) -> Result<ScenarioAnalysis, StudyError> {
    let (mut analysis, certificates) =
        assess(sc.name(), sc.closed_loop(), sc.options(), sc.x0(), t)
            .map_err(analysis_error(sc))?;
    let (sampled, sampled_certificates) =
        assess_sampled_modes(sc.name(), sc.closed_loop(), imp, sc.options(), sc.x0(), t)
            .map_err(analysis_error(sc))?;
    analysis.verdict.margins.sampling = sampling_margin(&sampled, &analysis.verdict);
    Ok(ScenarioAnalysis {
        analysis,
        certificates,
        map_sweeps: Vec::new(),
        sampled: Some(SampledResult {
            analysis: sampled,
            certificates: sampled_certificates,
            simulated: None,
            simulation_note: None,
        }),
    })
}
