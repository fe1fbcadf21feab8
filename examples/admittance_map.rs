//! ros2_control's users' question (ros2_controllers #1169, docs/controllers.md, "What the
//! admittance parameters do"): what `mass`, `damping_ratio` and `stiffness` do to contact
//! stability and to the force on this process. A map over M × ζ × K_n, for the wheel as
//! specified and for Λm halved and doubled, on `admittance5`'s task (F_d = 5 kgf along n,
//! ros2_control's joint damping 5 1/s, the tangential axis as in the scenario), each point:
//!
//! - the continuous loop's operating point at t = 5 s of its flat-edge run and the time-average
//!   F_n over 5–10 s of that run (N);
//! - the sampled loop at 1 kHz with one sample of delay (ros2_control reads, updates and writes
//!   once per cycle): the largest |z| over the plunging and retracting modes there, with
//!   ros2_control's force filter (α = 0.05, its default) and without it (α = 1).
//!
//! `cargo run --release --example admittance_map` prints the Markdown tables committed in
//! docs/controllers.md (about a minute).

use deburr::analysis::sampled::{radius_with, ModeAt};
use deburr::analysis::stability::operating_points;
use deburr::control::{Admittance, Controller, Gain};
use deburr::model::grinding::Branch;
use deburr::sim::{Implementation, Noise};

const MASSES: [f64; 6] = [1.0, 5.5, 30.0, 100.0, 300.0, 1000.0];
const RATIOS: [f64; 4] = [0.5, 1.0, 2.828427, 5.0];
const STIFFNESSES: [f64; 3] = [0.0, 214.1, 2141.0];
const LAMBDA_FACTORS: [f64; 3] = [0.5, 1.0, 2.0];

/// ros2_control's force filter α (its default) and none.
const ALPHAS: [f64; 2] = [0.05, 1.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sc = deburr::scenario::load("admittance5")?;
    let base = sc.closed_loop();
    let imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None)?;
    let s0 = base.physics_map_start();
    let normal = |kind| Gain { kind, axis: 0 };
    // Each table's rows, one set per α: the continuous run (which has no filter) once per cell.
    let mut tables: Vec<Vec<(String, Vec<String>)>> = vec![Vec::new(); ALPHAS.len()];
    for &f in &LAMBDA_FACTORS {
        for &k in &STIFFNESSES {
            let head: Vec<String> = MASSES.iter().map(|m| format!("M = {m} kg")).collect();
            let mut text = vec![String::new(); ALPHAS.len()];
            for (i, alpha) in ALPHAS.iter().enumerate() {
                text[i] = format!(
                    "\n**Λm × {f}, K_n = {k} N/m, α = {alpha}** — max |z| at 1 kHz (one sample of delay) / time-average F_n (N)\n\n| ζ | {} |\n|---:|{}",
                    head.join(" | "),
                    "---:|".repeat(MASSES.len())
                );
            }
            let mut rows: Vec<Vec<String>> = vec![Vec::new(); ALPHAS.len()];
            for &zeta in &RATIOS {
                let mut cells: Vec<Vec<String>> = vec![Vec::new(); ALPHAS.len()];
                for &m in &MASSES {
                    let mut g = base.grinding().clone();
                    g.removal_parameter *= f;
                    let c = base
                        .controller()
                        .with_gain(0, normal(Admittance::MASS), m)
                        .with_gain(0, normal(Admittance::DAMPING_RATIO), zeta)
                        .with_gain(0, normal(Admittance::STIFFNESS), k);
                    let cl = base.clone().with_grinding(g).with_controller(c);
                    match operating_points(&cl, sc.options(), sc.x0(), &[5.0], (s0, s0 + 0.1)) {
                        Ok((flat, points, trace)) => {
                            let after: Vec<_> =
                                trace.samples.iter().filter(|s| s.t >= 5.0).collect();
                            let f_n = after.iter().map(|s| s.f_n).sum::<f64>() / after.len() as f64;
                            for (i, &alpha) in ALPHAS.iter().enumerate() {
                                let Controller::Admittance(law) = flat.controller().clone() else {
                                    unreachable!("admittance5 is an admittance")
                                };
                                let filtered = flat.clone().with_controller(
                                    Controller::Admittance(Admittance {
                                        filter_coefficient: alpha,
                                        ..law
                                    }),
                                );
                                let r = [Branch::PLUNGING, Branch::RETRACTING]
                                    .iter()
                                    .map(|&branch| {
                                        radius_with(
                                            &filtered,
                                            &imp,
                                            &points[0],
                                            ModeAt {
                                                gain_mode: 0,
                                                branch,
                                            },
                                        )
                                        .unwrap_or(f64::INFINITY)
                                    })
                                    .fold(0.0, f64::max);
                                cells[i].push(if r < 1.0 {
                                    format!("{r:.4} / {f_n:.1}")
                                } else {
                                    format!("**{r:.3}** / {f_n:.1}")
                                });
                            }
                        }
                        Err(e) => {
                            let msg = format!(
                                "run failed ({})",
                                e.to_string().chars().take(40).collect::<String>()
                            );
                            for c in cells.iter_mut() {
                                c.push(msg.clone());
                            }
                        }
                    }
                }
                for (i, c) in cells.into_iter().enumerate() {
                    rows[i].push(format!("| {zeta} | {} |", c.join(" | ")));
                }
            }
            for i in 0..ALPHAS.len() {
                tables[i].push((text[i].clone(), rows[i].clone()));
            }
        }
    }
    for set in tables {
        for (head, rows) in set {
            println!("{head}");
            for r in rows {
                println!("{r}");
            }
        }
    }
    Ok(())
}
