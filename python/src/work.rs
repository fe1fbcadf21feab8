//! The long work: sweeps (interruptible with Ctrl-C, resumable), tunes and the benchmark, each as
//! the CLI's command does it, and a certificate's exact check.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors;
use crate::scenario::Scenario;
use deburr::error::Invalid;
use deburr::sim::digital::Overrides;
use deburr::sweep::directory;
use deburr::sweep::identity::Shard;
use deburr::sweep::run::{collect, run_point, run_points_until};
use deburr::sweep::Sweep;
use deburr::tune::{self, Objective, TuneSettings, UncertaintyBox};

/// Verifies a certificate (its JSON text) in exact rationals; returns its kind.
#[pyfunction]
pub fn verify_certificate(py: Python<'_>, text: &str) -> PyResult<&'static str> {
    let v: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| errors::certificate(py, format!("not JSON: {e}")))?;
    py.detach(|| deburr::analysis::exact::verify_json(&v))
        .map(|k| k.name())
        .map_err(|e| errors::certificate(py, e.to_string()))
}

/// Runs `work` with the GIL released on another thread while this one watches for Ctrl-C every
/// 50 ms: on one, `stop` turns true, the work winds down (a sweep starts no more points) and the
/// KeyboardInterrupt is raised once it has.
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    let (result, interrupt) = py.detach(|| {
        std::thread::scope(|s| {
            let handle = s.spawn(|| work(&stop));
            let mut interrupt = None;
            while !handle.is_finished() {
                std::thread::sleep(Duration::from_millis(50));
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        stop.store(true, Ordering::Relaxed);
                        interrupt = Some(e);
                    }
                }
            }
            (handle.join(), interrupt)
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    match result {
        Ok(r) => Ok(r),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// Creates the output folder `out` if it is missing (docs/recordings.md, "Where outputs go").
fn create_out(py: Python<'_>, out: &Path) -> PyResult<()> {
    std::fs::create_dir_all(out).map_err(|e| {
        errors::invalid(
            py,
            Invalid::new(
                "out",
                out.display(),
                format!("must be a folder that can be created: {e}"),
            ),
        )
    })
}

/// `deburr sweep SPEC --out DIR [--shard K/N]`: runs the points of the shard (all by default)
/// into `out` on every core, resuming what is there; for the whole sweep, writes the tables.
/// Returns the tables' folder, or `None` for a shard.
#[pyfunction]
#[pyo3(signature = (spec, out, shard=None))]
pub fn sweep(
    py: Python<'_>,
    spec: PathBuf,
    out: PathBuf,
    shard: Option<&str>,
) -> PyResult<Option<PathBuf>> {
    let shard = match shard {
        Some(s) => {
            Shard::parse(s).map_err(|rule| errors::invalid(py, Invalid::new("shard", s, rule)))?
        }
        None => Shard::ALL,
    };
    let text = std::fs::read_to_string(&spec).map_err(|e| {
        errors::invalid(
            py,
            Invalid::new(
                "spec",
                spec.display(),
                format!("must be a readable sweep file: {e}"),
            ),
        )
    })?;
    let dir = spec.parent().unwrap_or(Path::new("."));
    let input = |m: String| errors::input(py, m, None);
    let sweep = Sweep::from_toml(&text, &spec.display().to_string(), dir)
        .map_err(|e| input(e.to_string()))?;
    let copy = directory::portable_spec(&text, &sweep, &spec).map_err(|e| input(e.to_string()))?;
    create_out(py, &out)?;
    directory::claim(&out, &copy).map_err(|e| input(e.to_string()))?;
    let mine = sweep.points_in(shard);
    let ran = interruptible(py, |stop| {
        run_points_until(
            &sweep.ids,
            &mine,
            &out,
            &|i| run_point(&sweep, i, &sweep.ids[i]),
            &|| {},
            &|| stop.load(Ordering::Relaxed),
        )
    })?;
    ran.map_err(|e| errors::failed(py, format!("{}: {e}", out.join("points").display())))?;
    if shard != Shard::ALL {
        return Ok(None);
    }
    let results =
        collect(&sweep, &mine, std::slice::from_ref(&out)).map_err(|e| input(e.to_string()))?;
    directory::write_tables(&sweep, &results, &out)
        .map_err(|e| errors::failed(py, e.to_string()))?;
    Ok(Some(out))
}

/// `deburr tune`: the certified tune of `scenario` for its implementation with
/// `implementation`'s overrides. Returns (tune.json's text, the tuned scenario file's text when gains were found).
/// A setting not given (`None`) is the library's default (`TuneSettings::DEFAULT`), as for the
/// CLI's flags.
#[pyfunction]
#[pyo3(signature = (scenario, implementation, gains=None, bounds=Vec::new(), bound_factor=None, uncertainty=Vec::new(),
    margin=None, gain_margin=None, objective=None, weight=None, seeds=None, saturation=None,
    seed=None, particles=None, iterations=None, path_points=None, certify_points=None, time_budget=None,
    anti_windup=None))]
#[allow(clippy::too_many_arguments)]
#[pyo3(name = "tune")]
pub fn tune_scenario(
    py: Python<'_>,
    scenario: &Scenario,
    implementation: crate::convert::ImplementationKeywords,
    gains: Option<Vec<String>>,
    bounds: Vec<(String, f64, f64)>,
    bound_factor: Option<f64>,
    uncertainty: Vec<(String, f64, f64)>,
    margin: Option<f64>,
    gain_margin: Option<f64>,
    objective: Option<&str>,
    weight: Option<f64>,
    seeds: Option<usize>,
    saturation: Option<f64>,
    seed: Option<u64>,
    particles: Option<usize>,
    iterations: Option<usize>,
    path_points: Option<usize>,
    certify_points: Option<usize>,
    time_budget: Option<f64>,
    anti_windup: Option<f64>,
) -> PyResult<(String, Option<String>)> {
    let bad = |i: Invalid| errors::invalid(py, i);
    let ranges: Vec<String> = uncertainty
        .iter()
        .map(|(n, lo, hi)| format!("{n}={lo}..{hi}"))
        .collect();
    let d = TuneSettings::DEFAULT;
    let settings = TuneSettings {
        gains,
        bound_factor: bound_factor.unwrap_or(d.bound_factor),
        bounds,
        uncertainty: UncertaintyBox::parse(&ranges).map_err(bad)?,
        radius_margin: margin,
        gain_margin_db: gain_margin.unwrap_or(d.gain_margin_db),
        objective: Objective::parse(
            objective.unwrap_or(d.objective.name()),
            weight.unwrap_or(deburr::tune::DEFAULT_WEIGHT),
        )
        .map_err(bad)?,
        seeds: seeds.unwrap_or(d.seeds),
        saturated_fraction: saturation.unwrap_or(d.saturated_fraction),
        seed: seed.unwrap_or(d.seed),
        particles: particles.unwrap_or(d.particles),
        iterations: iterations.unwrap_or(d.iterations),
        search_points: path_points.unwrap_or(d.search_points),
        certify_points: certify_points.unwrap_or(d.certify_points),
        time_budget_s: time_budget,
        anti_windup_time: anti_windup,
    };
    settings.validate().map_err(bad)?;
    let sc = &scenario.inner;
    let overrides = Overrides::from(implementation);
    let imp = overrides
        .resolve(sc.closed_loop().implementation(), &|f| f.to_string())
        .map_err(bad)?
        .ok_or_else(|| {
            bad(Invalid::new(
                "sample_rate",
                "(none)",
                "is needed: the scenario has no [implementation] to tune for",
            ))
        })?;
    tune::Space::of(sc.closed_loop().controller(), &imp, &settings).map_err(bad)?;
    let t = py
        .detach(|| tune::tune(sc, &imp, &settings, &|_| {}))
        .map_err(|e| match e {
            tune::TuneError::Invalid(i) => bad(i),
            other => errors::failed(py, other.to_string()),
        })?;
    let json =
        serde_json::to_string_pretty(&t).map_err(|e| errors::failed(py, e.to_string()))? + "\n";
    let tuned = match &t.result {
        Some(r) => Some(
            tune::tuned_file(
                sc,
                &t.space,
                &r.values,
                &imp,
                settings.anti_windup_time,
                &format!("deburr.tune(\"{}\", ...) (Python)", scenario.source),
            )
            .map_err(|e| errors::failed(py, e))?,
        ),
        None => None,
    };
    Ok((json, tuned))
}

/// `deburr bench [SPEC] --out DIR [--shard K/N]`: makes the tuned gains the cache lacks (not in a
/// shard: make them first with the whole, or `deburr bench --tune-only`), runs the shard's runs
/// and cells' implementation metrics into `out` on every core (resumable, Ctrl-C honoured), and
/// for the whole benchmark writes its tables, page and figures. Returns `out`, or `None` for a
/// shard.
#[pyfunction]
#[pyo3(signature = (spec, out, shard=None))]
pub fn bench(
    py: Python<'_>,
    spec: Option<PathBuf>,
    out: PathBuf,
    shard: Option<&str>,
) -> PyResult<Option<PathBuf>> {
    use deburr::bench::{directory as bdir, tuned, BenchFile, Plan};
    use deburr::sweep::run::collect_results;
    let named =
        |i: Invalid| errors::invalid(py, Invalid::new(i.field.to_lowercase(), i.value, i.rule));
    let shard = match shard {
        Some(s) => {
            Shard::parse(s).map_err(|rule| errors::invalid(py, Invalid::new("shard", s, rule)))?
        }
        None => Shard::ALL,
    };
    let (text, origin, dir) = bdir::spec_text(spec.as_deref()).map_err(named)?;
    let file = BenchFile::from_toml(&text, &origin).map_err(|e| errors::scenario(py, e))?;
    let cache = bdir::cache_dir(&file, &dir, &out);
    let bench_error = |e: deburr::bench::BenchError| match e {
        deburr::bench::BenchError::File(s) => errors::scenario(py, s),
        other => errors::input(py, other.to_string(), None),
    };
    let plan = Plan::from_toml(&text, &origin, &dir, &cache).map_err(bench_error)?;
    let copy = bdir::portable(&text, &dir).map_err(named)?;
    create_out(py, &out)?;
    bdir::claim(&out, &copy).map_err(|e| match e {
        bdir::ClaimError::Other(i) => errors::invalid(py, i),
        bdir::ClaimError::Write { path, message } => {
            errors::failed(py, format!("cannot write {path}: {message}"))
        }
    })?;
    let pending = plan.pending().len();
    if pending > 0 && shard != Shard::ALL {
        return Err(errors::invalid(
            py,
            Invalid::new(
                "shard",
                format!("{}/{}", shard.index, shard.count),
                format!(
                    "{pending} tunes are not in the cache {}: run the whole benchmark (or \
                     `deburr bench --tune-only`) once first",
                    cache.display()
                ),
            ),
        ));
    }
    for job in plan.pending() {
        py.detach(|| tuned::run_tune(&plan.file, job, &|_| {}))
            .map_err(|e| errors::failed(py, e.to_string()))?;
    }
    let bench = plan.build().map_err(bench_error)?;
    let mine = bench.runs_in(shard);
    let my_cells = bench.cells_in(shard);
    let margins_dir = out.join(bdir::MARGINS);
    let ran = interruptible(py, |stop| {
        let stop = || stop.load(Ordering::Relaxed);
        run_points_until(&bench.ids, &mine, &out, &|i| bench.run(i), &|| {}, &stop).and_then(|_| {
            run_points_until(
                &bench.cell_ids,
                &my_cells,
                &margins_dir,
                &|i| bench.margins(i),
                &|| {},
                &stop,
            )
        })
    })?;
    ran.map_err(|e| errors::failed(py, format!("{}: {e}", out.display())))?;
    if shard != Shard::ALL {
        return Ok(None);
    }
    let input = |e: deburr::sweep::run::CollectError| errors::input(py, e.to_string(), None);
    let results = collect_results(&bench.ids, &bench.values, &mine, std::slice::from_ref(&out))
        .map_err(input)?;
    let margins = collect_results(
        &bench.cell_ids,
        &bench.cell_values,
        &my_cells,
        std::slice::from_ref(&margins_dir),
    )
    .map_err(input)?;
    let (files, _) =
        bdir::output_files(&bench, &results, &margins).map_err(|(file, message)| {
            errors::failed(
                py,
                format!("cannot make {}: {message}", out.join(file).display()),
            )
        })?;
    let mut batch = deburr::record::Batch::default();
    let written = files
        .iter()
        .try_for_each(|(name, bytes)| batch.add(&out.join(name), bytes))
        .and_then(|()| batch.commit());
    written.map_err(|e| errors::failed(py, format!("cannot write {}: {e}", out.display())))?;
    Ok(Some(out))
}
