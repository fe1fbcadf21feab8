//! Geometry for pictures: points of the reference frame from task coordinates, the rough edge
//! and the edge as left after grinding.

use nalgebra::Vector2;

use crate::model::contour::{tangent_of_normal, Contour, TaskMap};
use crate::sim::{ClosedLoop, Trace};

/// The reference-frame point at normal coordinate n and position s along the edge, in the
/// closed loop's true contact coordinates (straight edge: (s, n); ellipse: P(θ(s)) + n N̂).
pub fn reference_point(cl: &ClosedLoop, n: f64, s: f64) -> Vector2<f64> {
    match &cl.physics_map {
        Contour::EllipseNormal(m) => {
            let th = m.theta_at_arc_length(s);
            m.ellipse.point(th) + m.ellipse.normal(th) * n
        }
        _ => Vector2::new(s, n),
    }
}

/// The task frame (n̂, t̂) of the true geometry at Y.
pub fn frame_at(cl: &ClosedLoop, y: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
    let (n, _) = cl.physics_map.frame(y);
    (n, tangent_of_normal(&n))
}

/// Profiles along the edge on a uniform grid of s: the rough edge's surface n_e(s), and the
/// surface after grinding max(n_e, deepest tool position at s), both in m.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeProfiles {
    pub s: Vec<f64>,
    pub rough: Vec<f64>,
    pub ground: Vec<f64>,
}

/// The edge profiles over the s-range the tool covered, on cells of `ds` (m), from the trace
/// up to time `until` (s).
pub fn edge_profiles(cl: &ClosedLoop, trace: &Trace, ds: f64, until: f64) -> EdgeProfiles {
    let pts: Vec<(f64, f64)> = trace
        .samples
        .iter()
        .filter(|p| p.t <= until)
        .map(|p| {
            let x = cl.physics_map.task_coords(&Vector2::new(p.x, p.y));
            (x[1], x[0])
        })
        .collect();
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (s, _)| {
            (a.min(*s), b.max(*s))
        });
    let full = trace
        .samples
        .iter()
        .map(|p| cl.physics_map.task_coords(&Vector2::new(p.x, p.y))[1]);
    let (flo, fhi) = full.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
        (a.min(s), b.max(s))
    });
    let (lo, hi) = if lo.is_finite() {
        (flo.min(lo), fhi.max(hi))
    } else {
        (flo, fhi)
    };
    let n = (((hi - lo) / ds).ceil() as usize).max(1) + 1;
    let s: Vec<f64> = (0..n).map(|i| lo + i as f64 * ds).collect();
    let rough: Vec<f64> = s
        .iter()
        .map(|&si| cl.edge.surface(cl.n_contour, si))
        .collect();
    let mut deepest = vec![f64::NEG_INFINITY; n];
    for (si, ni) in pts {
        let k = (((si - lo) / ds).round() as usize).min(n - 1);
        deepest[k] = deepest[k].max(ni);
    }
    let ground = rough.iter().zip(&deepest).map(|(r, d)| r.max(*d)).collect();
    EdgeProfiles { s, rough, ground }
}
