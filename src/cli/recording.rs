//! Writing Rerun recordings, figures and the scenario text shown in the viewer.

use std::path::Path;

use super::CliError;
use deburr::analysis::{Outcome, Summary};
use deburr::record::{
    figure_title, plot_errors, plot_forces, record_run, scenario_markdown, RerunSink,
};
use deburr::scenario::Scenario;
use deburr::sim::Trace;

/// The Markdown the viewer's scenario view shows (record::scenario_markdown).
pub fn scenario_text(sc: &Scenario, summary: &Summary, outcomes: &[Outcome]) -> String {
    scenario_markdown(
        sc.name(),
        &sc.file().title,
        &sc.origin(),
        &sc.source_text(),
        summary,
        outcomes,
    )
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
            sc.closed_loop(),
            trace,
            sc.force_limit(),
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
                sc.closed_loop(),
                trace,
                sc.force_limit(),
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
    let modes = sc.closed_loop().controller().mode_names();
    let errors = plot_errors(
        &figure_title(sc.name(), 'a', "position errors"),
        trace,
        modes,
    )
    .map_err(|e| w(&dir.join(&e_name), e))?;
    let forces = plot_forces(
        &figure_title(sc.name(), 'b', "forces"),
        trace,
        sc.force_limit(),
        modes,
    )
    .map_err(|e| w(&dir.join(&f_name), e))?;
    outputs.add(&dir.join(&e_name), errors.as_bytes())?;
    outputs.add(&dir.join(&f_name), forces.as_bytes())?;
    Ok((e_name, f_name))
}
