//! The files of `deburr analyze --out` and `--certificates`: for one scenario its report, figures,
//! map sweep files and JSON, its sampled-data report and z-plane map, and its certificates as
//! exact rationals in JSON (docs/stability.md, docs/deployment.md). Names only: the caller puts
//! them in a directory and writes them all or none (`record::files`).

use super::{
    analysis_json, passivity_svg, pole_map_svg, robustness_svg, sampled_report, stability_report,
    z_pole_map_svg,
};
use crate::analysis::sampled::{DiscreteCertificate, SampledAnalysis, SimulatedNoise};
use crate::analysis::stability::{Analysis, Certificates};

/// A file that could not be made: its name and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct FileError {
    pub file: String,
    pub message: String,
}

fn figure(file: &str, svg: Result<String, String>) -> Result<(String, Vec<u8>), FileError> {
    svg.map(|s| (file.to_string(), s.into_bytes()))
        .map_err(|message| FileError {
            file: file.to_string(),
            message,
        })
}

/// The report directory's files of one analysis, (file name, bytes): pole, passivity and
/// robustness figures, the maps' sweep files `map_sweeps`, the Markdown report and the JSON.
pub fn stability_files(
    a: &Analysis,
    certs: &Certificates,
    map_sweeps: &[String],
) -> Result<Vec<(String, Vec<u8>)>, FileError> {
    let name = &a.scenario;
    let mut files = vec![figure(&format!("{name}_poles.svg"), pole_map_svg(a))?];
    for p in &a.passivity {
        let f = format!("{name}_passivity_{}.svg", p.gain_mode);
        files.push(figure(&f, passivity_svg(a, p))?);
    }
    for (k, m) in a.robustness.iter().enumerate() {
        let f = format!("{name}_robustness_{}.svg", k + 1);
        files.push(figure(&f, robustness_svg(a, m))?);
    }
    let figures: Vec<String> = files.iter().map(|(f, _)| f.clone()).collect();
    for (k, text) in map_sweeps.iter().enumerate() {
        files.push((
            format!("{name}_robustness_{}.sweep.toml", k + 1),
            text.clone().into_bytes(),
        ));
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
    let json = format!("{name}_stability.json");
    let text = analysis_json(a, None, None).map_err(|e| FileError {
        file: json.clone(),
        message: e.to_string(),
    })?;
    files.push((json, text.into_bytes()));
    Ok(files)
}

/// The sampled-data files of one scenario: its z-plane pole map and report, which names the
/// certificate files `certificates` gives (their mode names).
pub fn sampled_files(
    a: &SampledAnalysis,
    simulated: Option<&SimulatedNoise>,
    certificates: &[(String, DiscreteCertificate)],
) -> Result<Vec<(String, Vec<u8>)>, FileError> {
    let names: Vec<String> = certificates
        .iter()
        .map(|(m, _)| format!("{}__{m}.json", a.scenario))
        .collect();
    let fig = format!("{}_zpoles.svg", a.scenario);
    Ok(vec![
        figure(&fig, z_pole_map_svg(a))?,
        (
            format!("{}_sampled.md", a.scenario),
            sampled_report(a, simulated, &names, Some(&fig)).into_bytes(),
        ),
    ])
}

/// The certificate files of one scenario `name`, (file name, JSON): its Lyapunov and passivity
/// certificates and its sampled loop's discrete ones, each stamped with scenario and mode.
pub fn certificate_files(
    name: &str,
    certs: &Certificates,
    discrete: &[(String, DiscreteCertificate)],
) -> Result<Vec<(String, Vec<u8>)>, FileError> {
    let mut out = Vec::new();
    let mut push = |mode: &str, mut v: serde_json::Value| -> Result<(), FileError> {
        let file = format!("{name}__{mode}.json");
        v["scenario"] = serde_json::json!(name);
        v["mode"] = serde_json::json!(mode);
        let text = serde_json::to_string_pretty(&v).map_err(|e| FileError {
            file: file.clone(),
            message: e.to_string(),
        })?;
        out.push((file, (text + "\n").into_bytes()));
        Ok(())
    };
    for (mode, c) in &certs.lyapunov {
        push(mode, c.to_json())?;
    }
    for (mode, c) in &certs.passivity {
        push(mode, c.to_json())?;
    }
    for (mode, c) in discrete {
        push(mode, c.to_json())?;
    }
    Ok(out)
}
