//! `deburr reproduce`: all ten simulations of chapter IV (and the variants the claims need),
//! and the thesis' claims beside what we measure.

use super::CliError;
use deburr::analysis::ClaimSet;
use deburr::error::Invalid;
use deburr::model::grinding::ForceLaw;
use deburr::scenario;

/// Arguments of `deburr reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Write the claims table and summaries as JSON.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
    /// Write one Rerun recording per scenario into this directory.
    #[arg(long)]
    rerun: Option<std::path::PathBuf>,
    /// Write two SVG figures per scenario and a Markdown report into this directory (with
    /// --seeds: the claims-over-seeds report and the verdicts per seed).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Decide every claim on burr seeds 1…N instead (each scenario with random burrs run N
    /// times), and report per claim the fraction of edges that confirm it.
    #[arg(long)]
    seeds: Option<u64>,
    /// The force law for every scenario: thesis (default), exact_arc or round_wheel
    /// (docs/model-variants.md).
    #[arg(long, value_enum, default_value = "thesis")]
    law: LawArg,
}

/// The `--law` choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LawArg {
    Thesis,
    #[value(name = "exact_arc")]
    ExactArc,
    #[value(name = "round_wheel")]
    RoundWheel,
}

impl LawArg {
    pub fn law(self) -> ForceLaw {
        match self {
            LawArg::Thesis => ForceLaw::Thesis,
            LawArg::ExactArc => ForceLaw::ExactArc,
            LawArg::RoundWheel => ForceLaw::RoundWheel,
        }
    }
}

/// `deburr reproduce --seeds N`.
fn over_seeds(n: u64, out: Option<&std::path::Path>) -> Result<String, CliError> {
    if n == 0 {
        return Err(CliError::Argument(Invalid::new(
            "--seeds",
            "0",
            "at least one seed",
        )));
    }
    let claims = ClaimSet::thesis();
    let names = claims.scenarios(&scenario::THESIS_SCENARIOS);
    let facts = deburr::study::claim_facts(&claims)?;
    let seeds: Vec<u64> = (1..=n).collect();
    let bar = super::progress_bar(n * names.len() as u64, "runs (at most)");
    let table =
        deburr::sweep::seeds::claims_over_seeds(&claims, &names, &facts, &seeds, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let md = deburr::sweep::tables::claims_over_seeds_markdown(&table);
    let mut text = md.clone();
    if let Some(dir) = out {
        let files = [
            ("claims_over_seeds.md", md),
            (
                "claims_over_seeds.csv",
                deburr::sweep::tables::claims_over_seeds_csv(&table),
            ),
        ];
        let mut outputs = super::Outputs::default();
        for (name, body) in &files {
            outputs.add(&dir.join(name), body.as_bytes())?;
        }
        outputs.commit()?;
        text += &format!(
            "\nwrote claims_over_seeds.md and .csv into {}\n",
            dir.display()
        );
    }
    Ok(text)
}

/// `deburr reproduce`.
pub fn run(args: &ReproduceArgs) -> Result<String, CliError> {
    // Every output is checked before the work, and written all or none after it.
    for (flag, dir) in [("--rerun", &args.rerun), ("--out", &args.out)] {
        if let Some(dir) = dir {
            super::Outputs::check_dir(flag, dir)?;
        }
    }
    if let Some(path) = &args.json {
        super::Outputs::check("--json", path)?;
    }
    if let Some(n) = args.seeds {
        if args.law != LawArg::Thesis {
            return Err(CliError::Argument(Invalid::new(
                "--law",
                args.law.law().name(),
                "is not combined with --seeds",
            )));
        }
        return over_seeds(n, args.out.as_deref());
    }
    let mut outputs = super::Outputs::default();
    let reproduction = {
        let n = ClaimSet::thesis()
            .scenarios(&scenario::THESIS_SCENARIOS)
            .len();
        let bar = super::progress_bar(n as u64, "scenarios run");
        let r = deburr::study::reproduce_with_law(args.law.law(), &|name| {
            bar.set_message(name.to_string());
            bar.inc(1)
        });
        bar.finish_and_clear();
        r?
    };
    let summaries = reproduction.summaries();
    let tally = reproduction.tally();
    let deburr::study::Reproduction {
        scenarios,
        runs,
        outcomes,
        ..
    } = reproduction;
    let mut out = String::from(
        "scenario          F_n mean   F_n max   max|e_n| (after 1 s)   steps   wall\n",
    );
    for sc in &scenarios {
        if let Err(e) = &runs[sc.name()] {
            out += &format!("{:<16} FAILED: {e}\n", sc.name());
        }
        if let Some(s) = summaries.iter().find(|m| m.scenario == sc.name()) {
            out += &format!(
                "{:<16} {:>7.3} kgf {:>7.3} kgf {:>12} µm {:>10} {:>7.1} ms\n",
                sc.name(),
                s.f_n.mean / deburr::model::grinding::KGF,
                s.f_n.max / deburr::model::grinding::KGF,
                deburr::number::Fixed(s.e_n.max_abs * 1e6, 3),
                s.solver.steps,
                s.solver.wall_time_s * 1e3
            );
        }
    }
    out += "\nclaims of the thesis: what it says, what we measure\n";
    for o in &outcomes {
        let flag = if o.verdict != o.expected {
            format!("  [expected {}]", o.expected.label())
        } else {
            String::new()
        };
        out += &format!(
            "\n[{}] {} ({})\n  thesis:   {}\n  measured: {}{}\n",
            o.verdict.label().to_uppercase(),
            o.id,
            o.scenario,
            o.text,
            o.measured,
            flag
        );
    }
    out += &format!(
        "\n{} claims: {} confirmed, {} contradicted, {} not checkable; {} differ from the verdicts we stand behind\n",
        tally.claims, tally.confirmed, tally.contradicted, tally.not_checkable, tally.unexpected
    );
    for dir in [&args.rerun, &args.out].into_iter().flatten() {
        super::create_dir(dir)?;
    }
    let mut figures = Vec::new();
    for sc in &scenarios {
        let Some(summary) = summaries.iter().find(|m| m.scenario == sc.name()) else {
            continue;
        };
        let Ok((trace, _, _)) = &runs[sc.name()] else {
            continue;
        };
        if let Some(dir) = &args.rerun {
            let text = super::recording::scenario_text(sc, summary, &outcomes);
            let path = dir.join(format!("{}.rrd", sc.name()));
            super::recording::write_recording(&mut outputs, Some(&path), sc, trace, &text)?;
        }
        if let Some(dir) = &args.out {
            let (e, f) = super::recording::write_figures(&mut outputs, dir, sc, trace)?;
            figures.push((sc.name().to_string(), e, f));
        }
    }
    if let Some(dir) = &args.rerun {
        out += &format!(
            "wrote {} recordings into {} (open one with `rerun FILE.rrd`)\n",
            summaries.len(),
            dir.display()
        );
    }
    if let Some(dir) = &args.out {
        let report = deburr::record::reproduce_report(&summaries, &figures, &outcomes);
        let path = dir.join("report.md");
        outputs.add(&path, report.as_bytes())?;
        out += &format!(
            "wrote {} figures and {}\n",
            2 * figures.len(),
            path.display()
        );
    }
    if let Some(path) = &args.json {
        let v = serde_json::json!({ "summaries": summaries, "claims": outcomes });
        let text = serde_json::to_string_pretty(&v).expect("serialisable") + "\n";
        outputs.add(path, text.as_bytes())?;
        out += &format!("wrote {}\n", path.display());
    }
    outputs.commit()?;
    Ok(out)
}
