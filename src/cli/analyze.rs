//! `deburr analyze`: the stability assessment of a scenario's closed loop
//! ([`crate::analysis::stability::assess`]) as a summary, JSON, certificates and a Markdown report
//! with SVG pole, passivity and robustness maps.

use std::path::{Path, PathBuf};

use super::CliError;
use crate::analysis::stability::{assess, Analysis, AssessSettings, Certificates};
use crate::record::{
    passivity_svg, pole_map_svg, robustness_svg, stability_report, stability_summary, write_atomic,
};
use crate::scenario::{self, Scenario};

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
    /// Grid points per axis of the robustness maps (each point re-solves the operating point);
    /// 0 skips the maps.
    #[arg(long, default_value_t = 8)]
    grid: usize,
}

/// Analyses a scenario (no files written), with robustness maps of `grid` points per axis.
pub fn analyze_scenario(
    sc: &Scenario,
    t: f64,
    grid: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<(Analysis, Certificates), CliError> {
    let settings = AssessSettings {
        time: t,
        robustness_grid: grid,
    };
    assess(
        sc.name(),
        &sc.closed_loop,
        &sc.options,
        sc.x0,
        &settings,
        progress,
    )
    .map_err(|e| CliError::Simulation {
        scenario: sc.name().to_string(),
        source: e,
    })
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic(path, bytes).map_err(|e| CliError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Write {
        path: dir.display().to_string(),
        message: e.to_string(),
    })
}

fn svg_error(name: &str) -> impl Fn(String) -> CliError + '_ {
    move |e| CliError::Write {
        path: name.to_string(),
        message: e,
    }
}

/// The files of one analysis: (file name, bytes) for the report directory.
fn report_files(a: &Analysis, certs: &Certificates) -> Result<Vec<(String, Vec<u8>)>, CliError> {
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
        (serde_json::to_string_pretty(a).expect("serialisable") + "\n").into_bytes(),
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
    let scenarios: Vec<Scenario> = if all {
        scenario::THESIS_SCENARIOS
            .iter()
            .map(|n| scenario::load(n))
            .collect::<Result<_, _>>()?
    } else {
        vec![scenario::load(&args.scenario)?]
    };
    // Everything is computed before anything is written.
    let per = 3 * args.grid * args.grid;
    let bar = super::progress_bar((per * scenarios.len()) as u64, "robustness grid points");
    let mut results = Vec::new();
    for sc in &scenarios {
        let tick = || bar.inc(1);
        results.push(analyze_scenario(sc, args.time, args.grid, &tick)?);
    }
    bar.finish_and_clear();
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut out = String::new();
    for (a, certs) in &results {
        out += &stability_summary(a);
        out += "\n";
        if let Some(path) = &args.json {
            let bytes =
                (serde_json::to_string_pretty(a).expect("serialisable") + "\n").into_bytes();
            let p = if all {
                path.join(format!("{}.json", a.scenario))
            } else {
                path.clone()
            };
            files.push((p, bytes));
        }
        if let Some(dir) = &args.out {
            for (f, b) in report_files(a, certs)? {
                files.push((dir.join(f), b));
            }
        }
        if let Some(dir) = &args.certificates {
            for (f, b) in certificate_files(&a.scenario, certs) {
                files.push((dir.join(f), b));
            }
        }
    }
    for dir in [&args.out, &args.certificates].into_iter().flatten() {
        create_dir(dir)?;
    }
    if let (true, Some(dir)) = (all, &args.json) {
        create_dir(dir)?;
    }
    for (p, b) in &files {
        write(p, b)?;
    }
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
        let sc = scenario::load(&name)?;
        let (a, _) = analyze_scenario(&sc, 5.0, 0, &|| {})?;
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
