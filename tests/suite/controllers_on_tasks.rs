//! The built-in `CTRL@TASK` scenarios (scenario/compose.rs, docs/scenarios.md "A controller on
//! another task") and the committed table of every outside controller on the ten thesis tasks
//! (docs/controllers/tasks.md, from examples/controllers_on_tasks.rs).

use deburr::analysis::sampled::{along_path, path_times};
use deburr::analysis::stability::Class;
use deburr::analysis::Summary;
use deburr::control::Controller;
use deburr::model::grinding::KGF;
use deburr::scenario::{self, ScenarioError};
use deburr::sim::{simulate, Implementation, Noise};

/// `parallel5` is simulation 5's task with the parallel controller, so `parallel5@sim5` runs
/// the same loop: every sample of the two traces is equal, to the bit.
#[test]
fn a_controller_on_its_own_task_is_its_own_scenario() {
    let run = |name: &str| {
        let sc = scenario::load(name).unwrap();
        simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {})
            .unwrap()
            .0
    };
    let (own, composed) = (run("parallel5"), run("parallel5@sim5"));
    assert_eq!(own.samples.len(), composed.samples.len());
    for (a, b) in own.samples.iter().zip(&composed.samples) {
        assert_eq!(a, b, "at t = {} s", a.t);
    }
}

/// The task decides the normal force where its controller asks for one (simulation 6: 12 kgf),
/// keeping the controller's ratio F_dt/F_dn (Franka's scenario: 3.5/5); a task that asks for
/// none (simulation 1's impedance) leaves the controller's own; the servo comes along.
#[test]
fn the_task_decides_the_normal_force() {
    let fd = |name: &str| {
        let sc = scenario::load(name).unwrap();
        sc.closed_loop().controller().desired_force(0) / KGF
    };
    let f = fd("cartesian_impedance5@sim6");
    assert!(
        (f[0] - 12.0).abs() < 1e-12 && (f[1] - 8.4).abs() < 1e-12,
        "{f:?}"
    );
    let f = fd("cartesian_impedance5@sim1");
    assert!(
        (f[0] - 5.0).abs() < 1e-12 && (f[1] - 3.5).abs() < 1e-12,
        "{f:?}"
    );
    let sc = scenario::load("forward_dynamics5@sim8").unwrap();
    assert!(sc.closed_loop().servo().is_some());
    assert!(matches!(
        sc.closed_loop().controller(),
        Controller::ForwardDynamics(_)
    ));
    assert_eq!(sc.name(), "forward_dynamics5@sim8");
}

/// A part that is not a built-in is refused, naming it and the built-ins.
#[test]
fn an_unknown_part_is_named() {
    for (name, part) in [("parallel5@sim11", "sim11"), ("nothing@sim1", "nothing")] {
        match scenario::load(name) {
            Err(ScenarioError::NotFound { message }) => {
                assert!(
                    message.contains(part) && message.contains("sim10"),
                    "{message}"
                )
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Two cells of docs/controllers/tasks.md recomputed as examples/controllers_on_tasks.rs
/// computes them: the page fails this test when it goes stale.
#[test]
fn the_committed_table_is_current() {
    let page = include_str!("../../docs/controllers/tasks.md");
    let tasks = scenario::THESIS_SCENARIOS;
    for (ctrl, task, rate, delay) in [
        ("parallel5", "sim6", 1000.0, 1),
        ("cartesian_impedance5", "sim3", 1000.0, 1),
    ] {
        let sc = scenario::load(&format!("{ctrl}@{task}")).unwrap();
        let imp = Implementation::new(1.0 / rate, delay, None, Noise::NONE, None, None).unwrap();
        let times = path_times(1.0, sc.options().t_end, 11);
        let p = along_path(sc.closed_loop(), &imp, sc.options(), sc.x0(), &times).unwrap();
        let worst = p.worst_cutting_radius();
        let word = match p.cutting {
            Class::Unstable => "**UNSTABLE**",
            Class::Marginal => "marginal",
            _ => "stable",
        };
        let (trace, stats) =
            simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
        let s = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
        let column = tasks.iter().position(|t| *t == task).unwrap() + 1;
        let cells = |prefix: &str| -> String {
            let row = page
                .lines()
                .find(|l| l.starts_with(prefix))
                .unwrap_or_else(|| panic!("no row {prefix}"));
            row.split('|')
                .map(str::trim)
                .nth(column + 1)
                .unwrap()
                .to_string()
        };
        let sampled = cells(&format!("| `{ctrl}` ({rate} Hz, {delay})"));
        assert_eq!(
            sampled,
            format!("{word} {worst:.4}"),
            "{ctrl}@{task} sampled"
        );
        let run = cells(&format!("| `{ctrl}` |"));
        assert_eq!(
            run,
            format!("{:.2} / {:.0}", s.f_n.mean / KGF, s.e_n.rms * 1e6),
            "{ctrl}@{task} run"
        );
    }
}
