//! docs/model-sensitivity.md is what `deburr sensitivity` computes now: the ten scenarios and
//! the claims under each force-law variant beside the thesis' law (docs/model-variants.md); its
//! figures are well-formed SVG with a series per law.

#[test]
fn the_committed_sensitivity_table_is_the_commands() {
    let (table, figures) = deburr::study::sensitivity().unwrap();
    assert_eq!(figures.len(), 10);
    for (name, svg) in &figures {
        roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            svg.contains("round_wheel") && svg.contains("exact_arc"),
            "{name}"
        );
    }
    let committed = include_str!("../../docs/model-sensitivity.md");
    assert!(
        table == committed,
        "docs/model-sensitivity.md is stale: run `deburr sensitivity --out docs/model-sensitivity.md`\n{table}"
    );
    // The one claim the exact arc decides otherwise, and why (docs/model-variants.md).
    assert!(table.contains("`inner-loop-needs-fast-computation-impedance` (sim1): confirmed under the thesis' law, contradicted under exact_arc"));
}
