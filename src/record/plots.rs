//! SVG figures like the thesis' figures 4.4–4.24: (a) position errors, (b) forces, against time.

use plotters::prelude::*;

/// The colours of the modes in the pole maps (continuous and z-plane), in mode order.
pub(super) const MODE_COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

use crate::model::grinding::KGF;
use crate::sim::Trace;

type Series<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

fn chart(title: &str, y_label: &str, series: &[Series<'_>], t_end: f64) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, _, pts) in series {
            for (_, v) in pts {
                if v.is_finite() {
                    lo = lo.min(*v);
                    hi = hi.max(*v);
                }
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05).max(1e-12);
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc("time (s)")
            .y_desc(y_label)
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, color, pts) in series {
            let color = *color;
            c.draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(1)))
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn t_end(trace: &Trace) -> f64 {
    trace.samples.last().map(|s| s.t).unwrap_or(1.0).max(1e-9)
}

/// Figure (a): e_n and e_t (µm) against time; series named "e_n (µm)", "e_t (µm)".
pub fn plot_errors(title: &str, trace: &Trace) -> Result<String, String> {
    let s = &trace.samples;
    chart(
        title,
        "position error (µm)",
        &[
            (
                "e_n (µm)",
                BLUE,
                s.iter().map(|p| (p.t, p.e_n * 1e6)).collect(),
            ),
            (
                "e_t (µm)",
                RED,
                s.iter().map(|p| (p.t, p.e_t * 1e6)).collect(),
            ),
        ],
        t_end(trace),
    )
}

/// An adaptive run's estimates against time (docs/adaptive.md): Λ̂m and the plant's Λm in
/// 1e-9 m³/(s·kgf), from the first estimate on.
pub fn plot_estimates(
    title: &str,
    est: &[crate::analysis::estimation::EstimateSample],
) -> Result<String, String> {
    let unit = 1e-9 / KGF;
    let t_end = est.last().map_or(1.0, |e| e.t).max(1e-9);
    chart(
        title,
        "Λm (1e-9 m³/(s·kgf))",
        &[
            (
                "estimate of Λm",
                BLUE,
                est.iter()
                    .filter_map(|e| e.removal_parameter.map(|l| (e.t, l / unit)))
                    .collect(),
            ),
            (
                "plant Λm",
                BLACK,
                est.iter()
                    .map(|e| (e.t, e.true_removal_parameter / unit))
                    .collect(),
            ),
        ],
        t_end,
    )
}

/// Figure (b): F_n and F_t (kgf) against time, with the force limit if there is one.
pub fn plot_forces(title: &str, trace: &Trace, limit: Option<f64>) -> Result<String, String> {
    let s = &trace.samples;
    let mut series = vec![
        (
            "F_n (kgf)",
            BLUE,
            s.iter().map(|p| (p.t, p.f_n / KGF)).collect::<Vec<_>>(),
        ),
        (
            "F_t (kgf)",
            RED,
            s.iter().map(|p| (p.t, p.f_t / KGF)).collect(),
        ),
    ];
    if let Some(l) = limit {
        series.push((
            "F_limit (kgf)",
            BLACK,
            vec![(0.0, l / KGF), (t_end(trace), l / KGF)],
        ));
    }
    chart(title, "force (kgf)", &series, t_end(trace))
}

/// F_n (kgf) against time of one scenario under several force laws (docs/model-variants.md),
/// one series per law, with the force limit if there is one.
pub fn plot_laws(
    title: &str,
    runs: &[(&str, &Trace)],
    limit: Option<f64>,
) -> Result<String, String> {
    let colors = [BLUE, RED, GREEN, MAGENTA];
    let end = runs.iter().map(|(_, t)| t_end(t)).fold(1e-9, f64::max);
    let mut series: Vec<Series<'_>> = runs
        .iter()
        .zip(colors.iter().cycle())
        .map(|((name, trace), color)| {
            (
                *name,
                *color,
                trace.samples.iter().map(|p| (p.t, p.f_n / KGF)).collect(),
            )
        })
        .collect();
    if let Some(l) = limit {
        series.push(("F_limit", BLACK, vec![(0.0, l / KGF), (end, l / KGF)]));
    }
    chart(title, "F_n (kgf)", &series, end)
}
