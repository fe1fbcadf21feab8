//! `deburr run` and `deburr list`.

use deburr::error::Invalid;
use std::path::PathBuf;

use serde::Serialize;

use super::CliError;
use deburr::analysis::Summary;
use deburr::scenario::{self, Scenario, BUILTIN};
use deburr::sim::{Method, SolverStats, Trace};

/// Arguments of `deburr run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A built-in scenario (see `deburr list`) or a scenario file.
    scenario: String,
    /// Write the sampled run as CSV (columns and units: docs/recordings.md).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the summary (and convergence report) as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Relative tolerance (overrides the scenario's).
    #[arg(long)]
    rtol: Option<f64>,
    /// Integration method (overrides the scenario's): dopri5, tsit45, esdirk34, tr_bdf2, bdf.
    #[arg(long)]
    method: Option<String>,
    /// Re-run at a 100× tighter tolerance and report the largest difference of each output.
    #[arg(long)]
    convergence: bool,
    /// Write a Rerun recording (.rrd) of the run.
    #[arg(long)]
    rerun: Option<PathBuf>,
    /// Stream the recording to a running Rerun viewer instead of a file.
    #[arg(long)]
    connect: bool,
    /// Write the run's SVG figures into this directory: position errors, forces, and for an
    /// adaptive plan its estimate against the plant's Λm.
    #[arg(long)]
    figures: Option<PathBuf>,
    /// Stop the run after this much wall time, s, and say so (exit status 1, nothing written).
    #[arg(long, value_name = "SECONDS")]
    time_budget: Option<f64>,
}

#[derive(Serialize)]
struct RunReport<'a> {
    summary: &'a Summary,
    method: &'static str,
    rtol: f64,
    convergence: Option<&'a deburr::study::Convergence>,
}

/// Parses a method name.
pub fn parse_method(s: &str) -> Result<Method, CliError> {
    s.parse().map_err(|e: deburr::sim::UnknownMethod| {
        CliError::Argument(Invalid::new("--method", s, e.to_string()))
    })
}

/// Runs a scenario with a progress bar on stderr.
pub fn run_scenario(sc: &Scenario, quiet: bool) -> Result<(Trace, SolverStats), CliError> {
    let len = if quiet {
        0
    } else {
        (sc.options().t_end * 1000.0) as u64
    };
    let bar = super::progress_bar(len, "ms simulated");
    bar.set_prefix(format!("{} ", sc.name()));
    let r = deburr::study::run_scenario(sc, &mut |t| bar.set_position((t * 1000.0) as u64));
    bar.finish_and_clear();
    Ok(r?)
}

/// The CSV's schema sidecar: `NAME.schema.json` beside the file the CSV is really written to
/// (through a symbolic link, beside its target, not beside the link's name).
fn schema_path(csv: &std::path::Path) -> PathBuf {
    deburr::record::check_target(csv)
        .unwrap_or_else(|_| csv.to_path_buf())
        .with_extension("schema.json")
}

/// `deburr run`.
pub fn run(args: &RunArgs) -> Result<String, CliError> {
    let mut sc = scenario::load(&args.scenario)?;
    // Every output is checked before the run, and written all or none after it.
    for (flag, path) in [
        ("--csv", &args.csv),
        ("--json", &args.json),
        ("--rerun", &args.rerun),
    ] {
        if let Some(path) = path {
            super::Outputs::check(flag, path)?;
            if flag == "--csv" {
                super::Outputs::check(flag, &schema_path(path))?;
            }
        }
    }
    if let Some(dir) = &args.figures {
        super::Outputs::check_dir("--figures", dir)?;
    }
    let mut outputs = super::Outputs::default();
    let method = match &args.method {
        Some(m) => parse_method(m)?,
        None => sc.options().method,
    };
    let bad_rtol =
        |r: f64, rule: String| CliError::Argument(Invalid::new("--rtol", r.to_string(), rule));
    // The scenario's own rtol is checked again too: `--method` may change the range.
    let r = args.rtol.unwrap_or(sc.options().rtol);
    let rtol = method.check_rtol(r).map_err(|rule| bad_rtol(r, rule))?;
    let max_wall_time_s = match args.time_budget {
        Some(b) if !(b.is_finite() && b > 0.0) => {
            return Err(CliError::Argument(Invalid::new(
                "--time-budget",
                b.to_string(),
                "must be a finite number of seconds > 0",
            )))
        }
        Some(b) => Some(b),
        None => sc.options().max_wall_time_s,
    };
    let options = deburr::sim::SolverOptions {
        method,
        rtol,
        max_wall_time_s,
        ..*sc.options()
    };
    sc = sc.with_solver(options)?;
    if args.convergence {
        let fine = sc.options().rtol / deburr::study::REFERENCE_FACTOR;
        method.check_rtol(fine).map_err(|_| {
            bad_rtol(
                sc.options().rtol,
                format!(
                    "--convergence re-runs at rtol/100, so rtol must be ≥ {:e} for method {}",
                    100.0 * method.min_rtol(),
                    method.name()
                ),
            )
        })?;
    }
    let (trace, stats) = run_scenario(&sc, false)?;
    let summary = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
    let mut out = summary.to_text();
    let convergence = if args.convergence {
        let len = (sc.options().t_end * 1000.0) as u64;
        let bar = super::progress_bar(len, "ms simulated");
        bar.set_prefix(format!("{} at rtol/100 ", sc.name()));
        let c =
            deburr::study::convergence(&sc, &trace, &mut |t| bar.set_position((t * 1000.0) as u64));
        bar.finish_and_clear();
        let c = c?;
        out += &c.to_text();
        Some(c)
    } else {
        None
    };
    if let Some(path) = &args.csv {
        outputs.add(path, trace.to_csv().as_bytes())?;
        let schema = schema_path(path);
        outputs.add(&schema, trace.csv_schema().as_bytes())?;
        out += &format!(
            "wrote {} ({} rows; units in {})\n",
            path.display(),
            trace.samples.len(),
            schema.display()
        );
    }
    if let Some(dir) = &args.figures {
        super::create_dir(dir)?;
        let (e, f) = super::recording::write_figures(&mut outputs, dir, &sc, &trace)?;
        let mut names = vec![e, f];
        if let Some(est) = deburr::analysis::estimation::loop_estimates(sc.closed_loop(), &trace) {
            let name = format!("{}_estimates.svg", sc.name());
            let path = dir.join(&name);
            let svg = deburr::record::plot_estimates(
                &format!("{}: the adaptive plan's estimate of Λm", sc.name()),
                &est,
            )
            .map_err(|e| CliError::Write {
                path: path.display().to_string(),
                message: e,
            })?;
            outputs.add(&path, svg.as_bytes())?;
            names.push(name);
        }
        out += &format!("wrote {} in {}\n", names.join(", "), dir.display());
    }
    if args.rerun.is_some() || args.connect {
        let text = super::recording::scenario_text(
            &sc,
            &summary,
            &deburr::study::own_outcomes(&sc, &trace, stats),
        );
        super::recording::write_recording(
            &mut outputs,
            if args.connect {
                None
            } else {
                args.rerun.as_deref()
            },
            &sc,
            &trace,
            &text,
        )?;
        out += &match (&args.rerun, args.connect) {
            (_, true) => "streamed the recording to the Rerun viewer\n".to_string(),
            (Some(p), _) => format!(
                "wrote {} (open it with `rerun {}`)\n",
                p.display(),
                p.display()
            ),
            _ => String::new(),
        };
    }
    if let Some(path) = &args.json {
        let report = RunReport {
            summary: &summary,
            method: sc.options().method.name(),
            rtol: sc.options().rtol,
            convergence: convergence.as_ref(),
        };
        let text = serde_json::to_string_pretty(&report).expect("serialisable") + "\n";
        outputs.add(path, text.as_bytes())?;
        out += &format!("wrote {}\n", path.display());
    }
    outputs.commit()?;
    match &convergence {
        Some(c) if !c.passed => Err(CliError::CheckFailed {
            report: out,
            message: format!(
                "{}: not converged: {} of {} outputs differ from the rtol = {:e} run by more than \
                 the stated tolerance",
                sc.name(),
                c.failures(),
                c.columns.len(),
                c.reference_rtol
            ),
        }),
        _ => Ok(out),
    }
}

/// `deburr list`.
pub fn list() -> Result<String, CliError> {
    let mut out = String::new();
    let w = BUILTIN.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, _) in BUILTIN {
        let sc = scenario::load(name)?;
        out += &format!(
            "{:<w$} {:<9} {}\n",
            name,
            sc.options().method.name(),
            sc.file().title
        );
    }
    out += "\nCTRL@TASK runs one built-in's controller on another's task, e.g. parallel5@sim8 \
            (docs/scenarios.md, \"A controller on another task\").\n";
    Ok(out)
}
