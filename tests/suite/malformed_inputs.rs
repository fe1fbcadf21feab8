//! The malformed-input corpus, tests/malformed/cases.toml: every case must exit with status 2,
//! print one `error: …` that contains the message the case names (field, value, rule, and the
//! line of the offending key), not panic, not hang and write nothing. Plus the inputs too large to
//! commit, generated here: a 10 MB line and 100 000 burrs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Corpus {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    /// A built-in scenario whose file is mutated into `{input}`.
    base: Option<String>,
    #[serde(default)]
    replace: Vec<[String; 2]>,
    #[serde(default)]
    files: BTreeMap<String, String>,
    /// Default: `run {input}`.
    args: Option<Vec<String>>,
    expect: Vec<String>,
}

/// Longest a malformed input may take to be refused: it is refused before any work.
const DEADLINE: Duration = Duration::from_secs(30);

/// Longest error message: a message quotes at most a line's stretch, never a whole input.
const LONGEST_MESSAGE: usize = 2_000;

struct Outcome {
    status: Option<i32>,
    stderr: String,
    stdout: String,
    elapsed: Duration,
}

fn run(args: &[String], dir: &Path) -> Outcome {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let out = child.wait_with_output().expect("output");
    Outcome {
        status: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        elapsed: start.elapsed(),
    }
}

fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// Runs `args` in `dir` and returns what is wrong with the outcome, if anything.
fn judge(args: &[String], dir: &Path, expect: &[String]) -> Result<Outcome, String> {
    let before = listing(dir);
    let o = run(args, dir);
    let mut faults = Vec::new();
    if o.elapsed > DEADLINE {
        faults.push(format!("still running after {DEADLINE:?}"));
    }
    if o.status != Some(2) {
        faults.push(format!("exit status {:?}, not 2", o.status));
    }
    if o.stderr.contains("panicked") || o.stderr.contains("RUST_BACKTRACE") {
        faults.push("panicked".into());
    }
    if !o.stderr.starts_with("error: ") {
        faults.push("stderr does not start with `error: `".into());
    }
    if o.stderr.len() > LONGEST_MESSAGE {
        faults.push(format!("a {} byte message", o.stderr.len()));
    }
    for e in expect {
        if !o.stderr.contains(e.as_str()) {
            faults.push(format!("message lacks {e:?}"));
        }
    }
    if !o.stdout.is_empty() {
        faults.push(format!("printed to stdout: {:?}", o.stdout));
    }
    let after = listing(dir);
    if after != before {
        faults.push(format!("wrote files: {after:?} (had {before:?})"));
    }
    if faults.is_empty() {
        Ok(o)
    } else {
        Err(format!(
            "{}\n  stderr: {}",
            faults.join("; "),
            o.stderr.chars().take(600).collect::<String>().trim_end()
        ))
    }
}

fn scenario_text(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn case_dir(tag: &str, i: usize) -> PathBuf {
    let d = std::env::temp_dir().join(format!("deburr-malformed-{tag}-{}-{i}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn every_case_of_the_corpus_is_refused_with_its_message() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed/cases.toml"),
    )
    .unwrap();
    let corpus: Corpus = toml::from_str(&text).expect("the corpus parses");
    assert!(corpus.case.len() >= 60, "{} cases", corpus.case.len());
    let mut failures = Vec::new();
    let mut tally = (0, 0);
    for (i, case) in corpus.case.iter().enumerate() {
        let dir = case_dir("case", i);
        let input = dir.join("scenario.toml");
        if let Some(base) = &case.base {
            let mut s = scenario_text(base);
            for [from, to] in &case.replace {
                assert!(
                    s.contains(from.as_str()),
                    "{}: {from:?} is not in {base}.toml",
                    case.name
                );
                s = s.replacen(from.as_str(), to, 1);
            }
            std::fs::write(&input, s).unwrap();
        }
        for (name, body) in &case.files {
            std::fs::write(dir.join(name), body).unwrap();
        }
        let args: Vec<String> = case
            .args
            .clone()
            .unwrap_or_else(|| vec!["run".into(), "{input}".into()])
            .iter()
            .map(|a| {
                a.replace("{input}", &input.display().to_string())
                    .replace("{dir}", &dir.display().to_string())
            })
            .collect();
        match judge(&args, &dir, &case.expect) {
            Ok(_) => tally.0 += 1,
            Err(e) => {
                tally.1 += 1;
                failures.push(format!("[{}] {}", case.name, e));
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    println!(
        "malformed-input corpus: {} inputs, {} refused as stated, {} not",
        corpus.case.len(),
        tally.0,
        tally.1
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A 10 MB one-line title: refused (a missing table) without echoing the line.
#[test]
fn a_ten_megabyte_line_is_not_echoed() {
    let dir = case_dir("long-line", 0);
    let long = format!(
        "name = \"x\"\ntitle = \"{}\"\nduration = 1.0\n",
        "a".repeat(10_000_000)
    );
    std::fs::write(dir.join("long.toml"), &long).unwrap();
    let args = vec!["run".to_string(), "long.toml".to_string()];
    // judge() returns every fault it found: the message, the exit status, the length, files.
    let missing = judge(&args, &dir, &["missing field `contour`".into()]);
    assert!(missing.is_ok(), "{}", missing.err().unwrap_or_default());
    // A syntax error on that line quotes a stretch of it, not the line.
    std::fs::write(
        dir.join("long.toml"),
        long.replace("\"\nduration", "\" x\nduration"),
    )
    .unwrap();
    let quoted = judge(&args, &dir, &["line 2, column".into(), "…".into()])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        quoted.stderr.len() < 400,
        "a {} byte message for a 10 MB line",
        quoted.stderr.len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// 100 000 rectangle burrs: refused at once (the run would evaluate each at every step).
#[test]
fn a_hundred_thousand_burrs_are_refused_at_once() {
    let dir = case_dir("many-burrs", 0);
    let mut s = scenario_text("sim5");
    for k in 0..100_000 {
        let x = 0.1 + 1e-6 * k as f64;
        s += &format!(
            "\n[[edge.burrs]]\nkind = \"rectangle\"\nstart = {x}\nend = {}\nheight = 1e-5\n",
            x + 5e-7
        );
    }
    std::fs::write(dir.join("many.toml"), s).unwrap();
    let args = vec!["run".to_string(), "many.toml".to_string()];
    let o = judge(
        &args,
        &dir,
        &[
            "invalid edge.burrs = 100001 entries".into(),
            "at most 100".into(),
        ],
    )
    .unwrap();
    assert!(o.elapsed < Duration::from_secs(10), "{:?}", o.elapsed);
    let _ = std::fs::remove_dir_all(&dir);
}
