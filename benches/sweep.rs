//! Sweep throughput (issue 10): a 1000-point sweep of simulation 5 over burr seeds 1–1000, as
//! `deburr sweep` runs it but in memory: the sweep file read and every point built and validated
//! as a scenario, then every point run on all cores with its metrics. Runs per second per core
//! are 1000 / (time × cores).

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use deburr::sweep::run::evaluate_points;
use deburr::sweep::Sweep;

const SIM5_SEEDS: &str = r#"
base = "sim5"
design = "grid"
[[axis]]
path = "edge.burrs[0].seed"
lin = { from = 1, to = 1000, n = 1000 }
"#;

fn sweep(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .warm_up_time(Duration::from_millis(500));
    g.bench_function("sim5, 1000 seeds: load and validate", |b| {
        b.iter(|| Sweep::from_toml(SIM5_SEEDS, "bench", Path::new(".")).unwrap())
    });
    let s = Sweep::from_toml(SIM5_SEEDS, "bench", Path::new(".")).unwrap();
    let all: Vec<usize> = (0..s.points.len()).collect();
    g.bench_function("sim5, 1000 seeds: run on all cores", |b| {
        b.iter(|| {
            let r = evaluate_points(&s, &all, &|| {});
            assert!(r.iter().all(|p| p.status == "ok"));
            r
        })
    });
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
