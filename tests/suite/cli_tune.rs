//! `deburr tune`: bad input exits 2 naming the field, the value and the rule, with nothing
//! written; a small tune of simulation 1 writes a tuned file that `deburr analyze` and `deburr
//! run` accept on its own, certificates that verify again here, and the same bytes on one thread
//! and on two.

use std::process::Command;

use deburr::analysis::sampled::{verify_discrete, DiscreteCertificate};
use serde_json::Value;

fn deburr(args: &[&str], threads: Option<usize>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_deburr"));
    c.args(args);
    if let Some(n) = threads {
        c.env("RAYON_NUM_THREADS", n.to_string());
    }
    c.output().expect("runs")
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("deburr-cli-tune-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Each bad input: exit 2, the message names what the issue asks (field, value, rule), and the
/// output directory is not created.
#[test]
fn tune_refuses_bad_input_with_nothing_written() {
    let d = scratch("bad");
    std::fs::create_dir_all(&d).unwrap();
    let no_gain = d.join("no_gain.toml");
    let text = deburr::scenario::source("sim5", std::path::Path::new(""))
        .unwrap()
        .0;
    let zeroed = text
        .lines()
        .map(|l| {
            if l.starts_with("kp = ") {
                "kp = [0.0, 0.0]"
            } else if l.starts_with("kd = ") {
                "kd = [0.0, 0.0]"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&no_gain, zeroed).unwrap();
    let out = d.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, [&str; 3])> = vec![
        (
            vec!["sim1", "--sample-rate", "1000", "--gains", "mass_x"],
            ["--gains", "mass_x", "unknown gain"],
        ),
        (
            vec!["sim1", "--sample-rate", "1000", "--bound", "mass_n=20..1"],
            ["--bound", "mass_n=20..1", "reversed"],
        ),
        (
            vec![
                "sim1",
                "--sample-rate",
                "1000",
                "--box",
                "removal_parameter=0..2",
            ],
            ["--box", "removal_parameter=0..2", "> 0"],
        ),
        (
            vec!["sim1", "--sample-rate", "1000", "--objective", "smooth"],
            ["--objective", "smooth", "one of contour, force, weighted"],
        ),
        (
            vec![no_gain.to_str().unwrap(), "--sample-rate", "1000"],
            ["controller", "simultaneous", "no tunable gain"],
        ),
        (
            vec!["sim5", "--sample-rate", "1000", "--gains", "kf_n"],
            ["--gains", "kf_n", "cannot be tuned"],
        ),
        (
            vec!["sim1", "--sample-rate", "1000", "--anti-windup", "0.1"],
            ["--anti-windup", "0.1", "no force integrator"],
        ),
        (
            vec!["sim1"],
            ["--sample-rate", "(none)", "no [implementation]"],
        ),
        (
            vec!["sim1", "--sample-rate", "1000", "--margin", "1.5"],
            ["--margin", "1.5", "[0, 1)"],
        ),
    ];
    for (args, [field, value, rule]) in cases {
        let mut all = vec!["tune"];
        all.extend(&args);
        all.extend(["--out", o]);
        let r = deburr(&all, None);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        for part in [field, value, rule] {
            assert!(err.contains(part), "{args:?}: `{part}` not in: {err}");
        }
        assert!(!out.exists(), "{args:?}: {} was written", out.display());
    }
}

/// A small tune of simulation 1's normal target mass at 1 kHz with a one-sample delay: the
/// files; the tuned scenario runs and analyses on its own, its gain is the one tune.json
/// reports, and the analysis of it says stable along the path; every certificate written
/// verifies again; one thread and two give the same bytes.
#[test]
fn tune_writes_a_tuned_file_that_stands_on_its_own() {
    let run = |threads: usize| {
        let d = scratch(&format!("ok{threads}"));
        let args = [
            "tune",
            "sim1",
            "--sample-rate",
            "1000",
            "--delay",
            "1",
            "--gains",
            "mass_n",
            "--particles",
            "4",
            "--iterations",
            "2",
            "--path-points",
            "3",
            "--certify-points",
            "5",
            "--seeds",
            "1",
            "--out",
            d.to_str().unwrap(),
        ];
        let o = deburr(&args, Some(threads));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        d
    };
    let (one, two) = (run(1), run(2));
    for f in ["tune.json", "sim1-tuned.toml", "tune.md"] {
        let a = std::fs::read(one.join(f)).unwrap();
        let b = std::fs::read(two.join(f)).unwrap();
        // The tuned file and the report name the command, whose --out differs.
        let strip = |x: Vec<u8>| {
            String::from_utf8(x)
                .unwrap()
                .replace(one.to_str().unwrap(), "DIR")
                .replace(two.to_str().unwrap(), "DIR")
        };
        assert_eq!(strip(a), strip(b), "{f} differs between 1 and 2 threads");
    }
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("tune.json")).unwrap()).unwrap();
    let tuned = v["result"]["values"][0].as_f64().expect("a tuned mass_n");
    assert!(
        tuned > 2.5,
        "the thesis' 2.5 kg is unstable at 1 kHz; tuned {tuned}"
    );
    let file = one.join("sim1-tuned.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("# Tuned by `deburr tune sim1"), "{text}");
    let sc = deburr::scenario::load(file.to_str().unwrap()).expect("the tuned file loads");
    let g = sc.closed_loop().controller().gains(0);
    assert_eq!(g[0].1, tuned, "the file holds the gain tune.json reports");
    let a = deburr(&["analyze", file.to_str().unwrap()], None);
    let out = String::from_utf8_lossy(&a.stdout);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert!(out.contains("stable while cutting"), "{out}");
    let r = deburr(&["run", file.to_str().unwrap()], None);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let mut n = 0;
    for e in std::fs::read_dir(one.join("certificates")).unwrap() {
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
        for c in v["certificates"].as_array().unwrap() {
            let c = DiscreteCertificate::from_json(c).expect("parses");
            verify_discrete(&c).expect("verifies");
            n += 1;
        }
    }
    assert_eq!(n, 3 * 5, "3 modes × 5 instants");
}
