//! Robustness maps: stability of the linearised loop over a grid of process parameters.

use super::{linearise, spectral_abscissa, OperatingPoint};
use crate::model::grinding::{Branch, KGF};
use crate::sim::ClosedLoop;

/// A map: the spectral abscissa (1/s) of each cutting mode at every grid point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RobustnessMap {
    /// What the axes are, with units.
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// [mode][iy][ix]: largest real part, for plunging and retracting.
    pub abscissa: Vec<Vec<Vec<f64>>>,
    pub modes: Vec<String>,
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

fn map(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    gain_mode: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    labels: (&str, &str),
    set: impl Fn(&mut ClosedLoop, &mut OperatingPoint, f64, f64),
) -> RobustnessMap {
    let modes = [
        ("plunging", Branch::PLUNGING),
        ("retracting", Branch::RETRACTING),
    ];
    let abscissa = modes
        .iter()
        .map(|(_, b)| {
            y.iter()
                .map(|&yv| {
                    x.iter()
                        .map(|&xv| {
                            let mut c = flat.clone();
                            let mut o = op.clone();
                            set(&mut c, &mut o, xv, yv);
                            linearise(&c, &o, *b, gain_mode)
                                .map(|l| spectral_abscissa(&l.a))
                                .unwrap_or(f64::NAN)
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    RobustnessMap {
        x_label: labels.0.to_string(),
        y_label: labels.1.to_string(),
        x,
        y,
        abscissa,
        modes: modes.iter().map(|m| m.0.to_string()).collect(),
    }
}

/// Stability over Λm (the range SPEC.md gives, 2e-10 … 1e-8 m³/(s·kgf), log) × μ (0.3 … 1.0),
/// at the operating point's depth and speeds.
pub fn map_lambda_mu(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    gain_mode: usize,
    n: usize,
) -> RobustnessMap {
    map(
        flat,
        op,
        gain_mode,
        logspace(2e-10, 1e-8, n),
        linspace(0.3, 1.0, n),
        ("Λm (m³/(s·kgf))", "μ"),
        |c, _, l, mu| {
            c.grinding.removal_parameter = l / KGF;
            c.grinding.mu = mu;
        },
    )
}

/// Stability over the depth of cut (0.05 … 2 mm: the flat edge moved along n under the tool)
/// × Λm, at the operating point's speeds.
pub fn map_depth_lambda(
    flat: &ClosedLoop,
    op: &OperatingPoint,
    gain_mode: usize,
    n: usize,
) -> RobustnessMap {
    let d_now = op.depth;
    map(
        flat,
        op,
        gain_mode,
        linspace(0.05e-3, 2e-3, n),
        logspace(2e-10, 1e-8, n),
        ("depth of cut d0 (m)", "Λm (m³/(s·kgf))"),
        move |c, _, d, l| {
            c.edge.cut_layer += d - d_now;
            c.grinding.removal_parameter = l / KGF;
        },
    )
}
