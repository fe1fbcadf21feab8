//! `deburr run` and `deburr list`.

use std::path::PathBuf;

use serde::Serialize;

use super::CliError;
use crate::analysis::{compare_traces, ColumnDifference, Summary};
use crate::scenario::{self, Scenario, BUILTIN};
use crate::sim::{Method, SolverStats, Trace};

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
}

/// The stated convergence tolerance, relative to each output's range, as a multiple of rtol:
/// an adaptive method's global error is typically 10–1000 times its local tolerance, and the
/// forces differentiate the state (the plunge term multiplies v_n by 1.5e5 N·s/m).
pub const CONVERGENCE_FACTOR: f64 = 1000.0;

/// The convergence report: differences to a run at rtol/100, and the stated tolerance.
#[derive(Debug, Clone, Serialize)]
pub struct Convergence {
    pub rtol: f64,
    pub reference_rtol: f64,
    /// A column passes when its relative difference is at most this (1000 × rtol).
    pub tolerance: f64,
    pub columns: Vec<ColumnDifference>,
    pub passed: bool,
}

#[derive(Serialize)]
struct RunReport<'a> {
    summary: &'a Summary,
    method: &'static str,
    rtol: f64,
    convergence: Option<&'a Convergence>,
}

/// Parses a method name.
pub fn parse_method(s: &str) -> Result<Method, CliError> {
    s.parse()
        .map_err(|e: crate::sim::UnknownMethod| CliError::Argument {
            field: "--method".into(),
            value: s.into(),
            rule: e.to_string(),
        })
}

/// Runs a scenario with a progress bar on stderr.
pub fn run_scenario(sc: &Scenario, quiet: bool) -> Result<(Trace, SolverStats), CliError> {
    let len = if quiet {
        0
    } else {
        (sc.options.t_end * 1000.0) as u64
    };
    let bar = super::progress_bar(len, "ms simulated");
    bar.set_prefix(format!("{} ", sc.name()));
    let r = crate::study::run_scenario(sc, &mut |t| bar.set_position((t * 1000.0) as u64));
    bar.finish_and_clear();
    Ok(r?)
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
                super::Outputs::check(flag, &path.with_extension("schema.json"))?;
            }
        }
    }
    if let Some(dir) = &args.figures {
        super::Outputs::check_dir("--figures", dir)?;
    }
    let mut outputs = super::Outputs::default();
    if let Some(m) = &args.method {
        sc.options.method = parse_method(m)?;
    }
    let method = sc.options.method;
    let bad_rtol = |r: f64, rule: String| CliError::Argument {
        field: "--rtol".into(),
        value: r.to_string(),
        rule,
    };
    // The scenario's own rtol is checked again too: `--method` may change the range.
    let r = args.rtol.unwrap_or(sc.options.rtol);
    sc.options.rtol = method.check_rtol(r).map_err(|rule| bad_rtol(r, rule))?;
    if args.convergence {
        let fine = sc.options.rtol / 100.0;
        method.check_rtol(fine).map_err(|_| {
            bad_rtol(
                sc.options.rtol,
                format!(
                    "--convergence re-runs at rtol/100, so rtol must be ≥ {:e} for method {}",
                    100.0 * method.min_rtol(),
                    method.name()
                ),
            )
        })?;
    }
    let (trace, stats) = run_scenario(&sc, false)?;
    let summary = Summary::of(sc.name(), &trace, sc.transient, sc.force_limit, stats);
    let mut out = summary.to_text();
    let convergence = if args.convergence {
        let mut fine = sc.clone();
        fine.options.rtol = sc.options.rtol / 100.0;
        let (reference, _) = run_scenario(&fine, false)?;
        let columns = compare_traces(&trace, &reference);
        let tolerance = CONVERGENCE_FACTOR * sc.options.rtol;
        let passed = columns.iter().all(|c| c.passes(tolerance));
        out += &format!(
            "convergence: against rtol = {:.1e}; a column passes when max|diff| ≤ {tolerance:.1e} × \
             max|value|, or is below its absolute floor (1 nm, 1 µN, 1 µN·m: round-off)\n",
            fine.options.rtol
        );
        for c in &columns {
            out += &format!(
                "  {:<5} max|diff| = {:.3e}  (scale {:.3e}, relative {:.3e}) {}\n",
                c.column,
                c.max_abs,
                c.scale,
                c.relative,
                if c.passes(tolerance) {
                    "ok"
                } else {
                    "ABOVE TOLERANCE"
                }
            );
        }
        out += if passed {
            "  all outputs converged within the stated tolerance\n"
        } else {
            "  some outputs differ by more than the stated tolerance\n"
        };
        Some(Convergence {
            rtol: sc.options.rtol,
            reference_rtol: fine.options.rtol,
            tolerance,
            columns,
            passed,
        })
    } else {
        None
    };
    if let Some(path) = &args.csv {
        outputs.add(path, trace.to_csv().as_bytes())?;
        outputs.add(
            &path.with_extension("schema.json"),
            trace.csv_schema().as_bytes(),
        )?;
        out += &format!(
            "wrote {} ({} rows; units in {})\n",
            path.display(),
            trace.samples.len(),
            path.with_extension("schema.json").display()
        );
    }
    if let Some(dir) = &args.figures {
        super::create_dir(dir)?;
        let (e, f) = super::recording::write_figures(&mut outputs, dir, &sc, &trace)?;
        let mut names = vec![e, f];
        if let Some(est) = crate::analysis::estimation::loop_estimates(&sc.closed_loop, &trace) {
            let name = format!("{}_estimates.svg", sc.name());
            let path = dir.join(&name);
            let svg = crate::record::plot_estimates(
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
            &super::recording::own_outcomes(&sc, &trace, stats),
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
            method: sc.options.method.name(),
            rtol: sc.options.rtol,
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
                c.columns.iter().filter(|d| !d.passes(c.tolerance)).count(),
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
            sc.options.method.name(),
            sc.file.title
        );
    }
    Ok(out)
}
