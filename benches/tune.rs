//! The tuner's cost (docs/tuning.md): one candidate of simulation 1 at 1 kHz with one sample of
//! delay, evaluated as the search does (6 instants of the path × the box's 3 × 3 corners × 3
//! modes, and the 6 dB gain margin of its 6 gains: 3 flat-edge runs and ~400 sampled
//! linearisations), and simulated as the confirmation does (one seed's 10 s digital run).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use deburr::scenario;
use deburr::sim::{Implementation, Noise};
use deburr::tune::{Problem, Space, TuneSettings};

fn candidate(c: &mut Criterion) {
    let mut g = c.benchmark_group("tune_candidate");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_millis(500));
    let sc = scenario::load("sim1").unwrap();
    let imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None).unwrap();
    let settings = TuneSettings::default();
    let space = Space::of(sc.closed_loop().controller(), &imp, &settings).unwrap();
    let problem = Problem::new(&sc, &imp, &space, &settings);
    // A feasible candidate: the tuned gains of docs/tuning.md's first row.
    let values = [174.0, 25.34, 20000.0, 4498.0, 400000.0, 1929.0];
    g.bench_function("sim1 linear (search density)", |b| {
        b.iter(|| problem.evaluate(&values, settings.search_points))
    });
    g.bench_function("sim1 simulated (one seed)", |b| {
        b.iter(|| problem.simulate(&values, 1))
    });
    g.finish();
}

criterion_group!(benches, candidate);
criterion_main!(benches);
