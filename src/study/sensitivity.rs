//! The force-law sensitivity study of `deburr sensitivity`: the ten scenarios and the thesis' claims under each force-law variant
//! beside the thesis' law (docs/model-sensitivity.md, docs/model-variants.md).

use super::{analyze_scenario, reproduce_with_law, Reproduction, StudyError};
use crate::analysis::sampled::reference_implementation;
use crate::analysis::Summary;
use crate::model::grinding::{ForceLaw, KGF};
use crate::number::Fixed;
use crate::scenario::THESIS_SCENARIOS;

/// The variants compared, the thesis' law first.
pub const LAWS: [ForceLaw; 3] = [ForceLaw::Thesis, ForceLaw::ExactArc, ForceLaw::RoundWheel];

/// One scenario under one law: its summary, its stability verdict per contact mode, and the
/// largest sample periods at which its first gain mode stays stable while plunging.
struct Row {
    summary: Summary,
    duration: f64,
    stability: String,
    sampled: String,
}

/// A limit of the sampled assessment in ms.
fn ms(l: &crate::analysis::sampled::Limit) -> String {
    use crate::analysis::sampled::Limit;
    match *l {
        Limit::Found(v) => format!("{:.3}", v * 1e3),
        Limit::BeyondRange(v) => format!("> {:.0}", v * 1e3),
        Limit::Never(_) => "none".into(),
    }
}

/// The sensitivity table as Markdown: per scenario and law the headline figures and the
/// continuous loop's stability per contact mode at t = 5 s, then the claims whose verdict
/// changes with the law.
pub fn sensitivity_table() -> Result<String, StudyError> {
    Ok(sensitivity()?.0)
}

/// The table, and for each scenario its F_n-by-law figure (file name `NAME_laws.svg`, SVG text).
pub fn sensitivity() -> Result<(String, Vec<(String, String)>), StudyError> {
    let mut rows: Vec<Vec<Row>> = Vec::new();
    let mut reproductions: Vec<Reproduction> = Vec::new();
    let reference = reference_implementation();
    for law in LAWS {
        let rep = reproduce_with_law(law, &|_| {})?;
        let mut per = Vec::new();
        for name in THESIS_SCENARIOS {
            let sc = rep
                .scenarios
                .iter()
                .find(|sc| sc.name() == name)
                .ok_or_else(|| StudyError::Missing {
                    scenario: name.to_string(),
                    reason: "not among the scenarios `deburr reproduce` runs".into(),
                })?;
            let (trace, stats, limit) =
                rep.runs[name].as_ref().map_err(|e| StudyError::Missing {
                    scenario: name.to_string(),
                    reason: format!("did not run under law {}: {e}", law.name()),
                })?;
            // The claims' facts assessed some scenarios already, in the same way.
            let fresh;
            let r = match rep.assessments.get(name) {
                Some(r) => r,
                None => {
                    fresh = analyze_scenario(sc, name, 5.0, 0, Some(&reference), &|| {})?;
                    &fresh
                }
            };
            let stability = verdicts(r.analysis.modes.iter().map(|m| (m.name.as_str(), m.stable)));
            let sampled = r
                .sampled
                .iter()
                .flat_map(|s| &s.analysis.modes)
                .find(|m| m.name.ends_with("plunging"))
                .map_or("—".to_string(), |m| {
                    format!(
                        "{} / {}",
                        ms(&m.largest_period_s),
                        ms(&m.largest_period_delayed_s)
                    )
                });
            per.push(Row {
                summary: Summary::of(name, trace, sc.transient(), *limit, *stats),
                duration: sc.options().t_end,
                stability,
                sampled,
            });
        }
        rows.push(per);
        reproductions.push(rep);
    }
    let mut s = String::from(
        "# Model sensitivity: the thesis' force law against its variants\n\n\
         Made by `deburr sensitivity --out docs/model-sensitivity.md` and checked by \
         tests/suite/model_sensitivity.rs; the variants and what the numbers mean are in \
         docs/model-variants.md. Each scenario is run for its 10 s under each law; statistics \
         after its transient; stability of the continuous loop linearised at t = 5 s, and of the \
         sampled loop (zero-order hold, ideal sensor; docs/deployment.md) in its first gain mode \
         while plunging.\n\n\
         | scenario | law | mean / RMS e_n (µm) | RMS e_t (µm) | mean / peak F_n (kgf) | time above limit (s) | out of contact | stable at t = 5 s (P plunging, R retracting, O out of contact) | largest stable T while plunging, no delay / one-sample delay (ms) |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, name) in THESIS_SCENARIOS.iter().enumerate() {
        for (law, per) in LAWS.iter().zip(&rows) {
            let r = &per[k];
            let m = &r.summary;
            s += &format!(
                "| {name} | {} | {} / {} | {} | {:.2} / {:.2} | {} | {} % | {} | {} |\n",
                law.name(),
                Fixed(m.e_n.mean * 1e6, 1),
                Fixed(m.e_n.rms * 1e6, 1),
                Fixed(m.e_t.rms * 1e6, 1),
                m.f_n.mean / KGF,
                m.f_n.max / KGF,
                m.time_above_limit
                    .map_or("—".to_string(), |t| Fixed(t, 3).to_string()),
                Fixed(100.0 * m.time_out_of_contact / r.duration, 1),
                r.stability,
                r.sampled
            );
        }
    }
    s += "\n## Claims whose verdict changes with the law\n\n";
    let base = &reproductions[0].outcomes;
    let mut any = false;
    for (law, rep) in LAWS.iter().zip(&reproductions).skip(1) {
        for (o0, o) in base.iter().zip(&rep.outcomes) {
            if o0.verdict != o.verdict {
                any = true;
                s += &format!(
                    "- `{}` ({}): {} under the thesis' law, {} under {}.\n  - thesis' law: {}\n  - {}: {}\n",
                    o.id,
                    o.scenario,
                    o0.verdict.label(),
                    o.verdict.label(),
                    law.name(),
                    o0.measured,
                    law.name(),
                    o.measured
                );
            }
        }
    }
    if !any {
        s += "- none\n";
    }
    let mut figures = Vec::new();
    for name in THESIS_SCENARIOS {
        let runs: Vec<(&str, &crate::sim::Trace)> = LAWS
            .iter()
            .zip(&reproductions)
            .filter_map(|(law, rep)| rep.runs[name].as_ref().ok().map(|r| (law.name(), &r.0)))
            .collect();
        let limit = reproductions[0].runs[name].as_ref().ok().and_then(|r| r.2);
        let svg =
            crate::record::plot_laws(&format!("{name}: F_n under each force law"), &runs, limit)
                .map_err(|e| StudyError::Figure {
                    figure: format!("{name}_laws.svg"),
                    message: e,
                })?;
        figures.push((format!("{name}_laws.svg"), svg));
    }
    Ok((s, figures))
}

/// Stability per mode as "P ✓ R ✓ O ✗", grouped by gain mode ("position: P ✓ …; force: …")
/// where the controller has several.
fn verdicts<'a>(modes: impl Iterator<Item = (&'a str, bool)>) -> String {
    let mut groups: Vec<(String, String)> = Vec::new();
    for (name, stable) in modes {
        let (gain, contact) = name.rsplit_once('/').unwrap_or(("", name));
        let letter = match contact {
            "plunging" => "P",
            "retracting" => "R",
            "out_of_contact" => "O",
            other => other,
        };
        let mark = format!("{letter} {}", if stable { "✓" } else { "✗" });
        match groups.last_mut() {
            Some((g, marks)) if g == gain => {
                marks.push(' ');
                marks.push_str(&mark);
            }
            _ => groups.push((gain.to_string(), mark)),
        }
    }
    groups
        .into_iter()
        .map(|(g, m)| if g.is_empty() { m } else { format!("{g}: {m}") })
        .collect::<Vec<_>>()
        .join("; ")
}
