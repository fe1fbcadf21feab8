//! The sampled output of a run.

/// One output sample, SI, on a fixed output interval.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Tool point, m.
    pub x: f64,
    pub y: f64,
    /// Errors e = desired − actual in the controller's task coordinates, m.
    pub e_n: f64,
    pub e_t: f64,
    /// Grinding force, N.
    pub f_n: f64,
    pub f_t: f64,
    /// Applied (saturated) joint torques, N·m.
    pub tau1: f64,
    pub tau2: f64,
    /// Controller mode index (see the trace's mode names).
    pub mode: usize,
    /// Depth of cut, m.
    pub depth: f64,
    /// Speed into the material and along the edge, m/s.
    pub v_n: f64,
    pub v_t: f64,
    /// Whether a torque is at its limit.
    pub saturated: bool,
    /// Joint angles (rad) and velocities (rad/s).
    pub q: [f64; 2],
    pub qd: [f64; 2],
    /// Impulses ∫F_n dt, ∫F_t dt since t = 0, N·s.
    pub impulse: [f64; 2],
    /// Controller integrator states [∫e_pn, ∫e_pt, ∫e_fn, ∫e_ft].
    pub z: [f64; 4],
    /// The force sensor's output [F̃_n, F̃_t], N, before noise: in a digital loop the filtered
    /// (or, without a filter, the unfiltered) contact force in the controller's frame; in the
    /// continuous loop the grinding force [F_n, F_t] itself.
    pub f_sensor: [f64; 2],
    /// An adaptive loop's estimates [Λ̂m (m³/(s·N)), μ̂] once they exist (docs/adaptive.md);
    /// `None` without an adaptive plan.
    pub estimates: Option<[f64; 2]>,
}

/// The samples of one run and the names of its controller's modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub mode_names: Vec<String>,
    pub samples: Vec<Sample>,
}

impl Trace {
    /// The trace of a run of `controller` (its mode names) with these samples.
    pub fn new(controller: &crate::control::Controller, samples: Vec<Sample>) -> Self {
        Trace {
            mode_names: controller
                .mode_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            samples,
        }
    }

    /// The CSV header; the columns and their units are listed in docs/recordings.md.
    pub const CSV_HEADER: &'static str =
        "t,x,y,e_n,e_t,f_n,f_t,tau1,tau2,mode,depth,v_n,v_t,contact,saturated,q1,q2,qd1,qd2,f_sensor_n,f_sensor_t";

    /// The trace as CSV text, one row per sample, full precision (`{:e}` round-trips f64).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.samples.len() * 200 + 100);
        s.push_str(Self::CSV_HEADER);
        s.push('\n');
        for p in &self.samples {
            use std::fmt::Write;
            let _ = writeln!(
                s,
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{},{},{:e},{:e},{:e},{:e},{:e},{:e}",
                p.t,
                p.x,
                p.y,
                p.e_n,
                p.e_t,
                p.f_n,
                p.f_t,
                p.tau1,
                p.tau2,
                self.mode_names[p.mode],
                p.depth,
                p.v_n,
                p.v_t,
                u8::from(p.depth > 0.0),
                u8::from(p.saturated),
                p.q[0],
                p.q[1],
                p.qd[0],
                p.qd[1],
                p.f_sensor[0],
                p.f_sensor[1],
            );
        }
        s
    }
}
