//! Desired trajectories: constant speed, LSPB (4.1), the ellipse arc at constant V_x and at
//! constant task-space speed.

use deburr::model::contour::{Ellipse, EllipseNormalMap, TaskMap};
use deburr::model::trajectory::{
    ConstantSpeed, EllipseConstantSpeed, EllipseConstantVx, Lspb, LspbLine, Trajectory,
};
use nalgebra::Vector2;
use proptest::prelude::*;

/// Central difference in time, step 1e-5 s: truncation ~1e-10·|x‴|, rounding ~1e-16/1e-5.
fn dt<F: Fn(f64) -> Vector2<f64>>(f: F, t: f64) -> Vector2<f64> {
    let h = 1e-5;
    (f(t + h) - f(t - h)) / (2.0 * h)
}

/// LSPB of simulation 3: t_b = 10/3 s, a_t = 0.0045 m/s², endpoints reached at rest, position
/// and velocity continuous at both blends, velocity V_t on the cruise.
#[test]
fn lspb_blends_and_endpoints() {
    let l = Lspb::thesis();
    assert!((l.blend_time() - 10.0 / 3.0).abs() < 1e-12);
    assert!((l.acceleration() - 0.0045).abs() < 1e-15);
    assert_eq!(l.eval(0.0), (0.1, 0.0, 0.0));
    let (xf, vf, _) = l.eval(10.0);
    assert!((xf - 0.2).abs() < 1e-15 && vf.abs() < 1e-15);
    for tb in [l.blend_time(), 10.0 - l.blend_time()] {
        let (x0, v0, _) = l.eval(tb - 1e-12);
        let (x1, v1, _) = l.eval(tb + 1e-12);
        assert!(
            (x0 - x1).abs() < 1e-13 && (v0 - v1).abs() < 1e-13,
            "jump at {tb}: {x0} {x1} {v0} {v1}"
        );
    }
    assert_eq!(l.eval(5.0).1, 0.015);
    assert_eq!(l.eval(12.0), (0.2, 0.0, 0.0));
}

proptest! {
    /// LSPB velocity and acceleration are the time derivatives of position and velocity
    /// (central differences, step 1e-5 s, tolerance 1e-9 m/s and 1e-6 m/s²), away from blends.
    #[test]
    fn lspb_derivatives(t in 0.0..10.0f64, v in 0.0101..0.02f64) {
        let l = Lspb::new(0.1, 0.2, v, 10.0).unwrap();
        prop_assume!((t - l.blend_time()).abs() > 1e-4 && (t - 10.0 + l.blend_time()).abs() > 1e-4 && t > 1e-4 && t < 10.0 - 1e-4);
        let line = LspbLine { profile: l, y0: 0.4 };
        let sp = line.sample(t);
        prop_assert!((dt(|t| line.sample(t).pos, t) - sp.vel).norm() < 1e-9);
        prop_assert!((dt(|t| line.sample(t).vel, t) - sp.acc).norm() < 1e-6);
        prop_assert_eq!(sp.pos[1], 0.4);
    }

    /// The ellipse arc at constant V_x stays on the ellipse (2.35), and its velocity and
    /// acceleration are the time derivatives of position and velocity.
    #[test]
    fn ellipse_constant_vx(t in 0.0..10.0f64) {
        let tr = EllipseConstantVx::new(Ellipse::THESIS, 0.1, 0.01, 10.0).unwrap();
        let sp = tr.sample(t);
        prop_assert!(Ellipse::THESIS.implicit(&sp.pos).abs() < 1e-14);
        prop_assert!((sp.vel[0] - 0.01).abs() < 1e-18);
        prop_assert!((dt(|t| tr.sample(t).pos, t) - sp.vel).norm() < 1e-10);
        prop_assert!((dt(|t| tr.sample(t).vel, t) - sp.acc).norm() < 1e-9);
    }

    /// The ellipse arc at constant task-space speed: |Ẏ_d| = V, the normal map gives
    /// X_d = (0, V t), and velocity and acceleration are the time derivatives.
    #[test]
    fn ellipse_constant_speed(t in 0.0..10.0f64) {
        let map = EllipseNormalMap::new(Ellipse::THESIS, 0.1).unwrap();
        let tr = EllipseConstantSpeed { map, speed: 0.01 };
        let sp = tr.sample(t);
        prop_assert!((sp.vel.norm() - 0.01).abs() < 1e-16);
        let x = map.task_coords(&sp.pos);
        prop_assert!(x[0].abs() < 1e-15 && (x[1] - 0.01 * t).abs() < 1e-14, "X_d = {x}");
        prop_assert!((map.jacobian(&sp.pos) * sp.vel - Vector2::new(0.0, 0.01)).norm() < 1e-15);
        prop_assert!((dt(|t| tr.sample(t).pos, t) - sp.vel).norm() < 1e-10);
        prop_assert!((dt(|t| tr.sample(t).vel, t) - sp.acc).norm() < 1e-9);
    }
}

/// Constant speed along the straight edge from (0.1, 0.4) m reaches (0.2, 0.4) m at 10 s.
#[test]
fn constant_speed_line() {
    let tr = ConstantSpeed {
        start: Vector2::new(0.1, 0.4),
        velocity: Vector2::new(0.01, 0.0),
    };
    let sp = tr.sample(10.0);
    assert!((sp.pos - Vector2::new(0.2, 0.4)).norm() < 1e-15);
    assert_eq!(sp.acc, Vector2::zeros());
}

/// An LSPB that cannot reach its end in time, or whose blends would overlap, is rejected with
/// the field, the value and the admissible range.
#[test]
fn lspb_validity_conditions() {
    for v in [0.009, 0.01, 0.0201, -0.015] {
        let e = Lspb::new(0.1, 0.2, v, 10.0).unwrap_err().to_string();
        assert!(
            e.contains("invalid speed")
                && e.contains(&v.to_string())
                && e.contains("0.01 < |speed| ≤ 0.02 m/s"),
            "{e}"
        );
    }
    assert!(Lspb::new(0.1, 0.2, 0.02, 10.0).is_ok());
    assert!(Lspb::new(0.2, 0.1, -0.015, 10.0).is_ok());
    assert!(Lspb::new(0.1, 0.1, 0.015, 10.0)
        .unwrap_err()
        .to_string()
        .contains("invalid end = 0.1: must differ from start"));
    assert!(Lspb::new(0.1, 0.2, 0.015, 0.0)
        .unwrap_err()
        .to_string()
        .contains("invalid final_time = 0: must be > 0"));
}

/// An ellipse path that leaves |x − g| < a is rejected, naming the scenario's key that makes
/// it leave: `vx` for a path that starts on the arc and runs off it, `start` for one that starts
/// off it.
#[test]
fn ellipse_path_outside_is_rejected() {
    let e = EllipseConstantVx::new(Ellipse::THESIS, 0.1, 0.05, 10.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("invalid vx = 0.05") && e.contains("outside"),
        "{e}"
    );
    let e = EllipseConstantVx::new(Ellipse::THESIS, 5.0, 0.01, 10.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("invalid start = 5"), "{e}");
}

/// Erratum E21: the thesis explains simulation 10's falling forces by "constant V_x causes the
/// tangential velocity to gradually decrease"; on the upper arc from x = 0.1 to 0.2 m the speed
/// along the arc V_x √(1 + y′²) increases, from 10.083 to 10.408 mm/s.
#[test]
fn constant_vx_speed_increases_along_the_arc() {
    let tr = EllipseConstantVx::new(Ellipse::THESIS, 0.1, 0.01, 10.0).unwrap();
    let v0 = tr.sample(0.0).vel.norm();
    let v1 = tr.sample(10.0).vel.norm();
    assert!((v0 - 0.010_082_988_974_836_1).abs() < 1e-15, "{v0}");
    assert!((v1 - 0.010_408_329_997_330_7).abs() < 1e-15, "{v1}");
    let map = EllipseNormalMap::new(Ellipse::THESIS, 0.1).unwrap();
    let mut prev = 0.0;
    for k in 0..=10 {
        let sp = tr.sample(k as f64);
        let vt = (map.jacobian(&sp.pos) * sp.vel)[1];
        assert!(vt > prev, "ṫ = {vt} at t = {k} s");
        prev = vt;
    }
}

proptest! {
    /// `Path::retimed(k)` is the same path k times as fast, Y_d^k(t) = Y_d(k t): positions equal,
    /// velocities k×, accelerations k² × (relative 1e-12), for every kind of path.
    #[test]
    fn retimed_path_is_the_path_at_k_times_the_speed(t in 0.0..4.0f64, k in 0.25..2.0f64) {
        use deburr::model::trajectory::Path;
        let map = EllipseNormalMap::new(Ellipse::THESIS, 0.1).unwrap();
        let paths = [
            Path::Constant(ConstantSpeed {
                start: Vector2::new(0.1, 0.4),
                velocity: Vector2::new(0.01, 0.0),
            }),
            Path::Lspb(LspbLine { profile: Lspb::thesis(), y0: 0.4 }),
            Path::EllipseVx(EllipseConstantVx::new(Ellipse::THESIS, 0.1, 0.01, 10.0).unwrap()),
            Path::EllipseSpeed(EllipseConstantSpeed { map, speed: 0.01 }),
        ];
        for p in paths {
            let r = p.retimed(k).unwrap();
            let (a, b) = (r.sample(t), p.sample(k * t));
            let close = |x: Vector2<f64>, y: Vector2<f64>| (x - y).norm() <= 1e-12 * y.norm().max(1e-12);
            prop_assert!(close(a.pos, b.pos), "{p:?}: {} vs {}", a.pos, b.pos);
            prop_assert!(close(a.vel, b.vel * k), "{p:?}: {} vs {}", a.vel, b.vel * k);
            prop_assert!(close(a.acc, b.acc * (k * k)), "{p:?}: {} vs {}", a.acc, b.acc * (k * k));
        }
    }
}

/// `retimed` rejects factors that are not positive and finite.
#[test]
fn retimed_rejects_bad_factors() {
    use deburr::model::trajectory::Path;
    let p = Path::Lspb(LspbLine {
        profile: Lspb::thesis(),
        y0: 0.4,
    });
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(p.retimed(k).is_none(), "{k}");
    }
}
