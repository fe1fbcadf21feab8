//! The sweep's aggregate per metric over the points that ran: mean, standard deviation, a 95 %
//! confidence interval of the mean, quantiles; and the fraction of points per status.

use super::run::PointResult;

/// One metric over the points where it has a value.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricAggregate {
    pub metric: String,
    /// Points with a value.
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n − 1); NaN for n < 2.
    pub std: f64,
    /// mean ∓ 1.96 std/√n: the normal approximation to the mean's 95 % interval (for n ≥ 30 or
    /// so; the table says n).
    pub ci95: (f64, f64),
    pub min: f64,
    /// The 5, 25, 50, 75 and 95 % quantiles, linear between order statistics (Hyndman & Fan's
    /// definition 7, R's default).
    pub quantiles: [f64; 5],
    pub max: f64,
}

/// The levels of [`MetricAggregate::quantiles`].
pub const LEVELS: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// Quantile p of sorted values, definition 7: x[(n − 1)p] interpolated.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The aggregate of each metric (in the sweep file's order) over `results`.
pub fn aggregate(names: &[String], results: &[PointResult]) -> Vec<MetricAggregate> {
    names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let mut v: Vec<f64> = results
                .iter()
                .filter_map(|r| r.metrics.get(k).copied().flatten())
                .filter(|x| x.is_finite())
                .collect();
            v.sort_by(f64::total_cmp);
            let n = v.len();
            let mean = v.iter().sum::<f64>() / n as f64;
            let std = if n >= 2 {
                (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
            } else {
                f64::NAN
            };
            let half = 1.96 * std / (n as f64).sqrt();
            MetricAggregate {
                metric: name.clone(),
                n,
                mean,
                std,
                ci95: (mean - half, mean + half),
                min: v.first().copied().unwrap_or(f64::NAN),
                quantiles: LEVELS.map(|p| quantile(&v, p)),
                max: v.last().copied().unwrap_or(f64::NAN),
            }
        })
        .collect()
}

/// The number of points per status, in order of first appearance.
pub fn statuses(results: &[PointResult]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for r in results {
        match out.iter_mut().find(|(s, _)| *s == r.status) {
            Some((_, c)) => *c += 1,
            None => out.push((r.status.clone(), 1)),
        }
    }
    out
}

/// One claim over the points whose run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimAggregate {
    pub claim: String,
    /// Points whose run ended (the claim was decided on them).
    pub decided: usize,
    pub confirmed: usize,
    pub contradicted: usize,
    pub not_checkable: usize,
    /// confirmed / decided.
    pub fraction: f64,
    /// Wilson's 95 % score interval of the fraction (Wilson 1927), which stays inside [0, 1]
    /// and is not empty at 0 or 1.
    pub ci95: (f64, f64),
}

/// Wilson's score interval for k successes in n trials at z = 1.96.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let (k, n, z) = (k as f64, n as f64, 1.96f64);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Each claim (in the sweep's order) over `results`.
pub fn claims(ids: &[String], results: &[PointResult]) -> Vec<ClaimAggregate> {
    ids.iter()
        .enumerate()
        .map(|(k, id)| {
            let v: Vec<&str> = results
                .iter()
                .filter_map(|r| r.claims.get(k).map(String::as_str))
                .collect();
            let count = |w: &str| v.iter().filter(|&&x| x == w).count();
            let (c, x, nc) = (
                count("confirmed"),
                count("contradicted"),
                count("not checkable"),
            );
            ClaimAggregate {
                claim: id.clone(),
                decided: v.len(),
                confirmed: c,
                contradicted: x,
                not_checkable: nc,
                fraction: c as f64 / v.len() as f64,
                ci95: wilson(c, v.len()),
            }
        })
        .collect()
}

/// A stability sweep's verdict in one contact mode: at how many points the linearised loop is
/// stable (spectral abscissa < 0) and marginal (= 0) there, of all points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StabilityCount {
    /// The contact mode (`plunging`, `retracting`).
    pub mode: &'static str,
    pub stable: usize,
    pub marginal: usize,
    pub points: usize,
}

/// The verdict per contact mode of a sweep whose metrics (`names`, in the results' order)
/// include a robustness map's spectral abscissae (analysis::stability::STABILITY_METRICS);
/// none for another sweep.
pub fn stability_counts(names: &[String], results: &[PointResult]) -> Vec<StabilityCount> {
    use crate::analysis::stability::STABILITY_METRICS;
    const MODES: [&str; 2] = ["plunging", "retracting"];
    let mut out = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let Some(m) = (0..2).find(|&m| name == STABILITY_METRICS[m]) else {
            continue;
        };
        let count = |f: &dyn Fn(f64) -> bool| {
            results
                .iter()
                .filter(|r| r.metrics[k].is_some_and(f))
                .count()
        };
        out.push(StabilityCount {
            mode: MODES[m],
            stable: count(&|a| a < 0.0),
            marginal: count(&|a| a == 0.0),
            points: results.len(),
        });
    }
    out
}
