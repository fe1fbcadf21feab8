//! The z-plane pole map of a sampled assessment ([`SampledAnalysis`]) as SVG.

use super::chart::err;
use crate::analysis::sampled::SampledAnalysis;

/// The z-plane pole map of a sampled assessment as SVG: every mode's poles and the unit circle
/// (stable inside), equal axes.
pub fn z_pole_map_svg(a: &SampledAnalysis) -> Result<String, String> {
    use super::chart::{legend, ring_radius, Swatch};
    use plotters::prelude::*;
    super::chart::figure(
        (990, 800),
        &format!(
            "{}: z-plane poles at T = {} ms, {} sample(s) of delay",
            a.scenario,
            a.implementation.sample_period_s * 1e3,
            a.implementation.delay_samples
        ),
        18,
        |data, strip| {
            let r = a
                .modes
                .iter()
                .flat_map(|m| m.poles.iter().map(|p| p.modulus))
                .fold(1.0, f64::max)
                * 1.1;
            let mut c = ChartBuilder::on(&data)
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(55)
                .build_cartesian_2d(-r..r, -r..r)
                .map_err(err)?;
            // a tick at zero prints as 0, not −0.0
            let tick = |v: &f64| format!("{:.1}", if v.abs() < 1e-9 { 0.0 } else { *v });
            c.configure_mesh()
                .x_desc("Re z")
                .y_desc("Im z")
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .draw()
                .map_err(err)?;
            let colors = super::plots::MODE_COLORS;
            // The unit circle over angles `arc` (rad) and every mode's poles, mode k a ring of its
            // own radius: the whole plane, and the inset below.
            type Plane<'a, 'b> = ChartContext<
                'a,
                SVGBackend<'b>,
                Cartesian2d<
                    plotters::coord::types::RangedCoordf64,
                    plotters::coord::types::RangedCoordf64,
                >,
            >;
            let draw_plane =
                |c: &mut Plane<'_, '_>, arc: (f64, f64)| -> Result<(), String> {
                    c.draw_series(LineSeries::new(
                        (0..=400).map(|k| {
                            let t = arc.0 + (arc.1 - arc.0) * k as f64 / 400.0;
                            (t.cos(), t.sin())
                        }),
                        BLACK.stroke_width(1),
                    ))
                    .map_err(err)?;
                    for (k, m) in a.modes.iter().enumerate() {
                        let col = colors[k % colors.len()];
                        c.draw_series(m.poles.iter().map(|p| {
                            Circle::new((p.re, p.im), ring_radius(k), col.stroke_width(2))
                        }))
                        .map_err(err)?;
                    }
                    Ok(())
                };
            draw_plane(&mut c, (0.0, std::f64::consts::TAU))?;
            let entries: Vec<(String, Swatch)> = a
                .modes
                .iter()
                .enumerate()
                .map(|(k, m)| {
                    (
                        format!("{} (max |z| = {:.6})", m.name, m.spectral_radius),
                        Swatch::Ring(colors[k % colors.len()], ring_radius(k)),
                    )
                })
                .collect();
            legend(
                &strip,
                Some("mode (stable inside the unit circle)"),
                &entries,
            )?;
            // An inset around z = 1 when the poles crowd there (slow modes at a fast rate).
            let d = a
                .modes
                .iter()
                .flat_map(|m| m.poles.iter().map(|p| (p.re - 1.0).hypot(p.im)))
                .fold(0.0, f64::max)
                * 1.3;
            if d > 0.0 && d < 0.25 {
                let (w, h) = data.dim_in_pixel();
                let inset = data
                    .clone()
                    .shrink((95, h as i32 / 2 - 40), (w / 2 - 40, h / 2 - 60));
                inset.fill(&WHITE).map_err(err)?;
                let (iw, ih) = inset.dim_in_pixel();
                inset
                    .draw(&Rectangle::new(
                        [(0, 0), (iw as i32 - 1, ih as i32 - 1)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(err)?;
                let mut z = ChartBuilder::on(&inset)
                    .caption(
                        format!("near z = 1 (|z − 1| ≤ {})", crate::number::Sig(d, 2)),
                        ("sans-serif", 13),
                    )
                    .margin(6)
                    .x_label_area_size(30)
                    .y_label_area_size(55)
                    .build_cartesian_2d((1.0 - d)..(1.0 + 0.25 * d), -d..d)
                    .map_err(err)?;
                z.configure_mesh()
                    .x_labels(4)
                    .y_labels(5)
                    .light_line_style(WHITE)
                    .draw()
                    .map_err(err)?;
                // every pole lies within d of z = 1 (d is 1.3 × the farthest), so all are drawn
                draw_plane(&mut z, (-2.0 * d, 2.0 * d))?;
            }
            Ok(())
        },
    )
}
