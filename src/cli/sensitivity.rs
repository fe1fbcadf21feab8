//! `deburr sensitivity`: the ten scenarios and the thesis' claims under each force-law variant
//! beside the thesis' law ([`deburr::study::sensitivity`]; docs/model-sensitivity.md).

use super::CliError;
use deburr::study::{sensitivity, LAWS};

/// Arguments of `deburr sensitivity`.
#[derive(Debug, clap::Args)]
pub struct SensitivityArgs {
    /// Write the Markdown table to this file (nothing is written if any run fails).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Write one figure per scenario into this directory: F_n against time under each law.
    #[arg(long)]
    figures: Option<std::path::PathBuf>,
}

/// `deburr sensitivity`: the verdict first (how many claims change), then the page, or with
/// `--out` the file written.
pub fn run(args: &SensitivityArgs) -> Result<String, CliError> {
    if let Some(dir) = &args.figures {
        super::Outputs::check_dir("--figures", dir)?;
    }
    if let Some(path) = &args.out {
        super::Outputs::check("--out", path)?;
    }
    let (table, figures) = sensitivity()?;
    let mut outputs = super::Outputs::default();
    let changed = table
        .split("## Claims whose verdict changes with the law")
        .nth(1)
        .map_or(0, |c| {
            c.lines()
                .filter_map(|l| l.strip_prefix("- `")?.split('`').next())
                .collect::<std::collections::BTreeSet<_>>()
                .len()
        });
    let verdict = format!(
        "{changed} of the thesis' claims change verdict under a force-law variant ({})\n",
        LAWS[1..]
            .iter()
            .map(|l| l.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut wrote = String::new();
    if let Some(dir) = &args.figures {
        super::create_dir(dir)?;
        for (name, svg) in &figures {
            outputs.add(&dir.join(name), svg.as_bytes())?;
        }
        wrote += &format!("wrote {} figures in {}\n", figures.len(), dir.display());
    }
    if let Some(path) = &args.out {
        outputs.add(path, table.as_bytes())?;
        outputs.commit()?;
        return Ok(format!("{verdict}{wrote}wrote {}\n", path.display()));
    }
    outputs.commit()?;
    Ok(format!("{verdict}{wrote}\n{table}"))
}
