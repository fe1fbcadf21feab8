//! SVG figures like the thesis' figures 4.4–4.24: (a) position errors, (b) forces, against time;
//! titled with the thesis figure ([`super::chart::figure_title`]), the legend beside the data, a
//! gain schedule's force-mode intervals shaded, and a second panel from t = T/10 on when a
//! start-up transient sets the scale.

use plotters::prelude::*;

use super::chart::{err, figure, legend, Area, Swatch};
use crate::model::grinding::KGF;
use crate::sim::Trace;

/// The colours of the modes in the pole maps (continuous and z-plane), in mode order.
pub(super) const MODE_COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// The shade of a gain schedule's force-mode intervals.
const FORCE_MODE_SHADE: RGBColor = RGBColor(255, 214, 150);

/// One curve of a time figure; `dashed` for constant limits.
struct Line {
    name: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

impl Line {
    fn solid(name: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Line {
        Line {
            name: name.into(),
            color,
            dashed: false,
            points,
        }
    }

    fn limit(name: &str, value: f64, t_end: f64) -> Line {
        Line {
            name: name.into(),
            color: BLACK,
            dashed: true,
            points: vec![(0.0, value), (t_end, value)],
        }
    }
}

/// A figure against time.
struct TimeFigure {
    title: String,
    y_label: String,
    lines: Vec<Line>,
    t_end: f64,
    /// Intervals (s) shaded and their legend text.
    shade: Vec<(f64, f64)>,
    shade_label: String,
}

/// The range of the solid curves' values over t ∈ [from, to].
fn value_range(lines: &[Line], from: f64, to: f64) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for l in lines.iter().filter(|l| !l.dashed) {
        for &(t, v) in &l.points {
            if t >= from && t <= to && v.is_finite() {
                r = Some(r.map_or((v, v), |(a, b)| (a.min(v), b.max(v))));
            }
        }
    }
    r
}

/// Where the second panel starts: T/10, if the curves' range from there on is under a quarter of
/// the whole run's (a start-up transient sets the scale); else None.
fn steady_start(lines: &[Line], t_end: f64) -> Option<f64> {
    let t0 = 0.1 * t_end;
    let (a, b) = value_range(lines, 0.0, t_end)?;
    let (c, d) = value_range(lines, t0, t_end)?;
    (d - c < 0.25 * (b - a)).then_some(t0)
}

/// One panel over t ∈ [from, to]: shaded intervals, the curves, the mesh.
fn panel(
    area: &Area<'_>,
    fig: &TimeFigure,
    from: f64,
    to: f64,
    caption: Option<&str>,
) -> Result<(), String> {
    let (mut lo, mut hi) = value_range(&fig.lines, from, to).unwrap_or((0.0, 1.0));
    // The limits widen the whole run's panel so that they show; a panel past the start-up
    // transient keeps the data's own scale.
    if from == 0.0 {
        for l in fig.lines.iter().filter(|l| l.dashed) {
            for &(_, v) in l.points.iter().filter(|p| p.1.is_finite()) {
                (lo, hi) = (lo.min(v), hi.max(v));
            }
        }
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
    let mut b = ChartBuilder::on(area);
    b.margin(12).x_label_area_size(45).y_label_area_size(80);
    if let Some(c) = caption {
        b.caption(c, ("sans-serif", 15));
    }
    let mut c = b
        .build_cartesian_2d(from..to, (lo - pad)..(hi + pad))
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("time (s)")
        .y_desc(fig.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    c.draw_series(
        fig.shade
            .iter()
            .filter(|(a, b)| *b > from && *a < to)
            .map(|&(a, b)| {
                Rectangle::new(
                    [(a.max(from), lo - pad), (b.min(to), hi + pad)],
                    FORCE_MODE_SHADE.mix(0.6).filled(),
                )
            }),
    )
    .map_err(err)?;
    for l in &fig.lines {
        let pts = l
            .points
            .iter()
            .copied()
            .filter(|p| p.0 >= from && p.0 <= to);
        if l.dashed {
            c.draw_series(DashedLineSeries::new(
                [(from, l.points[0].1), (to, l.points[0].1)],
                6,
                4,
                l.color.stroke_width(1),
            ))
            .map_err(err)?;
        } else {
            c.draw_series(LineSeries::new(pts, l.color.stroke_width(1)))
                .map_err(err)?;
        }
    }
    Ok(())
}

impl TimeFigure {
    fn render(&self) -> Result<String, String> {
        let second = steady_start(&self.lines, self.t_end);
        let height = if second.is_some() { 900 } else { 600 };
        figure((1000, height), &self.title, 20, |data, strip| {
            match second {
                None => panel(data, self, 0.0, self.t_end, None)?,
                Some(t0) => {
                    let (top, bottom) = data.split_vertically(460);
                    panel(&top, self, 0.0, self.t_end, Some("the whole run"))?;
                    let caption = format!("from t = {t0} s on, past the start-up transient");
                    panel(&bottom, self, t0, self.t_end, Some(caption.as_str()))?;
                }
            }
            let mut entries: Vec<(String, Swatch)> = self
                .lines
                .iter()
                .map(|l| {
                    let s = if l.dashed {
                        Swatch::Dashed(l.color)
                    } else {
                        Swatch::Line(l.color)
                    };
                    (l.name.clone(), s)
                })
                .collect();
            if !self.shade.is_empty() {
                entries.push((self.shade_label.clone(), Swatch::Box(FORCE_MODE_SHADE)));
            }
            legend(strip, None, &entries)
        })
    }
}

fn t_end(trace: &Trace) -> f64 {
    trace.samples.last().map(|s| s.t).unwrap_or(1.0).max(1e-9)
}

/// The intervals (s) in which a trace is in a gain mode other than the first.
fn mode_intervals(trace: &Trace) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for p in &trace.samples {
        match (p.mode != 0, start) {
            (true, None) => start = Some(p.t),
            (false, Some(a)) => {
                out.push((a, p.t));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, t_end(trace)));
    }
    out
}

/// The shading of a trace's second gain mode (`modes` the controller's mode names).
fn shading(trace: &Trace, modes: &[&str]) -> (Vec<(f64, f64)>, String) {
    if modes.len() < 2 {
        return (Vec::new(), String::new());
    }
    (mode_intervals(trace), format!("{} mode (shaded)", modes[1]))
}

/// Figure (a): e_n and e_t (µm) against time, titled `title`; with several gain `modes`, the
/// intervals outside the first shaded.
pub fn plot_errors(title: &str, trace: &Trace, modes: &[&str]) -> Result<String, String> {
    let s = &trace.samples;
    let (shade, shade_label) = shading(trace, modes);
    TimeFigure {
        title: title.into(),
        y_label: "position error (µm)".into(),
        lines: vec![
            Line::solid(
                "e_n, normal (µm)",
                BLUE,
                s.iter().map(|p| (p.t, p.e_n * 1e6)).collect(),
            ),
            Line::solid(
                "e_t, tangential (µm)",
                RED,
                s.iter().map(|p| (p.t, p.e_t * 1e6)).collect(),
            ),
        ],
        t_end: t_end(trace),
        shade,
        shade_label,
    }
    .render()
}

/// An adaptive run's estimates against time (docs/adaptive.md): Λ̂m and the plant's Λm in
/// 1e-9 m³/(s·kgf), from the first estimate on.
pub fn plot_estimates(
    title: &str,
    est: &[crate::analysis::estimation::EstimateSample],
) -> Result<String, String> {
    let unit = 1e-9 / KGF;
    TimeFigure {
        title: title.into(),
        y_label: "Λm (1e-9 m³/(s·kgf))".into(),
        lines: vec![
            Line::solid(
                "estimate of Λm",
                BLUE,
                est.iter()
                    .filter_map(|e| e.removal_parameter.map(|l| (e.t, l / unit)))
                    .collect(),
            ),
            Line::solid(
                "plant Λm",
                BLACK,
                est.iter()
                    .map(|e| (e.t, e.true_removal_parameter / unit))
                    .collect(),
            ),
        ],
        t_end: est.last().map_or(1.0, |e| e.t).max(1e-9),
        shade: Vec::new(),
        shade_label: String::new(),
    }
    .render()
}

/// Figure (b): F_n and F_t (kgf) against time, with the force limit (dashed) if there is one;
/// with several gain `modes`, the intervals outside the first shaded.
pub fn plot_forces(
    title: &str,
    trace: &Trace,
    limit: Option<f64>,
    modes: &[&str],
) -> Result<String, String> {
    let s = &trace.samples;
    let end = t_end(trace);
    let mut lines = vec![
        Line::solid(
            "F_n, normal (kgf)",
            BLUE,
            s.iter().map(|p| (p.t, p.f_n / KGF)).collect(),
        ),
        Line::solid(
            "F_t, tangential (kgf)",
            RED,
            s.iter().map(|p| (p.t, p.f_t / KGF)).collect(),
        ),
    ];
    if let Some(l) = limit {
        lines.push(Line::limit("F_limit (kgf)", l / KGF, end));
    }
    let (shade, shade_label) = shading(trace, modes);
    TimeFigure {
        title: title.into(),
        y_label: "force (kgf)".into(),
        lines,
        t_end: end,
        shade,
        shade_label,
    }
    .render()
}

/// F_n (kgf) against time of one scenario under several force laws (docs/model-variants.md),
/// one series per law, with the force limit (dashed) if there is one.
pub fn plot_laws(
    title: &str,
    runs: &[(&str, &Trace)],
    limit: Option<f64>,
) -> Result<String, String> {
    let colors = [BLUE, RED, GREEN, MAGENTA];
    let end = runs.iter().map(|(_, t)| t_end(t)).fold(1e-9, f64::max);
    let mut lines: Vec<Line> = runs
        .iter()
        .zip(colors.iter().cycle())
        .map(|((name, trace), color)| {
            Line::solid(
                name,
                *color,
                trace.samples.iter().map(|p| (p.t, p.f_n / KGF)).collect(),
            )
        })
        .collect();
    if let Some(l) = limit {
        lines.push(Line::limit("F_limit", l / KGF, end));
    }
    TimeFigure {
        title: title.into(),
        y_label: "F_n (kgf)".into(),
        lines,
        t_end: end,
        shade: Vec::new(),
        shade_label: String::new(),
    }
    .render()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(f: impl Fn(f64) -> f64) -> Line {
        Line::solid(
            "x",
            BLUE,
            (0..=1000)
                .map(|k| (k as f64 * 0.01, f(k as f64 * 0.01)))
                .collect(),
        )
    }

    /// A decaying start-up spike (simulation 10's e_t) gets the second panel from T/10; a spike
    /// later in the run (simulation 7's switch) does not, and neither does a constant limit.
    #[test]
    fn second_panel_only_when_a_start_up_transient_sets_the_scale() {
        let startup = [
            line(|t| 120.0 * (-t / 0.05).exp()),
            line(|t| 1e-3 * t.sin()),
        ];
        assert_eq!(steady_start(&startup, 10.0), Some(1.0));
        let late = [line(|t| {
            if (4.0..4.1).contains(&t) {
                15.0
            } else {
                5.0 + 0.5 * (30.0 * t).sin()
            }
        })];
        assert_eq!(steady_start(&late, 10.0), None);
        // a limit above the spike would hide it if it counted as data
        let mut with_limit = vec![line(|t| 120.0 * (-t / 0.05).exp())];
        with_limit.push(Line::limit("F_limit", 200.0, 10.0));
        assert_eq!(
            steady_start(&with_limit, 10.0),
            Some(1.0),
            "the dashed limit is not data"
        );
    }
}

/// One quantity of several runs against time, e.g. e_n under the scenario's gains and under
/// tuned ones (`deburr tune`): one series per (name, trace), `value` the sample's quantity in
/// the unit `y_label` states.
pub fn plot_compare(
    title: &str,
    y_label: &str,
    series: &[(&str, &Trace)],
    value: fn(&crate::sim::Sample) -> f64,
) -> Result<String, String> {
    let colors = [BLUE, RED, GREEN, MAGENTA];
    TimeFigure {
        title: title.into(),
        y_label: y_label.into(),
        lines: series
            .iter()
            .zip(colors.iter().cycle())
            .map(|((name, tr), &c)| {
                Line::solid(
                    name,
                    c,
                    tr.samples.iter().map(|p| (p.t, value(p))).collect(),
                )
            })
            .collect(),
        t_end: series.iter().map(|(_, t)| t_end(t)).fold(1e-9, f64::max),
        shade: Vec::new(),
        shade_label: String::new(),
    }
    .render()
}
