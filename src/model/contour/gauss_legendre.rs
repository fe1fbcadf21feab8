//! Gauss–Legendre quadrature, used for the ellipse's arc length.

use crate::model::scalar::{c, Scalar};

/// Number of nodes per panel.
pub const NODES: usize = 16;

/// A 16-point Gauss–Legendre rule on [−1, 1], nodes computed by Newton's method on P₁₆.
/// Exact for polynomials of degree ≤ 31.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussLegendre {
    nodes: [f64; NODES],
    weights: [f64; NODES],
}

impl Default for GaussLegendre {
    fn default() -> Self {
        Self::new()
    }
}

impl GaussLegendre {
    /// The rule's nodes and weights, w_i = 2 / ((1 − x_i²) P′₁₆(x_i)²).
    pub fn new() -> Self {
        let n = NODES;
        let mut nodes = [0.0; NODES];
        let mut weights = [0.0; NODES];
        for i in 0..n {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() < 1e-16 {
                    dp = legendre(n, x).1;
                    break;
                }
            }
            nodes[i] = x;
            weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
        }
        GaussLegendre { nodes, weights }
    }

    /// ∫_lo^hi f, on `panels` equal panels of the rule.
    pub fn integrate<T: Scalar>(&self, lo: T, hi: T, panels: usize, f: impl Fn(T) -> T) -> T {
        let panels = panels.max(1);
        let h = (hi - lo) / c::<T>(panels as f64);
        let half = h * c(0.5);
        let mut sum = T::zero();
        for k in 0..panels {
            let mid = lo + h * c(k as f64 + 0.5);
            for (x, w) in self.nodes.iter().zip(self.weights.iter()) {
                sum += f(mid + half * c(*x)) * c(*w);
            }
        }
        sum * half
    }
}

/// (P_n(x), P_n′(x)) by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}
