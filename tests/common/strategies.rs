//! Proptest strategies shared by every property test (the nalgebra way: one module).

use nalgebra::Vector2;
use proptest::prelude::*;

use deburr::model::contour::Ellipse;

/// q in the reachable workspace away from singularities: q1 ∈ [−π, π], q2 ∈ [0.15, π − 0.15]
/// rad (elbow branch q2 > 0, |sin q2| ≥ 0.149 so det J_c = l1 l2 sin q2 stays away from 0).
pub fn joint_angles() -> impl Strategy<Value = Vector2<f64>> {
    (
        -std::f64::consts::PI..std::f64::consts::PI,
        0.15..(std::f64::consts::PI - 0.15),
    )
        .prop_map(|(a, b)| Vector2::new(a, b))
}

/// q̇ or q̈ components in [−3, 3] rad/s (rad/s²).
pub fn joint_rates() -> impl Strategy<Value = Vector2<f64>> {
    (-3.0..3.0, -3.0..3.0).prop_map(|(a, b)| Vector2::new(a, b))
}

/// A point within 5 mm of the upper arc of simulation 10's ellipse, for x from about 0.08 to
/// 0.22 m (the thesis' arc is 0.1 … 0.2 m).
pub fn near_arc_point() -> impl Strategy<Value = Vector2<f64>> {
    let e = Ellipse::THESIS;
    let lo = e.theta_at_x(0.22).unwrap();
    let hi = e.theta_at_x(0.08).unwrap();
    (lo..hi, -0.005..0.005).prop_map(move |(th, n)| e.point(th) + e.normal(th) * n)
}

/// A reference-frame velocity with components in [−0.05, 0.05] m/s.
pub fn planar_velocity() -> impl Strategy<Value = Vector2<f64>> {
    (-0.05..0.05, -0.05..0.05).prop_map(|(a, b)| Vector2::new(a, b))
}

/// A grinding nominal (ẋ_td, ẋ_nd, d0): 1…50 mm/s, 0…5 mm/s, 10 µm…2 mm.
pub fn nominal() -> impl Strategy<Value = (f64, f64, f64)> {
    (1e-3..5e-2, 0.0..5e-3, 1e-5..2e-3)
}

/// Perturbation fractions of the nominal, each within ±10 % (the thesis' assumption).
pub fn ten_percent() -> impl Strategy<Value = (f64, f64, f64)> {
    (-0.1..=0.1, -0.1..=0.1, -0.1..=0.1)
}
