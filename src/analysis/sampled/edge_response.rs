//! The sampled loop's response to the edge's height (proofs/sampled_edge_response.md): the
//! burrs as an input h(t) = burr(s(t)) − h̄ of the loop linearised along the path, s(t) the
//! tool's place on the edge in the flat-edge run and h̄ the flat edge's mean height. A linear
//! time-varying recursion over the run's samples gives the deviations of e_n and F_n that the
//! burrs cause, for any edge (random burrs, scallops, a large burr, a measured profile).

use nalgebra::{DMatrix, DVector, Vector2};

use super::discretise::{discrete_model, plant_task_rates, sampled_parts, van_loan, SampledParts};
use super::layout::{ModeAt, PLANT_PART, SAMPLED, W_D, W_U, W_X, W_XD};
use super::limits::{is_stable, kept_matrix};
use super::noise::{normal_force, output_rows};
use super::period::sampled_point;
use super::poles::spectral_radius;
use super::SampledError;
use crate::analysis::stability::{joint_state, OperatingPoint};
use crate::model::edge::Edge;
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, Implementation, Trace};

/// The central-difference step in the edge's height, m. The force law is linear in the depth
/// on a branch, (2.17), except the thesis' plunge arc (0.285 D + d) d, quadratic: the
/// truncation error is zero for the traverse term and (h/d)²-relative at most otherwise,
/// 4e-10 at the thesis' d = 0.5 mm; the rounding error is ε d / h ≈ 6e-12 relative.
pub const HEIGHT_STEP: f64 = 1e-8;

/// The edge's height as an input of the sampled loop on one branch of (2.17):
/// w_(k+1) = A_d w_k + b_plant h(t_k + T/2) + b_reading h(t_k),
/// e_n,k = c_e w_k, F_n,k = c_f w_k + d_f h(t_k).
#[derive(Debug, Clone, PartialEq)]
pub struct BranchModel {
    /// A_d, SAMPLED × SAMPLED.
    pub a: DMatrix<f64>,
    /// The plant's response over the period to the height held at its mid-sample value
    /// (Γ_h of the zero-order hold), per m.
    pub b_plant: DVector<f64>,
    /// Through the controller: an ideal sensor reads the force the height makes at the sample,
    /// entering as a force-reading noise would (B_w's force columns × ∂F̃/∂h), per m; zero
    /// with a sensor filter or a wrist (the reading is then a state).
    pub b_reading: DVector<f64>,
    /// c_e (m per unit of w) and c_f (N per unit of w).
    pub c_e: DVector<f64>,
    pub c_f: DVector<f64>,
    /// d_f = ∂F_n/∂h at the sample, N/m.
    pub d_f: f64,
}

/// The loop in contact at one operating point of the flat-edge run, with the edge's height as
/// an input.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeModel {
    /// The operating point's time, s.
    pub t: f64,
    /// The describing-function linearisation ([`edge_model`]).
    pub model: BranchModel,
    /// The plunge damping b = ∂F_n/∂ṅ on the plunging branch less the retracting one's, N·s/m:
    /// the one-sided damper σ_n l b/Λm of (2.17).
    pub plunge_damping: f64,
    /// Whether `model` is the describing function; `false` where that linear loop is not
    /// Schur-stable (a mix of two stable loops need not be) and `model` is the plunging
    /// branch's, the one the stability constraint certifies.
    pub describing: bool,
}

/// The flat-edge loop `cl` with its layer raised by `dh` (m): more stock everywhere, as a burr
/// of height dh would be (the surface n_e = n_contour − h_c − burr(s) of docs/edges.md).
/// (A layer of 0 lowered by dh is below the contour: a derivative's evaluation, not an edge.)
fn raised(cl: &ClosedLoop, dh: f64) -> ClosedLoop {
    let edge = cl.edge();
    cl.clone().with_edge(Edge {
        cut_layer: edge.cut_layer + dh,
        components: edge.components.clone(),
    })
}

/// The linearisation with the height input at `op`, mixing the branches `mix` [(branch,
/// weight)] in continuous time (the plant, controller and output parts, each linear in the
/// force law's derivatives, so the mix is the linearisation of the mixed force law) before
/// discretising; with each branch's F_n row c_f (N per unit of w), in `mix`'s order.
pub fn edge_model_mixed(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    gain_mode: usize,
    mix: &[(Branch, f64)],
) -> Result<(BranchModel, Vec<DVector<f64>>), SampledError> {
    let h = HEIGHT_STEP;
    let (up, down) = (raised(cl, h), raised(cl, -h));
    let q0 = [op.state[0], op.state[1]];
    let mut parts: Option<SampledParts> = None;
    let mut b_c = DMatrix::zeros(12, 1);
    let mut reading = Vector2::zeros();
    let (mut c_e, mut c_f, mut d_f) = (DVector::zeros(SAMPLED), DVector::zeros(SAMPLED), 0.0);
    let mut force_rows = Vec::with_capacity(mix.len());
    for &(branch, wgt) in mix {
        let at = ModeAt { gain_mode, branch };
        let w0 = sampled_point(cl, imp, op, at)?;
        let p = sampled_parts(cl, imp, op, &w0, at)?;
        parts = Some(match parts {
            None => SampledParts {
                a_p: wgt * &p.a_p,
                b_p: wgt * &p.b_p,
                k_w: wgt * &p.k_w,
                k_n: wgt * &p.k_n,
                controller: p.controller,
            },
            Some(s) => SampledParts {
                a_p: s.a_p + wgt * &p.a_p,
                b_p: s.b_p + wgt * &p.b_p,
                k_w: s.k_w + wgt * &p.k_w,
                k_n: s.k_n + wgt * &p.k_n,
                controller: s.controller,
            },
        });
        let xp: [f64; 12] = std::array::from_fn(|i| w0[PLANT_PART[i]]);
        let tau = Vector2::new(w0[W_U], w0[W_U + 1]);
        let rates = |c: &ClosedLoop| {
            plant_task_rates(
                c,
                op.t,
                imp.sensor.as_ref(),
                imp.wrist.as_ref(),
                q0,
                &xp,
                &tau,
                branch,
            )
        };
        let (ru, rd) = (rates(&up)?, rates(&down)?);
        for i in 0..12 {
            b_c[(i, 0)] += wgt * (ru[i] - rd[i]) / (2.0 * h);
        }
        let x = Vector2::new(w0[W_X], w0[W_X + 1]);
        let xd = Vector2::new(w0[W_XD], w0[W_XD + 1]);
        let (q, qd) = joint_state(cl, q0, &x, &xd).map_err(|_| SampledError::Singular)?;
        if imp.sensor.is_none() && imp.wrist.is_none() {
            reading += wgt
                * (up.sensed_force(op.t, &q, &qd, Some(branch))
                    - down.sensed_force(op.t, &q, &qd, Some(branch)))
                / (2.0 * h);
        }
        let d = Vector2::new(w0[W_D], w0[W_D + 1]);
        let dd = Vector2::new(w0[W_D + 2], w0[W_D + 3]);
        d_f += wgt
            * (normal_force(&up, imp, op.t, &q, &qd, &d, &dd, branch)
                - normal_force(&down, imp, op.t, &q, &qd, &d, &dd, branch))
            / (2.0 * h);
        let (e, f) = output_rows(cl, imp, op, &w0, branch)?;
        c_e += wgt * e;
        c_f += wgt * &f;
        force_rows.push(f);
    }
    let parts = parts.ok_or(SampledError::Singular)?;
    let (a, b_w) = discrete_model(&parts, imp.sample_period, imp.delay_samples);
    let (_, gamma) = van_loan(&parts.a_p, &b_c, imp.sample_period);
    let mut b_plant = DVector::zeros(SAMPLED);
    for (i, &pi) in PLANT_PART.iter().enumerate() {
        b_plant[pi] = gamma[(i, 0)];
    }
    let b_reading = b_w.column(4) * reading[0] + b_w.column(5) * reading[1];
    Ok((
        BranchModel {
            a,
            b_plant,
            b_reading,
            c_e,
            c_f,
            d_f,
        },
        force_rows,
    ))
}

/// The loop's linearisation with the height input at `op` in gain mode `gain_mode`, on the
/// describing function of the plunge damper. In contact the plunge term σ_n l v_n of (2.17)
/// acts only while v_n > 0, and the burrs move v_n both ways about the path's v_n ≈ 0. For a
/// zero-mean v_n of any symmetric distribution the equivalent gain E[v f(v)]/E[v²] of
/// f(v) = b max(v, 0) is b/2: the mean of the plunging and the retracting branches'
/// linearisations, mixed in continuous time (proofs/sampled_edge_response.md). Switching
/// between the two discrete branch models at the samples instead is not a model of the loop:
/// the plunge damping's time constant (m/b ≈ 0.1 ms on the thesis' arm) is shorter than a
/// sample, and the switched recursion diverges where the loop does not. Where the describing
/// function's loop is not stable itself, the plunging branch stands in ([`EdgeModel::describing`]).
pub fn edge_model(
    cl: &ClosedLoop,
    imp: &Implementation,
    op: &OperatingPoint,
    gain_mode: usize,
) -> Result<EdgeModel, SampledError> {
    let (model, rows) = edge_model_mixed(
        cl,
        imp,
        op,
        gain_mode,
        &[(Branch::PLUNGING, 0.5), (Branch::RETRACTING, 0.5)],
    )?;
    let plunge_damping = rows[0][W_XD] - rows[1][W_XD];
    if is_stable(spectral_radius(&kept_matrix(&model.a).1)) {
        return Ok(EdgeModel {
            t: op.t,
            model,
            plunge_damping,
            describing: true,
        });
    }
    let (model, _) = edge_model_mixed(cl, imp, op, gain_mode, &[(Branch::PLUNGING, 1.0)])?;
    Ok(EdgeModel {
        t: op.t,
        model,
        plunge_damping,
        describing: false,
    })
}

/// The tool's place s (m) on the edge along the flat-edge run `trace` of `cl`, as a function
/// of time (s), linear between the output samples and held beyond them.
pub fn edge_place(cl: &ClosedLoop, trace: &Trace) -> impl Fn(f64) -> f64 {
    use crate::model::contour::TaskMap;
    let pts: Vec<(f64, f64)> = trace
        .samples
        .iter()
        .map(|s| {
            (
                s.t,
                cl.physics_map().task_coords(&Vector2::new(s.x, s.y))[1],
            )
        })
        .collect();
    move |t: f64| {
        let k = pts.partition_point(|p| p.0 < t);
        if k == 0 {
            return pts.first().map_or(0.0, |p| p.1);
        }
        if k == pts.len() {
            return pts[k - 1].1;
        }
        let ((t0, s0), (t1, s1)) = (pts[k - 1], pts[k]);
        if t1 > t0 {
            s0 + (s1 - s0) * (t - t0) / (t1 - t0)
        } else {
            s1
        }
    }
}

/// The deviation the height makes at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeResponse {
    /// The sample instant t_k, s.
    pub t: f64,
    /// δe_n (m) and δF_n (N).
    pub e_n: f64,
    pub f_n: f64,
    /// δṅ, m/s.
    pub v_n: f64,
}

/// The deviations of e_n and F_n at the samples t_k = k T of [t0, t_end] (T = `period`, s)
/// driven by the height h(t) (m, `height`), from rest at the first sample: at each sample the
/// model of the nearest operating point (`models`, in time order). A loop that is not stable
/// lets the deviation grow; the caller sees it as large or non-finite.
pub fn edge_response(
    models: &[EdgeModel],
    period: f64,
    t0: f64,
    t_end: f64,
    height: &dyn Fn(f64) -> f64,
) -> Vec<EdgeResponse> {
    if models.is_empty() || !(period > 0.0) {
        return Vec::new();
    }
    let first = (t0 / period).ceil() as i64;
    let last = (t_end / period).floor() as i64;
    let mut w = DVector::<f64>::zeros(SAMPLED);
    let mut next = DVector::<f64>::zeros(SAMPLED);
    let mut out = Vec::with_capacity((last - first + 1).max(0) as usize);
    let mut j = 0;
    for k in first..=last {
        let t = k as f64 * period;
        while j + 1 < models.len() && (models[j + 1].t - t).abs() <= (models[j].t - t).abs() {
            j += 1;
        }
        let m = &models[j].model;
        let (h_now, h_mid) = (height(t), height(t + 0.5 * period));
        out.push(EdgeResponse {
            t,
            e_n: m.c_e.dot(&w),
            f_n: m.c_f.dot(&w) + m.d_f * h_now,
            v_n: w[W_XD],
        });
        m.a.mul_to(&w, &mut next);
        next.axpy(h_mid, &m.b_plant, 1.0);
        next.axpy(h_now, &m.b_reading, 1.0);
        std::mem::swap(&mut w, &mut next);
    }
    out
}

/// The burrs' deviations of e_n and F_n over [t0, t_end]: [`edge_response`] to the height h, plus
/// the response to the mean of what the describing function leaves out of the plunge damper,
/// b max(v, 0) − (b/2) v = (b/2) |v|: a constant normal force F̄ = (b/2) mean|δṅ| over the
/// window, entering as the height F̄/d_f that would make it (proofs/sampled_edge_response.md).
/// The one-sided damper pushes the tool out of the stock on average; a single linearisation
/// has no such mean.
pub fn burr_response(
    models: &[EdgeModel],
    period: f64,
    t0: f64,
    t_end: f64,
    height: &dyn Fn(f64) -> f64,
) -> Vec<EdgeResponse> {
    let mut out = edge_response(models, period, t0, t_end, height);
    if out.is_empty() {
        return out;
    }
    let n = models.len() as f64;
    let b = models.iter().map(|m| m.plunge_damping).sum::<f64>() / n;
    let d_f = models.iter().map(|m| m.model.d_f).sum::<f64>() / n;
    let mean_speed = out.iter().map(|r| r.v_n.abs()).sum::<f64>() / out.len() as f64;
    let force = 0.5 * b.max(0.0) * mean_speed;
    if force > 0.0 && d_f != 0.0 {
        let lift = edge_response(models, period, t0, t_end, &|_| force / d_f);
        for (r, l) in out.iter_mut().zip(lift) {
            r.e_n += l.e_n;
            r.f_n += l.f_n;
            r.v_n += l.v_n;
        }
    }
    out
}
