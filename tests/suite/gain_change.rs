//! An online gain change in the digital loop (sim::GainChange, docs/controllers/gain_change.md):
//! a change to the same controller changes nothing, a ramp moves every gain linearly, and a
//! change of law is refused.

use deburr::control::{Admittance, Gain};
use deburr::scenario;
use deburr::sim::{simulate, GainChange, Implementation, Noise, SimError};

fn digital(change: Option<GainChange>) -> Result<deburr::sim::Trace, SimError> {
    let sc = scenario::load("admittance5").unwrap();
    let mut imp = Implementation::new(1e-3, 1, None, Noise::NONE, None, None).unwrap();
    if let Some(c) = change {
        imp = imp.with_gain_change(c).unwrap();
    }
    let cl = sc
        .closed_loop()
        .clone()
        .with_implementation(Some(imp))
        .unwrap();
    let opts = sc.options().clone();
    let mut o = opts;
    o.t_end = 0.3;
    simulate(&cl, &o, sc.x0(), &mut |_| {}).map(|r| r.0)
}

/// A step at 0.1 s to the loop's own controller: every sample equal, to the bit.
#[test]
fn a_change_to_the_same_controller_changes_nothing() {
    let sc = scenario::load("admittance5").unwrap();
    let same = GainChange {
        at: 0.1,
        ramp: 0.0,
        to: sc.closed_loop().controller().clone(),
    };
    let (a, b) = (digital(None).unwrap(), digital(Some(same)).unwrap());
    assert_eq!(a.samples, b.samples);
    // And one that changes a gain leaves every sample before it alone and moves those after.
    let stiffer = GainChange {
        at: 0.1,
        ramp: 0.0,
        to: sc.closed_loop().controller().with_gain(
            0,
            Gain {
                kind: Admittance::STIFFNESS,
                axis: 0,
            },
            2e4,
        ),
    };
    let c = digital(Some(stiffer)).unwrap();
    for (x, y) in a.samples.iter().zip(&c.samples) {
        if x.t <= 0.1 {
            assert_eq!(x, y, "at t = {} s, before the change", x.t);
        }
    }
    assert_ne!(a.samples.last(), c.samples.last());
}

/// Halfway through the ramp every gain is the mean of its two values, before it none has
/// moved, after it the controller is the target.
#[test]
fn a_ramp_moves_every_gain_linearly() {
    let sc = scenario::load("admittance5").unwrap();
    let from = sc.closed_loop().controller().clone();
    let g = |kind, axis| Gain { kind, axis };
    let to = from
        .with_gain(0, g(Admittance::STIFFNESS, 0), 2000.0)
        .with_gain(0, g(Admittance::MASS, 1), 11.0);
    let change = GainChange {
        at: 1.0,
        ramp: 0.5,
        to: to.clone(),
    };
    assert!(change.controller_at(&from, 0.999).is_none());
    let mid = change.controller_at(&from, 1.25).unwrap();
    assert_eq!(mid.gain_value(0, g(Admittance::STIFFNESS, 0)), Some(1000.0));
    assert_eq!(mid.gain_value(0, g(Admittance::MASS, 1)), Some(8.25));
    assert_eq!(mid.gain_value(0, g(Admittance::MASS, 0)), Some(5.5));
    assert_eq!(change.controller_at(&from, 1.5).unwrap(), to);
}

/// The integrator states carry over a change, so the law must stay: another is refused before
/// any time passes, naming both.
#[test]
fn a_change_of_law_is_refused() {
    let other = scenario::load("parallel5").unwrap();
    let change = GainChange {
        at: 0.1,
        ramp: 0.0,
        to: other.closed_loop().controller().clone(),
    };
    match digital(Some(change)) {
        Err(SimError::Setup { message }) => {
            assert!(
                message.contains("admittance") && message.contains("parallel"),
                "{message}"
            )
        }
        other => panic!("{other:?}"),
    }
}
