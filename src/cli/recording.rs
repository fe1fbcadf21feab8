//! Writing Rerun recordings, figures and the scenario text shown in the viewer.

use std::collections::BTreeMap;
use std::path::Path;

use super::CliError;
use deburr::analysis::{evaluate_claims, ClaimSet, Outcome, Summary};
use deburr::record::{figure_title, plot_errors, plot_forces, record_run, RerunSink};
use deburr::scenario::Scenario;
use deburr::sim::{SolverStats, Trace};

/// The Markdown the viewer's scenario view shows: title, summary, verdicts, the file.
pub fn scenario_text(sc: &Scenario, summary: &Summary, outcomes: &[Outcome]) -> String {
    let mut s = format!(
        "# {} — {}\n\nFrom `{}`.\n\n## Summary\n\n```\n{}```\n",
        sc.name(),
        sc.file.title,
        sc.origin,
        summary.to_text()
    );
    let mine: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.scenario == sc.name())
        .collect();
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
        sc.source_text.trim_end()
    );
    s
}

/// The claims about this one scenario that its run alone decides.
pub fn own_outcomes(sc: &Scenario, trace: &Trace, stats: SolverStats) -> Vec<Outcome> {
    let mut runs = BTreeMap::new();
    runs.insert(
        sc.name().to_string(),
        Ok((trace.clone(), stats, sc.force_limit)),
    );
    evaluate_claims(&ClaimSet::thesis(), &runs)
        .into_iter()
        .filter(|o| o.scenario == sc.name() && o.verdict != deburr::analysis::Verdict::NotCheckable)
        .collect()
}

/// Records a run to a `.rrd` file (staged in `outputs`, renamed into place with the command's
/// other files) or to a running viewer.
pub fn write_recording(
    outputs: &mut super::Outputs,
    target: Option<&Path>,
    sc: &Scenario,
    trace: &Trace,
    text: &str,
) -> Result<(), CliError> {
    match target {
        None => record_run(
            RerunSink::Connect,
            sc.name(),
            &sc.closed_loop,
            trace,
            sc.force_limit,
            text,
        )
        .map_err(|e| CliError::Write {
            path: "the Rerun viewer".into(),
            message: e.to_string(),
        }),
        Some(path) => outputs.add_with(path, |tmp| {
            record_run(
                RerunSink::File(tmp),
                sc.name(),
                &sc.closed_loop,
                trace,
                sc.force_limit,
                text,
            )
            .map_err(|e| e.to_string())
        }),
    }
}

/// Stages the two SVG figures of a run in `dir`, returning their file names.
pub fn write_figures(
    outputs: &mut super::Outputs,
    dir: &Path,
    sc: &Scenario,
    trace: &Trace,
) -> Result<(String, String), CliError> {
    let e_name = format!("{}_errors.svg", sc.name());
    let f_name = format!("{}_forces.svg", sc.name());
    let w = |p: &Path, e: String| CliError::Write {
        path: p.display().to_string(),
        message: e,
    };
    let modes = sc.closed_loop.controller.mode_names();
    let errors = plot_errors(
        &figure_title(sc.name(), 'a', "position errors"),
        trace,
        modes,
    )
    .map_err(|e| w(&dir.join(&e_name), e))?;
    let forces = plot_forces(
        &figure_title(sc.name(), 'b', "forces"),
        trace,
        sc.force_limit,
        modes,
    )
    .map_err(|e| w(&dir.join(&f_name), e))?;
    outputs.add(&dir.join(&e_name), errors.as_bytes())?;
    outputs.add(&dir.join(&f_name), forces.as_bytes())?;
    Ok((e_name, f_name))
}
