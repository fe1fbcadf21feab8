//! `deburr sweep` end to end (docs/sweeps.md): four shards merged equal the single run byte for
//! byte, a Slurm job-array task picks its shard from the environment, a killed sweep resumes
//! without re-running finished points, incomplete or foreign outputs are refused, bad input
//! writes nothing; and the pieces: quantiles against R's definition 7, identities stable under
//! adding points.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use deburr::sweep::aggregate::quantile;
use deburr::sweep::identity::{identities, Shard};
use deburr::sweep::Sweep;

/// Eight points of simulation 5 (a grid of burr seeds and μ), 2 s each.
const SPEC: &str = r#"
base = "sim5"
design = "grid"
metrics = ["rms_e_n", "mean_f_n", "max_f_n", "time_above_limit"]
claims = ["sim5-accurate-position"]
[[axis]]
path = "edge.burrs[0].seed"
values = [1, 2, 3, 4]
[[axis]]
path = "grinding.mu"
values = [0.6, 0.7]
[[axis]]
path = "duration"
values = [2.0]
[[axis]]
path = "outputs.force_limit_kgf"
values = [4.0]
"#;

fn deburr(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_deburr"));
    c.args(args);
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
    ] {
        c.env_remove(v);
    }
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("deburr-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn four_shards_merged_equal_the_single_run() {
    let root = scratch("shards");
    let spec = root.join("sweep.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let single = root.join("single");
    let o = deburr(&["sweep", s(&spec), "--out", s(&single)], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("8 of 8 points ran to the end"),
        "{}",
        text(&o)
    );

    let sharded = root.join("sharded");
    let mut held = 0;
    for k in 0..4 {
        let o = if k == 2 {
            // A job-array task: the shard from SLURM_ARRAY_*, the array starting at 1.
            deburr(
                &["sweep", s(&spec), "--out", s(&sharded)],
                &[
                    ("SLURM_ARRAY_TASK_ID", "3"),
                    ("SLURM_ARRAY_TASK_MIN", "1"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ],
            )
        } else {
            deburr(
                &[
                    "sweep",
                    s(&spec),
                    "--out",
                    s(&sharded),
                    "--shard",
                    &format!("{k}/4"),
                ],
                &[],
            )
        };
        assert!(o.status.success(), "{}", text(&o));
        let t = text(&o);
        assert!(t.contains(&format!("shard {k}/4")), "{t}");
        held += t
            .split_whitespace()
            .skip_while(|w| *w != format!("{k}/4:"))
            .nth(1)
            .unwrap()
            .parse::<usize>()
            .unwrap();
        if k < 3 {
            // Not complete yet: merging is refused, naming what is missing.
            let m = deburr(&["sweep", "merge", s(&sharded)], &[]);
            assert_eq!(m.status.code(), Some(2), "{}", text(&m));
            assert!(text(&m).contains("have no result"), "{}", text(&m));
        }
    }
    assert_eq!(held, 8, "the shards partition the points");
    let m = deburr(&["sweep", "merge", s(&sharded)], &[]);
    assert!(m.status.success(), "{}", text(&m));
    for table in [
        "results.csv",
        "results.parquet",
        "aggregate.csv",
        "claims.csv",
    ] {
        let a = std::fs::read(single.join(table)).unwrap();
        let b = std::fs::read(sharded.join(table)).unwrap();
        assert_eq!(a, b, "{table} differs");
    }
    let results = std::fs::read_to_string(single.join("results.csv")).unwrap();
    assert_eq!(results.lines().count(), 9);
    assert!(
        results.lines().skip(1).all(|l| l.contains(",ok,")),
        "{results}"
    );
    parquet_matches_csv(&single);
    // The claim, decided on every point: sim5's position stays within 1 µm on all 8.
    let claims = std::fs::read_to_string(single.join("claims.csv")).unwrap();
    assert!(
        claims
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("sim5-accurate-position,8,8,0,0,1.0,"),
        "{claims}"
    );
    assert!(
        results.lines().skip(1).all(|l| l.contains(",confirmed,")),
        "{results}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// The Parquet table holds the CSV's numbers: every metric of every row, to the bit, and the
/// axes typed as numbers.
fn parquet_matches_csv(dir: &Path) {
    use arrow_array::{Array, Float64Array, UInt64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let file = std::fs::File::open(dir.join("results.parquet")).unwrap();
    let batches: Vec<_> = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let lines: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(
        batches.iter().map(|b| b.num_rows()).sum::<usize>(),
        lines.len()
    );
    let mut row_of_csv = 0;
    for batch in &batches {
        let index = batch.column_by_name("index").unwrap();
        let index = index.as_any().downcast_ref::<UInt64Array>().unwrap();
        for row in 0..batch.num_rows() {
            let cells: Vec<&str> = lines[row_of_csv].split(',').collect();
            assert_eq!(index.value(row).to_string(), cells[0]);
            for name in [
                "grinding.mu",
                "rms_e_n",
                "mean_f_n",
                "max_f_n",
                "time_above_limit",
            ] {
                let col = header.iter().position(|h| *h == name).unwrap();
                let values = batch.column_by_name(name).unwrap();
                let values = values.as_any().downcast_ref::<Float64Array>().unwrap();
                assert!(!values.is_null(row));
                assert_eq!(
                    values.value(row),
                    cells[col].parse::<f64>().unwrap(),
                    "{name}"
                );
            }
            row_of_csv += 1;
        }
    }
}

#[test]
fn a_killed_sweep_resumes_and_foreign_outputs_are_refused() {
    let root = scratch("resume");
    let spec = root.join("sweep.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let out = root.join("out");
    let o = deburr(&["sweep", s(&spec), "--out", s(&out)], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let before = std::fs::read(out.join("results.csv")).unwrap();
    // As if killed before two points finished: their results are gone.
    let mut files: Vec<PathBuf> = std::fs::read_dir(out.join("points"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let kept = std::fs::read(&files[0]).unwrap();
    std::fs::remove_file(&files[1]).unwrap();
    std::fs::remove_file(&files[2]).unwrap();
    let o = deburr(&["sweep", s(&spec), "--out", s(&out)], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("6 already done, resumed"), "{}", text(&o));
    assert_eq!(
        std::fs::read(&files[0]).unwrap(),
        kept,
        "a finished point was re-run"
    );
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
    // Another sweep into the same directory is refused.
    let other = root.join("other.toml");
    std::fs::write(&other, SPEC.replace("0.6, 0.7", "0.5, 0.7")).unwrap();
    let o = deburr(&["sweep", s(&other), "--out", s(&out)], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("different sweep file"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn bad_sweeps_exit_2_and_write_nothing() {
    let root = scratch("bad");
    let cases = [
        (
            SPEC.replace("[0.6, 0.7]", "[0.6, -0.7]"),
            "grinding.mu = -0.7",
        ),
        (SPEC.replace("\"max_f_n\"", "\"max_f_m\""), "metrics[2]"),
        (
            SPEC.replace("outputs.force_limit_kgf", "outputs.force_limits"),
            "force_limits",
        ),
    ];
    for (k, (body, wanted)) in cases.iter().enumerate() {
        let spec = root.join(format!("bad{k}.toml"));
        std::fs::write(&spec, body).unwrap();
        let out = root.join(format!("out{k}"));
        let o = deburr(&["sweep", s(&spec), "--out", s(&out)], &[]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains(wanted), "{}", text(&o));
        assert!(!out.exists(), "{} was created", out.display());
    }
    let spec = root.join("good.toml");
    std::fs::write(&spec, SPEC).unwrap();
    for (args, wanted) in [
        (vec!["--shard", "4/4"], "--shard"),
        (vec!["--shard", "x"], "--shard"),
    ] {
        let mut a = vec!["sweep", s(&spec), "--out", s(&root)];
        a.extend(args);
        let o = deburr(&a, &[]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains(wanted), "{}", text(&o));
    }
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn quantiles_follow_definition_7() {
    // R: quantile(1:10, c(.05, .25, .5, .75, .95)) = 1.45 3.25 5.50 7.75 9.55.
    let x: Vec<f64> = (1..=10).map(f64::from).collect();
    for (p, q) in [
        (0.05, 1.45),
        (0.25, 3.25),
        (0.5, 5.5),
        (0.75, 7.75),
        (0.95, 9.55),
    ] {
        assert!(
            (quantile(&x, p) - q).abs() < 1e-12,
            "{p}: {}",
            quantile(&x, p)
        );
    }
    assert_eq!(quantile(&[2.0], 0.3), 2.0);
    // Wilson's 95 % interval: 5 of 10 gives 0.2366–0.7634, 0 of 10 gives 0–0.2775.
    let (lo, hi) = deburr::sweep::aggregate::wilson(5, 10);
    assert!(
        (lo - 0.2366).abs() < 5e-5 && (hi - 0.7634).abs() < 5e-5,
        "{lo} {hi}"
    );
    let (lo, hi) = deburr::sweep::aggregate::wilson(0, 10);
    assert!(lo == 0.0 && (hi - 0.2775).abs() < 5e-5, "{lo} {hi}");
    assert!(quantile(&[], 0.5).is_nan());
}

#[test]
fn identities_are_stable_when_points_are_added() {
    let spec = |n: usize| {
        format!(
            "base = 'sim5'\ndesign = 'monte_carlo'\npoints = {n}\n[[axis]]\npath = 'grinding.mu'\n\
             uniform = {{ low = 0.5, high = 0.9 }}\n[[axis]]\npath = 'edge.burrs[0].seed'\n\
             values = [1, 2]\n"
        )
    };
    let small = Sweep::from_toml(&spec(10), "a", Path::new(".")).unwrap();
    let large = Sweep::from_toml(&spec(30), "b", Path::new(".")).unwrap();
    let a = identities(&small.file, &small.points);
    let b = identities(&large.file, &large.points);
    assert_eq!(a[..], b[..10]);
    let shard = Shard { index: 1, count: 3 };
    let held: Vec<bool> = a.iter().map(|id| shard.holds(id)).collect();
    assert_eq!(
        held,
        b[..10].iter().map(|id| shard.holds(id)).collect::<Vec<_>>()
    );
    assert!(held.iter().any(|&h| h) && !held.iter().all(|&h| h));
    let unique: std::collections::HashSet<&String> = b.iter().collect();
    assert_eq!(unique.len(), b.len());
    assert_eq!(
        Shard::from_slurm(|v| match v {
            "SLURM_ARRAY_TASK_ID" => Some("5".into()),
            "SLURM_ARRAY_TASK_COUNT" => Some("4".into()),
            "SLURM_ARRAY_TASK_MIN" => Some("2".into()),
            _ => None,
        }),
        Ok(Some(Shard { index: 3, count: 4 }))
    );
    assert_eq!(Shard::from_slurm(|_| None), Ok(None));
    assert!(Shard::from_slurm(|v| (v != "SLURM_ARRAY_TASK_MIN").then(|| "4".to_string())).is_err());
}

/// A point's wall-time budget (`point_budget_s`): a run that spends it stops with the status
/// `budget` and its simulated time in the message, and the other points are untouched; a budget
/// that is not finite and > 0 is refused, naming the field.
#[test]
fn a_point_over_its_budget_is_reported_as_such() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spec = |budget: &str| {
        format!(
            "base = \"sim5\"\ndesign = \"grid\"\npoint_budget_s = {budget}\n\
             [[axis]]\npath = \"duration\"\nvalues = [1.5]\n"
        )
    };
    let sweep = Sweep::from_toml(&spec("1e-12"), "budget.toml", dir).unwrap();
    let r = deburr::sweep::run::evaluate_points(&sweep, &[0], &|| {});
    assert_eq!(r[0].status, "budget", "{:?}", r[0]);
    assert!(
        r[0].message
            .contains("wall-time budget of 1e-12 s by t = 0.000 s"),
        "{}",
        r[0].message
    );
    let sweep = Sweep::from_toml(&spec("600.0"), "budget.toml", dir).unwrap();
    let r = deburr::sweep::run::evaluate_points(&sweep, &[0], &|| {});
    assert_eq!(r[0].status, "ok", "{:?}", r[0]);
    for bad in ["0.0", "-1.0", "inf"] {
        let e = Sweep::from_toml(&spec(bad), "budget.toml", dir).unwrap_err();
        assert!(e.to_string().contains("point_budget_s"), "{bad}: {e}");
    }
}

/// The output directory's protocol through the library (`sweep::directory`): a new directory
/// takes the sweep file's copy, the same sweep may resume in it, another is refused with both
/// paths named; a directory without a copy is no sweep's output.
#[test]
fn the_output_directory_belongs_to_one_sweep() {
    use deburr::sweep::directory::{claim, kept_spec, DirectoryError, SPEC_COPY};
    let dir = scratch("protocol");
    assert!(matches!(
        kept_spec(&dir),
        Err(DirectoryError::NotASweep { .. })
    ));
    claim(&dir, "base = \"sim5\"\n").unwrap();
    assert_eq!(kept_spec(&dir).unwrap().0, "base = \"sim5\"\n");
    claim(&dir, "base = \"sim5\"\n").unwrap();
    let e = claim(&dir, "base = \"sim6\"\n").unwrap_err();
    assert_eq!(
        e,
        DirectoryError::OtherSweep {
            dir: dir.clone(),
            copy: dir.join(SPEC_COPY)
        }
    );
    assert!(e
        .to_string()
        .contains("holds results of a different sweep file"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A stability sweep's verdict per contact mode counts the points by the sign of the spectral
/// abscissa of that mode's column (< 0 stable, = 0 marginal, missing or > 0 neither), and a
/// sweep without those columns has none.
#[test]
fn stability_counts_read_the_spectral_abscissae() {
    use deburr::sweep::aggregate::stability_counts;
    use deburr::sweep::run::PointResult;
    let point = |a: [Option<f64>; 3]| PointResult {
        index: 0,
        id: String::new(),
        values: vec![],
        status: "ok".into(),
        message: String::new(),
        metrics: a.to_vec(),
        claims: vec![],
        wall_time_s: 0.0,
    };
    let names: Vec<String> = [
        "f_n_mean",
        "spectral_abscissa_retracting",
        "spectral_abscissa_plunging",
    ]
    .map(String::from)
    .to_vec();
    let results = [
        point([Some(1.0), Some(-2.0), Some(0.0)]),
        point([Some(1.0), Some(3.0), Some(-1.0)]),
        point([Some(1.0), None, Some(-1e-9)]),
    ];
    let c = stability_counts(&names, &results);
    assert_eq!(c.len(), 2);
    assert_eq!(
        (c[0].mode, c[0].stable, c[0].marginal, c[0].points),
        ("retracting", 1, 0, 3)
    );
    assert_eq!(
        (c[1].mode, c[1].stable, c[1].marginal, c[1].points),
        ("plunging", 2, 1, 3)
    );
    assert!(stability_counts(&names[..1], &results).is_empty());
}

/// Shards of two different sweeps (the same axis, over simulation 5 and simulation 6) are not
/// merged: the merge exits 2 naming both directories' sweep files and writes no table (before,
/// it gave one results.csv with rows of each). Shards of one sweep merge into an --out folder
/// that does not exist yet, which the merge creates, as `run` creates its output folders.
#[test]
fn shards_of_different_sweeps_are_not_merged() {
    let root = scratch("foreign");
    let spec = |base: &str| {
        format!(
            "base = \"{base}\"\ndesign = \"grid\"\nmetrics = [\"mean_f_n\"]\n[[axis]]\n\
             path = \"edge.burrs[0].seed\"\nvalues = [1, 2, 3, 4]\n[[axis]]\npath = \"duration\"\n\
             values = [2.0]\n"
        )
    };
    let (five, six) = (root.join("five.toml"), root.join("six.toml"));
    std::fs::write(&five, spec("sim5")).unwrap();
    std::fs::write(&six, spec("sim6")).unwrap();
    let (a, b, a2) = (root.join("a"), root.join("b"), root.join("a2"));
    for (sweep, dir, shard) in [(&five, &a, "0/2"), (&six, &b, "1/2"), (&five, &a2, "1/2")] {
        let o = deburr(&["sweep", s(sweep), "--out", s(dir), "--shard", shard], &[]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let merged = root.join("merged");
    let m = deburr(&["sweep", "merge", s(&a), s(&b), "--out", s(&merged)], &[]);
    let t = text(&m);
    assert_eq!(m.status.code(), Some(2), "{t}");
    assert!(
        t.contains("different sweep")
            && t.contains(s(&a.join("sweep.toml")))
            && t.contains(s(&b.join("sweep.toml"))),
        "{t}"
    );
    assert!(!merged.join("results.csv").exists(), "nothing written");
    let fresh = root.join("new").join("folder");
    let m = deburr(&["sweep", "merge", s(&a), s(&a2), "--out", s(&fresh)], &[]);
    assert!(m.status.success(), "{}", text(&m));
    let rows = std::fs::read_to_string(fresh.join("results.csv")).unwrap();
    assert_eq!(rows.lines().count(), 5, "{rows}");
}
