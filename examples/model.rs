//! The model, evaluated directly: the Berkeley SCARA's mass matrix and tool point at one joint
//! state, and the grinding force of eq. (2.17) at one depth of cut, on f64 and on dual numbers
//! (which give the force's exact derivative, the linearised impedance of (2.19)–(2.21)).
//!
//! `cargo run --release --example model`

use deburr::model::grinding::{force, GrindingParams, KGF};
use deburr::model::robot::{Manipulator, Scara};
use nalgebra::Vector2;
use num_dual::Dual64;

fn main() {
    let arm = Scara::berkeley();
    let q = Vector2::new(0.3, 1.2); // rad
    let m = arm.mass_matrix(&q); // kg·m², eq. (2.2)
    let y = arm.forward_kinematics(&q); // m, base frame
    println!("q = ({}, {}) rad", q[0], q[1]);
    println!("tool point Y = ({:.4}, {:.4}) m", y[0], y[1]);
    println!(
        "M(q) = [[{:.4}, {:.4}], [{:.4}, {:.4}]] kg·m²",
        m[(0, 0)],
        m[(0, 1)],
        m[(1, 0)],
        m[(1, 1)]
    );

    let p = GrindingParams::thesis();
    let (d, v_n, v_t) = (0.5e-3, 0.0, 0.01); // m, m/s, m/s
    let f = force(&p, d, v_n, v_t);
    println!(
        "F at d = 0.5 mm, v_t = 10 mm/s: F_n = {:.3} N ({:.3} kgf), F_t = {:.3} N",
        f[0],
        f[0] / KGF,
        f[1]
    );
    // ∂F_n/∂d by a dual number: the contact stiffness k_d^e of (2.19), N/m.
    let fd = force(
        &p,
        Dual64::from_re(d).derivative(),
        Dual64::from_re(v_n),
        Dual64::from_re(v_t),
    );
    println!("∂F_n/∂d = {:.4e} N/m (exact, by dual numbers)", fd[0].eps);
    assert!(
        (fd[0].re - f[0]).abs() <= 1e-12 * f[0],
        "the same force on both scalar types"
    );
}
