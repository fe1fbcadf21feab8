//! `deburr model`: its JSON against an independent rigid-body model, its table, its errors.

use crate::common;

use std::process::Command;

use common::rigid_body;
use common::strategies::{joint_angles, joint_rates};
use common::{assert_rel, m2, v2};
use deburr::model::robot::ScaraParams;
use nalgebra::Vector2;
use proptest::prelude::*;
use serde_json::Value;

fn deburr(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(args)
        .output()
        .expect("runs")
}

fn nums(v: &Value) -> Vec<f64> {
    common::reference::flat(v)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// `deburr model --json` agrees with the independent rigid-body model (tests/suite/common/
    /// rigid_body.rs) to 1e-12 relative at random states, for every field docs/conventions.md names.
    #[test]
    fn model_json_matches_independent_rigid_body(q in joint_angles(), qd in joint_rates()) {
        let out = deburr(&["model", &format!("--q={},{}", q[0], q[1]), &format!("--qd={},{}", qd[0], qd[1]), "--json"]);
        prop_assert!(out.status.success());
        let j: Value = serde_json::from_slice(&out.stdout).unwrap();
        let p = ScaraParams::berkeley();
        let c = rigid_body::coriolis(&p, &q, &qd);
        assert_rel(&nums(&j["position"]), &v2(&rigid_body::tool_position(&p, &q)), 1e-12, 0.0, "position");
        assert_rel(&nums(&j["jacobian"]), &m2(&rigid_body::tool_jacobian(&p, &q)), 1e-12, 0.0, "jacobian");
        assert_rel(&nums(&j["jdot_qd"]), &v2(&rigid_body::tool_jdot_qd(&p, &q, &qd)), 1e-12, 1e-12, "jdot_qd");
        assert_rel(&nums(&j["mass_matrix"]), &m2(&rigid_body::mass_matrix(&p, &q)), 1e-12, 0.0, "mass_matrix");
        assert_rel(&nums(&j["coriolis"]), &m2(&c), 1e-12, 1e-12, "coriolis");
        assert_rel(&nums(&j["coriolis_qd"]), &v2(&(c * qd)), 1e-12, 1e-12, "coriolis_qd");
    }
}

/// Negative values are accepted with `=` and as a separate word.
#[test]
fn negative_values_are_accepted() {
    for args in [
        vec!["model", "--q=-0.3,1.2", "--json"],
        vec!["model", "--q", "-0.3,1.2", "--qd", "-1,-2", "--json"],
    ] {
        let out = deburr(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let j: Value = serde_json::from_slice(&out.stdout).unwrap();
        let y = nums(&j["position"]);
        let q = Vector2::new(-0.3, 1.2);
        assert_rel(
            &y,
            &v2(&rigid_body::tool_position(&ScaraParams::berkeley(), &q)),
            1e-15,
            0.0,
            "position",
        );
    }
}

/// Without --json, a readable table with units.
#[test]
fn table_has_units() {
    let out = deburr(&["model", "--q=0.708,1.6704", "--qd=-0.3,1.2"]);
    let s = String::from_utf8(out.stdout).unwrap();
    for want in ["position", "m/rad", "kg·m²", "N·m", "J̇_c q̇"] {
        assert!(s.contains(want), "missing {want:?} in\n{s}");
    }
}

/// Bad input exits with status 2 and a message naming the field, the value and the rule.
#[test]
fn bad_input_is_reported() {
    let out = deburr(&["model", "--q=1"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(
        e.contains("--q") && e.contains("[1.0]") && e.contains("two"),
        "{e}"
    );
    let out = deburr(&["model", "--q=1,inf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("finite"));
    let out = deburr(&["model", "--q=1,x"]);
    assert_eq!(out.status.code(), Some(2));
    let dir = std::env::temp_dir().join(format!("deburr-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("robot.toml");
    std::fs::write(
        &bad,
        deburr::model::robot::BERKELEY_SCARA_TOML.replace("l2 = 0.24", "l2 = 0.0"),
    )
    .unwrap();
    let out = deburr(&["model", "--q=1,1", "--robot", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(e.contains("length.l2") && e.contains("> 0"), "{e}");
    assert!(out.stdout.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}
