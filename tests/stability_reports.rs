//! The committed stability reports (docs/stability/simN_stability.json, written by
//! `deburr analyze all --maps --out docs/stability --certificates proofs/certificates`) are what the
//! code computes now: for each thesis scenario a fresh assessment (without the robustness maps,
//! which take minutes) agrees with the committed JSON, and every certificate it finds is
//! committed in proofs/certificates/.

use deburr::analysis::stability::assess;
use deburr::scenario;
use serde_json::Value;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * scale.max(a.abs()).max(1e-300)
}

#[test]
fn committed_reports_match_a_fresh_analysis() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in scenario::THESIS_SCENARIOS {
        let path = root.join(format!("docs/stability/{name}_stability.json"));
        let committed: Value = serde_json::from_str(
            &std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )
        .unwrap();
        let sc = scenario::load(name).unwrap();
        let (a, certs) = assess(name, &sc.closed_loop, &sc.options, sc.x0, 5.0).unwrap();
        let fresh = serde_json::to_value(&a).unwrap();
        for key in ["depth", "v_n", "v_t", "f_n", "f_t"] {
            let (x, y) = (
                fresh["operating_point"][key].as_f64().unwrap(),
                committed["operating_point"][key].as_f64().unwrap(),
            );
            assert!(close(x, y, 0.0), "{name} operating point {key}: {x} vs {y}");
        }
        let (fm, cm) = (
            fresh["modes"].as_array().unwrap(),
            committed["modes"].as_array().unwrap(),
        );
        assert_eq!(fm.len(), cm.len(), "{name}: modes");
        for (f, c) in fm.iter().zip(cm) {
            assert_eq!(f["name"], c["name"]);
            assert_eq!(f["stable"], c["stable"], "{name}/{}", f["name"]);
            let ev = |v: &Value| -> Vec<f64> {
                v["eigenvalues"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(|p| p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                    .collect()
            };
            let (fe, ce) = (ev(f), ev(c));
            let scale = fe.iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert_eq!(fe.len(), ce.len());
            for (x, y) in fe.iter().zip(&ce) {
                assert!(close(*x, *y, scale), "{name}/{}: λ {x} vs {y}", f["name"]);
            }
            assert_eq!(
                f["lyapunov_p"].is_null(),
                c["lyapunov_p"].is_null(),
                "{name}/{}",
                f["name"]
            );
        }
        assert_eq!(
            fresh["common_lyapunov_p"].is_null(),
            committed["common_lyapunov_p"].is_null()
        );
        for (f, c) in fresh["passivity"]
            .as_array()
            .unwrap()
            .iter()
            .zip(committed["passivity"].as_array().unwrap())
        {
            assert_eq!(f["passive"], c["passive"], "{name}");
            assert_eq!(f["minimal_order"], c["minimal_order"], "{name}");
        }
        let names: Vec<String> = certs
            .lyapunov
            .iter()
            .map(|(m, _)| m.clone())
            .chain(certs.passivity.iter().map(|(m, _)| m.clone()))
            .collect();
        for m in names {
            let file = root.join(format!("proofs/certificates/{name}__{m}.json"));
            assert!(file.exists(), "{} is not committed", file.display());
        }
    }
}
