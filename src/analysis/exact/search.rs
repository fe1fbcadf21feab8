//! The one search behind every Lyapunov certificate, continuous and discrete: a candidate rate
//! gives a Kronecker system K vec(P) = −vec(I) (column-major vec); its solution is symmetrised,
//! rounded to 30, 40 and 52 significant bits so the certificate's numbers stay short, and the
//! first rounding whose certificate verifies in exact arithmetic is kept.

use nalgebra::{DMatrix, DVector};
use num_rational::BigRational;

use super::rational::{rat_rows, round_bits};

/// For each candidate in order, the Kronecker matrix `kron(candidate)` (n² × n²) solved
/// against −vec(I), and P rounded; the first `certify(P, candidate)` that returns a verified
/// certificate.
pub fn search<C>(
    n: usize,
    candidates: impl IntoIterator<Item = f64>,
    kron: impl Fn(f64) -> DMatrix<f64>,
    certify: impl Fn(Vec<Vec<BigRational>>, f64) -> Option<C>,
) -> Option<C> {
    let rhs = DVector::from_fn(n * n, |idx, _| if idx % n == idx / n { -1.0 } else { 0.0 });
    for candidate in candidates {
        let Some(v) = kron(candidate).lu().solve(&rhs) else {
            continue;
        };
        for bits in [30, 40, 52] {
            let p = DMatrix::from_fn(n, n, |i, j| {
                round_bits(0.5 * (v[i + j * n] + v[j + i * n]), bits)
            });
            let Some(p) = rat_rows(&p) else {
                continue;
            };
            if let Some(c) = certify(p, candidate) {
                return Some(c);
            }
        }
    }
    None
}

/// K with K vec(P) = vec(SᵀP + PS): the continuous Lyapunov operator of S.
pub fn continuous_operator(s: &DMatrix<f64>) -> DMatrix<f64> {
    let n = s.nrows();
    let st = s.transpose();
    let mut k = DMatrix::zeros(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            for l in 0..n {
                // (Sᵀ P)_{ij} = Σ_l Sᵀ_{il} P_{lj};  (P S)_{ij} = Σ_l P_{il} S_{lj}
                k[(i + j * n, l + j * n)] += st[(i, l)];
                k[(i + j * n, i + l * n)] += s[(l, j)];
            }
        }
    }
    k
}

/// K with K vec(P) = vec(SᵀPS − P): the discrete (Stein) operator of S.
pub fn discrete_operator(s: &DMatrix<f64>) -> DMatrix<f64> {
    let n = s.nrows();
    let mut k = DMatrix::zeros(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            for kk in 0..n {
                for l in 0..n {
                    // (SᵀPS)_ij = Σ_kl S_ki P_kl S_lj
                    k[(i + j * n, kk + l * n)] += s[(kk, i)] * s[(l, j)];
                }
            }
            k[(i + j * n, i + j * n)] -= 1.0;
        }
    }
    k
}
