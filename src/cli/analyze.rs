//! `deburr analyze`: the arguments of a scenario's stability assessment
//! ([`deburr::study::analyze_scenario`]), checked before the work, and its summary, JSON,
//! certificates and Markdown reports ([`deburr::record::stability_files`]) written all or none
//! after it.

use deburr::error::Invalid;
use std::path::PathBuf;

use super::implementation_flags::ImplementationFlags;
use super::{create_dir, CliError};
use deburr::record::{
    analysis_json, certificate_files, deployment_row, sampled_files, sampled_summary,
    stability_files, stability_summary, FileError, DEPLOYMENT_HEADER,
};
use deburr::scenario::{self, Scenario};
use deburr::study::analyze_scenario;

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

/// `deburr analyze`.
pub fn run(args: &AnalyzeArgs) -> Result<String, CliError> {
    if !(args.time.is_finite() && args.time > 0.0) {
        return Err(CliError::Argument(Invalid::new(
            "--time",
            args.time.to_string(),
            "must be > 0",
        )));
    }
    if args.grid == 1 || args.grid > 64 {
        return Err(CliError::Argument(Invalid::new(
            "--grid",
            args.grid.to_string(),
            "must be 0 (no maps) or 2 … 64",
        )));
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
    if let Some(sc) = scenarios.iter().find(|sc| args.time > sc.file().duration) {
        return Err(CliError::Argument(Invalid::new(
            "--time",
            args.time.to_string(),
            format!(
                "must not exceed {}'s duration, {} s (the operating point is a time on its run)",
                sc.name(),
                sc.file().duration
            ),
        )));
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
                .resolve(sc.closed_loop().implementation())
        })
        .collect::<Result<_, _>>()?;
    let mut results = Vec::new();
    for ((sc, imp), base) in scenarios.iter().zip(&implementations).zip(&names) {
        let tick = || bar.inc(1);
        results.push(analyze_scenario(
            sc,
            base,
            args.time,
            grid,
            imp.as_ref(),
            &tick,
        )?);
    }
    bar.finish_and_clear();
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut out = String::new();
    let mut table = String::new();
    let file_error = |e: FileError| CliError::Write {
        path: e.file,
        message: e.message,
    };
    for (r, sc) in results.iter().zip(&scenarios) {
        let (a, certs, sr) = (&r.analysis, &r.certificates, &r.sampled);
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
                sc.closed_loop().controller().mode_names()[0],
                r.simulated.as_ref(),
            );
        }
        if let Some(path) = &args.json {
            let bytes = analysis_json(
                a,
                sr.as_ref().map(|r| &r.analysis),
                sr.as_ref().and_then(|r| r.simulated.as_ref()),
            )
            .map_err(|e| CliError::Write {
                path: path.display().to_string(),
                message: e.to_string(),
            })?
            .into_bytes();
            let p = if all {
                path.join(format!("{}.json", a.scenario))
            } else {
                path.clone()
            };
            files.push((p, bytes));
        }
        if let Some(dir) = &args.out {
            for (f, b) in stability_files(a, certs, &r.map_sweeps).map_err(file_error)? {
                files.push((dir.join(f), b));
            }
            if let Some(r) = sr {
                for (f, b) in sampled_files(&r.analysis, r.simulated.as_ref(), &r.certificates)
                    .map_err(file_error)?
                {
                    files.push((dir.join(f), b));
                }
            }
        }
        if let Some(dir) = &args.certificates {
            let discrete = sr.as_ref().map_or(&[][..], |r| &r.certificates[..]);
            for (f, b) in certificate_files(&a.scenario, certs, discrete).map_err(file_error)? {
                files.push((dir.join(f), b));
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
