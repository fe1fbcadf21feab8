//! A sweep's tables as CSV: `results.csv` (one row per point: index, identity, the axes' values,
//! status, the metrics, the failure's message; the same bytes for the same sweep on any number of
//! shards), `timings.csv` (wall time per point) and `aggregate.csv` (per metric).

use super::aggregate::{ClaimAggregate, MetricAggregate, LEVELS};
use super::run::PointResult;
use super::SweepFile;

fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
    }
}

fn csv_text(header: Vec<String>, rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header).expect("in memory");
    for r in rows {
        w.write_record(&r).expect("in memory");
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8 fields")
}

/// `results.csv`: rows in point order; a metric without a value is an empty field. Units: the
/// metrics' own (SI; `_kgf` in kilogram-force), see docs/sweeps.md.
pub fn results_csv(file: &SweepFile, results: &[PointResult]) -> String {
    let mut header: Vec<String> = vec!["index".into(), "id".into()];
    header.extend(file.axes.iter().map(|a| a.path.clone()));
    header.push("status".into());
    header.extend(file.metrics.iter().cloned());
    header.extend(file.claims.iter().map(|c| format!("claim:{c}")));
    header.push("message".into());
    csv_text(
        header,
        results.iter().map(|r| {
            let mut row = vec![r.index.to_string(), r.id.clone()];
            row.extend(r.values.iter().cloned());
            row.push(r.status.clone());
            row.extend(r.metrics.iter().map(|m| m.map_or(String::new(), number)));
            row.extend(
                (0..file.claims.len()).map(|k| r.claims.get(k).cloned().unwrap_or_default()),
            );
            row.push(r.message.clone());
            row
        }),
    )
}

/// `timings.csv`: index, id, wall_time_s.
pub fn timings_csv(results: &[PointResult]) -> String {
    csv_text(
        vec!["index".into(), "id".into(), "wall_time_s".into()],
        results.iter().map(|r| {
            vec![
                r.index.to_string(),
                r.id.clone(),
                format!("{:.6}", r.wall_time_s),
            ]
        }),
    )
}

/// `aggregate.csv`: per metric n, mean, std, the mean's 95 % interval, min, quantiles, max.
pub fn aggregate_csv(rows: &[MetricAggregate]) -> String {
    let mut header: Vec<String> = ["metric", "n", "mean", "std", "ci95_low", "ci95_high", "min"]
        .map(String::from)
        .to_vec();
    header.extend(LEVELS.map(|p| format!("p{:02}", (p * 100.0).round() as u32)));
    header.push("max".into());
    csv_text(
        header,
        rows.iter().map(|a| {
            let mut row = vec![
                a.metric.clone(),
                a.n.to_string(),
                number(a.mean),
                number(a.std),
                number(a.ci95.0),
                number(a.ci95.1),
                number(a.min),
            ];
            row.extend(a.quantiles.iter().map(|&q| number(q)));
            row.push(number(a.max));
            row
        }),
    )
}

/// `results.parquet`: the columns of [`results_csv`], typed: `index` UInt64; `id`, `status` and
/// `message` Utf8; an axis Float64 where every value is a number, else Utf8 (its values as
/// text); each metric Float64, null where it has no value. The same bytes for the same results.
pub fn results_parquet(
    file: &SweepFile,
    results: &[PointResult],
) -> Result<Vec<u8>, parquet::errors::ParquetError> {
    use std::sync::Arc;

    use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
    use arrow_schema::{DataType, Field, Schema};

    let mut fields = vec![
        Field::new("index", DataType::UInt64, false),
        Field::new("id", DataType::Utf8, false),
    ];
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from_iter_values(
            results.iter().map(|r| r.index as u64),
        )),
        Arc::new(StringArray::from_iter_values(results.iter().map(|r| &r.id))),
    ];
    for (k, a) in file.axes.iter().enumerate() {
        let numbers: Option<Vec<f64>> = results
            .iter()
            .map(|r| r.values[k].parse::<f64>().ok())
            .collect();
        match numbers {
            Some(v) => {
                fields.push(Field::new(&a.path, DataType::Float64, false));
                columns.push(Arc::new(Float64Array::from(v)));
            }
            None => {
                fields.push(Field::new(&a.path, DataType::Utf8, false));
                columns.push(Arc::new(StringArray::from_iter_values(
                    results.iter().map(|r| &r.values[k]),
                )));
            }
        }
    }
    fields.push(Field::new("status", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from_iter_values(
        results.iter().map(|r| &r.status),
    )));
    for (k, m) in file.metrics.iter().enumerate() {
        fields.push(Field::new(m, DataType::Float64, true));
        columns.push(Arc::new(Float64Array::from(
            results
                .iter()
                .map(|r| r.metrics[k])
                .collect::<Vec<Option<f64>>>(),
        )));
    }
    for (k, c) in file.claims.iter().enumerate() {
        fields.push(Field::new(format!("claim:{c}"), DataType::Utf8, true));
        columns.push(Arc::new(StringArray::from(
            results
                .iter()
                .map(|r| r.claims.get(k).cloned())
                .collect::<Vec<Option<String>>>(),
        )));
    }
    fields.push(Field::new("message", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from_iter_values(
        results.iter().map(|r| &r.message),
    )));
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), columns)?;
    let mut bytes = Vec::new();
    let mut w = parquet::arrow::ArrowWriter::try_new(&mut bytes, schema, None)?;
    w.write(&batch)?;
    w.close()?;
    Ok(bytes)
}

fn code(v: crate::analysis::ClaimVerdict) -> &'static str {
    match v {
        crate::analysis::ClaimVerdict::Confirmed => "confirmed",
        crate::analysis::ClaimVerdict::Contradicted => "contradicted",
        crate::analysis::ClaimVerdict::NotCheckable => "not_checkable",
    }
}

/// `claims_over_seeds.csv`: one row per claim, one column per seed, the verdict.
pub fn claims_over_seeds_csv(t: &super::seeds::ClaimsOverSeeds) -> String {
    let mut header = vec!["claim".to_string(), "scenario".to_string()];
    header.extend(t.seeds.iter().map(|s| format!("seed_{s}")));
    csv_text(
        header,
        (0..t.claims.len()).map(|k| {
            let mut row = vec![t.claims[k].clone(), t.scenarios[k].clone()];
            row.extend(t.verdicts[k].iter().map(|&v| code(v).to_string()));
            row
        }),
    )
}

/// The claims-over-seeds report: the verdict first, then per claim its verdict on seed 1 and
/// how many edges confirm it; a claim that seed 1 confirms and most edges do not is flagged, and
/// the reverse.
pub fn claims_over_seeds_markdown(t: &super::seeds::ClaimsOverSeeds) -> String {
    use crate::analysis::ClaimVerdict;
    let n = t.seeds.len();
    let first = t.seeds.iter().position(|&s| s == 1);
    let (mut every, mut never, mut unchecked, mut fixed) = (0, 0, 0, 0);
    let mut mixed = Vec::new();
    let mut rows = String::new();
    for k in 0..t.claims.len() {
        let (c, x, nc) = t.counts(k);
        let seed1 = first.map(|i| t.verdicts[k][i]);
        let flag = if !t.edge_dependent[k] {
            fixed += 1;
            "the same on every edge (no random burrs, or decided on a flat edge)".to_string()
        } else if c == n {
            every += 1;
            String::new()
        } else if x == n {
            never += 1;
            String::new()
        } else if nc == n {
            unchecked += 1;
            String::new()
        } else {
            mixed.push(t.claims[k].clone());
            match seed1 {
                Some(ClaimVerdict::Confirmed) if 2 * c < n => {
                    "**holds for seed 1, not for most edges**".to_string()
                }
                Some(ClaimVerdict::Contradicted) if 2 * c > n => {
                    "**fails for seed 1, holds for most edges**".to_string()
                }
                _ => "depends on the edge".to_string(),
            }
        };
        rows += &format!(
            "| {} | {} | {} | {c}/{n} ({:.0} %) | {x} | {nc} | {flag} |\n",
            t.claims[k],
            t.scenarios[k],
            seed1.map_or("—", |v| v.label()),
            100.0 * c as f64 / n as f64,
        );
    }
    let mut out = format!(
        "# The thesis' claims over {n} random edges\n\n\
         Each claim decided on burr seeds {}–{} (written by `deburr reproduce --seeds {n} --out \
         DIR`; the verdicts per seed are in claims_over_seeds.csv).\n\n\
         **{} claims. Depending on the edge: {}{}. The same on every edge: {every} confirmed, \
         {never} contradicted, {unchecked} not checkable; {fixed} more do not depend on the \
         edge at all.**\n\n",
        t.seeds.first().copied().unwrap_or(0),
        t.seeds.last().copied().unwrap_or(0),
        t.claims.len(),
        mixed.len(),
        if mixed.is_empty() {
            String::new()
        } else {
            format!(" ({})", mixed.join(", "))
        },
    );
    out += "| claim | scenario | seed 1 | confirmed | contradicted | not checkable | |\n";
    out += "|---|---|---|---|---|---|---|\n";
    out + &rows
}

/// `claims.csv`: per claim, the points it was decided on, the verdicts' counts, the fraction
/// confirmed and its 95 % Wilson interval.
pub fn claims_csv(rows: &[ClaimAggregate]) -> String {
    csv_text(
        [
            "claim",
            "decided",
            "confirmed",
            "contradicted",
            "not_checkable",
            "fraction_confirmed",
            "ci95_low",
            "ci95_high",
        ]
        .map(String::from)
        .to_vec(),
        rows.iter().map(|a| {
            vec![
                a.claim.clone(),
                a.decided.to_string(),
                a.confirmed.to_string(),
                a.contradicted.to_string(),
                a.not_checkable.to_string(),
                number(a.fraction),
                number(a.ci95.0),
                number(a.ci95.1),
            ]
        }),
    )
}
