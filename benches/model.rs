//! Cost of the model's building blocks on f64 and on dual numbers.

use criterion::{criterion_group, criterion_main, Criterion};
use deburr::model::contour::{task_state, Ellipse, EllipseNormalMap, StraightEdge};
use deburr::model::grinding::{force, GrindingParams, LinearForce, Nominal};
use deburr::model::robot::{Manipulator, Scara};
use nalgebra::Vector2;
use num_dual::DualSVec64;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let arm = Scara::berkeley();
    let q = Vector2::new(0.708, 1.6704);
    let qd = Vector2::new(-0.3, 1.2);
    let straight = StraightEdge { y0: 0.4 };
    let ellipse = EllipseNormalMap::new(Ellipse::THESIS, 0.1).unwrap();
    let g = GrindingParams::thesis();

    c.bench_function("arm M, C, J_c, J̇_c q̇ (f64)", |b| {
        b.iter(|| {
            let q = black_box(q);
            let qd = black_box(qd);
            (
                arm.mass_matrix(&q),
                arm.coriolis(&q, &qd),
                arm.jacobian(&q),
                arm.jacobian_dot_qd(&q, &qd),
            )
        })
    });
    c.bench_function("task state, straight edge (f64)", |b| {
        b.iter(|| task_state(&arm, &straight, &black_box(q), &black_box(qd)))
    });
    c.bench_function("task state, ellipse normal coordinates (f64)", |b| {
        b.iter(|| task_state(&arm, &ellipse, &black_box(q), &black_box(qd)))
    });
    c.bench_function("task state, straight edge (DualSVec64<4>)", |b| {
        let qd4 = q.map(DualSVec64::<4>::from_re);
        let qdd4 = qd.map(DualSVec64::<4>::from_re);
        b.iter(|| task_state(&arm, &straight, &black_box(qd4), &black_box(qdd4)))
    });
    c.bench_function("grinding force (2.17)", |b| {
        b.iter(|| force(&g, black_box(5.5e-4), black_box(1e-4), black_box(0.01)))
    });
    c.bench_function("exact linearisation (2.19)-(2.21)", |b| {
        let n = Nominal::new(0.01, 0.0, 5.5e-4).unwrap();
        b.iter(|| LinearForce::exact(&g, &black_box(n)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
