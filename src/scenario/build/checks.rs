//! The scenario builder's checks across sections: the name (it names output files), the stock
//! against the wheel, the path against the workspace, and the implementation against the
//! friction model and the controller (docs/scenarios.md).

use super::Builder;
use super::MIN_SIN_Q2;
use crate::model::edge::Edge;
use crate::model::grinding::GrindingParams;
use crate::model::robot::{ElbowBranch, Manipulator};
use crate::model::trajectory::Trajectory;
use crate::scenario::ScenarioError;
use crate::sim::ClosedLoop;

/// The longest scenario name, characters.
pub const NAME_MAX: usize = 100;

impl Builder<'_> {
    /// A scenario's name names its output files (figures, reports, certificates, recordings):
    /// it must be 1 to [`NAME_MAX`] characters of ASCII letters, digits and `_ - . @ +`, and not
    /// start with `.`, so that no name leaves the folder an output is written into.
    pub(super) fn name(&self, name: &str) -> Result<(), ScenarioError> {
        let safe = |c: char| c.is_ascii_alphanumeric() || "_-.@+".contains(c);
        if !name.is_empty()
            && name.len() <= NAME_MAX
            && !name.starts_with('.')
            && name.chars().all(safe)
        {
            return Ok(());
        }
        let shown: String = name.chars().take(NAME_MAX).collect();
        let more = if name.chars().count() > NAME_MAX {
            "…"
        } else {
            ""
        };
        Err(self.invalid(
            "name",
            format!("{shown:?}{more}"),
            &format!(
                "must be 1 to {NAME_MAX} characters of letters, digits and _ - . @ +, not \
                 starting with '.': it names the output files"
            ),
        ))
    }

    /// The stock above the desired contour, h_c plus the burrs' highest (m), must be below the
    /// wheel's radius: the contact arc of (2.17), √(D d), describes a depth of cut small against
    /// the wheel, and a burr taller than the wheel's radius is not ground by its rim.
    pub(super) fn check_stock(&self, edge: &Edge, g: &GrindingParams) -> Result<(), ScenarioError> {
        let stock = edge.cut_layer + edge.max_height();
        let radius = g.wheel_diameter / 2.0;
        if stock < radius {
            return Ok(());
        }
        // Name the burr that contributes most, or the layer if there is none.
        let highest = (0..edge.components.len())
            .max_by(|&a, &b| {
                let h = |i: usize| edge.components[i].max_height();
                h(a).total_cmp(&h(b))
            })
            .map(|i| format!("edge.burrs[{i}]"))
            .unwrap_or_else(|| "edge.cut_layer".into());
        Err(self.invalid(
            &highest,
            format!(
                "a stock of cut_layer + the burrs' highest = {} m",
                crate::number::Num(stock)
            ),
            &format!(
                "the stock must be below the wheel's radius, {} m (grinding.wheel_diameter / 2): \
                 the force law's contact arc (2.17) holds for cuts small against the wheel",
                crate::number::Num(radius)
            ),
        ))
    }

    /// Inertia estimation identifies the model of the computed-torque inner loop (3.4): a law
    /// that does not use that loop has nothing for it to adapt.
    pub(super) fn check_inertia_estimation(&self, cl: &ClosedLoop) -> Result<(), ScenarioError> {
        let estimates = cl
            .implementation
            .as_ref()
            .is_some_and(|i| i.inertia_estimation.is_some());
        if estimates && cl.controller.actuation() != crate::control::Actuation::ComputedTorque {
            return Err(self.invalid(
                "implementation.inertia_estimation",
                cl.controller.kind(),
                "adapts the computed-torque inner loop's arm model (3.4); this controller \
                 does not use that loop",
            ));
        }
        Ok(())
    }

    /// A digital loop under `friction = "thesis"` needs the inner loop to cancel the plant's
    /// own friction ([`crate::sim::digital::THESIS_FRICTION_RULE`]).
    pub(super) fn check_friction(&self, cl: &ClosedLoop) -> Result<(), ScenarioError> {
        crate::sim::friction_rule(cl).map_err(|e| self.in_file(e))
    }

    /// Every point of the desired path must be reachable on the q2 > 0 branch and away from the
    /// singularity sin q2 = 0.
    pub(super) fn check_workspace(
        &self,
        cl: &ClosedLoop,
        duration: f64,
    ) -> Result<(), ScenarioError> {
        let n = 200;
        for i in 0..=n {
            let t = duration * i as f64 / n as f64;
            let y = cl.path.sample(t).pos;
            let where_ = format!("t = {t:.3} s, (x, y) = ({:.4}, {:.4}) m", y[0], y[1]);
            let q = cl
                .arm
                .inverse_kinematics(&y, ElbowBranch::Positive)
                .ok_or_else(|| {
                    self.invalid("trajectory", &where_, "the path leaves the arm's workspace")
                })?;
            if q[1].sin().abs() < MIN_SIN_Q2 {
                return Err(self.invalid(
                    "trajectory",
                    &where_,
                    &format!("the path passes within |sin q2| < {MIN_SIN_Q2} of a singularity"),
                ));
            }
        }
        Ok(())
    }
}
