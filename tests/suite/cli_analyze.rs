//! `deburr analyze`: the JSON the issue specifies, the report and its figures, the certificates
//! it writes (verified again here), and its errors (exit 2, nothing written).

use std::process::Command;

use deburr::analysis::sampled::{verify_discrete, DiscreteCertificate};
use deburr::analysis::stability::{
    verify_certificate, verify_passivity, Certificate, PassivityCertificate,
};
use serde_json::Value;

fn deburr(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(args)
        .output()
        .expect("runs")
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("deburr-cli-analyze-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Simulation 5 on a 2 × 2 grid: the JSON has the fields (modes with name, a_matrix,
/// eigenvalues, stable, lyapunov_p; common_lyapunov_p; dwell_time_s) and the passivity results;
/// the report names its figures, which exist and parse as SVG; every certificate written verifies.
#[test]
fn analyze_writes_json_report_and_certificates() {
    let d = scratch("ok");
    let (json, out, certs) = (d.join("a.json"), d.join("report"), d.join("certs"));
    let o = deburr(&[
        "analyze",
        "sim5",
        "--maps",
        "--grid",
        "2",
        "--json",
        json.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--certificates",
        certs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("passivity at the contact port"), "{stdout}");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scenario"], "sim5");
    assert!(v["operating_point"]["definition"].is_string());
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    for m in modes {
        let n = m["a_matrix"].as_array().unwrap().len();
        assert_eq!(m["eigenvalues"].as_array().unwrap().len(), n);
        assert!(m["name"].is_string() && m["stable"].is_boolean());
        assert!(m["lyapunov_p"].is_array() || m["lyapunov_p"].is_null());
    }
    assert!(v["common_lyapunov_p"].is_array());
    assert!(v.get("dwell_time_s").is_some());
    assert_eq!(v["passivity"][0]["passive"], true);
    assert_eq!(v["robustness"].as_array().unwrap().len(), 3);
    let report = std::fs::read_to_string(out.join("sim5_stability.md")).unwrap();
    let mut figures = 0;
    for line in report.lines().filter(|l| l.starts_with("![")) {
        let file = line.split('(').nth(1).unwrap().trim_end_matches(')');
        let svg = std::fs::read_to_string(out.join(file)).unwrap();
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{file}: {e}"));
        figures += 1;
    }
    assert_eq!(
        figures,
        1 + 1 + 3,
        "pole map, passivity sweep, three robustness maps"
    );
    let mut verified = 0;
    for e in std::fs::read_dir(&certs).unwrap() {
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
        if v.get("kind").is_some() {
            verify_passivity(&PassivityCertificate::from_json(&v).unwrap()).unwrap();
        } else {
            verify_certificate(&Certificate::from_json(&v).unwrap()).unwrap();
        }
        verified += 1;
    }
    assert_eq!(
        verified, 3,
        "three contact modes; sim5's port is rigid (Y ≡ 0)"
    );
    maps_are_sweeps(&v, &out, &d);
    let _ = std::fs::remove_dir_all(&d);
}

/// The robustness maps are sweeps: the report holds each map's sweep file, and `deburr sweep`
/// run on it gives the map's numbers to the bit (the traverse-speed map, whose axis is the
/// trajectory's time scale, drawn as a speed).
fn maps_are_sweeps(v: &Value, report: &std::path::Path, d: &std::path::Path) {
    for k in 1..=3 {
        assert!(report
            .join(format!("sim5_robustness_{k}.sweep.toml"))
            .exists());
    }
    let spec = report.join("sim5_robustness_3.sweep.toml");
    let dir = d.join("sweep");
    let o = deburr(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let map = &v["robustness"][2];
    let nx = map["x"].as_array().unwrap().len();
    let mut rows = 0;
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[col("status")], "ok", "{line}");
        for (k, mode) in ["plunging", "retracting"].iter().enumerate() {
            let swept: f64 = f[col(&format!("spectral_abscissa_{mode}"))]
                .parse()
                .unwrap();
            let mapped = map["abscissa"][k][i / nx][i % nx].as_f64().unwrap();
            assert_eq!(swept, mapped, "point {i}, {mode}");
        }
        let contact = map["in_contact"][i / nx][i % nx].as_bool().unwrap();
        assert_eq!(
            f[col("in_contact")],
            if contact { "1.0" } else { "0.0" },
            "point {i}"
        );
        rows += 1;
    }
    assert_eq!(rows, 4, "a 2 × 2 grid");
}

/// Bad arguments: exit status 2, the message names the field, the value and the rule, and no
/// file is written.
#[test]
fn analyze_rejects_bad_arguments() {
    let d = scratch("bad");
    for (args, field) in [
        (vec!["--grid", "1"], "--grid"),
        (vec!["--grid", "65"], "--grid"),
        (vec!["--time", "-1"], "--time"),
        (vec!["--sample-rate", "0"], "--sample-rate"),
        (vec!["--sample-rate", "-1000"], "--sample-rate"),
        (vec!["--sample-rate", "NaN"], "--sample-rate"),
        (vec!["--sample-rate", "1e13"], "at most 1e6 Hz"),
        (vec!["--delay", "1"], "--sample-rate"),
        (vec!["--sample-rate", "1000", "--delay", "2"], "--delay"),
        (
            vec!["--sample-rate", "1000", "--sensor-cutoff", "-5"],
            "--sensor-cutoff",
        ),
        (
            vec![
                "--sample-rate",
                "1000",
                "--sensor-order",
                "3",
                "--sensor-cutoff",
                "200",
            ],
            "--sensor-order",
        ),
        (
            vec!["--sample-rate", "1000", "--sensor-order", "1"],
            "--sensor-cutoff",
        ),
        (
            vec![
                "--sample-rate",
                "1000",
                "--sensor-cutoff",
                "200",
                "--sensor-damping",
                "0",
            ],
            "--sensor-damping",
        ),
        (
            vec!["--sample-rate", "1000", "--force-noise", "-0.5"],
            "--force-noise",
        ),
        (
            vec!["--sample-rate", "1000", "--velocity-noise", "inf"],
            "--velocity-noise",
        ),
    ] {
        let mut all = vec!["analyze", "sim5", "--out", d.to_str().unwrap()];
        all.extend(args.iter().copied());
        let o = deburr(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
        assert!(!d.exists(), "{args:?} wrote {}", d.display());
    }
    let o = deburr(&["analyze", "no-such-scenario"]);
    assert_eq!(o.status.code(), Some(2));
}

/// The sampled-data assessment from flags: simulation 5 at 1 kHz with a one-sample delay and a
/// 200 Hz sensor is stable in every mode, and the verdict comes first; the JSON carries the
/// sampled analysis beside the continuous one; the report directory holds the sampled report and
/// the deployment table; every discrete certificate written verifies exactly. Simulation 1 at
/// 1 kHz is unstable while plunging, by a pole named in the verdict.
#[test]
fn analyze_sampled_from_flags() {
    let d = scratch("sampled");
    let (json, out, certs) = (d.join("a.json"), d.join("report"), d.join("certs"));
    let o = deburr(&[
        "analyze",
        "sim5",
        "--grid",
        "0",
        "--sample-rate",
        "1000",
        "--delay",
        "1",
        "--sensor-cutoff",
        "200",
        "--json",
        json.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--certificates",
        certs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("sampled-data loop of sim5"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains("STABLE in all 3 modes"), "{line}");
    assert!(stdout.contains("1000 Hz (T = 1 ms), delay 1 sample, sensor second order, 200 Hz"));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scenario"], "sim5");
    let modes = v["sampled"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    for m in modes {
        assert_eq!(m["stable"], true);
        assert!(m["spectral_radius"].as_f64().unwrap() < 1.0);
        let n = m["a_d"].as_array().unwrap().len();
        assert_eq!(m["poles"].as_array().unwrap().len(), n);
    }
    assert_eq!(v["sampled"]["implementation"]["delay_samples"], 1);
    let report = std::fs::read_to_string(out.join("sim5_sampled.md")).unwrap();
    assert!(report.starts_with("# Sampled-data stability of sim5\n\n**STABLE"));
    assert!(report.contains("![z-plane poles](sim5_zpoles.svg)"));
    let svg = std::fs::read_to_string(out.join("sim5_zpoles.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert!(
        doc.descendants()
            .any(|n| n.text().is_some_and(|t| t.contains("z-plane poles"))),
        "the figure's caption"
    );
    let table = std::fs::read_to_string(out.join("deployment.md")).unwrap();
    assert_eq!(table.lines().count(), 3, "header, rule, one row");
    let mut discrete = 0;
    for e in std::fs::read_dir(&certs).unwrap() {
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
        if v["kind"] == "discrete_lyapunov" {
            verify_discrete(&DiscreteCertificate::from_json(&v).unwrap()).unwrap();
            discrete += 1;
        }
    }
    assert_eq!(discrete, 3, "one per contact mode");

    let o = deburr(&["analyze", "sim1", "--grid", "0", "--sample-rate", "1000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("sampled-data loop of sim1"))
        .unwrap();
    assert!(
        line.contains("UNSTABLE in 1 of 3 modes; plunging: z = "),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A scenario's own `[implementation]` is analysed without flags: `sim5-deployed` (1 kHz, one-
/// sample delay, 200 Hz sensor, noise, 5 % model error) gets its sampled verdict, and its noise
/// is measured in simulation beside the prediction.
#[test]
fn analyze_uses_the_scenarios_implementation() {
    let o = deburr(&["analyze", "sim5-deployed", "--grid", "0"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("sampled-data loop of sim5-deployed: STABLE"),
        "{stdout}"
    );
    assert!(stdout.contains("the inner loop on its own (erroneous) model"));
    assert!(stdout.contains("noise measured in simulation"), "{stdout}");
}

/// An output directory is checked by writing a probe of the process' own name in its nearest
/// existing ancestor, so a user's directory or file named like a probe there ("probe") does not
/// make the check fail.
#[test]
fn an_output_check_is_not_fooled_by_a_users_probe_directory() {
    let dir = std::env::temp_dir().join(format!("deburr-probe-dir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("probe")).unwrap();
    let out = dir.join("new");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(["analyze", "sim1", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("sim1_stability.md").exists());
    std::fs::remove_dir_all(&dir).ok();
}
