//! Every controller from outside the thesis on the ten thesis tasks (docs/controllers/tasks.md):
//! the built-in `CTRL@simN` scenarios (docs/scenarios.md, "A controller on another task"), each
//! at its natural rate:
//!
//! - the sampled loop along the path (the same analysis as `deburr analyze CTRL@simN
//!   --sample-rate R --delay D`: the frozen linearisation at 11 instants of the flat-edge run,
//!   1 s to the end), its verdict while cutting and the largest |z| of the cutting modes;
//! - the continuous run (`deburr run CTRL@simN`): the time-average F_n and the RMS e_n after
//!   the transient, or the reason it stops.
//!
//! `cargo run --release --example controllers_on_tasks` prints the Markdown table committed in
//! docs/controllers/tasks.md.

use deburr::analysis::sampled::{along_path, path_times};
use deburr::analysis::stability::Class;
use deburr::analysis::Summary;
use deburr::model::grinding::KGF;
use deburr::sim::{simulate, Implementation, Noise};

/// Each controller's built-in scenario and its natural rate (Hz) and delay (samples), from
/// docs/controllers.md.
const CONTROLLERS: [(&str, f64, usize); 7] = [
    ("admittance5", 1000.0, 1),
    ("admittance5-servo", 1000.0, 1),
    ("cartesian_impedance5", 1000.0, 1),
    ("forward_dynamics5", 500.0, 0),
    ("force_tracking5", 1000.0, 1),
    ("parallel5", 1000.0, 1),
    ("fuzzy8", 1000.0, 1),
];

/// The sampled verdict while cutting with its largest |z|, and the run's F_n and RMS e_n.
fn cell(
    name: &str,
    rate: f64,
    delay: usize,
) -> Result<(String, String), Box<dyn std::error::Error>> {
    let sc = deburr::scenario::load(name)?;
    let imp = Implementation::new(1.0 / rate, delay, None, Noise::NONE, None, None)?;
    let times = path_times(1.0, sc.options().t_end, 11);
    let sampled = match along_path(sc.closed_loop(), &imp, sc.options(), sc.x0(), &times) {
        Ok(p) => {
            let worst = p.worst_cutting_radius();
            let word = match p.cutting {
                Class::Unstable => "**UNSTABLE**",
                Class::Marginal => "marginal",
                _ => "stable",
            };
            format!("{word} {worst:.4}")
        }
        Err(e) => format!("no analysis: {e}"),
    };
    let run = match simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}) {
        Ok((trace, stats)) => {
            let s = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
            format!("{:.2} / {:.0}", s.f_n.mean / KGF, s.e_n.rms * 1e6)
        }
        Err(e) => format!("stops: {e}"),
    };
    Ok((sampled, run))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tasks = deburr::scenario::THESIS_SCENARIOS;
    let mut rows = Vec::new();
    for (ctrl, rate, delay) in CONTROLLERS {
        let mut row = Vec::new();
        for task in tasks {
            let name = format!("{ctrl}@{task}");
            let c = cell(&name, rate, delay).unwrap_or_else(|e| (format!("fails: {e}"), "".into()));
            eprintln!("{name}: {} ; {}", c.0, c.1);
            row.push(c);
        }
        rows.push((ctrl, rate, delay, row));
    }
    let head = format!(
        "| controller (rate, delay) | {} |\n|---|{}",
        tasks.join(" | "),
        "---|".repeat(tasks.len())
    );
    println!("The sampled loop while cutting, largest |z| along the path:\n\n{head}");
    for (ctrl, rate, delay, row) in &rows {
        let cells: Vec<&str> = row.iter().map(|c| c.0.as_str()).collect();
        println!("| `{ctrl}` ({rate} Hz, {delay}) | {} |", cells.join(" | "));
    }
    println!("\nThe continuous run, time-average F_n (kgf) / RMS e_n (µm) over 1–10 s:\n\n{head}");
    for (ctrl, _, _, row) in &rows {
        let cells: Vec<&str> = row.iter().map(|c| c.1.as_str()).collect();
        println!("| `{ctrl}` | {} |", cells.join(" | "));
    }
    Ok(())
}
