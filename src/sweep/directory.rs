//! A sweep's output directory (docs/sweeps.md): the copy of the sweep file that ties the
//! directory to one sweep (and lets a run resume and shards merge), the points' results under
//! points/ ([`super::run`]), and the whole sweep's tables, written once every point is in.

use std::path::{Path, PathBuf};

use super::aggregate::{aggregate, claims, ClaimAggregate, MetricAggregate};
use super::run::PointResult;
use super::tables::{aggregate_csv, claims_csv, results_csv, results_parquet, timings_csv};
use super::Sweep;
use crate::record::write_atomic;
use crate::scenario::BUILTIN;

/// The sweep file's copy kept in the output directory, for resuming and merging.
pub const SPEC_COPY: &str = "sweep.toml";

/// The tables of a whole sweep, in the order they are written.
pub const TABLES: [&str; 5] = [
    "results.csv",
    "results.parquet",
    "timings.csv",
    "aggregate.csv",
    "claims.csv",
];

/// Why a sweep's directory cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DirectoryError {
    /// The sweep's base scenario file cannot be read (to make its path absolute in the copy).
    #[error("invalid base = {base}: must be a readable scenario file: {message}")]
    Base { base: String, message: String },
    /// The directory holds the results of another sweep file.
    #[error(
        "invalid --out = {dir}: holds results of a different sweep file ({copy} differs): use \
         another directory"
    )]
    OtherSweep { dir: PathBuf, copy: PathBuf },
    /// The directory holds no sweep's output.
    #[error("invalid DIR = {dir}: must hold a sweep's output ({SPEC_COPY}): {message}")]
    NotASweep { dir: PathBuf, message: String },
    /// Directories to merge that hold shards of different sweeps.
    #[error(
        "invalid DIR = {other}: holds shards of a different sweep than {first} ({other_copy} \
         differs from {first_copy}): merge the shards of one sweep only"
    )]
    Foreign {
        first: PathBuf,
        first_copy: PathBuf,
        other: PathBuf,
        other_copy: PathBuf,
    },
    /// A file that cannot be written.
    #[error("cannot write {path}: {message}")]
    Write { path: PathBuf, message: String },
}

/// The sweep file's text with a base given as a path made absolute, so the copy in the output
/// directory still finds it; `spec` is the sweep file's path.
pub fn portable_spec(text: &str, sweep: &Sweep, spec: &Path) -> Result<String, DirectoryError> {
    if BUILTIN.iter().any(|(n, _)| *n == sweep.file.base) {
        return Ok(text.to_string());
    }
    let dir = spec.parent().unwrap_or(Path::new("."));
    let base = dir
        .join(&sweep.file.base)
        .canonicalize()
        .map_err(|e| DirectoryError::Base {
            base: sweep.file.base.clone(),
            message: e.to_string(),
        })?;
    let mut t: toml::Table = toml::from_str(text).expect("parsed once already");
    t.insert(
        "base".into(),
        toml::Value::String(base.display().to_string()),
    );
    Ok(toml::to_string(&t).expect("a table serialises"))
}

/// Ties `dir` to the sweep whose portable text is `copy`: writes the copy into a new directory,
/// accepts a directory that holds the same (a resumed run), refuses one that holds another.
pub fn claim(dir: &Path, copy: &str) -> Result<(), DirectoryError> {
    let kept = dir.join(SPEC_COPY);
    match std::fs::read_to_string(&kept) {
        Ok(old) if old != copy => Err(DirectoryError::OtherSweep {
            dir: dir.to_path_buf(),
            copy: kept,
        }),
        Ok(_) => Ok(()),
        Err(_) => write(&kept, copy.as_bytes()),
    }
}

/// The sweep file's text kept in a sweep's output directory.
pub fn kept_spec(dir: &Path) -> Result<(String, PathBuf), DirectoryError> {
    let kept = dir.join(SPEC_COPY);
    std::fs::read_to_string(&kept)
        .map(|t| (t, kept))
        .map_err(|e| DirectoryError::NotASweep {
            dir: dir.to_path_buf(),
            message: e.to_string(),
        })
}

/// The sweep file's text that every one of `dirs` keeps, and the first one's copy: the shards
/// of one sweep, or an error naming the first directory whose sweep file differs.
pub fn common_spec(dirs: &[PathBuf]) -> Result<(String, PathBuf), DirectoryError> {
    let first = dirs.first().ok_or_else(|| DirectoryError::NotASweep {
        dir: PathBuf::new(),
        message: "no directory given".into(),
    })?;
    let (text, copy) = kept_spec(first)?;
    for dir in &dirs[1..] {
        let (other, other_copy) = kept_spec(dir)?;
        if other != text {
            return Err(DirectoryError::Foreign {
                first: first.clone(),
                first_copy: copy,
                other: dir.clone(),
                other_copy,
            });
        }
    }
    Ok((text, copy))
}

/// The aggregates the tables hold, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Tables {
    pub metrics: Vec<MetricAggregate>,
    pub claims: Vec<ClaimAggregate>,
}

/// Writes the whole sweep's tables ([`TABLES`]) into `dir`: every table computed first, then
/// each written atomically.
pub fn write_tables(
    sweep: &Sweep,
    results: &[PointResult],
    dir: &Path,
) -> Result<Tables, DirectoryError> {
    let metrics = aggregate(&sweep.file.metrics, results);
    let decided = claims(&sweep.file.claims, results);
    let parquet = results_parquet(&sweep.file, results).map_err(|e| DirectoryError::Write {
        path: dir.join(TABLES[1]),
        message: e.to_string(),
    })?;
    let files: [Vec<u8>; 5] = [
        results_csv(&sweep.file, results).into_bytes(),
        parquet,
        timings_csv(results).into_bytes(),
        aggregate_csv(&metrics).into_bytes(),
        claims_csv(&decided).into_bytes(),
    ];
    for (name, bytes) in TABLES.iter().zip(&files) {
        write(&dir.join(name), bytes)?;
    }
    Ok(Tables {
        metrics,
        claims: decided,
    })
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), DirectoryError> {
    write_atomic(path, bytes).map_err(|e| DirectoryError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
