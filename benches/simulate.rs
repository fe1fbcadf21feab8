//! Simulation cost: one right-hand-side evaluation, each scenario's 10 s, `reproduce`, and the
//! stability assessment (`deburr analyze` without robustness maps, and one passivity check).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use deburr::scenario::{self, BUILTIN};
use deburr::sim::simulate;
use std::hint::black_box;

fn rhs(c: &mut Criterion) {
    let mut g = c.benchmark_group("rhs");
    for name in ["sim1", "sim7", "sim10"] {
        let sc = scenario::load(name).unwrap();
        let mut x = sc.x0();
        x[2] = 0.1;
        x[3] = -0.2;
        g.bench_function(name, |b| {
            b.iter(|| {
                sc.closed_loop()
                    .rhs(black_box(1.234), black_box(&x), 0)
                    .unwrap()
            })
        });
    }
    g.finish();
}

fn scenarios(c: &mut Criterion) {
    let mut g = c.benchmark_group("scenario_10s");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for (name, _) in BUILTIN {
        let sc = scenario::load(name).unwrap();
        g.bench_function(*name, |b| {
            b.iter(|| simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap())
        });
    }
    g.finish();
}

fn reproduce(c: &mut Criterion) {
    let mut g = c.benchmark_group("reproduce");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_millis(500));
    g.bench_function("all scenarios and claims", |b| {
        b.iter(|| deburr::study::reproduce_all(&|_| {}).unwrap())
    });
    g.finish();
}

fn stability(c: &mut Criterion) {
    use deburr::analysis::stability::{assess, operating_point, passivity};
    let mut g = c.benchmark_group("stability");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for name in ["sim4", "sim6", "sim8"] {
        let sc = scenario::load(name).unwrap();
        g.bench_function(format!("assess {name} (no maps)"), |b| {
            b.iter(|| assess(name, sc.closed_loop(), sc.options(), sc.x0(), 5.0).unwrap())
        });
    }
    let sc = scenario::load("sim6").unwrap();
    let s0 = sc.closed_loop().physics_map_start();
    let (flat, op) =
        operating_point(sc.closed_loop(), sc.options(), sc.x0(), 5.0, (s0, s0 + 0.1)).unwrap();
    g.bench_function(
        "passivity sim6 (port model, sweep, KYP SDP, certificate)",
        |b| b.iter(|| passivity(&flat, &op, 0, "position_force").unwrap()),
    );
    g.finish();
}

/// One update of the Λm and μ estimator (docs/adaptive.md): its own cost, against the
/// right-hand side's.
fn estimator(c: &mut Criterion) {
    let mut g = c.benchmark_group("estimator");
    let mut e = deburr::control::RemovalEstimator::new(0.01, 0.0508, 1.0).unwrap();
    g.bench_function("update", |b| {
        b.iter(|| {
            e.update(
                black_box(1e-3),
                black_box(54.0),
                black_box(37.8),
                black_box(1e-4),
                black_box(0.01),
                black_box(5.3e-4),
            );
            e.removal_parameter()
        })
    });
    g.finish();
}

/// The estimator's cost in the loop (docs/adaptive.md): simulation 2 alone, and simulation 2
/// with the adaptive plan of sim2-unknown-wheel-adaptive added. Its estimate converges to the
/// plan simulation 2 already has, so the two runs cut alike and differ by the estimator's three
/// states.
fn adaptive_overhead(c: &mut Criterion) {
    let mut g = c.benchmark_group("adaptive_overhead");
    g.sample_size(60)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(1));
    let fixed = scenario::load("sim2").unwrap();
    let adaptive = fixed
        .closed_loop()
        .clone()
        .with_adaptation(
            scenario::load("sim2-unknown-wheel-adaptive")
                .unwrap()
                .closed_loop()
                .adaptation()
                .copied(),
        )
        .unwrap();
    for (name, cl) in [
        ("sim2", fixed.closed_loop()),
        ("sim2 + estimator and adaptive plan", &adaptive),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| simulate(cl, fixed.options(), fixed.x0(), &mut |_| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    rhs,
    scenarios,
    reproduce,
    stability,
    estimator,
    adaptive_overhead
);
criterion_main!(benches);
