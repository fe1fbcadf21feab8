//! The Dormand–Prince 5(4) method (the class of MATLAB's ode45, which the thesis used) as a
//! diffsol tableau, with Hairer's 4th-order continuous extension for dense output and events.
//!
//! Coefficients: J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980); dense output as in Hairer, Nørsett, Wanner, *Solving
//! Ordinary Differential Equations I*, DOPRI5's CONTD5. proofs/derive.py §5 expands the dense
//! output into the polynomial coefficients used here (reference-data/dopri5.json).

use diffsol::{Tableau, TableauMat, TableauVec};

/// c of DOPRI5.
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// 5th-order weights b (row 7 of A: the FSAL stage).
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Embedded 4th-order weights b̂.
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Hairer's dense-output coefficients d_i of CONTD5.
pub const D_DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// A (rows below the diagonal).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// The dense-output weights b_i(θ) = Σ_k β_ik θ^(k+1), k = 0…3, of CONTD5:
/// y(θ) − y0 = θ Δ + θ(1−θ)(h k1 − Δ) + θ²(1−θ)(Δ − h k7 − (h k1 − Δ)) + θ²(1−θ)² h Σ d_i k_i
/// with Δ = h Σ b_i k_i.
pub fn dense_coefficients() -> [[f64; 4]; 7] {
    std::array::from_fn(|i| {
        let e1 = if i == 0 { 1.0 } else { 0.0 };
        let e7 = if i == 6 { 1.0 } else { 0.0 };
        let (b, d) = (B[i], D_DENSE[i]);
        // θΔ + θ(1−θ)(k1 − Δ) + θ²(1−θ)(2Δ − k7 − k1) + θ²(1−θ)² d, per stage coefficient.
        let bspl = e1 - b;
        let r4 = b - e7 - bspl;
        // expand: θ b + (θ − θ²) bspl + (θ² − θ³) r4 + (θ² − 2θ³ + θ⁴) d
        [b + bspl, -bspl + r4 + d, -r4 - 2.0 * d, d]
    })
}

/// DOPRI5 as a diffsol tableau (order 5, error estimate b − b̂, dense output of order 4).
pub fn dopri5_tableau() -> Tableau<f64> {
    let mut a = TableauMat::zeros(7, 7);
    for (i, row) in A.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if j < i {
                a[(i, j)] = v;
            }
        }
    }
    let b = TableauVec::from_slice(&B);
    let c = TableauVec::from_slice(&C);
    let d: Vec<f64> = B.iter().zip(B_HAT.iter()).map(|(b, bh)| b - bh).collect();
    let d = TableauVec::from_slice(&d);
    let beta_rows = dense_coefficients();
    let mut beta = Vec::with_capacity(28);
    for k in 0..4 {
        for row in beta_rows.iter() {
            beta.push(row[k]);
        }
    }
    Tableau::new(a, b, c, d, 5, Some(TableauMat::from_slice(7, 4, &beta)))
}
