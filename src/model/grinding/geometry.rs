//! The wheel's contact geometry behind the plunge term, eqs. (2.9)–(2.14).

/// Contact angle θ = arccos(1 − d/(D/2)) of (2.10), rad, for 0 ≤ d ≤ D.
pub fn contact_angle_exact(d: f64, wheel_diameter: f64) -> f64 {
    (1.0 - 2.0 * d / wheel_diameter).acos()
}

/// The thesis' "Maclaurin" approximation (2.11), θ ≈ π/2 − (1 − d/(D/2)), rad. It expands
/// arccos about 0, while its argument 1 − 2d/D is near 1 for small d, so it does not tend to 0 as
/// d → 0 (docs/errata.md E9); the small-d expansion is θ ≈ 2√(d/D).
pub fn contact_angle_thesis(d: f64, wheel_diameter: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 - (1.0 - 2.0 * d / wheel_diameter)
}

/// (π/2 − 1)/2 = 0.28540…, the coefficient that (2.14) rounds to 0.285.
pub fn plunge_coefficient_exact() -> f64 {
    (std::f64::consts::FRAC_PI_2 - 1.0) / 2.0
}
