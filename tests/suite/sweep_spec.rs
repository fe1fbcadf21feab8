//! Sweep files (docs/sweeps.md): dotted paths set in a scenario's TOML tree, the designs' points
//! (grid order, zip, Monte Carlo determinism, the Latin hypercube's strata), and every point
//! validated as a scenario, with errors naming the point, the field, the value and the rule.

use std::path::Path;

use deburr::sweep::path::{self, PathError};
use deburr::sweep::{design, Design, PointError, Sweep, Values};
use statrs::distribution::{ContinuousCDF, Normal};
use toml::{Table, Value};

fn table(text: &str) -> Table {
    toml::from_str(text).unwrap()
}

#[test]
fn dotted_path_sets_keys_indices_and_creates_tables() {
    let mut t = table("[a]\nx = 1.0\nn = 3\n[[a.list]]\nseed = 1\n[[a.list]]\nseed = 2\n");
    path::set(&mut t, "a.x", Value::Float(2.5)).unwrap();
    assert_eq!(t["a"]["x"], Value::Float(2.5));
    // An integer field takes an integral number as an integer.
    path::set(&mut t, "a.list[1].seed", Value::Float(7.0)).unwrap();
    assert_eq!(t["a"]["list"][1]["seed"], Value::Integer(7));
    assert_eq!(t["a"]["list"][0]["seed"], Value::Integer(1));
    // A missing section is created.
    path::set(&mut t, "b.c.d", Value::Float(1.0)).unwrap();
    assert_eq!(t["b"]["c"]["d"], Value::Float(1.0));
    assert_eq!(
        path::set(&mut t, "a.n", Value::Float(1.5)),
        Err(PathError::NotInteger {
            path: "a.n".into(),
            value: 1.5
        })
    );
    assert_eq!(
        path::set(&mut t, "a.list[2].seed", Value::Integer(1)),
        Err(PathError::OutOfRange {
            path: "a.list[2].seed".into(),
            array: "a.list".into(),
            index: 2,
            len: 2
        })
    );
    assert!(matches!(
        path::set(&mut t, "a.x.y", Value::Integer(1)),
        Err(PathError::NotContainer { found: "float", .. })
    ));
    for bad in ["", "a..b", "a[", "a[x]", "a[0]b", "a b"] {
        assert!(
            matches!(path::parse(bad), Err(PathError::Syntax { .. })),
            "{bad:?} parsed"
        );
    }
    assert_eq!(
        path::parse("edge.burrs[0].seed").unwrap().len(),
        4,
        "edge, burrs, [0], seed"
    );
}

fn floats(v: &[f64]) -> Values {
    Values::List(v.iter().map(|&x| Value::Float(x)).collect())
}

#[test]
fn grid_is_the_product_with_the_last_axis_fastest_and_zip_pairs() {
    let axes = [floats(&[1.0, 2.0]), floats(&[10.0, 20.0, 30.0])];
    let g = design::points(Design::Grid, &axes, None, 1);
    assert_eq!(g.len(), 6);
    assert_eq!(g[0], vec![Value::Float(1.0), Value::Float(10.0)]);
    assert_eq!(g[1], vec![Value::Float(1.0), Value::Float(20.0)]);
    assert_eq!(g[5], vec![Value::Float(2.0), Value::Float(30.0)]);
    let z = design::points(
        Design::Zip,
        &[floats(&[1.0, 2.0]), floats(&[5.0, 6.0])],
        None,
        1,
    );
    assert_eq!(
        z,
        vec![
            vec![Value::Float(1.0), Value::Float(5.0)],
            vec![Value::Float(2.0), Value::Float(6.0)]
        ]
    );
}

fn column(points: &[Vec<Value>], k: usize) -> Vec<f64> {
    points.iter().map(|p| p[k].as_float().unwrap()).collect()
}

#[test]
fn monte_carlo_is_seeded_and_keeps_its_first_points() {
    let axes = [
        Values::Uniform {
            low: -1.0,
            high: 1.0,
        },
        Values::LogUniform {
            low: 1e-9,
            high: 1e-7,
        },
        Values::Normal {
            mean: 5.0,
            std: 2.0,
        },
    ];
    let a = design::points(Design::MonteCarlo, &axes, Some(2000), 7);
    let b = design::points(Design::MonteCarlo, &axes, Some(2000), 7);
    let more = design::points(Design::MonteCarlo, &axes, Some(2500), 7);
    let other = design::points(Design::MonteCarlo, &axes, Some(2000), 8);
    assert_eq!(a, b);
    assert_eq!(a[..], more[..2000]);
    assert_ne!(a, other);
    let u = column(&a, 0);
    assert!(u.iter().all(|x| (-1.0..1.0).contains(x)));
    let l = column(&a, 1);
    assert!(l.iter().all(|x| (1e-9..1e-7).contains(x)));
    // Moments, to several standard errors: uniform mean 0 (s.e. 0.013), log10 of the
    // log-uniform mean −8 (s.e. 0.013), normal mean 5 (s.e. 0.045) and std 2.
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(mean(&u).abs() < 0.05, "{}", mean(&u));
    let lg: Vec<f64> = l.iter().map(|x| x.log10()).collect();
    assert!((mean(&lg) + 8.0).abs() < 0.05, "{}", mean(&lg));
    let n = column(&a, 2);
    let m = mean(&n);
    let sd = (n.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n.len() - 1) as f64).sqrt();
    assert!((m - 5.0).abs() < 0.2, "{m}");
    assert!((sd - 2.0).abs() < 0.15, "{sd}");
}

#[test]
fn latin_hypercube_uses_each_stratum_once() {
    let n = 37;
    let axes = [
        Values::Uniform {
            low: 0.0,
            high: 1.0,
        },
        Values::LogUniform {
            low: 1.0,
            high: 100.0,
        },
        floats(&[
            1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0,
            17.0, 18.0, 19.0, 20.0, 21.0, 22.0, 23.0, 24.0, 25.0, 26.0, 27.0, 28.0, 29.0, 30.0,
            31.0, 32.0, 33.0, 34.0, 35.0, 36.0, 37.0,
        ]),
    ];
    let p = design::points(Design::LatinHypercube, &axes, Some(n), 3);
    assert_eq!(p.len(), n);
    let strata = |u: Vec<f64>| {
        let mut s: Vec<usize> = u.iter().map(|x| (x * n as f64).floor() as usize).collect();
        s.sort();
        s
    };
    let all: Vec<usize> = (0..n).collect();
    assert_eq!(strata(column(&p, 0)), all);
    let logs: Vec<f64> = column(&p, 1).iter().map(|x| x.log10() / 2.0).collect();
    assert_eq!(strata(logs), all);
    // A list of n values: each value once.
    let mut listed = column(&p, 2);
    listed.sort_by(f64::total_cmp);
    assert_eq!(listed, (1..=n).map(|i| i as f64).collect::<Vec<_>>());
    assert_ne!(
        column(&p, 0),
        column(
            &design::points(Design::LatinHypercube, &axes, Some(n), 4),
            0
        )
    );
}

#[test]
fn latin_hypercube_stratifies_a_normal_axis() {
    let n = 50;
    let axes = [Values::Normal {
        mean: 0.7,
        std: 0.05,
    }];
    let p = design::points(Design::LatinHypercube, &axes, Some(n), 9);
    // Φ((x − μ)/σ) puts each point in its own stratum of probability 1/n.
    let phi = Normal::new(0.7, 0.05).unwrap();
    let mut strata: Vec<usize> = column(&p, 0)
        .iter()
        .map(|&x| (phi.cdf(x) * n as f64).floor() as usize)
        .collect();
    strata.sort();
    assert_eq!(strata, (0..n).collect::<Vec<_>>());
    // The quantile function at a published point: Φ⁻¹(0.975) = 1.959963984540054.
    let z = Normal::new(0.0, 1.0).unwrap().inverse_cdf(0.975);
    assert!((z - 1.959_963_984_540_054).abs() < 1e-12, "{z}");
}

fn sweep(text: &str) -> Result<Sweep, PointError> {
    Sweep::from_toml(text, "test.toml", Path::new("."))
}

#[test]
fn every_point_is_a_validated_scenario() {
    let s = sweep(
        r#"
        base = "sim5"
        design = "grid"
        [[axis]]
        path = "grinding.removal_parameter_kgf"
        log = { from = 1e-9, to = 1e-7, n = 3 }
        [[axis]]
        path = "edge.burrs[0].seed"
        values = [1, 2]
        "#,
    )
    .unwrap();
    assert_eq!(s.scenarios.len(), 6);
    // A log range is exact at its ends, as a lin range is.
    assert_eq!(s.points[0][0], Value::Float(1e-9));
    assert_eq!(s.points[5][0], Value::Float(1e-7));
    let base = deburr::scenario::load("sim5").unwrap();
    let lambda0 = base.closed_loop().grinding().removal_parameter;
    // Λm scales with the kgf value: 1e-9 is a tenth of the base's 1e-8.
    let ratio = s.scenarios[0].closed_loop().grinding().removal_parameter / lambda0;
    assert!((ratio - 0.1).abs() < 1e-12, "{ratio}");
    let ratio = s.scenarios[5].closed_loop().grinding().removal_parameter / lambda0;
    assert!((ratio - 10.0).abs() < 1e-9, "{ratio}");
    // The point's scenario text carries the values.
    let text: Table = toml::from_str(&s.scenarios[3].source_text()).unwrap();
    let kgf = text["grinding"]["removal_parameter_kgf"]
        .as_float()
        .unwrap();
    assert!((kgf / 1e-8 - 1.0).abs() < 1e-12, "{kgf}");
    assert_eq!(text["edge"]["burrs"][0]["seed"], Value::Integer(2));
}

/// Sweep files on sim5 (the header `base = "sim5"` added) with what their error must say.
const BAD: &[(&str, &[&str])] = &[
    // A value breaking the field's rule: the point, its values, the scenario's field and rule.
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.removal_parameter_kgf'\nvalues = [1e-8, -1e-8]",
        &["point 1", "grinding.removal_parameter_kgf = -1e-8", "invalid grinding.removal_parameter_kgf"],
    ),
    // An unknown field: the scenario's parser names it.
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.removal_parameter_kfg'\nvalues = [1e-8]",
        &["point 0", "removal_parameter_kfg"],
    ),
    // A wrong type.
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nvalues = ['high']",
        &["point 0", "grinding.mu = \"high\""],
    ),
    // An index past the end.
    (
        "design = 'grid'\n[[axis]]\npath = 'edge.burrs[3].seed'\nvalues = [2]",
        &["out of range", "edge.burrs"],
    ),
    // Design rules.
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nuniform = { low = 0.5, high = 0.9 }",
        &["axis[0]", "monte_carlo"],
    ),
    (
        "design = 'zip'\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5, 0.6]\n\
         [[axis]]\npath = 'grinding.width'\nvalues = [0.01]",
        &["axis[1]", "2 values"],
    ),
    (
        "design = 'monte_carlo'\n[[axis]]\npath = 'grinding.mu'\nnormal = { mean = 0.7, std = 0.05 }",
        &["points = missing"],
    ),
    (
        "design = 'monte_carlo'\npoints = 4\n[[axis]]\npath = 'grinding.mu'\n\
         normal = { mean = 0.7, std = 0.0 }",
        &["axis[0].normal", "std > 0"],
    ),
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]\n\
         lin = { from = 0.5, to = 0.9, n = 3 }",
        &["exactly one"],
    ),
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nuniform = { low = 0.9, high = 0.5 }",
        &["axis[0].uniform", "low < high"],
    ),
    // Too many points to build before running.
    (
        "design = 'monte_carlo'\npoints = 2000000\n[[axis]]\npath = 'grinding.mu'\n\
         uniform = { low = 0.5, high = 0.9 }",
        &["2000000 points", "at most 1000000"],
    ),
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nlin = { from = 0.5, to = 0.9, n = 2000 }\n\
         [[axis]]\npath = 'grinding.width'\nlin = { from = 0.005, to = 0.02, n = 2000 }",
        &["4000000 points"],
    ),
    (
        "design = 'grid'\n[[axis]]\npath = 'grinding.mu'\nlin = { from = 0.5, to = 0.9, n = 1000000000000 }",
        &["axis[0].lin", "1 ≤ n ≤ 1000000"],
    ),
    // Claims: unknown, or not decidable on one run.
    (
        "design = 'grid'\nclaims = ['sim5-acurate']\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["claims[0]", "no such claim"],
    ),
    (
        "design = 'grid'\nclaims = ['sim5-accurate-position', 'sim5-superior-to-impedance']\n\
         [[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["claims[1]", "deburr reproduce"],
    ),
    // Stability sweeps: their own metrics, a positive operating time, no claims; a run sweep
    // has no operating time.
    (
        "design = 'grid'\nevaluate = 'stability'\nmetrics = ['rms_e_n']\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["metrics[0]", "\"rms_e_n\"", "spectral_abscissa_plunging"],
    ),
    (
        "design = 'grid'\nevaluate = 'stability'\noperating_time = -1.0\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["operating_time", "-1", "> 0"],
    ),
    (
        "design = 'grid'\nevaluate = 'stability'\nclaims = ['sim5-accurate-position']\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["claims", "a stability sweep has none"],
    ),
    (
        "design = 'grid'\noperating_time = 5.0\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["operating_time", "evaluate = \"stability\""],
    ),
    (
        "design = 'grid'\nevaluate = 'stabilty'\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]",
        &["unknown variant", "stabilty"],
    ),
    // A time scale that is not > 0 is refused like any invalid scenario field.
    (
        "design = 'grid'\n[[axis]]\npath = 'trajectory.time_scale'\nvalues = [1.0, 0.0]",
        &["point 1", "trajectory.time_scale = 0.0", "> 0"],
    ),
];

#[test]
fn bad_axes_name_the_point_field_value_and_rule() {
    for (body, wanted) in BAD {
        let m = sweep(&format!("base = 'sim5'\n{body}"))
            .unwrap_err()
            .to_string();
        for w in *wanted {
            assert!(m.contains(w), "{body}: {m} lacks {w}");
        }
    }
    let m = sweep("base = 'no-such-scenario'\ndesign = 'grid'\n[[axis]]\npath = 'grinding.mu'\nvalues = [0.5]")
        .unwrap_err()
        .to_string();
    assert!(m.contains("no-such-scenario"), "{m}");
}
