//! The Markdown report `deburr reproduce --out DIR` writes beside its figures.

use crate::analysis::{Outcome, Summary};
use crate::model::grinding::KGF;
use crate::number::Fixed;

/// The report: per scenario a summary line and links to its two figures, then the claims table.
/// `figures` are (scenario, errors file, forces file) relative to the report.
pub fn reproduce_report(
    summaries: &[Summary],
    figures: &[(String, String, String)],
    outcomes: &[Outcome],
) -> String {
    let mut s = String::from(
        "# deburr reproduce\n\nThe ten simulations of chapter IV (and the variants the claims \
         need), run by `deburr reproduce`. Forces are time averages (exact, from the impulse), \
         statistics after the transient.\n\n\
         | scenario | mean F_n (kgf) | max F_n (kgf) | max \\|e_n\\| (µm) | RMS e_n (µm) | time out of contact (s) | steps | wall (ms) |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for m in summaries {
        s += &format!(
            "| {} | {:.3} | {:.3} | {} | {} | {} | {} | {:.1} |\n",
            m.scenario,
            m.f_n.mean / KGF,
            m.f_n.max / KGF,
            Fixed(m.e_n.max_abs * 1e6, 3),
            Fixed(m.e_n.rms * 1e6, 3),
            Fixed(m.time_out_of_contact, 3),
            m.solver.steps,
            m.solver.wall_time_s * 1e3
        );
    }
    s += "\n## Figures\n\n";
    for (name, e, f) in figures {
        s += &format!("### {name}\n\n![{name}: position errors]({e})\n![{name}: forces]({f})\n\n");
    }
    s += "## Claims of chapter IV\n\n| verdict | claim | scenario | the thesis says | we measure |\n|---|---|---|---|---|\n";
    for o in outcomes {
        s += &format!(
            "| {} | {} | {} | {} | {} |\n",
            o.verdict.label(),
            o.id,
            o.scenario,
            o.text.replace('|', "\\|"),
            o.measured.replace('|', "\\|")
        );
    }
    s
}

/// The Markdown a recording's scenario view shows: the title, the run's summary, the verdicts
/// of the claims about the scenario `name` among `outcomes`, and the scenario file's text.
pub fn scenario_markdown(
    name: &str,
    title: &str,
    origin: &str,
    source: &str,
    summary: &Summary,
    outcomes: &[Outcome],
) -> String {
    let mut s = format!(
        "# {name} — {title}\n\nFrom `{origin}`.\n\n## Summary\n\n```\n{}```\n",
        summary.to_text()
    );
    let mine: Vec<&Outcome> = outcomes.iter().filter(|o| o.scenario == name).collect();
    if !mine.is_empty() {
        s += "\n## Claims of the thesis\n\n";
        for o in mine {
            s += &format!(
                "- **{}** `{}`: {}\n  - measured: {}\n",
                o.verdict.label(),
                o.id,
                o.text,
                o.measured
            );
        }
    }
    s += &format!(
        "\n## Scenario file\n\n```toml\n{}\n```\n",
        source.trim_end()
    );
    s
}
