//! The committed tunes of the controllers from outside the thesis (docs/controllers/tuned.md,
//! from examples/tune_controllers.sh): each tuned scenario's sampled loop is still stable in every
//! mode along the path, at the rate and delay of its own `[implementation]` (the tuner's
//! stability constraint, every mode's max |z| < 1), so that a change to the code that makes a
//! committed tune stale fails here.

use deburr::analysis::sampled::{along_path, path_times};
use deburr::analysis::stability::Class;
use deburr::scenario;

#[test]
fn committed_tunes_are_still_stable_along_the_path() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/controllers/tuned");
    for name in [
        "admittance5-spring",
        "admittance5-servo-spring",
        "cartesian_impedance5",
        "parallel5",
    ] {
        let file = dir.join(name).join(format!("{name}-tuned.toml"));
        let sc = scenario::load(file.to_str().unwrap()).unwrap();
        let imp = sc
            .closed_loop()
            .implementation()
            .expect("a tuned scenario has the [implementation] it was tuned for")
            .clone();
        let path = along_path(
            sc.closed_loop(),
            &imp,
            sc.options(),
            sc.x0(),
            &path_times(1.0, sc.options().t_end, 11),
        )
        .unwrap();
        let worst = path
            .modes
            .iter()
            .map(|m| m.worst_radius)
            .fold(0.0, f64::max);
        assert_eq!(path.overall, Class::Stable, "{name}: max |z| {worst}");
    }
}
