//! The KYP lemma as an SDP (clarabel's PSD cone) on the port model scaled by powers of four,
//! and the search for an exact certificate just below its ν.

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use nalgebra::DMatrix;
use num_traits::ToPrimitive;

use super::super::eigen_analysis;
use super::super::sdp::{
    csc_from_columns, solve_sdp, svec, svec_index, symmetric_from, SdpOutcome,
};
use super::*;
use crate::analysis::exact::{rat, rat_rows, round_bits};

/// The port model scaled for the SDP: time by ω0 and gain by σ, both powers of four, so that
/// Y_s(s) = Y(ω0 s)/σ exactly in floating point: A_s = A/ω0, B_s = B/√(ω0 σ), C_s = C/√(ω0 σ),
/// D_s = D/σ, and ν = σ ν_s.
pub(super) fn scaled(m: &PortModel, peak: f64) -> (PortModel, f64, f64) {
    let pow4 = |x: f64| 4f64.powi((x.log2() / 2.0).round() as i32);
    let mags: Vec<f64> = eigen_analysis(&m.a)
        .unwrap_or_default()
        .iter()
        .map(|p| p.natural_frequency)
        .filter(|w| *w > 0.0)
        .collect();
    let w0 = if mags.is_empty() {
        1.0
    } else {
        pow4((mags.iter().map(|w| w.ln()).sum::<f64>() / mags.len() as f64).exp())
    };
    let sigma = if peak > 0.0 { pow4(peak) } else { 1.0 };
    let r = (w0 * sigma).sqrt();
    (
        PortModel {
            a: &m.a / w0,
            b: &m.b / r,
            c: &m.c / r,
            d: &m.d / sigma,
        },
        w0,
        sigma,
    )
}

/// The SDP's constraint data for variables x = [svec P, extra]: the KYP block
/// −[AᵀP + PA, PB − Cᵀ; BᵀP − C, 2νI − (D + Dᵀ)] ⪰ t_kyp·I and P ⪰ t_p·I, assembled as
/// s = b − G x in clarabel's svec order. `nu_fixed`: ν given (the extra variable is then a margin
/// t in both blocks); otherwise the extra variable is ν and t = 0.
pub(super) fn kyp_problem(
    m: &PortModel,
    nu_fixed: Option<f64>,
) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>, usize) {
    let n = m.order();
    let k = m.b.ncols();
    let big = n + k;
    let vars = svec_index(n);
    let nv = vars.len() + 1;
    let embed = |top: &DMatrix<f64>, off: &DMatrix<f64>, low: &DMatrix<f64>| {
        let mut x = DMatrix::zeros(big, big);
        x.view_mut((0, 0), (n, n)).copy_from(top);
        x.view_mut((0, n), (n, k)).copy_from(off);
        x.view_mut((n, 0), (k, n)).copy_from(&off.transpose());
        x.view_mut((n, n), (k, k)).copy_from(low);
        x
    };
    let mut cols_p: Vec<Vec<f64>> = Vec::new(); // P ⪰ t I block, columns of G
    let mut cols_k: Vec<Vec<f64>> = Vec::new(); // KYP block
    for &(r, c) in &vars {
        let mut e = DMatrix::zeros(n, n);
        e[(r, c)] = 1.0;
        e[(c, r)] = 1.0;
        // s_P = svec(P) − t svec(I): G column = −svec(E)
        cols_p.push(svec(&e).iter().map(|v| -v).collect());
        // s_K = −M(P) − ...: M's linear part in P is [AᵀE + EA, EB; BᵀE, 0]; G column = +svec
        let lin = embed(
            &(m.a.transpose() * &e + &e * &m.a),
            &(&e * &m.b),
            &DMatrix::zeros(k, k),
        );
        cols_k.push(svec(&lin));
    }
    let eye_n = DMatrix::<f64>::identity(n, n);
    let eye_big = DMatrix::<f64>::identity(big, big);
    let (extra_p, extra_k, b_k): (Vec<f64>, Vec<f64>, Vec<f64>) = match nu_fixed {
        Some(nu) => {
            // margin t: s_P = svec(P) − t svec(I), s_K = −M(P, ν) − t svec(I)
            let m0 = embed(
                &DMatrix::zeros(n, n),
                &m.c.transpose(),
                &(&m.d + m.d.transpose() - DMatrix::identity(k, k) * (2.0 * nu)),
            );
            (svec(&eye_n), svec(&eye_big), svec(&m0))
        }
        None => {
            // ν: s_K = −M(P, ν): the ν column of M is [0, 0; 0, 2I]
            let m0 = embed(
                &DMatrix::zeros(n, n),
                &m.c.transpose(),
                &(&m.d + m.d.transpose()),
            );
            let nu_col = embed(
                &DMatrix::zeros(n, n),
                &DMatrix::zeros(n, k),
                &(DMatrix::identity(k, k) * 2.0),
            );
            (vec![0.0; svec(&eye_n).len()], svec(&nu_col), svec(&m0))
        }
    };
    cols_p.push(extra_p);
    cols_k.push(extra_k);
    let rows_p = svec(&eye_n).len();
    let rows_k = svec(&eye_big).len();
    let mut b = vec![0.0; rows_p];
    b.extend(b_k);
    let mut cones = vec![
        SupportedConeT::PSDTriangleConeT(n),
        SupportedConeT::PSDTriangleConeT(big),
    ];
    let mut extra_rows = 0;
    if nu_fixed.is_some() {
        // t ≤ 1: s = 1 − t ≥ 0
        cones.push(SupportedConeT::NonnegativeConeT(1));
        b.push(1.0);
        extra_rows = 1;
    }
    let m_rows = rows_p + rows_k + extra_rows;
    let columns: Vec<Vec<f64>> = (0..nv)
        .map(|j| {
            let mut col = cols_p[j].clone();
            col.extend(&cols_k[j]);
            if extra_rows == 1 {
                col.push(if j == nv - 1 { 1.0 } else { 0.0 });
            }
            col
        })
        .collect();
    (csc_from_columns(m_rows, &columns), b, cones, nv)
}

pub(super) fn solve(m: &PortModel, nu_fixed: Option<f64>) -> Result<(DMatrix<f64>, f64), String> {
    let n = m.order();
    let (g, b, cones, nv) = kyp_problem(m, nu_fixed);
    let mut q = vec![0.0; nv];
    q[nv - 1] = -1.0; // maximise ν (or the margin t)
    match solve_sdp(&q, &g, &b, &cones) {
        SdpOutcome::Solved(x) => Ok((symmetric_from(&x, n), x[nv - 1])),
        SdpOutcome::Infeasible => Err("PrimalInfeasible".into()),
        SdpOutcome::Unresolved(s) => Err(s),
    }
}

/// The SDP's ν and a certificate, on a minimal realisation `m` with sweep `sw`.
pub fn kyp(m: &PortModel, sw: &FrequencySweep) -> (Option<f64>, Option<PassivityCertificate>) {
    if m.order() == 0 {
        return (None, None);
    }
    let (ms, w0, sigma) = scaled(m, sw.peak_gain);
    let Ok((_, nu_s)) = solve(&ms, None) else {
        return (None, None);
    };
    let mut cert = None;
    for back_off in [1e-6, 1e-5, 1e-4, 1e-3, 1e-2] {
        let Some(nu_c) = rat(nu_s.min(0.0) - back_off) else {
            continue;
        };
        let nu_c_f = nu_c.to_f64().unwrap_or(f64::NAN);
        let Ok((p, t)) = solve(&ms, Some(nu_c_f)) else {
            continue;
        };
        if !(t > 0.0) {
            continue;
        }
        for bits in [30, 40, 52] {
            let pr = DMatrix::from_fn(p.nrows(), p.ncols(), |i, j| {
                round_bits(0.5 * (p[(i, j)] + p[(j, i)]), bits)
            });
            let (Some(a), Some(b), Some(c), Some(d), Some(p)) = (
                rat_rows(&ms.a),
                rat_rows(&ms.b),
                rat_rows(&ms.c),
                rat_rows(&ms.d),
                rat_rows(&pr),
            ) else {
                continue;
            };
            let c = PassivityCertificate {
                a,
                b,
                c,
                d,
                p,
                nu: nu_c.clone(),
                omega0: w0,
                sigma,
            };
            if verify_passivity(&c).is_ok() {
                cert = Some(c);
                break;
            }
        }
        if cert.is_some() {
            break;
        }
    }
    (Some(nu_s * sigma), cert)
}
