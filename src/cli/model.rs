//! `deburr model`: the arm's kinematic and dynamic terms at one state.

use deburr::error::Invalid;
use std::path::PathBuf;

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use super::CliError;
use deburr::model::robot::{Manipulator, Scara, ScaraParams};

/// Arguments of `deburr model`.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// Joint angles q1,q2 in rad (negative values as --q=-0.3,1.2).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    q: Vec<f64>,
    /// Joint velocities q̇1,q̇2 in rad/s.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        default_value = "0,0"
    )]
    qd: Vec<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Robot parameter file (TOML, as reference-data/berkeley_scara.toml); default the Berkeley SCARA.
    #[arg(long)]
    robot: Option<PathBuf>,
}

/// What `deburr model --json` prints (docs/conventions.md), SI units; matrices as rows.
#[derive(Debug, Serialize)]
pub struct ModelReport {
    /// Tool point [x, y], m.
    pub position: [f64; 2],
    /// J_c (2.34), rows x, y, m/rad.
    pub jacobian: [[f64; 2]; 2],
    /// J̇_c q̇, m/s².
    pub jdot_qd: [f64; 2],
    /// M(q), kg·m².
    pub mass_matrix: [[f64; 2]; 2],
    /// C(q, q̇), Christoffel form, kg·m²/s.
    pub coriolis: [[f64; 2]; 2],
    /// C(q, q̇) q̇, N·m.
    pub coriolis_qd: [f64; 2],
}

impl ModelReport {
    /// Evaluates the arm at (q, q̇).
    pub fn of<R: Manipulator>(arm: &R, q: &Vector2<f64>, qd: &Vector2<f64>) -> Self {
        let c = arm.coriolis(q, qd);
        ModelReport {
            position: vec2(&arm.forward_kinematics(q)),
            jacobian: mat2(&arm.jacobian(q)),
            jdot_qd: vec2(&arm.jacobian_dot_qd(q, qd)),
            mass_matrix: mat2(&arm.mass_matrix(q)),
            coriolis: mat2(&c),
            coriolis_qd: vec2(&(c * qd)),
        }
    }
}

fn vec2(v: &Vector2<f64>) -> [f64; 2] {
    [v[0], v[1]]
}

fn mat2(m: &Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

fn pair(field: &str, v: &[f64]) -> Result<Vector2<f64>, CliError> {
    if v.len() != 2 {
        return Err(CliError::Argument(Invalid::new(
            field.to_string(),
            format!("{v:?}"),
            "expects exactly two comma-separated numbers".to_string(),
        )));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(CliError::Argument(Invalid::new(
            field.to_string(),
            x.to_string(),
            "must be finite".to_string(),
        )));
    }
    Ok(Vector2::new(v[0], v[1]))
}

/// Runs `deburr model` and returns what it prints.
pub fn run(args: &ModelArgs) -> Result<String, CliError> {
    let q = pair("--q", &args.q)?;
    let qd = pair("--qd", &args.qd)?;
    let params = match &args.robot {
        None => ScaraParams::berkeley(),
        Some(path) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| deburr::error::ModelError::Io {
                    path: path.display().to_string(),
                    message: e.to_string(),
                })?;
            ScaraParams::from_toml_str(&text, &path.display().to_string())?
        }
    };
    let arm = Scara::new(params);
    let r = ModelReport::of(&arm, &q, &qd);
    if args.json {
        let mut s = serde_json::to_string_pretty(&r).expect("plain numbers serialise");
        s.push('\n');
        return Ok(s);
    }
    let m = |a: [[f64; 2]; 2]| {
        format!(
            "[{:>13.6e} {:>13.6e}]\n    [{:>13.6e} {:>13.6e}]",
            a[0][0], a[0][1], a[1][0], a[1][1]
        )
    };
    let v = |a: [f64; 2]| format!("[{:>13.6e} {:>13.6e}]", a[0], a[1]);
    Ok(format!(
        "state        q  = [{:.6}, {:.6}] rad, q̇ = [{:.6}, {:.6}] rad/s\n\
         position     Y  = {} m\n\
         jacobian     J_c (2.34), m/rad\n    {}\n\
         jdot_qd      J̇_c q̇ = {} m/s²\n\
         mass_matrix  M(q), kg·m²\n    {}\n\
         coriolis     C(q, q̇) (Christoffel), kg·m²/s\n    {}\n\
         coriolis_qd  C q̇ = {} N·m\n",
        q[0],
        q[1],
        qd[0],
        qd[1],
        v(r.position),
        m(r.jacobian),
        v(r.jdot_qd),
        m(r.mass_matrix),
        m(r.coriolis),
        v(r.coriolis_qd),
    ))
}
