//! Scenario files: every built-in scenario loads; bad files are errors naming the field, the
//! value and the rule; the CLI exits with status 2 and writes nothing.

use std::process::Command;

use deburr::scenario::{self, Scenario, BUILTIN};

const SIM5: &str = include_str!("../../scenarios/sim5.toml");

fn parse(text: &str) -> Result<Scenario, String> {
    Scenario::from_toml(text, "test.toml", std::path::Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn builtin_scenarios_load() {
    for (name, _) in BUILTIN {
        let sc = scenario::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(sc.name(), *name);
    }
}

/// Each rule broken gives an error that names the field, the value and the rule.
#[test]
fn invalid_scenarios_are_rejected() {
    let cases: Vec<(String, &[&str])> = vec![
        (
            SIM5.replace("duration = 10.0", "duration = 10.0\ncolour = \"red\""),
            &["unknown field", "colour"],
        ),
        (
            SIM5.replace("speed = 0.01\n", ""),
            &["missing field", "speed"],
        ),
        (
            SIM5.replace(
                "removal_parameter_kgf = 1.0e-8",
                "removal_parameter_kgf = 0.0",
            ),
            &["grinding.removal_parameter_kgf", "0", "> 0"],
        ),
        (
            SIM5.replace("kp = [400.0, 400.0]", "kp = [-400.0, 400.0]"),
            &["controller.kp[0]", "-400", "≥ 0"],
        ),
        (
            SIM5.replace("y0 = 0.4", "y0 = 0.7"),
            &["trajectory", "workspace"],
        ),
        (
            SIM5.replace("y0 = 0.4", "y0 = 0.1205")
                .replace("start = 0.1", "start = -0.05"),
            &["trajectory", "singularity"],
        ),
        (
            SIM5.replace("cut_layer = 0.5e-3", "cut_layer = -0.5e-3"),
            &["edge.cut_layer", "-0.0005", "≥ 0"],
        ),
        (
            SIM5.replace("frequency = 2000.0", "frequency = 0.0"),
            &["edge.burrs[0].frequency", "0", "> 0"],
        ),
        (
            SIM5.replace("rtol = 1e-6", "rtol = 2.0"),
            &["solver.rtol", "2", "[1e-12, 0.1) for method dopri5"],
        ),
        // Output buffers bounded before a run asks for them (they aborted with SIGABRT).
        (
            SIM5.replace("output_interval = 1e-3", "output_interval = 1e-12"),
            &[
                "solver.output_interval",
                "1.000e13 output samples",
                "at most 1000000",
            ],
        ),
        (
            SIM5.replace("duration = 10.0", "duration = 1.0e6"),
            &["invalid duration = 1e6", "at most 1000 s"],
        ),
        (
            SIM5.replace("duration = 10.0", "duration = 1e308")
                .replace("output_interval = 1e-3", "output_interval = 1e-300"),
            &["invalid duration = 1e308", "at most 1000 s"],
        ),
        (
            SIM5.replace("output_interval = 1e-3", "output_interval = 1e-9"),
            &[
                "solver.output_interval",
                "10 s / 1e-9 s = 1.000e10 output samples",
            ],
        ),
    ];
    for (text, wants) in &cases {
        let e = parse(text).unwrap_err();
        for w in *wants {
            assert!(e.contains(w), "error {e:?} lacks {w:?}");
        }
        assert!(e.starts_with("test.toml"), "{e}");
    }
}

/// `trajectory.time_scale` k retimes every kind of path to Y_d(k t): at time t the position is
/// the unscaled path's at k t, the velocity k times its velocity there and the acceleration k²
/// times (checked against the unscaled scenario's own path). A time scale that is not > 0, or
/// that takes the path off the ellipse within the duration, is refused.
#[test]
fn time_scale_retimes_the_path() {
    use deburr::model::trajectory::Trajectory;
    let sim3 = include_str!("../../scenarios/sim3.toml");
    let sim10 = include_str!("../../scenarios/sim10.toml");
    let scaled = |text: &str, k: &str| {
        text.replace("[trajectory]", &format!("[trajectory]\ntime_scale = {k}"))
    };
    for (text, k) in [(SIM5, 1.5), (sim3, 0.8), (sim10, 2.0)] {
        let base = parse(text).unwrap();
        let fast = parse(&scaled(text, &format!("{k:?}"))).unwrap();
        for t in [0.0, 0.7, 3.3, 4.9] {
            let (a, b) = (
                base.closed_loop().path().sample(k * t),
                fast.closed_loop().path().sample(t),
            );
            for (x, y, scale) in [
                (b.pos, a.pos, 1.0),
                (b.vel, a.vel, k),
                (b.acc, a.acc, k * k),
            ] {
                assert!(
                    (x - y * scale).norm() <= 1e-12 * (1.0 + (y * scale).norm()),
                    "k = {k}, t = {t}: {x} vs {}",
                    y * scale
                );
            }
        }
    }
    let e = parse(&scaled(SIM5, "0.0")).unwrap_err();
    assert!(
        e.contains("trajectory.time_scale") && e.contains("> 0"),
        "{e}"
    );
    // sim10 at 5×: x = 0.1 + 0.01 · 5 · 10 = 0.6 m, beyond the ellipse's g + a = 0.4 m
    let e = parse(&scaled(sim10, "5.0")).unwrap_err();
    assert!(
        e.contains("trajectory") && e.contains("outside the ellipse"),
        "{e}"
    );
}

/// An LSPB that cannot reach its end, a negative mass.
#[test]
fn invalid_lspb_and_mass() {
    let sim3 = include_str!("../../scenarios/sim3.toml");
    let e = parse(&sim3.replace("speed = 0.015", "speed = 0.009")).unwrap_err();
    assert!(
        e.contains("trajectory.speed = 0.009") && e.contains("0.01 < |speed| ≤ 0.02 m/s"),
        "{e}"
    );
    let e = parse(&sim3.replace("mass = [2.5, 2.5]", "mass = [-2.5, 2.5]")).unwrap_err();
    assert!(
        e.contains("controller.mass[0]") && e.contains("-2.5") && e.contains("> 0"),
        "{e}"
    );
}

/// The CLI exits with status 2 on a bad scenario and leaves no output file behind.
#[test]
fn cli_rejects_bad_scenario_without_writing() {
    let dir = std::env::temp_dir().join(format!("deburr-scn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        SIM5.replace(
            "removal_parameter_kgf = 1.0e-8",
            "removal_parameter_kgf = 0.0",
        ),
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(["run", bad.to_str().unwrap(), "--csv", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(
        e.contains("removal_parameter_kgf") && e.contains("> 0"),
        "{e}"
    );
    assert!(!csv.exists());
    assert!(
        std::fs::read_dir(&dir).unwrap().count() == 1,
        "nothing but the bad file"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(["run", "sim99"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

/// `deburr run sim5 --csv` writes the CSV columns of docs/recordings.md, one row per millisecond.
#[test]
fn cli_run_writes_csv() {
    let dir = std::env::temp_dir().join(format!("deburr-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sim5.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(["run", "sim5", "--csv", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("t,x,y,e_n,e_t,f_n,f_t,tau1,tau2,mode"));
    assert_eq!(lines.count(), 10_001);
    let stdout = String::from_utf8(out.stdout).unwrap();
    for want in [
        "max|e|",
        "µm",
        "kgf",
        "time out of contact",
        "RHS evaluations",
        "wall time",
    ] {
        assert!(stdout.contains(want), "summary lacks {want:?}:\n{stdout}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `deburr run sim6 --convergence` reports every output's difference to a run at rtol/100
/// below the stated tolerance (1000 × rtol of its range), in the JSON report too.
#[test]
fn cli_convergence_report_for_sim6() {
    let dir = std::env::temp_dir().join(format!("deburr-conv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("sim6.json");
    let out = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args([
            "run",
            "sim6",
            "--convergence",
            "--json",
            json.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("all outputs converged within the stated tolerance"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let conv = &v["convergence"];
    assert_eq!(conv["passed"], true);
    let tol = conv["tolerance"].as_f64().unwrap();
    assert!((tol - 1e-3).abs() < 1e-15);
    for c in conv["columns"].as_array().unwrap() {
        assert!(c["relative"].as_f64().unwrap() <= tol, "{c}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The convergence study through the library (`study::convergence`): simulation 5 over 2 s
/// against its run at rtol/100 converges within 1000 × rtol of every output's range; and the
/// rule refuses a column above it (the same differences judged at a 1000 times tighter rtol,
/// where the e_n column's relative difference exceeds the tolerance).
#[test]
fn convergence_study_through_the_library() {
    use deburr::study::{convergence, run_scenario, Convergence, CONVERGENCE_FACTOR};
    let mut sc = scenario::load("sim5").unwrap();
    sc = sc.with_options(|o| o.t_end = 2.0).unwrap();
    let (trace, _) = run_scenario(&sc, &mut |_| {}).unwrap();
    let c = convergence(&sc, &trace, &mut |_| {}).unwrap();
    assert!(c.passed, "{}", c.to_text());
    assert_eq!(c.reference_rtol, sc.options().rtol / 100.0);
    assert_eq!(c.tolerance, CONVERGENCE_FACTOR * sc.options().rtol);
    assert_eq!(c.failures(), 0);
    let worst = c
        .columns
        .iter()
        .filter(|d| d.max_abs > d.floor)
        .map(|d| d.relative)
        .fold(0.0, f64::max);
    assert!(worst > 0.0, "the two runs differ somewhere");
    // Judged at an rtol that puts the tolerance just below the largest relative difference.
    let strict = Convergence::of(
        0.5 * worst / CONVERGENCE_FACTOR,
        c.reference_rtol,
        c.columns,
    );
    assert!(
        !strict.passed && strict.failures() >= 1,
        "{}",
        strict.to_text()
    );
    assert!(strict.to_text().contains("ABOVE TOLERANCE"));
}

/// The choices a scenario file names parse from those names with `FromStr` exactly as serde
/// reads them from the file: every force law and friction model round-trips, and a name that is
/// neither is refused by both.
#[test]
fn named_choices_parse_as_the_scenario_file_reads_them() {
    use deburr::model::grinding::ForceLaw;
    use deburr::model::robot::FrictionModel;
    #[derive(serde::Deserialize)]
    struct Choice<T> {
        v: T,
    }
    fn serde_of<T: serde::de::DeserializeOwned>(name: &str) -> Option<T> {
        toml::from_str::<Choice<T>>(&format!("v = \"{name}\""))
            .ok()
            .map(|c| c.v)
    }
    for law in ForceLaw::ALL {
        assert_eq!(law.name().parse::<ForceLaw>(), Ok(law));
        assert_eq!(serde_of::<ForceLaw>(law.name()), Some(law));
    }
    for m in [FrictionModel::Thesis, FrictionModel::StickSlip] {
        assert_eq!(m.name().parse::<FrictionModel>(), Ok(m));
        assert_eq!(serde_of::<FrictionModel>(m.name()), Some(m));
    }
    assert!("round".parse::<ForceLaw>().is_err() && serde_of::<ForceLaw>("round").is_none());
    assert!("karnopp".parse::<FrictionModel>().is_err());
    assert!(serde_of::<FrictionModel>("karnopp").is_none());
}

/// `SolverOptions::new` validates what the scenario's `[solver]` table checks, each error naming
/// its field: an rtol outside the method's range, a duration ≤ 0, an output interval ≤ 0, longer
/// than the run or giving more than a million samples; valid options keep the defaults.
#[test]
fn solver_options_validate_at_construction() {
    use deburr::sim::{Method, SolverOptions, MAX_OUTPUT_SAMPLES};
    let field = |r: Result<SolverOptions, deburr::error::Invalid>| r.unwrap_err().field;
    assert_eq!(
        field(SolverOptions::new(Method::Dopri5, 1.0, 10.0, 1e-3)),
        "rtol"
    );
    assert_eq!(
        field(SolverOptions::new(Method::Bdf, 1e-12, 10.0, 1e-3)),
        "rtol"
    );
    assert_eq!(
        field(SolverOptions::new(Method::Dopri5, 1e-6, 0.0, 1e-3)),
        "duration"
    );
    assert_eq!(
        field(SolverOptions::new(Method::Dopri5, 1e-6, f64::NAN, 1e-3)),
        "duration"
    );
    assert_eq!(
        field(SolverOptions::new(Method::Dopri5, 1e-6, 10.0, -1e-3)),
        "output_interval"
    );
    assert_eq!(
        field(SolverOptions::new(Method::Dopri5, 1e-6, 1.0, 2.0)),
        "output_interval"
    );
    let many = 10.0 / (MAX_OUTPUT_SAMPLES as f64 * 2.0);
    let e = SolverOptions::new(Method::Dopri5, 1e-6, 10.0, many).unwrap_err();
    assert!(
        e.to_string().contains("output samples, at most 1000000"),
        "{e}"
    );
    let o = SolverOptions::new(Method::Tsit45, 1e-7, 3.0, 1e-2).unwrap();
    assert_eq!(
        (o.method, o.rtol, o.t_end, o.output_interval),
        (Method::Tsit45, 1e-7, 3.0, 1e-2)
    );
    assert_eq!(o.max_steps, SolverOptions::default().max_steps);
}

/// The scenario's overrides revalidate as the file is validated: a friction model error under
/// the thesis' friction is refused when the implementation (or the friction) changes, a solver
/// out of range is refused with its field, and a valid override takes effect.
#[test]
fn scenario_overrides_revalidate() {
    use deburr::model::robot::FrictionModel;
    use deburr::sim::Implementation;
    let sc = scenario::load("sim5-deployed").unwrap();
    assert_eq!(sc.closed_loop().friction(), FrictionModel::StickSlip);
    // sim5-deployed's implementation has a friction model error: not allowed under `thesis`.
    let e = sc.clone().with_friction(FrictionModel::Thesis).unwrap_err();
    assert!(
        e.to_string().contains("invalid robot.friction = thesis"),
        "{e}"
    );
    let mut imp = sc.closed_loop().implementation().cloned().unwrap();
    let thesis = scenario::load("sim5").unwrap();
    let e = thesis
        .clone()
        .with_implementation(Some(imp.clone()))
        .unwrap_err();
    assert!(e.to_string().contains("robot.friction"), "{e}");
    // The closed loop's own override checks the same rule.
    let e = thesis
        .closed_loop()
        .clone()
        .with_implementation(Some(imp.clone()))
        .unwrap_err();
    assert_eq!(e.field, "robot.friction");
    imp.model = None;
    let ok = thesis.clone().with_implementation(Some(imp)).unwrap();
    assert!(ok.closed_loop().implementation().is_some());
    let e = thesis.clone().with_options(|o| o.rtol = 0.5).unwrap_err();
    assert!(e.to_string().contains("invalid solver.rtol = 0.5"), "{e}");
    let e = thesis.clone().with_duration(-1.0).unwrap_err();
    assert!(e.to_string().contains("invalid duration = -1"), "{e}");
    let short = thesis.with_duration(2.0).unwrap();
    assert_eq!(short.options().t_end, 2.0);
    assert!(Implementation::sampled(1e-3).is_ok());
}
