//! Robust stability of the sampled loop over a box of model error and process parameter: a
//! common discrete Lyapunov function over the box's vertices (clarabel's PSD cone), verified
//! exactly at each vertex and, as evidence between them, at interior grid points
//! (proofs/sampled_data.md).

use nalgebra::DMatrix;
use serde::Serialize;

use super::common::{common_certificate, verifies, CommonOutcome};
use super::layout::ModeAt;
use super::limits::{is_stable, kept_discrete};
use super::poles::spectral_radius;
use crate::analysis::stability::{grid_operating_point, OperatingPoint, OperatingPointSpec};
use crate::model::grinding::Branch;
use crate::sim::{ClosedLoop, Implementation};

/// The box: p̂ = (1 + ε) p for ε ∈ [−e, e] (uniform over p̂1…p̂3) and Λm ∈ [Λm/f, Λm f].
#[derive(Debug, Clone, Serialize)]
pub struct RobustBox {
    pub mode: String,
    pub model_error: f64,
    pub lambda_factor: f64,
    /// max |z| at the four vertices (ε, Λm): (−, /f), (+, /f), (−, ×f), (+, ×f); NaN where the
    /// operating point could not be found.
    pub vertex_radii: Vec<f64>,
    /// A common P over the vertices was found and verified exactly at every vertex.
    pub common_verified: bool,
    /// Points of the 3 × 3 grid (ε ∈ {−e, 0, e} × Λm ∈ {/f, 1, ×f}) where the common P's decrease
    /// was verified exactly, of those evaluated.
    pub grid_verified: usize,
    pub grid_points: usize,
    pub note: String,
}

/// The robust box of the implementation `imp` of the loop `cl` (the scenario's, not flattened)
/// on the contact branch `branch` in gain mode `spec.gain_mode`: each Λm's operating point is
/// re-solved (the continuous flat-edge run, as the robustness maps), each ε changes the inner
/// loop's model. What a verified common P proves: every A_d in the convex hull of the four vertex
/// matrices is Schur-stable with the one quadratic function (A ↦ AᵀPA is matrix-convex), and so is
/// any switching among them. What it does not: A_d(ε, Λm) is not affine in (ε, Λm), so a point
/// inside the box need not lie in that hull; the 3 × 3 grid checks some, as evidence only.
pub fn robust_box(
    cl: &ClosedLoop,
    imp: &Implementation,
    spec: &OperatingPointSpec<'_>,
    branch: (&str, Branch),
    model_error: f64,
    lambda_factor: f64,
) -> RobustBox {
    let ops = box_operating_points(cl, spec, lambda_factor);
    robust_box_at(
        cl,
        imp,
        &ops,
        spec.gain_mode,
        branch,
        model_error,
        lambda_factor,
    )
}

/// The operating points of the box's Λm values (Λm/f, Λm, Λm f), each re-solved on the ideal
/// continuous loop, or `None` where the run fails.
pub fn box_operating_points(
    cl: &ClosedLoop,
    spec: &OperatingPointSpec<'_>,
    lambda_factor: f64,
) -> Vec<Option<(ClosedLoop, OperatingPoint)>> {
    let mut ideal = cl.clone();
    ideal.implementation = None;
    [1.0 / lambda_factor, 1.0, lambda_factor]
        .iter()
        .map(|&f| {
            let mut c = ideal.clone();
            c.grinding.removal_parameter *= f;
            grid_operating_point(&c, spec).ok()
        })
        .collect()
}

/// [`robust_box`] at operating points already solved by [`box_operating_points`].
pub fn robust_box_at(
    cl: &ClosedLoop,
    imp: &Implementation,
    ops: &[Option<(ClosedLoop, OperatingPoint)>],
    gain_mode: usize,
    branch: (&str, Branch),
    model_error: f64,
    lambda_factor: f64,
) -> RobustBox {
    let errors = [-model_error, 0.0, model_error];
    // A_d on its kept states at (ε, Λm), or None.
    let mut grid: Vec<Vec<Option<DMatrix<f64>>>> = vec![vec![None; 3]; 3];
    for (il, found) in ops.iter().enumerate().take(3) {
        let Some((flat, op)) = found else {
            continue;
        };
        for (ie, &e) in errors.iter().enumerate() {
            let mut trial = imp.clone();
            trial.model = match cl.arm.perturbed([e; 3], 0.0, 0.0) {
                Ok(m) => Some(m),
                Err(_) => continue,
            };
            let at = ModeAt {
                gain_mode,
                branch: branch.1,
            };
            grid[il][ie] = kept_discrete(flat, &trial, op, at).ok();
        }
    }
    robust_over_grid(branch.0.to_string(), model_error, lambda_factor, &grid)
}

/// The robust-box verdict of a 3 × 3 grid of kept A_d, `grid[Λm][ε]` with the nominal at
/// [1][1] and the vertices at the corners (`None` where a point failed): a common P over the
/// four vertices by the SDP, verified exactly at each and checked at the grid's other points.
pub fn robust_over_grid(
    mode: String,
    model_error: f64,
    lambda_factor: f64,
    grid: &[Vec<Option<DMatrix<f64>>>],
) -> RobustBox {
    let corners = [(0, 0), (0, 2), (2, 0), (2, 2)];
    let vertex: Vec<Option<&DMatrix<f64>>> =
        corners.iter().map(|&(l, e)| grid[l][e].as_ref()).collect();
    let vertex_radii: Vec<f64> = vertex
        .iter()
        .map(|a| a.map_or(f64::NAN, spectral_radius))
        .collect();
    let mut out = RobustBox {
        mode,
        model_error,
        lambda_factor,
        vertex_radii: vertex_radii.clone(),
        common_verified: false,
        grid_verified: 0,
        grid_points: grid.iter().flatten().filter(|a| a.is_some()).count(),
        note: String::new(),
    };
    if vertex.iter().any(|a| a.is_none()) {
        out.note = "an operating point or linearisation at a vertex failed".into();
        return out;
    }
    let mats: Vec<DMatrix<f64>> = vertex.iter().map(|a| (*a.unwrap()).clone()).collect();
    if mats.iter().any(|a| a.nrows() != mats[0].nrows()) {
        out.note = "the vertices keep different states".into();
        return out;
    }
    if let Some(k) = vertex_radii.iter().position(|r| !is_stable(*r)) {
        out.note = format!(
            "vertex {} is unstable (max |z| = {:.6}): no common function can exist",
            k + 1,
            vertex_radii[k]
        );
        return out;
    }
    let nominal = grid[1][1].as_ref().unwrap_or(&mats[0]);
    let (pr, at_vertex) = match common_certificate(nominal, &mats) {
        CommonOutcome::Verified(p) => {
            let n = mats.len();
            (p, vec![true; n])
        }
        CommonOutcome::NotVerified(p, at) => (p, at),
        CommonOutcome::Infeasible => {
            let closest = vertex_radii.iter().fold(0.0f64, |m, r| m.max(*r));
            out.note = if 1.0 - closest < 1e-4 {
                format!(
                    "the SDP reports no common quadratic Lyapunov function over the vertices; \
                     a vertex's spectral radius is {closest:.6}, within 1e-4 of the unit circle, \
                     where the SDP is ill-conditioned, and this is numerical evidence, not proof: each \
                     vertex is stable, robust stability over the box is not shown"
                )
            } else {
                "no common quadratic Lyapunov function over the vertices (SDP infeasible): \
                 each vertex is stable, robust stability over the box is not shown"
                    .into()
            };
            return out;
        }
        other => {
            out.note = other.describe();
            return out;
        }
    };
    out.common_verified = !at_vertex.contains(&false);
    // The vertices are grid points: counted from the check above, not checked twice.
    let interior = (0..3)
        .flat_map(|l| (0..3).map(move |e| (l, e)))
        .filter(|le| !corners.contains(le))
        .filter_map(|(l, e)| grid[l][e].as_ref())
        .filter(|a| verifies(&pr, a))
        .count();
    out.grid_verified = interior + at_vertex.iter().filter(|&&v| v).count();
    out.note = if out.common_verified {
        format!(
            "a common P verified exactly at the 4 vertices: every A_d in their convex hull, and any \
             switching among them, is stable; it also verifies at {} of the {} grid points (the \
             true A_d(ε, Λm) is not affine, so between grid points this is evidence, not proof)",
            out.grid_verified, out.grid_points
        )
    } else {
        "the SDP's P does not verify exactly at every vertex".into()
    };
    out
}
