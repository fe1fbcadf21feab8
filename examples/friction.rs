//! The ten thesis scenarios under both friction models, continuous and sampled (ideal sensor,
//! no delay, no noise, exact model), as the Markdown tables of docs/deployment.md, "Friction":
//!
//! - `convergence`: each continuous and at T = 1e-4 and 1e-5 s, under `friction = "thesis"` and
//!   `"stick_slip"`; mean and max |e_n| and mean F_n over t ≥ 1 s: the digital loop tends to the
//!   continuous one as T → 0 under either model;
//! - `periods`: max |e_n| over t ≥ 1 s, continuous and at T = 0.1, 1 and 5 ms, under each model:
//!   sampling and stiction as separate effects.
//!
//! `cargo run --release --example friction -- convergence|periods [DURATION_S]` (default 10 s;
//! each about 1 min on 2 cores)

use deburr::model::grinding::KGF;
use deburr::model::robot::FrictionModel;
use deburr::number::Sig;
use deburr::scenario;
use deburr::sim::{simulate, Implementation, Sample};

const NAMES: [&str; 10] = [
    "sim1", "sim2", "sim3", "sim4", "sim5", "sim6", "sim7", "sim8", "sim9", "sim10",
];

/// One run's statistics over t ≥ `t0`: mean e_n and max |e_n| (m), mean F_n (N); or why it
/// stopped.
fn run(
    name: &str,
    friction: FrictionModel,
    period: Option<f64>,
    duration: f64,
    t0: f64,
) -> Result<[f64; 3], String> {
    let mut sc = scenario::load(name).map_err(|e| e.to_string())?;
    sc = sc.with_friction(friction).unwrap();
    sc = sc
        .with_implementation(period.map(|t| Implementation::sampled(t).unwrap()))
        .unwrap();
    sc = sc.with_options(|o| o.t_end = duration).unwrap();
    let (tr, _) = simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
        .map_err(|e| e.to_string())?;
    let after: Vec<&Sample> = tr.samples.iter().filter(|s| s.t >= t0).collect();
    let (first, last) = (after[0], after[after.len() - 1]);
    Ok([
        after.iter().map(|s| s.e_n).sum::<f64>() / after.len() as f64,
        after.iter().map(|s| s.e_n.abs()).fold(0.0, f64::max),
        // The time average from the impulse ∫F_n dt, exact however short the force's spikes.
        (last.impulse[0] - first.impulse[0]) / (last.t - first.t),
    ])
}

fn cell(r: &Result<[f64; 3], String>) -> String {
    match r {
        Ok([mean, max, f]) => format!(
            "{} / {} µm, {} kgf",
            Sig(mean * 1e6, 4),
            Sig(max * 1e6, 4),
            Sig(f / KGF, 4)
        ),
        Err(e) => format!("stopped: {e}"),
    }
}

/// The runs of a table: per scenario and friction model, continuous then each period.
fn runs(periods: &[f64], duration: f64, t0: f64) -> Vec<Result<[f64; 3], String>> {
    let jobs: Vec<(usize, FrictionModel, Option<f64>)> = NAMES
        .iter()
        .enumerate()
        .flat_map(|(k, _)| {
            [FrictionModel::Thesis, FrictionModel::StickSlip]
                .into_iter()
                .flat_map(move |f| {
                    std::iter::once(None)
                        .chain(periods.iter().map(|&p| Some(p)))
                        .map(move |p| (k, f, p))
                })
        })
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let jobs = &jobs;
    let results = std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|s| {
        for _ in 0..std::thread::available_parallelism().map_or(2, |n| n.get()) {
            s.spawn(|| loop {
                let j = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(k, f, p)) = jobs.get(j) else { break };
                let r = run(NAMES[k], f, p, duration, t0);
                results.lock().unwrap()[j] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .unwrap()
        .into_iter()
        .map(Option::unwrap)
        .collect()
}

fn max_e_n(r: &Result<[f64; 3], String>) -> String {
    match r {
        Ok([_, max, _]) => format!("{} µm", Sig(max * 1e6, 4)),
        Err(e) if e.contains("unstable") => "diverges".to_string(),
        Err(e) => format!("stopped: {e}"),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let table = args.next().unwrap_or_default();
    let duration: f64 = args
        .next()
        .map(|s| s.parse().expect("DURATION_S: a number of seconds"))
        .unwrap_or(10.0);
    let t0 = 1.0_f64.min(0.5 * duration);
    let models = [FrictionModel::Thesis, FrictionModel::StickSlip];
    match table.as_str() {
        "convergence" => {
            let r = runs(&[1e-4, 1e-5], duration, t0);
            println!(
                "Mean e_n / max |e_n|, mean F_n over t ≥ {t0} s of {duration} s; T the sample \
                 period (ideal sensor, no delay, no noise, exact model).\n"
            );
            println!("| scenario | friction | continuous | T = 0.1 ms | T = 0.01 ms |");
            println!("|---|---|---|---|---|");
            for (k, row) in r.chunks(3).enumerate() {
                println!(
                    "| {} | {} | {} | {} | {} |",
                    NAMES[k / 2],
                    models[k % 2].name(),
                    cell(&row[0]),
                    cell(&row[1]),
                    cell(&row[2])
                );
            }
        }
        "periods" => {
            let r = runs(&[1e-4, 1e-3, 5e-3], duration, t0);
            println!(
                "max |e_n| over t ≥ {t0} s of {duration} s (ideal sensor, no delay, no noise, \
                 exact model).\n"
            );
            println!("| scenario | friction | continuous | T = 0.1 ms | T = 1 ms | T = 5 ms |");
            println!("|---|---|---|---|---|---|");
            for (k, row) in r.chunks(4).enumerate() {
                let cells: Vec<String> = row.iter().map(max_e_n).collect();
                println!(
                    "| {} | {} | {} |",
                    NAMES[k / 2],
                    models[k % 2].name(),
                    cells.join(" | ")
                );
            }
        }
        other => {
            eprintln!("friction: give `convergence` or `periods`, not `{other}`");
            std::process::exit(2);
        }
    }
}
