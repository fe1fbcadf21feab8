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

/// The sampled loop's two routes to A_d (`a_exp`: Van Loan's exponential; `a_sim`: dual numbers
/// through one period of the simulator) agree on the exponential route's kept states: as many
/// z-plane poles at period `period` (s), the spectral radii within 1e-4 relative, and each pole
/// of one within 2e-3 of one of the other's. Returns the kept states; `what` labels failures.
pub fn assert_routes_agree(
    a_exp: &nalgebra::DMatrix<f64>,
    a_sim: &nalgebra::DMatrix<f64>,
    period: f64,
    what: &str,
) -> Vec<usize> {
    use deburr::analysis::sampled::{kept_matrix, z_poles};
    let (kept, a) = kept_matrix(a_exp);
    let a_s = nalgebra::DMatrix::from_fn(kept.len(), kept.len(), |i, j| a_sim[(kept[i], kept[j])]);
    let (pe, ps) = (z_poles(&a, period).unwrap(), z_poles(&a_s, period).unwrap());
    assert_eq!(pe.len(), ps.len(), "{what}");
    let (re, rs) = (pe[0].modulus, ps[0].modulus);
    assert!(
        (re - rs).abs() <= 1e-4 * re,
        "{what}: spectral radius {re} vs {rs}"
    );
    for p in &pe {
        let nearest = ps
            .iter()
            .map(|q| (p.re - q.re).hypot(p.im - q.im))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 2e-3,
            "{what}: pole {p:?} is {nearest:e} from the nearest"
        );
    }
    kept
}

/// The operating point the analyses use for scenario `sc`: its flat-edge run at t = 5 s, edge
/// parameter over the first 0.1 of the map, gain mode 0.
pub fn flat_edge_spec(
    sc: &deburr::scenario::Scenario,
) -> deburr::analysis::stability::OperatingPointSpec<'_> {
    let s0 = sc.closed_loop().physics_map_start();
    deburr::analysis::stability::OperatingPointSpec {
        options: sc.options(),
        x0: sc.x0(),
        t: 5.0,
        s_range: (s0, s0 + 0.1),
        gain_mode: 0,
    }
}
