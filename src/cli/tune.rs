//! `deburr tune`: the arguments of a certified gain tune ([`deburr::tune::tune`]), every one
//! checked before the work, its verdict printed first, and its files (the tuned scenario,
//! `tune.md`, `tune.json`, figures, certificates) written all or none after it.

use std::path::PathBuf;

use deburr::error::Invalid;
use deburr::scenario;
use deburr::tune::{self, Objective, Progress, TuneSettings, UncertaintyBox};

use super::implementation_flags::ImplementationFlags;
use super::CliError;

/// The library's defaults ([`TuneSettings::default`]), which the flags' defaults are.
const DEFAULTS: TuneSettings = TuneSettings::DEFAULT;

/// Arguments of `deburr tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// A built-in scenario or a scenario file.
    scenario: String,
    /// Write the tuned scenario, tune.md, tune.json, figures and certificates into this
    /// directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The uncertainty box, NAME=LO..HI as factors on the scenario's value (repeatable):
    /// removal_parameter (default 0.5..2), p (the inner loop's p̂, default 0.9..1.1).
    #[arg(long = "box", value_name = "NAME=LO..HI")]
    uncertainty: Vec<String>,
    /// The gains to tune, comma-separated (default: every nonzero gain that acts, and the sensor
    /// cut-off if the implementation filters).
    #[arg(long, value_delimiter = ',')]
    gains: Option<Vec<String>>,
    /// A gain's bounds in its unit, NAME=LO..HI (repeatable; default ×/÷ --bound-factor).
    #[arg(long = "bound", value_name = "NAME=LO..HI")]
    bounds: Vec<String>,
    /// The default bounds: ×/÷ this factor around the scenario's value.
    #[arg(long, default_value_t = DEFAULTS.bound_factor)]
    bound_factor: f64,
    /// ε: every mode's max |z| ≤ 1 − ε along the path and over the box (default
    /// 1 − e^(−T/(10 t_end)): every mode decays within ten times the run's duration).
    #[arg(long)]
    margin: Option<f64>,
    /// The gain margin each tuned gain keeps on both sides, dB.
    #[arg(long, default_value_t = DEFAULTS.gain_margin_db)]
    gain_margin: f64,
    /// What to make small: contour (RMS e_n), force (RMS F_n − F_d) or weighted.
    #[arg(long, default_value = DEFAULTS.objective.name())]
    objective: String,
    /// With --objective weighted: the contour's weight in [0, 1].
    #[arg(long, default_value_t = tune::DEFAULT_WEIGHT)]
    weight: f64,
    /// Burr and noise seeds the final candidates are simulated over.
    #[arg(long, default_value_t = DEFAULTS.seeds)]
    seeds: usize,
    /// The largest fraction of the time after the transient a torque may be at its limit in the
    /// simulated runs.
    #[arg(long, default_value_t = DEFAULTS.saturated_fraction)]
    saturation: f64,
    /// The search's seed.
    #[arg(long, default_value_t = DEFAULTS.seed)]
    seed: u64,
    /// The particle swarm's size.
    #[arg(long, default_value_t = DEFAULTS.particles)]
    particles: usize,
    /// The swarm's generations (Nelder–Mead then takes up to 4× as many steps).
    #[arg(long, default_value_t = DEFAULTS.iterations)]
    iterations: usize,
    /// Instants of the path the search checks.
    #[arg(long, default_value_t = DEFAULTS.search_points)]
    path_points: usize,
    /// Instants of the path the result is confirmed and certified at.
    #[arg(long, default_value_t = DEFAULTS.certify_points)]
    certify_points: usize,
    /// A wall-time budget for each search stage, s (the result then depends on the machine).
    #[arg(long)]
    time_budget: Option<f64>,
    /// Give the tuned P/F controller the force integrators' anti-windup bleed with this time
    /// constant, s (docs/controllers.md, "Anti-windup").
    #[arg(long)]
    anti_windup: Option<f64>,
    #[command(flatten)]
    implementation: ImplementationFlags,
}

/// The scenario's name as a file name: letters, digits, `-` and `_` kept, anything else `_`.
fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "scenario".into()
    } else {
        s
    }
}

fn settings(args: &TuneArgs) -> Result<TuneSettings, CliError> {
    let bounds = args
        .bounds
        .iter()
        .map(|b| {
            let bad = || {
                CliError::Argument(Invalid::new(
                    "--bound",
                    b.clone(),
                    "must be NAME=LO..HI with two numbers, e.g. mass_n=1..20",
                ))
            };
            let (name, range) = b.split_once('=').ok_or_else(bad)?;
            let (lo, hi) = tune::parse_range(range).ok_or_else(bad)?;
            Ok((name.to_string(), lo, hi))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let s = TuneSettings {
        gains: args.gains.clone(),
        bound_factor: args.bound_factor,
        bounds,
        uncertainty: UncertaintyBox::parse(&args.uncertainty).map_err(CliError::Argument)?,
        radius_margin: args.margin,
        gain_margin_db: args.gain_margin,
        objective: Objective::parse(&args.objective, args.weight).map_err(CliError::Argument)?,
        seeds: args.seeds,
        saturated_fraction: args.saturation,
        seed: args.seed,
        particles: args.particles,
        iterations: args.iterations,
        search_points: args.path_points,
        certify_points: args.certify_points,
        time_budget_s: args.time_budget,
        anti_windup_time: args.anti_windup,
    };
    s.validate().map_err(CliError::Argument)?;
    Ok(s)
}

/// `deburr tune`.
pub fn run(args: &TuneArgs) -> Result<String, CliError> {
    let settings = settings(args)?;
    if let Some(dir) = &args.out {
        super::Outputs::check_dir("--out", dir)?;
    }
    let sc = scenario::load(&args.scenario)?;
    let imp = args
        .implementation
        .resolve(sc.closed_loop().implementation())?
        .ok_or_else(|| {
            CliError::Argument(Invalid::new(
                "--sample-rate",
                "(none)",
                "is needed: the scenario has no [implementation] to tune for",
            ))
        })?;
    // The variables are checked before any work (an unknown gain, bounds that miss the value).
    tune::Space::of(sc.closed_loop().controller(), &imp, &settings).map_err(CliError::Argument)?;
    let bar = super::progress_bar(1, "cost evaluations");
    let progress = |p: Progress| match p {
        Progress::Search { done, of } => {
            bar.set_length(of as u64);
            bar.set_position(done as u64);
        }
        Progress::Stage(what) => bar.set_message(what),
    };
    let t = tune::tune(&sc, &imp, &settings, &progress).map_err(|e| match e {
        tune::TuneError::Invalid(i) => CliError::Argument(i),
        other => CliError::Tune(other),
    })?;
    bar.finish_and_clear();
    let imp_text = implementation_text(&imp);
    let stem = file_stem(sc.name());
    let tuned_name = format!("{stem}-tuned.toml");
    let command = format!(
        "deburr tune {}",
        std::env::args().skip(2).collect::<Vec<_>>().join(" ")
    );
    let mut out = summary(&t, &imp_text);
    if let Some(dir) = &args.out {
        let mut files = super::Outputs::default();
        let write_error = |what: &str, e: String| CliError::Write {
            path: dir.join(what).display().to_string(),
            message: e,
        };
        if let Some(r) = &t.result {
            let text = tune::tuned_file(
                &sc,
                &t.space,
                &r.values,
                &imp,
                settings.anti_windup_time,
                &command,
            )
            .map_err(|e| write_error(&tuned_name, e))?;
            files.add(&dir.join(&tuned_name), text.as_bytes())?;
        }
        let md = tune::markdown(&t, &imp_text, &command, &tuned_name);
        files.add(&dir.join("tune.md"), md.as_bytes())?;
        let json = serde_json::to_string_pretty(&t)
            .map_err(|e| write_error("tune.json", e.to_string()))?;
        files.add(&dir.join("tune.json"), (json + "\n").as_bytes())?;
        for (name, svg) in tune::figures(&t).map_err(|e| write_error("figures", e))? {
            files.add(&dir.join(name), svg.as_bytes())?;
        }
        if let Some(c) = &t.certification {
            for (mode, certs) in &c.nominal {
                let list: Vec<serde_json::Value> = certs
                    .iter()
                    .map(|(time, cert)| {
                        let mut v = cert.to_json();
                        v["t_s"] = serde_json::json!(time);
                        v
                    })
                    .collect();
                let v = serde_json::json!({
                    "scenario": sc.name(),
                    "mode": format!("sampled-{}", mode.replace('/', "-")),
                    "box_point": "nominal (Λm ×1, p̂ ×1)",
                    "certificates": list,
                });
                let name = format!("certificates/{stem}__sampled-{}.json", file_stem(mode));
                let text = serde_json::to_string_pretty(&v)
                    .map_err(|e| write_error(&name, e.to_string()))?;
                files.add(&dir.join(name), (text + "\n").as_bytes())?;
            }
        }
        files.commit()?;
        out += &format!("wrote {}\n", dir.display());
    }
    Ok(out)
}

/// The implementation in words.
fn implementation_text(imp: &deburr::sim::Implementation) -> String {
    let sensor = match imp.sensor {
        None => "an ideal sensor".to_string(),
        Some(s) => {
            let hz = tune::sensor_cutoff(imp).unwrap_or(0.0);
            match s {
                deburr::model::sensor::SensorFilter::FirstOrder { .. } => {
                    format!("a first-order {hz} Hz sensor")
                }
                deburr::model::sensor::SensorFilter::SecondOrder { damping, .. } => {
                    format!("a second-order {hz} Hz sensor (ζ = {damping})")
                }
            }
        }
    };
    let noise = if imp.noise.is_some() {
        format!(
            ", noise {} N, {} rad, {} rad/s",
            imp.noise.force_std, imp.noise.q_std, imp.noise.qd_std
        )
    } else {
        String::new()
    };
    format!(
        "{} Hz with {} sample{} of delay, {sensor}{noise}",
        deburr::number::Num(1.0 / imp.sample_period),
        imp.delay_samples,
        if imp.delay_samples == 1 { "" } else { "s" }
    )
}

/// The printed summary: the verdict, then the gains and the constraints' margins.
fn summary(t: &tune::Tuning, imp_text: &str) -> String {
    use deburr::number::Sig;
    let mut s = match &t.result {
        Some(_) => format!(
            "{}: TUNED for {imp_text}: every constraint met\n",
            t.scenario
        ),
        None => format!(
            "{}: NO GAINS FOUND for {imp_text} that meet every constraint\n",
            t.scenario
        ),
    };
    for (k, v) in t.space.variables.iter().enumerate() {
        s += &format!(
            "  {:<16} {:>10} → {:>10} {}\n",
            v.name,
            Sig(v.start, 4).to_string(),
            t.result
                .as_ref()
                .map_or("—".into(), |r| Sig(r.values[k], 4).to_string()),
            v.unit
        );
    }
    let show = |label: &str, c: &tune::Candidate| {
        let mut s = format!("  {label}:");
        for k in c
            .evaluation
            .constraints
            .iter()
            .chain(&c.simulated.constraints)
        {
            s += &format!(
                " {} {} (margin {});",
                k.name,
                if k.met() { "met" } else { "NOT MET" },
                Sig(k.margin, 3)
            );
        }
        s += &format!(
            " RMS e_n {} µm simulated\n",
            Sig(c.simulated.rms_e_n_m * 1e6, 4)
        );
        s
    };
    s += &show("scenario's gains", &t.start);
    if let Some(r) = &t.result {
        s += &show("tuned gains", r);
    }
    if let Some(c) = &t.closest {
        s += &format!(
            "  closest candidate: {}\n",
            t.space
                .variables
                .iter()
                .zip(&c.values)
                .map(|(v, x)| format!("{} = {} {}", v.name, Sig(*x, 4), v.unit))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for k in &c.constraints {
            s += &format!(
                "    {} {}: {} = {} (limit {}, margin {}; worst at {})\n",
                k.name,
                if k.met() { "met" } else { "NOT MET" },
                k.what,
                Sig(k.value, 6),
                Sig(k.limit, 6),
                Sig(k.margin, 3),
                k.worst_at
            );
        }
        if let Some(f) = &c.failure {
            s += &format!("    failed: {f}\n");
        }
    }
    if !t.gain_margins.is_empty() {
        let db = |x: Option<f64>| x.map_or("> 40".to_string(), |d| Sig(d, 3).to_string());
        s += &format!(
            "  gain margins of the result, dB up / down: {}\n",
            t.gain_margins
                .iter()
                .map(|g| format!("{} {} / {}", g.gain, db(g.up_db), db(g.down_db)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    s += &format!("  {} cost evaluations\n", t.evaluations);
    s
}

#[cfg(test)]
mod tests {
    use super::super::{Cli, Command};
    use super::settings;
    use clap::Parser;
    use deburr::tune::TuneSettings;

    /// `deburr tune` without flags tunes with the library's defaults, every one of them: the
    /// flags' defaults are read from `TuneSettings::DEFAULT`, not restated.
    #[test]
    fn tune_flags_default_to_the_library_s_settings() {
        let cli = Cli::try_parse_from(["deburr", "tune", "sim1"]).unwrap();
        let Command::Tune(args) = cli.command else {
            panic!("not the tune command");
        };
        assert_eq!(settings(&args).unwrap(), TuneSettings::default());
    }
}
