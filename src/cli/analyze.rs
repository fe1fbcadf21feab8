//! `deburr analyze`: the stability assessment of a scenario's closed loop
//! ([`crate::analysis::stability::assess`]) as a summary, JSON, certificates and a Markdown report
//! with SVG pole, passivity and robustness maps; and, for a digital implementation (the
//! scenario's `[implementation]`, or flags), the sampled-data assessment
//! ([`crate::analysis::sampled::assess_sampled`]) with its deployment table.

use std::path::PathBuf;

use super::implementation_flags::ImplementationFlags;
use super::{create_dir, CliError};
use crate::analysis::sampled::{
    assess_sampled, reference_implementation, sampling_margin, simulated_noise,
    DiscreteCertificate, SampledAnalysis, SimulatedNoise,
};
use crate::analysis::stability::{assess, Analysis, Certificates};
use crate::record::{
    analysis_json, deployment_row, passivity_svg, pole_map_svg, robustness_svg, sampled_report,
    sampled_summary, stability_report, stability_summary, z_pole_map_svg, DEPLOYMENT_HEADER,
};
use crate::scenario::{self, Scenario};
use crate::sweep::maps;

/// Arguments of `deburr analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// A built-in scenario, a scenario file, or `all` for the ten thesis scenarios.
    scenario: String,
    /// Write the analysis as JSON (with `all`: a directory, one file per scenario).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write a Markdown report with SVG pole, passivity and robustness maps into this directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the verified Lyapunov and passivity certificates (exact rationals, JSON) into this
    /// directory.
    #[arg(long)]
    certificates: Option<PathBuf>,
    /// Time of the operating point on the (flat-edge) run, s.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    time: f64,
    /// Compute the robustness maps over Λm, μ, depth and speed (3 × grid² operating points,
    /// minutes; a progress bar shows them). Without it, no maps.
    #[arg(long)]
    maps: bool,
    /// Grid points per axis of the robustness maps (with --maps; each point re-solves the
    /// operating point); 0 skips the maps.
    #[arg(long, default_value_t = 8)]
    grid: usize,
    #[command(flatten)]
    implementation: ImplementationFlags,
}

/// The sampled-data assessment of one scenario, its certificates and the measured noise.
pub struct SampledResult {
    pub analysis: SampledAnalysis,
    pub certificates: Vec<(String, DiscreteCertificate)>,
    pub simulated: Option<SimulatedNoise>,
    /// Why the noise was not measured in simulation, if it was sought and not measured.
    pub simulation_note: Option<String>,
}

/// Assesses the sampled-data loop of a scenario with the implementation `imp`; with noise, and
/// stable while cutting, also measures the noise RMS in simulation (from 2 s on).
pub fn analyze_sampled(
    sc: &Scenario,
    imp: &crate::sim::Implementation,
    t: f64,
) -> Result<SampledResult, CliError> {
    let err = |e| CliError::Simulation {
        scenario: sc.name().to_string(),
        source: e,
    };
    let (analysis, certificates) =
        assess_sampled(sc.name(), &sc.closed_loop, imp, &sc.options, sc.x0, t).map_err(err)?;
    let cutting_stable = analysis
        .modes
        .iter()
        .filter(|m| m.name.ends_with("plunging") || m.name.ends_with("retracting"))
        .all(|m| m.stable);
    let (simulated, simulation_note) = if !imp.noise.is_some() || sc.options.t_end <= 2.0 {
        (None, None)
    } else if !cutting_stable {
        (
            None,
            Some("noise not simulated: the linearised loop is unstable while cutting".into()),
        )
    } else {
        match simulated_noise(&sc.closed_loop, imp, &sc.options, sc.x0, 2.0) {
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

/// The verdict's sampling margin of a scenario without an implementation, at
/// [`reference_implementation`]; None if the sampled loop cannot be linearised.
fn reference_sampling_margin(
    sc: &Scenario,
    t: f64,
    v: &crate::analysis::stability::Verdict,
) -> Option<crate::analysis::stability::SamplingMargin> {
    let imp = reference_implementation();
    assess_sampled(sc.name(), &sc.closed_loop, &imp, &sc.options, sc.x0, t)
        .ok()
        .and_then(|(a, _)| sampling_margin(&a, v))
}

/// One scenario's continuous-loop analysis: the assessment, its certificates, and the sweep
/// files of its robustness maps (empty without maps).
pub struct ScenarioAnalysis {
    pub analysis: Analysis,
    pub certificates: Certificates,
    pub map_sweeps: Vec<String>,
}

/// Analyses the scenario `sc`, named `base` (a built-in's name or a path), with robustness maps
/// of `grid` points per axis, each a sweep (no files written).
pub fn analyze_scenario(
    sc: &Scenario,
    base: &str,
    t: f64,
    grid: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<ScenarioAnalysis, CliError> {
    let (mut analysis, certificates) = assess(sc.name(), &sc.closed_loop, &sc.options, sc.x0, t)
        .map_err(|e| CliError::Simulation {
            scenario: sc.name().to_string(),
            source: e,
        })?;
    let mut map_sweeps = Vec::new();
    if grid > 0 {
        let sweeps = maps::map_sweeps(sc, base, analysis.operating_point.edge_layer, t, grid);
        analysis.robustness = maps::run_maps(sc, &sweeps, progress)?;
        map_sweeps = sweeps.into_iter().map(|m| m.text).collect();
    }
    Ok(ScenarioAnalysis {
        analysis,
        certificates,
        map_sweeps,
    })
}

fn svg_error(name: &str) -> impl Fn(String) -> CliError + '_ {
    move |e| CliError::Write {
        path: name.to_string(),
        message: e,
    }
}

/// The files of one analysis: (file name, bytes) for the report directory.
fn report_files(r: &ScenarioAnalysis) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let (a, certs) = (&r.analysis, &r.certificates);
    let name = &a.scenario;
    let mut files = Vec::new();
    let poles = format!("{name}_poles.svg");
    files.push((
        poles.clone(),
        pole_map_svg(a).map_err(svg_error(&poles))?.into_bytes(),
    ));
    let mut figures = vec![poles];
    for p in &a.passivity {
        let f = format!("{name}_passivity_{}.svg", p.gain_mode);
        files.push((
            f.clone(),
            passivity_svg(a, p).map_err(svg_error(&f))?.into_bytes(),
        ));
        figures.push(f);
    }
    for (k, m) in a.robustness.iter().enumerate() {
        let f = format!("{name}_robustness_{}.svg", k + 1);
        files.push((
            f.clone(),
            robustness_svg(a, m).map_err(svg_error(&f))?.into_bytes(),
        ));
        figures.push(f);
    }
    for (k, text) in r.map_sweeps.iter().enumerate() {
        files.push((
            format!("{name}_robustness_{}.sweep.toml", k + 1),
            text.clone().into_bytes(),
        ));
    }
    let cert_names: Vec<String> = certs
        .lyapunov
        .iter()
        .map(|(m, _)| m)
        .chain(certs.passivity.iter().map(|(m, _)| m))
        .map(|m| format!("{name}__{m}.json"))
        .collect();
    files.push((
        format!("{name}_stability.md"),
        stability_report(a, &figures, &cert_names).into_bytes(),
    ));
    files.push((
        format!("{name}_stability.json"),
        analysis_json(a, None, None)
            .map_err(|e| svg_error(name)(e.to_string()))?
            .into_bytes(),
    ));
    Ok(files)
}

/// The certificate files of one analysis: (file name, JSON).
fn certificate_files(name: &str, certs: &Certificates) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut push = |mode: &str, mut v: serde_json::Value| {
        v["scenario"] = serde_json::json!(name);
        v["mode"] = serde_json::json!(mode);
        out.push((
            format!("{name}__{mode}.json"),
            (serde_json::to_string_pretty(&v).expect("serialisable") + "\n").into_bytes(),
        ));
    };
    for (mode, c) in &certs.lyapunov {
        push(mode, c.to_json());
    }
    for (mode, c) in &certs.passivity {
        push(mode, c.to_json());
    }
    out
}

/// `deburr analyze`.
pub fn run(args: &AnalyzeArgs) -> Result<String, CliError> {
    if !(args.time.is_finite() && args.time > 0.0) {
        return Err(CliError::Argument {
            field: "--time".into(),
            value: args.time.to_string(),
            rule: "must be > 0".into(),
        });
    }
    if args.grid == 1 || args.grid > 64 {
        return Err(CliError::Argument {
            field: "--grid".into(),
            value: args.grid.to_string(),
            rule: "must be 0 (no maps) or 2 … 64".into(),
        });
    }
    let all = args.scenario == "all";
    // Every output is checked before the work, and written all or none after it.
    for (flag, dir) in [("--out", &args.out), ("--certificates", &args.certificates)] {
        if let Some(dir) = dir {
            super::Outputs::check_dir(flag, dir)?;
        }
    }
    match (&args.json, all) {
        (Some(dir), true) => super::Outputs::check_dir("--json", dir)?,
        (Some(path), false) => super::Outputs::check("--json", path)?,
        (None, _) => {}
    }
    let names: Vec<&str> = if all {
        scenario::THESIS_SCENARIOS.to_vec()
    } else {
        vec![args.scenario.as_str()]
    };
    let scenarios: Vec<Scenario> = names
        .iter()
        .map(|n| scenario::load(n))
        .collect::<Result<_, _>>()?;
    if let Some(sc) = scenarios.iter().find(|sc| args.time > sc.file.duration) {
        return Err(CliError::Argument {
            field: "--time".into(),
            value: args.time.to_string(),
            rule: format!(
                "must not exceed {}'s duration, {} s (the operating point is a time on its run)",
                sc.name(),
                sc.file.duration
            ),
        });
    }
    // Everything is computed before anything is written.
    let grid = if args.maps { args.grid } else { 0 };
    let per = 3 * grid * grid;
    let bar = super::progress_bar((per * scenarios.len()) as u64, "robustness grid points");
    // Every flag is validated before anything is computed.
    let implementations: Vec<_> = scenarios
        .iter()
        .map(|sc| {
            args.implementation
                .resolve(sc.closed_loop.implementation.as_ref())
        })
        .collect::<Result<_, _>>()?;
    let mut results = Vec::new();
    let mut sampled = Vec::new();
    for ((sc, imp), base) in scenarios.iter().zip(&implementations).zip(&names) {
        let tick = || bar.inc(1);
        let mut r = analyze_scenario(sc, base, args.time, grid, &tick)?;
        let sr = match imp {
            Some(imp) => Some(analyze_sampled(sc, imp, args.time)?),
            None => None,
        };
        r.analysis.verdict.margins.sampling = match &sr {
            Some(sr) => sampling_margin(&sr.analysis, &r.analysis.verdict),
            None => reference_sampling_margin(sc, args.time, &r.analysis.verdict),
        };
        results.push(r);
        sampled.push(sr);
    }
    bar.finish_and_clear();
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut out = String::new();
    let mut table = String::new();
    for (r, (sc, sr)) in results.iter().zip(scenarios.iter().zip(&sampled)) {
        let (a, certs) = (&r.analysis, &r.certificates);
        out += &stability_summary(a);
        out += "\n";
        if let Some(r) = sr {
            out += &sampled_summary(&r.analysis, r.simulated.as_ref());
            if let Some(note) = &r.simulation_note {
                out += &format!("{note}\n");
            }
            out += "\n";
            table += &deployment_row(
                &r.analysis,
                sc.closed_loop.controller.mode_names()[0],
                r.simulated.as_ref(),
            );
        }
        if let Some(path) = &args.json {
            let bytes = analysis_json(
                a,
                sr.as_ref().map(|r| &r.analysis),
                sr.as_ref().and_then(|r| r.simulated.as_ref()),
            )
            .map_err(|e| svg_error("--json")(e.to_string()))?
            .into_bytes();
            let p = if all {
                path.join(format!("{}.json", a.scenario))
            } else {
                path.clone()
            };
            files.push((p, bytes));
        }
        if let Some(dir) = &args.out {
            for (f, b) in report_files(r)? {
                files.push((dir.join(f), b));
            }
            if let Some(r) = sr {
                let names: Vec<String> = r
                    .certificates
                    .iter()
                    .map(|(m, _)| format!("{}__{m}.json", a.scenario))
                    .collect();
                let fig = format!("{}_zpoles.svg", a.scenario);
                files.push((
                    dir.join(&fig),
                    z_pole_map_svg(&r.analysis)
                        .map_err(svg_error(&fig))?
                        .into_bytes(),
                ));
                files.push((
                    dir.join(format!("{}_sampled.md", a.scenario)),
                    sampled_report(&r.analysis, r.simulated.as_ref(), &names, Some(&fig))
                        .into_bytes(),
                ));
            }
        }
        if let Some(dir) = &args.certificates {
            for (f, b) in certificate_files(&a.scenario, certs) {
                files.push((dir.join(f), b));
            }
            for (mode, c) in sr.iter().flat_map(|r| &r.certificates) {
                let mut v = c.to_json();
                v["scenario"] = serde_json::json!(a.scenario);
                v["mode"] = serde_json::json!(mode);
                files.push((
                    dir.join(format!("{}__{mode}.json", a.scenario)),
                    (serde_json::to_string_pretty(&v).expect("serialisable") + "\n").into_bytes(),
                ));
            }
        }
    }
    if let (Some(dir), false) = (&args.out, table.is_empty()) {
        files.push((
            dir.join("deployment.md"),
            format!("{DEPLOYMENT_HEADER}{table}").into_bytes(),
        ));
    }
    for dir in [&args.out, &args.certificates].into_iter().flatten() {
        create_dir(dir)?;
    }
    if let (true, Some(dir)) = (all, &args.json) {
        create_dir(dir)?;
    }
    let mut outputs = super::Outputs::default();
    for (p, b) in &files {
        outputs.add(p, b)?;
    }
    outputs.commit()?;
    if !files.is_empty() {
        out += &format!("wrote {} files\n", files.len());
    }
    Ok(out)
}

/// The facts the claims' `fact` checks need, by key, from analysing each scenario they name
/// (no robustness maps).
pub fn claim_facts(
    claims: &crate::analysis::ClaimSet,
) -> Result<std::collections::BTreeMap<String, f64>, CliError> {
    claim_facts_with_law(claims, crate::model::grinding::ForceLaw::Thesis)
}

/// [`claim_facts`] with every scenario's force law replaced by `law`.
pub fn claim_facts_with_law(
    claims: &crate::analysis::ClaimSet,
    law: crate::model::grinding::ForceLaw,
) -> Result<std::collections::BTreeMap<String, f64>, CliError> {
    let mut facts = std::collections::BTreeMap::new();
    let mut done = std::collections::BTreeSet::new();
    for c in &claims.claim {
        let crate::analysis::Check::Fact { key, .. } = &c.check else {
            continue;
        };
        let name = key.split('/').next().unwrap_or("").to_string();
        if !done.insert(name.clone()) {
            continue;
        }
        let sc = scenario::load(&name)?.with_law(law);
        if claims.claim.iter().any(|c| {
            matches!(&c.check, crate::analysis::Check::Fact { key, .. }
                if key.starts_with(&format!("{name}/sampled/")))
        }) {
            sampled_facts(&sc, &mut facts)?;
        }
        let a = analyze_scenario(&sc, &name, 5.0, 0, &|| {})?.analysis;
        for m in &a.modes {
            let abscissa = m
                .poles
                .iter()
                .map(|p| p.re)
                .fold(f64::NEG_INFINITY, f64::max);
            facts.insert(format!("{name}/{}/abscissa", m.name), abscissa);
            for g in &m.critical_gains {
                if let Some(v) = g.critical_value {
                    facts.insert(format!("{name}/{}/critical:{}", m.name, g.gain), v);
                }
            }
        }
        for e in &a.environment {
            facts.insert(
                format!("{name}/environment/{}/floor_10", e.branch),
                e.floor[1][1],
            );
        }
        for p in &a.passivity {
            facts.insert(
                format!("{name}/port-{}/passivity_index", p.gain_mode),
                p.sweep.min,
            );
        }
    }
    Ok(facts)
}

/// The implementation the claims' sampled facts refer to: 1 kHz, a one-sample delay, an ideal
/// sensor, no noise, an exact model.
pub fn claims_implementation() -> crate::sim::Implementation {
    crate::sim::Implementation::new(1e-3, 1, None, crate::sim::Noise::NONE, None, None)
        .expect("a valid implementation")
}

/// The sampled facts of a scenario at [`claims_implementation`], per mode: `radius` (max |z|),
/// `period_max` and `period_max_delayed` (s; the largest T with every shorter one stable, 0 if
/// none), `lowest_cutoff` (Hz; the lowest stable sensor cut-off, 1 Hz if stable to the scan's
/// end, infinite if none).
fn sampled_facts(
    sc: &Scenario,
    facts: &mut std::collections::BTreeMap<String, f64>,
) -> Result<(), CliError> {
    use crate::analysis::sampled::Limit;
    let r = analyze_sampled(sc, &claims_implementation(), 5.0)?;
    let value = |l: &Limit| match *l {
        Limit::Never(_) => 0.0,
        Limit::Found(v) | Limit::BeyondRange(v) => v,
    };
    for m in &r.analysis.modes {
        let key = |what: &str| format!("{}/sampled/{}/{what}", sc.name(), m.name);
        facts.insert(key("radius"), m.spectral_radius);
        facts.insert(key("period_max"), value(&m.largest_period_s));
        facts.insert(
            key("period_max_delayed"),
            value(&m.largest_period_delayed_s),
        );
        facts.insert(
            key("lowest_cutoff"),
            m.cutoff_bands.first().map_or(f64::INFINITY, |b| b.lo),
        );
    }
    Ok(())
}
