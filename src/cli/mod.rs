//! The `deburr` command line.

mod analyze;
mod bench;
mod implementation_flags;
mod model;
mod points;
mod recording;
mod reproduce;
mod run;
mod sensitivity;
mod sweep;
mod tune;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status for bad input (as clap uses for bad arguments).
pub const EXIT_BAD_INPUT: u8 = 2;

#[derive(Debug, Parser)]
#[command(
    name = "deburr",
    version,
    about = "Robotic deburring and edge grinding, after the thesis, checked"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate the arm's kinematics and dynamics at one state (SI units).
    Model(model::ModelArgs),
    /// List the built-in scenarios.
    List,
    /// Run one scenario and print its summary.
    Run(run::RunArgs),
    /// Run the ten simulations of chapter IV and print the thesis' claims beside our numbers.
    Reproduce(reproduce::ReproduceArgs),
    /// A scenario's stability: a verdict and its margins first, then each mode's poles,
    /// certificates and critical gains.
    Analyze(analyze::AnalyzeArgs),
    /// Run a scenario over many points (docs/sweeps.md): `deburr sweep SPEC.toml --out DIR`, on
    /// all cores, in shards (`--shard K/N`, or a Slurm job array), resumable; `deburr sweep
    /// merge DIR…` combines the shards.
    Sweep(sweep::SweepArgs),
    /// The ten simulations and the claims under each force-law variant beside the thesis' law
    /// (docs/model-sensitivity.md).
    Sensitivity(sensitivity::SensitivityArgs),
    /// Certified gain tuning for an implementation: the gains that keep the sampled loop stable
    /// along the path and over an uncertainty box, best in contour or force (docs/tuning.md).
    Tune(tune::TuneArgs),
    /// The benchmark (docs/benchmark.md): every controller, at its source's and its tuned gains,
    /// on every task and implementation over seeds, scored the same way; `deburr bench merge
    /// DIR…` combines shards.
    Bench(bench::BenchArgs),
}

/// An error the CLI reports on stderr before exiting with its status (`CliError::exit_status`):
/// 1 for failed work, [`EXIT_BAD_INPUT`] for bad input.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A model-layer error (bad parameter file, bad value).
    #[error(transparent)]
    Model(#[from] deburr::error::ModelError),
    /// A bad scenario.
    #[error(transparent)]
    Scenario(#[from] deburr::scenario::ScenarioError),
    /// A study that failed or was given bad input (its own error, wrapped).
    #[error(transparent)]
    Study(#[from] deburr::study::StudyError),
    /// An output file that cannot be written.
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
    /// A bad sweep file or point.
    #[error(transparent)]
    Sweep(#[from] deburr::sweep::PointError),
    /// A sweep's output directory that cannot be used or written.
    #[error(transparent)]
    Directory(#[from] deburr::sweep::directory::DirectoryError),
    /// A check the command made that did not pass (`run --convergence`): its report is printed,
    /// then the reason, and the exit status is 1.
    #[error("{message}")]
    CheckFailed { report: String, message: String },
    /// A bad command-line value (`field` the flag or argument).
    #[error(transparent)]
    Argument(deburr::error::Invalid),
    #[error(transparent)]
    Tune(deburr::tune::TuneError),
    /// A bad benchmark file or cell, or a tune the benchmark could not run or keep.
    #[error(transparent)]
    Bench(#[from] deburr::bench::BenchError),
}

/// Runs the CLI with the process' arguments.
pub fn main() -> ExitCode {
    // OpenBLAS's idle workers would spin for the process' first ~0.1 s beside rayon's threads.
    deburr::analysis::stability::release_idle_threads();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model(args) => model::run(&args),
        Command::List => run::list(),
        Command::Run(args) => run::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
        Command::Analyze(args) => analyze::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Sensitivity(args) => sensitivity::run(&args),
        Command::Tune(args) => tune::run(&args),
        Command::Bench(args) => bench::run(&args),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            if let CliError::CheckFailed { report, .. } = &e {
                print!("{report}");
            }
            eprintln!("error: {e}");
            ExitCode::from(e.exit_status())
        }
    }
}

impl CliError {
    /// The process' exit status for this error: 1 for work that failed (a run, an assessment,
    /// a study missing a run, a write, a check), [`EXIT_BAD_INPUT`] for bad input.
    fn exit_status(&self) -> u8 {
        use deburr::study::StudyError as S;
        match self {
            CliError::Study(S::Simulation { .. } | S::Analysis { .. } | S::Missing { .. })
            | CliError::Study(S::Figure { .. })
            | CliError::Write { .. }
            | CliError::Tune(_)
            | CliError::Bench(deburr::bench::BenchError::Tuned(_))
            | CliError::CheckFailed { .. }
            | CliError::Directory(deburr::sweep::directory::DirectoryError::Write { .. }) => 1,
            _ => EXIT_BAD_INPUT,
        }
    }
}

/// A command's output files, written all or none (record::Batch), each path checked before any
/// work is done.
#[derive(Debug, Default)]
pub(crate) struct Outputs {
    batch: deburr::record::Batch,
}

fn write_error(path: &std::path::Path, e: impl std::fmt::Display) -> CliError {
    CliError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl Outputs {
    /// That `path`, given as `flag`, can take an output file (record::check_target): called
    /// before the work, so a bad path is bad input (exit 2), found in no time.
    /// Its directory may be missing if it can be created: [`Outputs::add`] creates it.
    pub fn check(flag: &str, path: &std::path::Path) -> Result<(), CliError> {
        let parent = path.parent().unwrap_or(std::path::Path::new(""));
        if !parent.as_os_str().is_empty() && !parent.exists() {
            return Self::check_dir(flag, parent);
        }
        deburr::record::check_target(path).map(|_| ()).map_err(|e| {
            CliError::Argument(deburr::error::Invalid::new(
                flag.to_string(),
                path.display().to_string(),
                format!("cannot be written: {e}"),
            ))
        })
    }

    /// That `dir`, given as `flag`, is, or can be created as, a directory to write in.
    pub fn check_dir(flag: &str, dir: &std::path::Path) -> Result<(), CliError> {
        let mut existing = dir;
        while !existing.as_os_str().is_empty() && !existing.exists() {
            existing = existing.parent().unwrap_or(std::path::Path::new(""));
        }
        let existing = if existing.as_os_str().is_empty() {
            std::path::Path::new(".")
        } else {
            existing
        };
        let bad = |rule: String| {
            CliError::Argument(deburr::error::Invalid::new(
                flag.to_string(),
                dir.display().to_string(),
                rule,
            ))
        };
        if !existing.is_dir() {
            return Err(bad(format!("{} is not a directory", existing.display())));
        }
        deburr::record::check_writable(existing).map_err(|e| bad(format!("cannot be written: {e}")))
    }

    /// Stages `bytes` for `path`.
    pub fn add(&mut self, path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
        Self::create_parent(path)?;
        self.batch
            .add(path, bytes)
            .map_err(|e| write_error(path, e))
    }

    /// Stages what `write` puts into the temporary file it is given for `path`.
    pub fn add_with(
        &mut self,
        path: &std::path::Path,
        write: impl FnOnce(&std::path::Path) -> Result<(), String>,
    ) -> Result<(), CliError> {
        Self::create_parent(path)?;
        self.batch
            .add_with(path, |tmp| write(tmp).map_err(std::io::Error::other))
            .map_err(|e| write_error(path, e))
    }

    fn create_parent(path: &std::path::Path) -> Result<(), CliError> {
        match path.parent() {
            Some(d) if !d.as_os_str().is_empty() && !d.exists() => create_dir(d),
            _ => Ok(()),
        }
    }

    /// Renames every staged file into place.
    pub fn commit(self) -> Result<(), CliError> {
        self.batch
            .commit()
            .map_err(|e| write_error(std::path::Path::new("the outputs"), e))
    }
}

/// Creates `dir` and its parents, the error naming it.
pub(crate) fn create_dir(dir: &std::path::Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Write {
        path: dir.display().to_string(),
        message: e.to_string(),
    })
}

/// The one progress bar of every command: on stderr, `len` steps of `what`, with the elapsed time
/// and an ETA from the rate so far (each step one unit of the work: a grid point, a run, a
/// millisecond simulated), a prefix and a message the caller may set; hidden when stderr is not
/// a terminal or there is nothing to count.
pub(crate) fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if len == 0 || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(len);
    b.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{prefix}}[{{bar:30}}] {{pos}}/{{len}} {what} ({{elapsed}}, ETA {{eta}}) {{msg}}"
        ))
        .expect("valid template")
        .progress_chars("=> "),
    );
    b
}

#[cfg(test)]
mod tests {
    use super::{CliError, EXIT_BAD_INPUT};
    use deburr::study::StudyError;

    /// A study missing one of its runs is failed work (exit 1) and says which scenario and why,
    /// not a simulation-setup error; a bad scenario stays bad input (exit 2).
    #[test]
    fn a_study_missing_a_run_is_failed_work() {
        let e = CliError::from(StudyError::Missing {
            scenario: "sim7".into(),
            reason: "did not run under law exact_arc: step size too small".into(),
        });
        assert!(
            matches!(e, CliError::Study(StudyError::Missing { .. })),
            "{e:?}"
        );
        assert_eq!(e.exit_status(), 1);
        assert_eq!(
            e.to_string(),
            "sim7: did not run under law exact_arc: step size too small"
        );
        let bad = CliError::from(StudyError::Scenario(
            deburr::scenario::load("no_such_scenario").unwrap_err(),
        ));
        assert_eq!(bad.exit_status(), EXIT_BAD_INPUT);
    }
}
