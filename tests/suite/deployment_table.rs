//! The committed deployment table (docs/deployment/deployment.md, written by `deburr analyze all
//! --grid 0 --sample-rate 1000 --delay 1 --force-noise 0.5 --velocity-noise 1e-4 --out DIR`, the
//! table quoted in docs/deployment.md) is what the code computes now: each thesis scenario's row,
//! recomputed (the sampled assessment and its noisy and noise-free runs), is the committed one.

use deburr::record::{deployment_row, DEPLOYMENT_HEADER};
use deburr::scenario;
use deburr::sim::{Implementation, Noise};
use deburr::study::analyze_sampled;

#[test]
fn committed_deployment_table_is_current() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed = std::fs::read_to_string(root.join("docs/deployment/deployment.md")).unwrap();
    let imp = Implementation::new(
        1e-3,
        1,
        None,
        Noise {
            force_std: 0.5,
            q_std: 0.0,
            qd_std: 1e-4,
            seed: 1,
        },
        None,
        None,
    )
    .unwrap();
    let mut fresh = DEPLOYMENT_HEADER.to_string();
    for name in scenario::THESIS_SCENARIOS {
        let sc = scenario::load(name).unwrap();
        let r = analyze_sampled(&sc, &imp, 5.0).unwrap();
        fresh += &deployment_row(
            &r.analysis,
            sc.closed_loop().controller().mode_names()[0],
            r.simulated.as_ref(),
        );
    }
    assert_eq!(fresh, committed);
    let doc = std::fs::read_to_string(root.join("docs/deployment.md")).unwrap();
    for row in committed.lines().skip(2) {
        assert!(
            doc.contains(row),
            "docs/deployment.md quotes an old row: {row}"
        );
    }
}
