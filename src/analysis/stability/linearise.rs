//! The operating point and the exact Jacobian A = ∂f/∂x of the closed loop there.

use nalgebra::DMatrix;
use num_dual::DualSVec64;

use crate::model::edge::Edge;
use crate::model::grinding::Branch;
use crate::sim::{simulate, ClosedLoop, SimError, SolverOptions, IMPULSE, Q, QD, STATES, Z};

/// Names of the states of the task-space linearisation (the impulses are outputs only): X, Ẋ
/// and the controller's integrator states ([`crate::control::Law::STATES`]).
pub fn state_names(cl: &ClosedLoop) -> [&'static str; IMPULSE] {
    let z = cl.controller.states();
    let mut names = ["n", "t", "n_dot", "t_dot", "", "", "", ""];
    for (name, s) in names[Z..].iter_mut().zip(z) {
        *name = s.name;
    }
    names
}

/// Where the closed loop is linearised.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OperatingPoint {
    /// Time, s.
    pub t: f64,
    /// The state [q, q̇, z] there.
    pub state: Vec<f64>,
    /// The flat edge used: the cut layer plus the burrs' mean height, m.
    pub edge_layer: f64,
    /// Depth of cut d0 (m), speeds v_n, v_t (m/s) and forces (N) at the point.
    pub depth: f64,
    pub v_n: f64,
    pub v_t: f64,
    pub f_n: f64,
    pub f_t: f64,
    /// How it was found.
    pub definition: String,
}

/// The scenario's closed loop with its burrs replaced by their mean height along the path; an
/// error if that layer is not a valid edge (a mean that is not finite).
pub fn flat_edge(cl: &ClosedLoop, s_range: (f64, f64)) -> Result<ClosedLoop, SimError> {
    let n = 20_000;
    let mean = (0..n)
        .map(|i| {
            cl.edge
                .burr(s_range.0 + (i as f64 + 0.5) * (s_range.1 - s_range.0) / n as f64)
        })
        .sum::<f64>()
        / n as f64;
    let mut flat = cl.clone();
    flat.edge = Edge::new(cl.edge.cut_layer + mean, vec![]).map_err(|e| SimError::Setup {
        message: format!("the flat edge of the operating point: {e}"),
    })?;
    Ok(flat)
}

/// The operating point: the state at time `t` of the run on the flat edge (the burrs as their
/// mean height), in gain mode `mode`.
pub fn operating_point(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    t: f64,
    s_range: (f64, f64),
) -> Result<(ClosedLoop, OperatingPoint), SimError> {
    let flat = flat_edge(cl, s_range)?;
    let mut o = *opts;
    o.t_end = t;
    let (trace, _) = simulate(&flat, &o, x0, &mut |_| {})?;
    let last = trace.samples.last().ok_or_else(|| SimError::Setup {
        message: format!("the run to the operating point at t = {t} s output no sample"),
    })?;
    let op = point_of(&flat, last);
    Ok((flat, op))
}

/// The operating points along the path: the states of one run on the flat edge (as
/// [`operating_point`]) at the output samples nearest each of `times` (s, ascending, within the
/// run), each frozen at its instant; with the flat-edge loop and the run's trace.
pub fn operating_points(
    cl: &ClosedLoop,
    opts: &SolverOptions,
    x0: [f64; STATES],
    times: &[f64],
    s_range: (f64, f64),
) -> Result<(ClosedLoop, Vec<OperatingPoint>, crate::sim::Trace), SimError> {
    let flat = flat_edge(cl, s_range)?;
    let mut o = *opts;
    o.t_end = times.iter().copied().fold(0.0, f64::max);
    let (trace, _) = simulate(&flat, &o, x0, &mut |_| {})?;
    let samples = &trace.samples;
    if samples.is_empty() {
        return Err(SimError::Setup {
            message: format!(
                "the run to the operating points up to t = {} s output no sample",
                o.t_end
            ),
        });
    }
    let points = times
        .iter()
        .filter_map(|&t| trace.nearest(t))
        .map(|sample| point_of(&flat, sample))
        .collect();
    Ok((flat, points, trace))
}

/// The operating point of the flat-edge run `flat` at its output sample `s`.
fn point_of(flat: &ClosedLoop, s: &crate::sim::Sample) -> OperatingPoint {
    let mut state = vec![0.0; IMPULSE];
    state[Q..QD].copy_from_slice(&s.q);
    state[QD..Z].copy_from_slice(&s.qd);
    state[Z..].copy_from_slice(&s.z);
    OperatingPoint {
        t: s.t,
        state,
        edge_layer: flat.edge.cut_layer,
        depth: s.depth,
        v_n: s.v_n,
        v_t: s.v_t,
        f_n: s.f_n,
        f_t: s.f_t,
        definition: format!(
            "the simulated state at t = {:.3} s of the scenario run on a flat edge at \
             h_c + mean burr height = {:.4} mm (the burrs taken as a disturbance), frozen at \
             that instant",
            s.t,
            flat.edge.cut_layer * 1e3
        ),
    }
}

/// A linear model of one mode: ẋ = A x on the kept states.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// The full 8 × 8 Jacobian.
    pub full: DMatrix<f64>,
    /// The states kept (those that influence the others).
    pub kept: Vec<usize>,
    /// A on the kept states.
    pub a: DMatrix<f64>,
    /// The names of the full model's states ([`state_names`]).
    pub names: [&'static str; IMPULSE],
}

/// The closed loop in the controller's task coordinates, ξ = [X, Ẋ, z] ↦ [Ẋ, Ẍ, ż], through
/// [`ClosedLoop::rhs`]: q(X) by Newton's method on L_ct(L(q)) = X from the operating point's q
/// (8 steps; for dual numbers the first already carries the exact derivative), q̇ = J⁻¹ Ẋ, and
/// Ẍ = J q̈ + J̇ q̇ from the simulator's q̈, evaluated as `at` says (the controller's mode, the
/// force law held on a contact mode's branch).
pub fn task_rhs<T: crate::model::Scalar>(
    cl: &ClosedLoop,
    op: &OperatingPoint,
    xi: &[T; IMPULSE],
    at: &crate::sim::Eval<T>,
) -> Result<[T; IMPULSE], crate::sim::RhsError> {
    task_rhs_port(cl, op, xi, at).map(|(f, _)| f)
}

/// [`task_rhs`] with the contact port: the input u = F_env (N) of `at` (`at.f_env`), a force the
/// environment exerts on the tool in the controller's frame (n̂, t̂), and
/// the output y = [n̂·Ẏ, t̂·Ẏ] (m/s), the tool's velocity resolved in that frame, so that u·y is
/// the power (W) flowing into the manipulator at the port.
pub fn task_rhs_port<T: crate::model::Scalar>(
    cl: &ClosedLoop,
    op: &OperatingPoint,
    xi: &[T; IMPULSE],
    at: &crate::sim::Eval<T>,
) -> Result<([T; IMPULSE], [T; 2]), crate::sim::RhsError> {
    use crate::model::contour::{task_state, TaskMap};
    use nalgebra::Vector2;
    let x = Vector2::new(xi[0], xi[1]);
    let xd = Vector2::new(xi[2], xi[3]);
    let (q, qd) = joint_state(cl, [op.state[0], op.state[1]], &x, &xd)?;
    let mut state = [T::zero(); STATES];
    state[0] = q[0];
    state[1] = q[1];
    state[2] = qd[0];
    state[3] = qd[1];
    state[Z..IMPULSE].copy_from_slice(&xi[Z..IMPULSE]);
    let (dx, _) = cl.rhs_at(op.t, &state, at)?;
    let st = task_state(&cl.arm, &cl.control_map, &q, &qd);
    let xdd = st.j * Vector2::new(dx[2], dx[3]) + st.jdot * qd;
    let mut f = [T::zero(); IMPULSE];
    f[0] = xd[0];
    f[1] = xd[1];
    f[2] = xdd[0];
    f[3] = xdd[1];
    f[Z..IMPULSE].copy_from_slice(&dx[Z..IMPULSE]);
    let (n_hat, t_hat) = cl.control_map.frame(&st.y);
    Ok((f, [n_hat.dot(&st.yd), t_hat.dot(&st.yd)]))
}

/// The joint state (q, q̇) of the task state (X, Ẋ) in the controller's coordinates: q by
/// Newton's method on L_ct(L(q)) = X from `q0` (8 steps; for dual numbers the first already
/// carries the exact derivative), q̇ = J⁻¹ Ẋ (rad, rad/s).
pub fn joint_state<T: crate::model::Scalar>(
    cl: &ClosedLoop,
    q0: [f64; 2],
    x: &nalgebra::Vector2<T>,
    xd: &nalgebra::Vector2<T>,
) -> Result<(nalgebra::Vector2<T>, nalgebra::Vector2<T>), crate::sim::RhsError> {
    use crate::model::contour::TaskMap;
    use crate::model::robot::Manipulator;
    use crate::model::scalar::c;
    let mut q = nalgebra::Vector2::new(c::<T>(q0[0]), c::<T>(q0[1]));
    for _ in 0..8 {
        let y = cl.arm.forward_kinematics(&q);
        let j = cl.control_map.jacobian(&y) * cl.arm.jacobian(&q);
        let r = cl.control_map.task_coords(&y) - x;
        let step = j
            .try_inverse()
            .ok_or(crate::sim::RhsError::SingularJacobian)?
            * r;
        q -= step;
    }
    let y = cl.arm.forward_kinematics(&q);
    let j = cl.control_map.jacobian(&y) * cl.arm.jacobian(&q);
    let qd = j
        .try_inverse()
        .ok_or(crate::sim::RhsError::SingularJacobian)?
        * xd;
    Ok((q, qd))
}

/// The operating point in task coordinates, ξ* = [X*, Ẋ*, z*].
pub fn task_point(cl: &ClosedLoop, op: &OperatingPoint) -> [f64; IMPULSE] {
    use crate::model::contour::task_state;
    use nalgebra::Vector2;
    let q = Vector2::new(op.state[0], op.state[1]);
    let qd = Vector2::new(op.state[2], op.state[3]);
    let st = task_state(&cl.arm, &cl.control_map, &q, &qd);
    let mut xi = [0.0; IMPULSE];
    xi[0] = st.x[0];
    xi[1] = st.x[1];
    xi[2] = st.xd[0];
    xi[3] = st.xd[1];
    xi[Z..].copy_from_slice(&op.state[Z..IMPULSE]);
    xi
}

/// A = ∂f/∂ξ of the closed loop in task coordinates at the operating point, the force law held
/// on `branch` and the controller in gain mode `mode`, by dual numbers through [`task_rhs`].
pub fn linearise(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    branch: Branch,
    mode: usize,
) -> Result<LinearModel, crate::sim::RhsError> {
    let cl = flat;
    let xi0 = task_point(cl, op);
    let xi: [DualSVec64<IMPULSE>; IMPULSE] =
        std::array::from_fn(|i| DualSVec64::from_re(xi0[i]).derivative(i));
    let dx = task_rhs(cl, op, &xi, &crate::sim::Eval::on_branch(mode, branch))?;
    let full = DMatrix::from_fn(IMPULSE, IMPULSE, |i, j| {
        dx[i]
            .eps
            .unwrap_generic(nalgebra::Const::<IMPULSE>, nalgebra::U1)[j]
    });
    let kept = reduce(&full);
    let a = DMatrix::from_fn(kept.len(), kept.len(), |i, j| full[(kept[i], kept[j])]);
    Ok(LinearModel {
        full,
        kept,
        a,
        names: state_names(flat),
    })
}

/// The states that matter: drop, repeatedly, a state that no other kept state depends on and
/// whose own rate does not depend on itself (an integrator of an error that no gain feeds back,
/// an eigenvalue 0 that is neither controllable nor observable in the loop).
pub fn reduce(a: &DMatrix<f64>) -> Vec<usize> {
    let mut kept: Vec<usize> = (0..a.nrows()).collect();
    loop {
        let drop = kept
            .iter()
            .copied()
            .find(|&j| j >= 4 && kept.iter().all(|&i| a[(i, j)] == 0.0));
        match drop {
            Some(j) => kept.retain(|&k| k != j),
            None => return kept,
        }
    }
}
