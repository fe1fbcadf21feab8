//! Output files written atomically (record::files): what killed writers leave is taken over or
//! removed by the next successful write, and a live writer's temporary file is left alone.

use deburr::record::write_atomic;
use std::fs::File;

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("deburr-atomic-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn partials(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial"))
        .collect();
    v.sort();
    v
}

/// As after four SIGKILLs mid-write: the fixed `.out.csv.partial` (no writer holds its lock)
/// and three per-process ones of dead writers. One successful write takes the first over and
/// removes the others; nothing is left but out.csv with the new bytes.
#[test]
fn a_write_after_killed_writers_leaves_no_temporary_file() {
    let dir = scratch("killed");
    for name in [
        ".out.csv.partial",
        ".out.csv.partial-4000001",
        ".out.csv.partial-4000002",
        ".out.csv.partial-4000003",
    ] {
        std::fs::write(dir.join(name), vec![b'x'; 1000]).unwrap();
    }
    write_atomic(&dir.join("out.csv"), b"t,f_n\n0,1\n").unwrap();
    assert_eq!(partials(&dir), Vec::<String>::new());
    assert_eq!(
        std::fs::read(dir.join("out.csv")).unwrap(),
        b"t,f_n\n0,1\n".to_vec()
    );
}

/// A live writer (here this test, holding the lock of `.out.csv.partial`) keeps its temporary
/// file: the write goes through a per-process one beside it, which it renames into place, and
/// the live writer's file is still there, untouched, afterwards.
#[test]
fn a_live_writers_temporary_file_is_left_alone() {
    let dir = scratch("live");
    let held = dir.join(".out.csv.partial");
    std::fs::write(&held, b"in progress").unwrap();
    let f = File::options().write(true).open(&held).unwrap();
    f.lock().unwrap();
    write_atomic(&dir.join("out.csv"), b"done").unwrap();
    assert_eq!(partials(&dir), vec![".out.csv.partial".to_string()]);
    assert_eq!(std::fs::read(&held).unwrap(), b"in progress".to_vec());
    assert_eq!(
        std::fs::read(dir.join("out.csv")).unwrap(),
        b"done".to_vec()
    );
    drop(f);
}

/// `--csv` through a symbolic link writes the CSV to the link's target and its schema sidecar
/// beside the target (`real.schema.json`), not beside the link's name; `--csv /dev/null`, a
/// device, is refused before the run, exit 2.
#[test]
fn the_csv_schema_goes_beside_the_file_a_link_points_to() {
    let dir = scratch("link");
    std::fs::write(dir.join("real.csv"), b"").unwrap();
    std::os::unix::fs::symlink("real.csv", dir.join("link.csv")).unwrap();
    let run = |csv: &std::path::Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_deburr"))
            .args(["run", "sim5", "--csv", csv.to_str().unwrap()])
            .output()
            .unwrap()
    };
    let o = run(&dir.join("link.csv"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("real.schema.json").is_file());
    assert!(!dir.join("link.schema.json").exists());
    assert!(std::fs::metadata(dir.join("real.csv")).unwrap().len() > 1000);
    let o = run(std::path::Path::new("/dev/null"));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a regular file"));
}

/// `deburr run --time-budget`: a run that spends its wall-time budget stops, says so with the
/// simulated time it reached, exits 1 (a run that did not finish, not bad input) and writes
/// none of its outputs. Simulation 1 (about 80 ms) cannot finish within 1 ms.
#[test]
fn a_run_over_its_wall_time_budget_stops_and_writes_nothing() {
    let dir = scratch("budget");
    let csv = dir.join("run.csv");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(["run", "sim1", "--time-budget", "0.001", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("wall-time budget of 0.001 s"), "{err}");
    assert!(!csv.exists());
    assert_eq!(partials(&dir), Vec::<String>::new());
}
