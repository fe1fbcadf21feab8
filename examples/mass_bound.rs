//! What bounds the impedance's target mass from below when the force feedback is sampled
//! (proofs/sampled_force_feedback.md, docs/tuning.md): along simulation 1's path, the arm's
//! inertia along the normal Λ_nn = (J⁻ᵀ M J⁻¹)_nn, the one-axis bound M_min = Λ_nn (c + B)/
//! (c (2 − Φ)) (eq. (3) of the note, c the plunge damping so large that Φ = e^(−cT/Λ_nn) ≈ 0 and
//! M_min ≈ Λ_nn/2), and the boundary on `mass_n` the sampled analysis finds for the two-link arm
//! at 1 kHz with a one-sample delay, plunging.
//!
//! `cargo run --release --example mass_bound`

use deburr::analysis::sampled::{path_times, radius_with, ModeAt};
use deburr::analysis::stability::operating_points;
use deburr::control::Gain;
use deburr::model::contour::task_state;
use deburr::model::grinding::Branch;
use deburr::model::robot::Manipulator;
use deburr::sim::{Implementation, Noise};
use deburr::tune::boundary;
use nalgebra::Vector2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sc = deburr::scenario::load("sim1")?;
    let cl = sc.closed_loop();
    let imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None)?;
    let s0 = cl.physics_map_start();
    let times = path_times(1.0, sc.options().t_end, 10);
    let (flat, points, _) = operating_points(cl, sc.options(), sc.x0(), &times, (s0, s0 + 0.1))?;
    let mass_n = Gain {
        kind: deburr::control::Impedance::MASS,
        axis: 0,
    };
    let damping_n = cl
        .controller()
        .gains(0)
        .iter()
        .find(|g| g.0.name() == "damping_n")
        .map_or(0.0, |g| g.1);
    let at = ModeAt {
        gain_mode: 0,
        branch: Branch::PLUNGING,
    };
    println!("   t (s)   Λ_nn (kg)   1/(Λ⁻¹)_nn (kg)   half of it (kg)   boundary on mass_n (kg)   ratio");
    for op in &points {
        let q = Vector2::new(op.state[0], op.state[1]);
        let ts = task_state(cl.arm(), cl.control_map(), &q, &Vector2::zeros());
        let j_inv = ts.j.try_inverse().ok_or("singular J")?;
        let big = j_inv.transpose() * cl.arm().mass_matrix(&q) * j_inv;
        // The apparent mass along n with t free: 1/(Λ⁻¹)_nn = 1/(J M⁻¹ Jᵀ)_nn.
        let lambda = 1.0 / big.try_inverse().ok_or("singular Λ")?[(0, 0)];
        let lambda_nn = big[(0, 0)];
        let stable = |m: f64| {
            let c = flat
                .clone()
                .with_controller(flat.controller().with_gain(0, mass_n, m));
            radius_with(&c, &imp, op, at).map_or(false, |r| r < 1.0)
        };
        let found = boundary(&stable, 1e3, 1e-2, 1e-6);
        println!(
            "{:8.2} {:11.4} {:17.4} {:17.4} {:25.4} {:7.4}",
            op.t,
            lambda_nn,
            lambda,
            lambda / 2.0,
            found,
            found / (lambda / 2.0)
        );
    }
    println!("(target damping B_n = {damping_n} N·s/m)");
    Ok(())
}
