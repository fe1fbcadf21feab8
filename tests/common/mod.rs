//! Shared test support: proptest strategies, reference data, finite differences, and an
//! independent rigid-body model of the arm.
#![allow(dead_code)]

pub mod reference;
pub mod rigid_body;
pub mod strategies;

use nalgebra::{Matrix2, Vector2};

/// Central finite-difference step for functions of angles (rad) or positions (m), and the
/// tolerance it supports: truncation h²|f‴|/6 ≈ 1e-12·|f‴| plus rounding ε|f|/h ≈ 2e-10·|f|.
pub const FD_STEP: f64 = 1e-6;
/// Tolerance for central differences with [`FD_STEP`], relative to the largest entry (+1e-12).
pub const FD_TOL: f64 = 1e-7;

/// Jacobian of f: R² → R² by central differences with step h.
pub fn fd_jacobian(
    f: impl Fn(&Vector2<f64>) -> Vector2<f64>,
    x: &Vector2<f64>,
    h: f64,
) -> Matrix2<f64> {
    let mut j = Matrix2::zeros();
    for k in 0..2 {
        let mut dx = Vector2::zeros();
        dx[k] = h;
        let col = (f(&(x + dx)) - f(&(x - dx))) / (2.0 * h);
        j.set_column(k, &col);
    }
    j
}

/// Largest absolute entry of a slice.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// Asserts |a − b| ≤ rel · max(max|b|, floor) entry by entry.
#[track_caller]
pub fn assert_rel(a: &[f64], b: &[f64], rel: f64, floor: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    let scale = max_abs(b).max(floor);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= rel * scale,
            "{what}[{i}]: {x:e} vs {y:e}, |diff| = {:e} > {rel:e} × {scale:e}",
            (x - y).abs()
        );
    }
}

/// Matrix entries row by row.
pub fn m2(m: &Matrix2<f64>) -> [f64; 4] {
    [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
}

/// Vector entries.
pub fn v2(v: &Vector2<f64>) -> [f64; 2] {
    [v[0], v[1]]
}

/// Every certificate committed in proofs/certificates/: (path, its JSON).
pub fn committed_certificates() -> Vec<(std::path::PathBuf, serde_json::Value)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("proofs/certificates");
    let mut out = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let v = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        out.push((path, v));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}
