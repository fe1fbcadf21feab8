//! The deployable loop's cost: the sampled-data assessment of one scenario (`deburr analyze
//! --sample-rate 1000 --delay 1 --sensor-cutoff 200` without the continuous part), and a noisy
//! 10 s run of simulation 5 at 1 kHz.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use deburr::analysis::sampled::assess_sampled;
use deburr::model::sensor::SensorFilter;
use deburr::scenario;
use deburr::sim::{simulate, Implementation, Noise};

fn deployed() -> Implementation {
    Implementation::new(
        1e-3,
        1,
        Some(SensorFilter::second_order(200.0, 0.7).unwrap()),
        Noise {
            force_std: 0.5,
            q_std: 1e-5,
            qd_std: 1e-4,
            seed: 1,
        },
        None,
        None,
    )
    .unwrap()
}

fn analysis(c: &mut Criterion) {
    let mut g = c.benchmark_group("sampled_analysis");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for name in ["sim5", "sim1", "sim8"] {
        let sc = scenario::load(name).unwrap();
        let imp = deployed();
        g.bench_function(name, |b| {
            b.iter(|| {
                assess_sampled(name, sc.closed_loop(), &imp, sc.options(), sc.x0(), 5.0).unwrap()
            })
        });
    }
    g.finish();
}

fn noisy_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("digital_10s");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    let mut sc = scenario::load("sim5").unwrap();
    sc = sc.with_implementation(Some(deployed())).unwrap();
    g.bench_function("sim5 noisy at 1 kHz", |b| {
        b.iter(|| simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, analysis, noisy_run);
criterion_main!(benches);
