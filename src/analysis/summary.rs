//! The summary `deburr run` prints: errors after the transient, forces, time above the force
//! limit, out of contact and in saturation, solver statistics.

use serde::Serialize;

use super::metric;
use crate::model::grinding::KGF;
use crate::sim::{SolverStats, Trace};

/// Position error statistics over the window, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    pub max_abs: f64,
    pub mean: f64,
    pub rms: f64,
}

/// Force statistics over the window, N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceStats {
    /// Time average, exact from the impulse ∫F dt.
    pub mean: f64,
    pub max: f64,
    pub min: f64,
}

/// A run's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scenario: String,
    /// Statistics window [transient, end], s.
    pub window: (f64, f64),
    pub e_n: ErrorStats,
    pub e_t: ErrorStats,
    pub f_n: ForceStats,
    pub f_t: ForceStats,
    /// Normal force limit, N, and the time spent above it, s.
    pub force_limit: Option<f64>,
    pub time_above_limit: Option<f64>,
    /// Over the whole run, s.
    pub time_out_of_contact: f64,
    pub time_saturated: f64,
    pub mode_switches: usize,
    pub solver: SolverStats,
}

impl Summary {
    /// Summarises a trace; statistics over [transient, end].
    pub fn of(
        scenario: &str,
        trace: &Trace,
        transient: f64,
        force_limit: Option<f64>,
        solver: SolverStats,
    ) -> Self {
        let end = trace.samples.last().map(|s| s.t).unwrap_or(0.0);
        let w = (transient, end);
        let all = (0.0, end);
        let m = |name: &str, win| metric(trace, name, win, force_limit).unwrap_or(f64::NAN);
        let err = |c: &str| ErrorStats {
            max_abs: m(&format!("max_abs_{c}"), w),
            mean: m(&format!("mean_{c}"), w),
            rms: m(&format!("rms_{c}"), w),
        };
        let frc = |c: &str| ForceStats {
            mean: m(&format!("avg_{c}"), w),
            max: m(&format!("max_{c}"), w),
            min: m(&format!("min_{c}"), w),
        };
        Summary {
            scenario: scenario.to_string(),
            window: w,
            e_n: err("e_n"),
            e_t: err("e_t"),
            f_n: frc("f_n"),
            f_t: frc("f_t"),
            force_limit,
            time_above_limit: force_limit.map(|_| m("time_above_limit", all)),
            time_out_of_contact: m("time_out_of_contact", all),
            time_saturated: m("time_saturated", all),
            mode_switches: m("mode_switches", all) as usize,
            solver,
        }
    }

    /// A readable table with units.
    pub fn to_text(&self) -> String {
        let um = |x: f64| crate::number::Fixed(x * 1e6, 3);
        let kgf = |x: f64| x / KGF;
        let mut s = format!(
            "scenario {}  (statistics over t = {:.2} … {:.2} s)\n\
             position error     max|e|        mean          RMS\n\
             \x20 normal  e_n   {:>10} µm {:>10} µm {:>10} µm\n\
             \x20 tangent e_t   {:>10} µm {:>10} µm {:>10} µm\n\
             force              time average  max           min\n\
             \x20 normal  F_n   {:>8.3} N ({:.3} kgf) {:>8.3} N {:>8.3} N\n\
             \x20 tangent F_t   {:>8.3} N ({:.3} kgf) {:>8.3} N {:>8.3} N\n",
            self.scenario,
            self.window.0,
            self.window.1,
            um(self.e_n.max_abs),
            um(self.e_n.mean),
            um(self.e_n.rms),
            um(self.e_t.max_abs),
            um(self.e_t.mean),
            um(self.e_t.rms),
            self.f_n.mean,
            kgf(self.f_n.mean),
            self.f_n.max,
            self.f_n.min,
            self.f_t.mean,
            kgf(self.f_t.mean),
            self.f_t.max,
            self.f_t.min,
        );
        if let (Some(l), Some(t)) = (self.force_limit, self.time_above_limit) {
            s += &format!(
                "time above F_n limit {:.3} N ({:.1} kgf): {:.3} s\n",
                l,
                kgf(l),
                t
            );
        }
        s += &format!(
            "time out of contact: {:.3} s   time in torque saturation: {:.3} s   mode switches: {}\n\
             solver: {} steps, {} rejected, {} RHS evaluations, {} Jacobian-vector products, {} events; wall time {:.1} ms\n",
            self.time_out_of_contact,
            self.time_saturated,
            self.mode_switches,
            self.solver.steps,
            self.solver.rejected_steps,
            self.solver.rhs_evaluations,
            self.solver.jacobian_vector_products,
            self.solver.events,
            self.solver.wall_time_s * 1e3,
        );
        if let Some((l, mu)) = self.solver.estimates {
            s += &format!(
                "adaptive plan, estimates at the end: Λ̂m = {:.4e} m³/(s·kgf), μ̂ = {mu:.4}\n",
                l * KGF
            );
        }
        if let Some(r) = &self.solver.inertia {
            let (e, sd) = (&r.estimate, &r.standard_deviation);
            s += &format!(
                "inner loop's model identified at the end: p̂1 = {:.4} ± {:.4}, p̂2 = {:.4} ± {:.4}, \
                 p̂3 = {:.4} ± {:.4} kg·m²; tĥ1 = {:.3} ± {:.3}, tĥ2 = {:.3} ± {:.3} N·m \
                 ({} samples used, {} refused at the bound)\n",
                e[0], sd[0], e[1], sd[1], e[2], sd[2], e[3], sd[3], e[4], sd[4], r.updates,
                r.rejected
            );
        }
        s
    }
}
