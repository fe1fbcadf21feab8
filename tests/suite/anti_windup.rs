//! The force integrators' anti-windup bleed (docs/controllers.md, "Anti-windup"): out of contact
//! ż_f = −z_f/τ instead of e_f, in contact (3.21) unchanged; with it the out-of-contact mode of a
//! P/F loop is stable, not marginal, in the continuous and the sampled analysis.

use deburr::analysis::sampled::{along_path, path_times};
use deburr::analysis::stability::Class;
use deburr::control::{Law, Measurement, Reference, SimultaneousPF};
use deburr::scenario::Scenario;
use nalgebra::Vector2;

fn law(tau: Option<f64>) -> SimultaneousPF {
    SimultaneousPF {
        kp: Vector2::new(400.0, 10.0),
        kd: Vector2::new(40.0, 6.0),
        ki: Vector2::new(0.0, 0.005),
        kf: Vector2::new(0.002, 0.0),
        kfi: Vector2::new(1e-4, 0.0),
        desired_force: Vector2::new(50.0, 35.0),
        anti_windup_time: tau,
    }
}

/// Out of contact (F_n ≤ 0) the force rates are −z_f/τ; in contact (F_n > 0) e_f = F_d − F, as
/// without it; the position integrators' rates and v are the same either way.
#[test]
fn anti_windup_bleeds_the_force_integrators_out_of_contact_only() {
    let r = Reference::<f64> {
        x: Vector2::new(0.1, 0.4),
        xd: Vector2::zeros(),
        xdd: Vector2::zeros(),
        f_d: None,
    };
    let z = [1e-4, -2e-4, 3.0, -1.5];
    let tau = 0.2;
    for (f, out) in [
        (Vector2::new(0.0, 0.0), true),
        (Vector2::new(-1e-9, 0.0), true),
        (Vector2::new(12.0, 8.0), false),
    ] {
        let m = Measurement::in_task(Vector2::new(0.1001, 0.3999), Vector2::new(1e-3, 0.0), f);
        let (v0, r0) = law(None).command(0, &r, &m, &z);
        let (v1, r1) = law(Some(tau)).command(0, &r, &m, &z);
        assert_eq!(v0, v1, "v does not depend on the bleed");
        assert_eq!(r0[..2], r1[..2], "the position integrators are untouched");
        if out {
            assert_eq!(r1[2], -z[2] / tau);
            assert_eq!(r1[3], -z[3] / tau);
            assert_eq!(r0[2], 50.0 - f[0], "without it e_f winds up");
        } else {
            assert_eq!(r1[2..], r0[2..], "in contact (3.21) unchanged");
        }
    }
}

/// Simulation 6's out-of-contact mode: marginal (λ = 0, z = 1) as the thesis' law has it, not
/// marginal with τ = 0.1 s, in the continuous verdict and along the path of the sampled loop at
/// 1 kHz with a one-sample delay; while cutting, nothing changes (sim6 never leaves contact).
#[test]
fn anti_windup_makes_the_out_of_contact_mode_stable() {
    let text = deburr::scenario::source("sim6", std::path::Path::new(""))
        .expect("built in")
        .0;
    let with = text.replacen(
        "kind = \"simultaneous\"",
        "kind = \"simultaneous\"\nanti_windup_time = 0.1",
        1,
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let class = |text: &str| {
        let sc = Scenario::from_toml(text, "sim6", &dir).expect("valid");
        let (a, _) = deburr::assess(sc.name(), sc.closed_loop(), sc.options(), sc.x0(), 5.0)
            .expect("assessed");
        let out = a
            .verdict
            .modes
            .iter()
            .find(|m| m.mode.ends_with("out_of_contact"))
            .expect("an out-of-contact mode")
            .class;
        let imp =
            deburr::sim::Implementation::new(1e-3, 1, None, deburr::sim::Noise::NONE, None, None)
                .expect("valid");
        let path = along_path(
            sc.closed_loop(),
            &imp,
            sc.options(),
            sc.x0(),
            &path_times(1.0, 10.0, 4),
        )
        .expect("along the path");
        let sampled = path
            .modes
            .iter()
            .find(|m| m.name.ends_with("out_of_contact"))
            .expect("mode")
            .class;
        (out, sampled, path.cutting)
    };
    let (c0, s0, cut0) = class(&text);
    let (c1, s1, cut1) = class(&with);
    assert_eq!(
        (c0, s0),
        (Class::Marginal, Class::Marginal),
        "the thesis' law"
    );
    assert!(c1 < Class::Marginal, "continuous with the bleed: {c1:?}");
    assert_eq!(s1, Class::Stable, "sampled with the bleed");
    assert_eq!(cut0, cut1, "cutting unchanged");
}

/// Parallel P/F's force integrator bleeds by the same rule (it is (3.21) with k_i = 0): out of
/// contact ż_f = −z_f/τ, in contact e_f = F_d − F, v the same either way; `with_anti_windup`
/// sets τ, and the law without it keeps winding up.
#[test]
fn parallel_force_integrator_bleeds_out_of_contact_only() {
    use deburr::control::Parallel;
    let par = |tau| Parallel {
        kp: Vector2::new(400.0, 400.0),
        kd: Vector2::new(40.0, 40.0),
        kf: Vector2::new(1e-5, 0.0),
        ki: Vector2::new(1e-4, 0.0),
        desired_force: Vector2::new(49.0, 34.3),
        anti_windup_time: tau,
    };
    let r = Reference::<f64> {
        x: Vector2::new(0.1, 0.4),
        xd: Vector2::zeros(),
        xdd: Vector2::zeros(),
        f_d: None,
    };
    let z = [0.0, 0.0, 2.0, -1.0];
    let tau = 0.1;
    assert_eq!(par(None).with_anti_windup(tau), Some(par(Some(tau))));
    for (f, out) in [
        (Vector2::new(0.0, 0.0), true),
        (Vector2::new(30.0, 20.0), false),
    ] {
        let m = Measurement::in_task(Vector2::new(0.1001, 0.3999), Vector2::zeros(), f);
        let (v0, r0) = par(None).command(0, &r, &m, &z);
        let (v1, r1) = par(Some(tau)).command(0, &r, &m, &z);
        assert_eq!(v0, v1);
        if out {
            assert_eq!(r1[2..], [-z[2] / tau, -z[3] / tau]);
            assert_eq!(r0[2..], [49.0, 34.3]);
        } else {
            assert_eq!(r1[2..], [49.0 - 30.0, 34.3 - 20.0]);
            assert_eq!(r1, r0);
        }
    }
}
