//! Rerun recordings and SVG figures of `deburr reproduce --rerun DIR --out DIR`, read back and
//! held to the CSV of the same runs.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use re_chunk::Chunk;
use re_log_encoding::DecoderApp;
use re_log_types::{LogMsg, StoreKind};

/// (sim_time in s, values) rows of every entity with a Scalars component, and the row counts
/// of every entity.
struct Decoded {
    scalars: BTreeMap<String, Vec<(f64, Vec<f64>)>>,
    rows: BTreeMap<String, usize>,
}

fn decode(path: &Path) -> Decoded {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut out = Decoded {
        scalars: BTreeMap::new(),
        rows: BTreeMap::new(),
    };
    for msg in DecoderApp::decode_lazy(file) {
        let msg = msg.unwrap();
        let LogMsg::ArrowMsg(store, arrow) = &msg else {
            continue;
        };
        if store.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let entity = chunk.entity_path().to_string();
        let entity = entity.trim_start_matches('/').to_string();
        *out.rows.entry(entity.clone()).or_default() += chunk.num_rows();
        let times: Option<Vec<f64>> = chunk
            .timelines()
            .iter()
            .find(|(name, _)| name.as_str() == "sim_time")
            .map(|(_, col)| col.times_raw().iter().map(|ns| *ns as f64 * 1e-9).collect());
        for desc in chunk.component_descriptors() {
            if desc.component.as_str() == "Scalars:scalars" {
                let values: Vec<Vec<f64>> = chunk
                    .iter_slices::<f64>(desc.component)
                    .map(|s| s.to_vec())
                    .collect();
                let times = times
                    .clone()
                    .unwrap_or_else(|| vec![f64::NAN; values.len()]);
                out.scalars
                    .entry(entity.clone())
                    .or_default()
                    .extend(times.into_iter().zip(values));
            }
        }
    }
    for v in out.scalars.values_mut() {
        v.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    }
    out
}

/// Runs the CLI and requires success.
fn deburr(args: &[&str]) {
    let st = Command::new(env!("CARGO_BIN_EXE_deburr"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
}

#[test]
fn reproduce_writes_recordings_and_figures_that_read_back() {
    let dir = std::env::temp_dir().join(format!("deburr-rec-{}", std::process::id()));
    let (rrd, out) = (dir.join("rrd"), dir.join("out"));
    deburr(&[
        "reproduce",
        "--rerun",
        rrd.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);

    for name in deburr::scenario::THESIS_SCENARIOS {
        // the recording
        let path = rrd.join(format!("{name}.rrd"));
        let d = decode(&path);
        // the CSV of the same (deterministic) run
        let csv = dir.join(format!("{name}.csv"));
        let c = Command::new(env!("CARGO_BIN_EXE_deburr"))
            .args(["run", name, "--csv", csv.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(c.status.success());
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
        let rows: Vec<Vec<String>> = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        assert_eq!(rows.len(), 10_001);
        for (entity, column) in [
            ("errors/e_n", "e_n"),
            ("errors/e_t", "e_t"),
            ("forces/f_n", "f_n"),
            ("forces/f_t", "f_t"),
            ("torques/tau1", "tau1"),
            ("torques/tau2", "tau2"),
        ] {
            let series = d
                .scalars
                .get(entity)
                .unwrap_or_else(|| panic!("{name}: no {entity}"));
            assert_eq!(series.len(), rows.len(), "{name} {entity}: sample count");
            for (r, (t, v)) in rows.iter().zip(series) {
                let t_csv: f64 = r[col("t")].parse().unwrap();
                let v_csv: f64 = r[col(column)].parse().unwrap();
                assert!(
                    (t - t_csv).abs() < 1e-9,
                    "{name} {entity}: t {t} vs {t_csv}"
                );
                assert_eq!(v.len(), 1);
                assert!(
                    (v[0] - v_csv).abs() <= 1e-12 * v_csv.abs().max(1e-300),
                    "{name} {entity} at {t}: {} vs {v_csv}",
                    v[0]
                );
            }
        }
        // mode and contact agree with the CSV's
        let mode = &d.scalars["state/mode"];
        let contact = &d.scalars["state/contact"];
        for (k, r) in rows.iter().enumerate().step_by(37) {
            assert_eq!(contact[k].1[0], r[col("contact")].parse::<f64>().unwrap());
            let names = [
                "impedance",
                "hybrid_impedance",
                "position_force",
                "position",
                "force",
            ];
            assert!(names.contains(&r[col("mode_name")].as_str()));
            // the same index in both, and the name is the index's
            let index: usize = r[col("mode")].parse().unwrap();
            assert_eq!(mode[k].1[0], index as f64, "{name}: mode at row {k}");
            let sc = deburr::scenario::load(name).unwrap();
            assert_eq!(
                sc.closed_loop().controller().mode_names()[index],
                r[col("mode_name")]
            );
        }
        // the arm every 10 ms, the static geometry and the scenario text
        assert_eq!(
            d.rows.get("world/arm/links"),
            Some(&1001),
            "{name}: arm frames"
        );
        assert_eq!(d.rows.get("world/tool/frame"), Some(&1001));
        for e in [
            "world/contour",
            "world/edge/rough",
            "world/edge/ground",
            "world/tool/trail",
            "edge_mm/rough",
            "edge_mm/ground",
            "scenario",
        ] {
            assert!(d.rows.get(e).copied().unwrap_or(0) >= 1, "{name}: no {e}");
        }
        // torque limits logged beside the torques
        let lim = &d.scalars["torques/tau1_limit"][0].1;
        assert_eq!(lim, &vec![245.0, -245.0]);
        // constants are logged at the run's two ends only, not once per sample
        let rows = &d.scalars["torques/tau1_limit"];
        assert_eq!(rows.len(), 2, "{name}: tau1_limit rows");
        assert_eq!(rows[0].0, 0.0);
        assert!((rows[1].0 - 10.0).abs() < 1e-9, "{name}: {}", rows[1].0);

        // the figures: well-formed SVG carrying the expected series
        // each titled with its thesis figure (simulation N: 4.(2N+2) and 4.(2N+3), from 5 on
        // one later, past figure 4.12), a schedule's force mode shaded and keyed
        let n: u32 = name[3..].parse().unwrap();
        let fig = |panel: u32| 2 * n + 2 + u32::from(n >= 5) + panel;
        let scheduled = ["sim7", "sim8"].contains(&name);
        for (file, wants) in [
            (
                format!("{name}_errors.svg"),
                ["e_n, normal (µm)", "e_t, tangential (µm)"],
            ),
            (
                format!("{name}_forces.svg"),
                ["F_n, normal (kgf)", "F_t, tangential (kgf)"],
            ),
        ] {
            let panel = u32::from(file.ends_with("forces.svg"));
            let title = format!("Simulation {n} (thesis Fig. 4.{})", fig(panel));
            let svg = std::fs::read_to_string(out.join(&file)).unwrap();
            let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{file}: {e}"));
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
            for w in wants {
                assert!(texts.iter().any(|t| t.contains(w)), "{file} lacks {w}");
            }
            assert!(
                texts.iter().any(|t| t.trim().starts_with(&title)),
                "{file}: no {title}"
            );
            assert_eq!(
                texts.iter().any(|t| t.contains("force mode (shaded)")),
                scheduled,
                "{file}: force-mode key"
            );
            let lines = doc
                .descendants()
                .filter(|n| n.tag_name().name() == "polyline")
                .count();
            assert!(lines >= 2, "{file}: {lines} polylines");
        }
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("sim10_forces.svg")
            && report.contains("## Claims of chapter IV")
            && report.contains("contradicted")
    );
    assert_eq!(
        std::fs::read_dir(&rrd)
            .unwrap()
            .filter(|e| e
                .as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "rrd"))
            .count(),
        12
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// An adaptive run's recording holds the estimate beside the plant's values: Λ̂m and Λm
/// (m³/(s·kgf)), μ̂ and μ at every output sample, the loop's own estimates.
#[test]
fn adaptive_recording_shows_the_estimate_beside_the_truth() {
    use deburr::model::grinding::KGF;
    let name = "sim2-unknown-wheel-adaptive";
    let dir = std::env::temp_dir().join(format!("deburr-rec-adaptive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rrd = dir.join("run.rrd");
    deburr(&["run", name, "--rerun", rrd.to_str().unwrap()]);
    let d = decode(&rrd);
    let sc = deburr::scenario::load(name).unwrap();
    let (tr, _) =
        deburr::sim::simulate(sc.closed_loop(), sc.options(), sc.x0(), &mut |_| {}).unwrap();
    let est = deburr::analysis::estimation::loop_estimates(sc.closed_loop(), &tr).unwrap();
    assert!(est
        .iter()
        .zip(&tr.samples)
        .all(|(e, s)| e.removal_parameter == s.estimates.map(|x| x[0])
            && e.mu == s.estimates.map(|x| x[1])));
    let truth = &d.scalars["estimates/lambda_true"];
    assert_eq!(truth.len(), est.len());
    for ((t, v), e) in truth.iter().zip(&est) {
        assert!((t - e.t).abs() < 1e-9 && v[0] == e.true_removal_parameter * KGF);
    }
    let hat = &d.scalars["estimates/lambda_hat"];
    let with: Vec<_> = est
        .iter()
        .filter(|e| e.removal_parameter.is_some())
        .collect();
    assert_eq!(hat.len(), with.len());
    for ((t, v), e) in hat.iter().zip(with) {
        assert!(
            (t - e.t).abs() < 1e-9 && v[0] == e.removal_parameter.unwrap() * KGF,
            "t = {t}"
        );
    }
    assert_eq!(d.scalars["estimates/mu_true"].len(), est.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The claims a run decides on its own, and the Markdown the viewer shows for it: for
/// simulation 5, every outcome is about sim5 and decided (no "not checkable"), and the text holds
/// the title, each outcome's id and verdict, and the scenario file.
#[test]
fn a_runs_own_claims_and_its_scenario_text() {
    use deburr::analysis::{ClaimVerdict, Summary};
    let sc = deburr::scenario::load("sim5").unwrap();
    let (trace, stats) = deburr::study::run_scenario(&sc, &mut |_| {}).unwrap();
    let own = deburr::study::own_outcomes(&sc, &trace, stats);
    assert!(!own.is_empty());
    assert!(own
        .iter()
        .all(|o| o.scenario == "sim5" && o.verdict != ClaimVerdict::NotCheckable));
    let summary = Summary::of(sc.name(), &trace, sc.transient(), sc.force_limit(), stats);
    let md = deburr::record::scenario_markdown(
        sc.name(),
        &sc.file().title,
        &sc.origin(),
        &sc.source_text(),
        &summary,
        &own,
    );
    assert!(md.starts_with(&format!("# sim5 — {}", sc.file().title)));
    for o in &own {
        assert!(
            md.contains(&format!("**{}** `{}`", o.verdict.label(), o.id)),
            "{md}"
        );
    }
    assert!(md.contains("## Scenario file") && md.contains(sc.source_text().trim_end()));
}
