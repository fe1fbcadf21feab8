//! The tuned scenario files committed with docs/tuning.md, re-verified from disk: each loads on
//! its own, and its own gains meet every linear constraint the tune certified (the sampled loop
//! of its `[implementation]` stable with the margin along the path, over the box, in every
//! mode; the 6 dB gain margin; no saturation on the flat edge), at the tune's density.

use deburr::tune::{check, TuneSettings};

#[test]
fn tuned_files_in_the_docs_meet_their_constraints() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/tuning");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("docs/tuning exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no tuned files in {}", dir.display());
    for f in files {
        let sc = deburr::scenario::load(f.to_str().unwrap()).expect("the tuned file loads");
        let imp = sc
            .closed_loop()
            .implementation()
            .cloned()
            .expect("a tuned file carries its [implementation]");
        let ev = check(&sc, &imp, &TuneSettings::default()).expect("checked");
        assert!(ev.failure.is_none(), "{}: {:?}", f.display(), ev.failure);
        for c in &ev.constraints {
            assert!(
                c.met(),
                "{}: {} not met: {} = {} > {} ({})",
                f.display(),
                c.name,
                c.what,
                c.value,
                c.limit,
                c.worst_at
            );
        }
    }
}
