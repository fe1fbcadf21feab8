//! What every SVG figure shares: a legend (or colour key) in a strip beside the data, never over
//! it; a symmetric-log axis with ticks at real values; the thesis figure a scenario's plot
//! corresponds to.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A plotters error as the text of a write error.
pub(super) fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The drawing area of a figure.
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(super) enum Swatch {
    Line(RGBColor),
    Dashed(RGBColor),
    /// A ring of this radius (px): the pole maps draw mode k with radius 3 + 2k, so that poles
    /// of several modes at one place show as concentric rings.
    Ring(RGBColor, i32),
    Dot(RGBColor),
    Cross(RGBColor),
    /// A filled box: a map's colour or a shaded interval.
    Box(RGBColor),
}

/// The width of the legend strip, px.
pub(super) const LEGEND_WIDTH: u32 = 230;

/// A figure as SVG text: a white canvas of `size` px titled `title` (font size `font`), split
/// into the data area and the legend strip ([`with_legend_strip`]), which `draw` fills.
pub(super) fn figure(
    size: (u32, u32),
    title: &str,
    font: u32,
    draw: impl FnOnce(&Area<'_>, &Area<'_>) -> Result<(), String>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, ("sans-serif", font)).map_err(err)?;
        let (data, strip) = with_legend_strip(&root);
        draw(&data, &strip)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Splits `root` into the data area (left) and the legend strip (right, [`LEGEND_WIDTH`] px).
pub(super) fn with_legend_strip<'a>(root: &Area<'a>) -> (Area<'a>, Area<'a>) {
    let (w, _) = root.dim_in_pixel();
    root.split_horizontally(w.saturating_sub(LEGEND_WIDTH))
}

/// Draws a legend in `area` (a strip beside the data): an optional heading, then one row per
/// entry, a swatch and its text (long texts wrap at the strip's width).
pub(super) fn legend(
    area: &Area<'_>,
    heading: Option<&str>,
    entries: &[(String, Swatch)],
) -> Result<(), String> {
    let font = ("sans-serif", 13).into_font();
    let mut y = 60;
    if let Some(h) = heading {
        for line in wrap(h, 30) {
            area.draw(&Text::new(
                line,
                (8, y),
                font.clone().style(FontStyle::Bold),
            ))
            .map_err(err)?;
            y += 17;
        }
        y += 4;
    }
    for (text, swatch) in entries {
        let (x0, yc) = (8, y + 7);
        match *swatch {
            Swatch::Line(c) => area
                .draw(&PathElement::new(
                    vec![(x0, yc), (x0 + 24, yc)],
                    c.stroke_width(2),
                ))
                .map_err(err)?,
            Swatch::Dashed(c) => {
                for k in 0..3 {
                    area.draw(&PathElement::new(
                        vec![(x0 + 9 * k, yc), (x0 + 9 * k + 5, yc)],
                        c.stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            }
            Swatch::Ring(c, r) => area
                .draw(&Circle::new((x0 + 12, yc), r, c.stroke_width(2)))
                .map_err(err)?,
            Swatch::Dot(c) => area
                .draw(&Circle::new((x0 + 12, yc), 3, c.filled()))
                .map_err(err)?,
            Swatch::Cross(c) => area
                .draw(&Cross::new((x0 + 12, yc), 6, c.stroke_width(3)))
                .map_err(err)?,
            Swatch::Box(c) => {
                area.draw(&Rectangle::new(
                    [(x0, yc - 6), (x0 + 24, yc + 6)],
                    c.filled(),
                ))
                .map_err(err)?;
                area.draw(&Rectangle::new(
                    [(x0, yc - 6), (x0 + 24, yc + 6)],
                    BLACK.stroke_width(1),
                ))
                .map_err(err)?;
            }
        }
        for line in wrap(text, 27) {
            area.draw(&Text::new(line, (x0 + 32, y), font.clone()))
                .map_err(err)?;
            y += 16;
        }
        y += match swatch {
            Swatch::Ring(_, r) => (2 * r - 10).max(6),
            _ => 6,
        };
    }
    Ok(())
}

/// `text` in lines of at most `width` characters, broken at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("one line at least");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// sign(x) · log₁₀(1 + |x|): linear through zero, logarithmic for |x| ≫ 1.
/// The ring radius (px) of mode `k` in a pole map.
pub(super) fn ring_radius(k: usize) -> i32 {
    3 + 2 * (k as i32).min(8)
}

pub(super) fn symlog(x: f64) -> f64 {
    x.signum() * x.abs().ln_1p() / std::f64::consts::LN_10
}

/// A symmetric-log axis over real values `lo..hi` (lo < 0 < hi or either side): positions by
/// [`symlog`], ticks at 0 and ±10^k, labelled with those real values.
#[derive(Debug, Clone, Copy)]
pub(super) struct SymLog(pub f64, pub f64);

impl Ranged for SymLog {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = (symlog(self.0), symlog(self.1));
        let f = (symlog(*v) - a) / (b - a);
        limit.0 + (f * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let top = self.0.abs().max(self.1.abs()).max(1.0).log10().floor() as i32;
        let mut step = 1;
        loop {
            let mut pts = vec![0.0];
            let mut k = 0;
            while k <= top {
                let v = 10f64.powi(k);
                for x in [-v, v] {
                    if x >= self.0 && x <= self.1 {
                        pts.push(x);
                    }
                }
                k += step;
            }
            if pts.len() <= hint.max_num_points().max(3) || step > 8 {
                pts.sort_by(f64::total_cmp);
                return pts;
            }
            step += 1;
        }
    }

    fn range(&self) -> Range<f64> {
        self.0..self.1
    }
}

impl ValueFormatter<f64> for SymLog {
    fn format_ext(&self, v: &f64) -> String {
        if *v == 0.0 {
            return "0".into();
        }
        let k = v.abs().log10().round() as i32;
        let sign = if *v < 0.0 { "−" } else { "" };
        match k {
            0 => format!("{sign}1"),
            1 => format!("{sign}10"),
            2 => format!("{sign}100"),
            _ => format!("{sign}1e{k}"),
        }
    }
}

/// The thesis figure of a scenario's panel ('a' position errors, 'b' forces), figures 4.4–4.24:
/// simulations 1–4 have figures 4.(2N+2) and 4.(2N+3); figure 4.12 is the large burrs'
/// schematic, so simulations 5–10 have 4.(2N+3) and 4.(2N+4).
pub fn thesis_figure(sim: u32, panel: char) -> Option<String> {
    let first = match sim {
        1..=4 => 2 * sim + 2,
        5..=10 => 2 * sim + 3,
        _ => return None,
    };
    Some(format!("4.{}", first + u32::from(panel == 'b')))
}

/// The title of a scenario's panel: "Simulation 7 (thesis Fig. 4.17): (a) position errors", a
/// variant (`sim8-impedance`) named with the figure it compares to, any other scenario by name.
pub fn figure_title(scenario: &str, panel: char, what: &str) -> String {
    let digits: String = scenario
        .strip_prefix("sim")
        .unwrap_or("")
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    let rest = &scenario[(3 + digits.len()).min(scenario.len())..];
    let sim: Option<u32> =
        if scenario.starts_with("sim") && (rest.is_empty() || rest.starts_with('-')) {
            digits.parse().ok()
        } else {
            None
        };
    match sim.and_then(|n| thesis_figure(n, panel).map(|f| (n, f))) {
        Some((n, f)) if rest.is_empty() => {
            format!("Simulation {n} (thesis Fig. {f}): ({panel}) {what}")
        }
        Some((n, f)) => format!(
            "{scenario}, a variant of simulation {n} (cf. thesis Fig. {f}): ({panel}) {what}"
        ),
        None => format!("{scenario}: ({panel}) {what}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_figures_of_the_ten_simulations() {
        let all: Vec<String> = (1..=10)
            .flat_map(|n| ['a', 'b'].map(|p| thesis_figure(n, p).unwrap()))
            .collect();
        assert_eq!(
            all[..8],
            ["4.4", "4.5", "4.6", "4.7", "4.8", "4.9", "4.10", "4.11"]
        );
        assert_eq!(
            all[8..10],
            ["4.13", "4.14"],
            "4.12 is the large burrs' schematic"
        );
        assert_eq!(all[18..], ["4.23", "4.24"]);
        assert_eq!(thesis_figure(11, 'a'), None);
        assert_eq!(
            figure_title("sim7", 'b', "forces"),
            "Simulation 7 (thesis Fig. 4.18): (b) forces"
        );
        assert_eq!(
            figure_title("sim8-impedance", 'a', "position errors"),
            "sim8-impedance, a variant of simulation 8 (cf. thesis Fig. 4.19): (a) position errors"
        );
        assert_eq!(figure_title("similar", 'a', "x"), "similar: (a) x");
        assert_eq!(figure_title("sim77", 'a', "x"), "sim77: (a) x");
    }

    #[test]
    fn symlog_ticks_are_real_decades() {
        let ax = SymLog(-2e4, 50.0);
        assert_eq!(
            ax.key_points(20usize),
            [-1e4, -1e3, -100.0, -10.0, -1.0, 0.0, 1.0, 10.0]
        );
        assert_eq!(ax.format_ext(&-1e4), "−1e4");
        assert_eq!(ax.format_ext(&10.0), "10");
        // fewer points asked: every other decade
        assert!(ax.key_points(4usize).len() <= 4);
        assert_eq!(
            ax.map(&0.0, (0, 100)),
            (100.0 * symlog(2e4) / (symlog(2e4) + symlog(50.0))).round() as i32
        );
        assert!((symlog(9.0) - 1.0).abs() < 1e-15 && (symlog(-99.0) + 2.0).abs() < 1e-15);
    }
}
