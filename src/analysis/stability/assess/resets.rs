//! Stage: switching between the gain modes of a schedule that resets the integrators at every
//! switch (simulations 7 and 8): multiple Lyapunov functions with jump conditions
//! (proofs/switching_with_resets.md). Per contact mode, each gain mode's own certificate
//! V_g = xᵀP_g x with V̇_g ≤ −2α_g V_g (verified exactly), the jump maps J of the switches on the
//! modes' kept states (an integrator reset to zero, the other states carried), and the jump
//! factors μ_gh with V_h(J x) ≤ μ_gh V_g(x), each verified exactly as μ_gh P_g − Jᵀ P_h J ≻ 0.
//! Over a cycle position → force → position V falls by μ_pf μ_fp e^(−2α_f τ_f − 2α_p τ_p): with
//! the rule's dwell τ_f ≥ min_dwell in force mode and none required in position mode, the cycle
//! contracts if μ_pf μ_fp e^(−2α_f min_dwell) < 1.

use nalgebra::{DMatrix, SymmetricEigen};
use num_rational::BigRational;
use num_traits::ToPrimitive;

use super::table::Entry;
use crate::analysis::exact::Certificate;
use crate::analysis::exact::{first_nonpositive_pivot, rat, round_bits};
use crate::control::GainSchedule;

fn to_f64(p: &[Vec<BigRational>]) -> DMatrix<f64> {
    let n = p.len();
    DMatrix::from_fn(n, n, |i, j| p[i][j].to_f64().unwrap_or(f64::NAN))
}

/// The jump map from the kept states `from` to the kept states `to` (indices of the full
/// state, whose names `names` are): each `to` state carried from its `from` entry, an
/// integrator (`int_…`) reset to zero when `reset`; `None` if a carried state is not kept in
/// `from`.
fn jump(from: &[usize], to: &[usize], names: &[&str], reset: bool) -> Option<DMatrix<f64>> {
    let mut j = DMatrix::zeros(to.len(), from.len());
    for (r, k) in to.iter().enumerate() {
        if reset && names[*k].starts_with("int_") {
            continue;
        }
        j[(r, from.iter().position(|f| f == k)?)] = 1.0;
    }
    Some(j)
}

/// The least μ with V_to(J x) ≤ μ V_from(x), rounded up and verified exactly: μ P_from − Jᵀ
/// P_to J ≻ 0 (P_from, P_to as the certificates' rationals); `None` if it does not verify.
fn jump_factor(
    p_from: &[Vec<BigRational>],
    p_to: &[Vec<BigRational>],
    j: &DMatrix<f64>,
) -> Option<f64> {
    let (pf, pt) = (to_f64(p_from), to_f64(p_to));
    let l = pf.clone().cholesky()?.l();
    let li = l.try_inverse()?;
    let m = &li * j.transpose() * &pt * j * li.transpose();
    let mu = SymmetricEigen::new(0.5 * (&m + m.transpose()))
        .eigenvalues
        .max();
    let mu = round_bits(mu.max(0.0) * (1.0 + 1e-6) + 1e-12, 30);
    jump_holds(mu, p_from, p_to, j).then_some(mu)
}

/// Whether μ P_from − Jᵀ P_to J ≻ 0 exactly (μ and J taken as the rationals they are).
fn jump_holds(
    mu: f64,
    p_from: &[Vec<BigRational>],
    p_to: &[Vec<BigRational>],
    j: &DMatrix<f64>,
) -> bool {
    let n = p_from.len();
    let Some(jr) = (0..j.nrows())
        .map(|r| (0..n).map(|c| rat(j[(r, c)])).collect::<Option<Vec<_>>>())
        .collect::<Option<Vec<_>>>()
    else {
        return false;
    };
    let Some(mu_r) = rat(mu) else {
        return false;
    };
    let m_r: Vec<Vec<BigRational>> = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let mut s = &mu_r * &p_from[a][b];
                    for (r, row) in jr.iter().enumerate() {
                        for (c, col) in jr.iter().enumerate() {
                            s -= &row[a] * &p_to[r][c] * &col[b];
                        }
                    }
                    s
                })
                .collect()
        })
        .collect();
    first_nonpositive_pivot(&m_r).is_none()
}

/// The certificate across the schedule's gain-mode switches in each cutting contact mode, as
/// one note per mode; the table's rows of gain modes 0 (position) and 1 (force), with the
/// modes' own certificates as the assessment found them (`certs`, by the row's name with `/`
/// as `-`).
pub(super) fn across_gain_modes(
    table: &[Entry],
    certs: &[(String, Certificate)],
    schedule: &GainSchedule,
) -> Vec<String> {
    let cert_of = |e: &Entry| {
        let name = e.name.replace('/', "-");
        certs.iter().find(|(n, _)| *n == name).map(|(_, c)| c)
    };
    let rule = &schedule.rule;
    let mut notes = Vec::new();
    for contact in ["plunging", "retracting"] {
        let row = |gm: usize| {
            table
                .iter()
                .find(|e| e.gain_mode == gm && e.contact == contact)
        };
        let (Some(p), Some(f)) = (row(0), row(1)) else {
            continue;
        };
        let names = &p.lin.names[..];
        let (Some(cp), Some(cf)) = (cert_of(p), cert_of(f)) else {
            notes.push(format!(
                "across gain modes, {contact}: a gain mode is not asymptotically stable there, \
                 so no multiple Lyapunov functions"
            ));
            continue;
        };
        let (Some(j_pf), Some(j_fp)) = (
            jump(&p.lin.kept, &f.lin.kept, names, rule.reset_integrators),
            jump(&f.lin.kept, &p.lin.kept, names, rule.reset_integrators),
        ) else {
            notes.push(format!(
                "across gain modes, {contact}: a state one mode carries is not kept by the other"
            ));
            continue;
        };
        let (Some(mu_pf), Some(mu_fp)) = (
            jump_factor(&cp.p, &cf.p, &j_pf),
            jump_factor(&cf.p, &cp.p, &j_fp),
        ) else {
            notes.push(format!(
                "across gain modes, {contact}: a jump factor did not verify exactly"
            ));
            continue;
        };
        let (a_p, a_f) = (
            cp.alpha.to_f64().unwrap_or(0.0),
            cf.alpha.to_f64().unwrap_or(0.0),
        );
        let growth = (mu_pf * mu_fp).ln();
        let contraction = growth - 2.0 * a_f * rule.min_dwell;
        let needed = (growth / (2.0 * a_f)).max(0.0);
        notes.push(if contraction < 0.0 {
            format!(
                "across gain modes, {contact}: multiple Lyapunov functions with the reset's jump \
                 conditions, verified exactly (α_position = {a_p:.4e}, α_force = {a_f:.4e} 1/s, \
                 jump factors μ_pf = {mu_pf:.4e}, μ_fp = {mu_fp:.4e}): every switching the rule \
                 allows (at least {} s in force mode) is stable, a cycle contracting V by \
                 e^({contraction:.3e}) at least",
                rule.min_dwell
            )
        } else {
            format!(
                "across gain modes, {contact}: multiple Lyapunov functions with the reset's jump \
                 conditions (α_position = {a_p:.4e}, α_force = {a_f:.4e} 1/s, jump factors \
                 μ_pf = {mu_pf:.4e}, μ_fp = {mu_fp:.4e}, verified exactly) certify the switching \
                 only with {needed:.4e} s in force mode per cycle, ln(μ_pf μ_fp)/(2 α_force): the \
                 rule's {} s is not shown to be enough, and with the force mode's slow decay no \
                 jump factors above 1 would make it so (the reset also moves the integrators by \
                 their operating values, an input at each switch this bound leaves out)",
                rule.min_dwell
            )
        });
    }
    notes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag(v: &[i64]) -> Vec<Vec<BigRational>> {
        (0..v.len())
            .map(|i| {
                (0..v.len())
                    .map(|j| BigRational::from_integer(if i == j { v[i] } else { 0 }.into()))
                    .collect()
            })
            .collect()
    }

    /// From V = |x|² to V = 2 x1² + 3 x2² through J = I the least factor is 3: the rounded-up
    /// factor verifies, any below 3 does not.
    #[test]
    fn jump_factor_is_the_largest_generalised_eigenvalue() {
        let (from, to) = (diag(&[1, 1]), diag(&[2, 3]));
        let j = DMatrix::identity(2, 2);
        let mu = jump_factor(&from, &to, &j).unwrap();
        assert!(mu > 3.0 && mu < 3.0 + 1e-5, "{mu}");
        assert!(!jump_holds(2.999, &from, &to, &j));
        assert!(
            !jump_holds(3.0, &from, &to, &j),
            "3 makes it singular, not definite"
        );
    }

    /// A reset zeroes the integrators and carries the rest; a carried state the source does not
    /// keep has no map.
    #[test]
    fn jump_resets_integrators_and_carries_the_rest() {
        let names = ["n", "t", "int_e_fn"];
        let j = jump(&[0, 1], &[0, 1, 2], &names, true).unwrap();
        assert_eq!(
            j,
            DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        );
        assert!(jump(&[0], &[0, 1], &names, true).is_none());
        assert!(jump(&[0, 1], &[0, 1, 2], &names, false).is_none());
    }
}
