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
        let (a, certs) = assess(name, sc.closed_loop(), sc.options(), sc.x0(), 5.0).unwrap();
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

/// Every numeric field of `deburr analyze`'s JSON has a unit in its `units` table, and the JSON
/// names its schema: the continuous analysis of an impedance loop, a gain schedule and an
/// adaptive plan, and the sampled analysis of an implementation with a sensor filter and noise
/// (whose noise gains are then present). A field added without a unit fails here.
#[test]
fn analysis_json_has_a_unit_for_every_number() {
    use deburr::analysis::sampled::{assess_sampled, reference_implementation};
    use deburr::model::sensor::SensorFilter;
    use deburr::record::{analysis_json, ANALYSIS_SCHEMA};
    fn numeric_paths(v: &Value, path: String, out: &mut std::collections::BTreeSet<String>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    numeric_paths(x, p, out);
                }
            }
            Value::Array(xs) => xs
                .iter()
                .for_each(|x| numeric_paths(x, format!("{path}[]"), out)),
            Value::Number(_) => {
                out.insert(path);
            }
            _ => {}
        }
    }
    let mut imp = reference_implementation();
    imp.sensor = Some(SensorFilter::SecondOrder {
        cutoff_hz: 200.0,
        damping: 0.7,
    });
    imp.noise.force_std = 0.5;
    let mut seen = 0;
    for name in ["sim2", "sim7", "sim2-unknown-wheel-adaptive"] {
        let sc = scenario::load(name).unwrap();
        let (a, _) = assess(name, sc.closed_loop(), sc.options(), sc.x0(), 5.0).unwrap();
        let sampled = (name == "sim7").then(|| {
            assess_sampled(name, sc.closed_loop(), &imp, sc.options(), sc.x0(), 5.0)
                .unwrap()
                .0
        });
        let v: Value =
            serde_json::from_str(&analysis_json(&a, sampled.as_ref(), None).unwrap()).unwrap();
        assert_eq!(v["schema"], ANALYSIS_SCHEMA);
        let units = v["units"].as_object().unwrap();
        let mut paths = std::collections::BTreeSet::new();
        numeric_paths(&v, String::new(), &mut paths);
        for p in &paths {
            assert!(units.contains_key(p), "{name}: no unit for {p}");
        }
        seen += paths.len();
        if name == "sim7" {
            assert!(
                paths.contains("sampled.modes[].noise.e_n_rms_m"),
                "noise gains present"
            );
        }
        if name.ends_with("adaptive") {
            assert!(paths.contains("adaptive.decay_rate"));
        }
    }
    assert!(seen > 100, "{seen} numeric fields checked");
}
