//! An independent rigid-body model of the two-link arm: M(q) summed body by body from each
//! body's linear and angular Jacobians, C from Christoffel symbols of M by dual numbers. It uses
//! none of the model's p1, p2, p3 or its closed-form C.

use nalgebra::{Matrix2, RowVector2, Vector2};
use num_dual::DualSVec64;

use deburr::model::robot::ScaraParams;
use deburr::model::Scalar;

/// One rigid body: mass (kg), inertia about its centre (kg·m²), which link carries its centre
/// (1 or 2), the centre's distance along that link (m), and whether it turns with link 1 or
/// with link 2's absolute angle.
struct Body {
    mass: f64,
    inertia: f64,
    link: u8,
    r: f64,
    turns_with_link2: bool,
}

fn bodies(p: &ScaraParams) -> Vec<Body> {
    let (i, m, l) = (&p.inertia, &p.mass, &p.length);
    vec![
        Body {
            mass: m.m1,
            inertia: i.i1,
            link: 1,
            r: 0.0,
            turns_with_link2: false,
        },
        Body {
            mass: m.m2,
            inertia: i.i2,
            link: 1,
            r: l.l1c,
            turns_with_link2: false,
        },
        Body {
            mass: m.m3,
            inertia: i.i3c,
            link: 1,
            r: l.l1,
            turns_with_link2: false,
        },
        Body {
            mass: 0.0,
            inertia: i.i3,
            link: 1,
            r: l.l1,
            turns_with_link2: true,
        },
        Body {
            mass: m.m4,
            inertia: i.i4,
            link: 2,
            r: l.l2c,
            turns_with_link2: true,
        },
        Body {
            mass: m.mp,
            inertia: i.ip,
            link: 2,
            r: l.l2,
            turns_with_link2: true,
        },
    ]
}

/// Linear velocity Jacobian of a body's centre.
fn linear_jacobian<T: Scalar>(p: &ScaraParams, b: &Body, q: &Vector2<T>) -> Matrix2<T> {
    let l1: T = nalgebra::convert(p.length.l1);
    let r: T = nalgebra::convert(b.r);
    let q12 = q[0] + q[1];
    match b.link {
        1 => Matrix2::new(-r * q[0].sin(), T::zero(), r * q[0].cos(), T::zero()),
        _ => Matrix2::new(
            -l1 * q[0].sin() - r * q12.sin(),
            -r * q12.sin(),
            l1 * q[0].cos() + r * q12.cos(),
            r * q12.cos(),
        ),
    }
}

/// M(q) = Σ m_i J_viᵀ J_vi + I_i J_ωiᵀ J_ωi.
pub fn mass_matrix<T: Scalar>(p: &ScaraParams, q: &Vector2<T>) -> Matrix2<T> {
    let mut m = Matrix2::zeros();
    for b in bodies(p) {
        let jv = linear_jacobian(p, &b, q);
        let jw = if b.turns_with_link2 {
            RowVector2::new(T::one(), T::one())
        } else {
            RowVector2::new(T::one(), T::zero())
        };
        let mass: T = nalgebra::convert(b.mass);
        let inertia: T = nalgebra::convert(b.inertia);
        m += jv.transpose() * jv * mass + jw.transpose() * jw * inertia;
    }
    m
}

/// ∂M/∂q_k, k = 0, 1, exactly, by dual numbers.
pub fn mass_matrix_gradient(p: &ScaraParams, q: &Vector2<f64>) -> [Matrix2<f64>; 2] {
    let qd = Vector2::new(
        DualSVec64::<2>::from_re(q[0]).derivative(0),
        DualSVec64::<2>::from_re(q[1]).derivative(1),
    );
    let m = mass_matrix(p, &qd);
    let grad = |k: usize| m.map(|e| e.eps.unwrap_generic(nalgebra::U2, nalgebra::U1)[k]);
    [grad(0), grad(1)]
}

/// C(q, q̇) with c_kj = Σ_i ½ (∂m_kj/∂q_i + ∂m_ki/∂q_j − ∂m_ij/∂q_k) q̇_i.
pub fn coriolis(p: &ScaraParams, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    let dm = mass_matrix_gradient(p, q);
    Matrix2::from_fn(|k, j| {
        (0..2)
            .map(|i| 0.5 * (dm[i][(k, j)] + dm[j][(k, i)] - dm[k][(i, j)]) * qd[i])
            .sum()
    })
}

/// Position of the tool (the payload's centre), m.
pub fn tool_position(p: &ScaraParams, q: &Vector2<f64>) -> Vector2<f64> {
    let (l1, l2) = (p.length.l1, p.length.l2);
    Vector2::new(
        l1 * q[0].cos() + l2 * (q[0] + q[1]).cos(),
        l1 * q[0].sin() + l2 * (q[0] + q[1]).sin(),
    )
}

/// J_c of the tool by dual numbers on [`tool_position`]'s formula.
pub fn tool_jacobian(p: &ScaraParams, q: &Vector2<f64>) -> Matrix2<f64> {
    let (_, j) = num_dual::jacobian(
        |v: Vector2<DualSVec64<2>>| {
            use num_dual::DualNum;
            let (l1, l2) = (p.length.l1, p.length.l2);
            let q12 = v[0] + v[1];
            Vector2::new(
                v[0].cos() * l1 + q12.cos() * l2,
                v[0].sin() * l1 + q12.sin() * l2,
            )
        },
        q,
    );
    j
}

/// J̇_c q̇ of the tool: d/dt of the payload body's linear Jacobian along q + q̇ t, times q̇.
pub fn tool_jdot_qd(p: &ScaraParams, q: &Vector2<f64>, qd: &Vector2<f64>) -> Vector2<f64> {
    let payload = bodies(p).pop().unwrap();
    let t = num_dual::Dual64::from_re(0.0).derivative();
    let qt = Vector2::new(t * qd[0] + q[0], t * qd[1] + q[1]);
    let j = linear_jacobian(p, &payload, &qt);
    j.map(|e| e.eps) * qd
}
