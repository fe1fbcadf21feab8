//! A scenario read through accessors and changed through overrides that revalidate as the
//! file is validated (its fields are the scenario module's own).

use std::path::Path;

use super::{Builder, Scenario, ScenarioFile};
use crate::model::robot::FrictionModel;
use crate::scenario::ScenarioError;
use crate::sim::{ClosedLoop, Implementation, SolverOptions, STATES};

impl Scenario {
    /// The same scenario with the force law's contact arc `law` (docs/model-variants.md), as if
    /// its file said `[grinding] law = …`.
    pub fn with_law(mut self, law: crate::model::grinding::ForceLaw) -> Self {
        self.closed_loop.grinding.law = law;
        self.file.grinding.law = law;
        self
    }

    /// The file as read.
    pub fn file(&self) -> &ScenarioFile {
        &self.file
    }
    /// Where it came from (a built-in name or a path).
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The file's text.
    pub fn source_text(&self) -> &str {
        &self.source_text
    }
    /// The directory its relative paths start from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
    /// The closed loop.
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.closed_loop
    }
    /// How to integrate it.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }
    /// The initial state.
    pub fn x0(&self) -> [f64; STATES] {
        self.x0
    }
    /// The statistics window's start, s.
    pub fn transient(&self) -> f64 {
        self.transient
    }
    /// The normal force limit the summary measures time above, N.
    pub fn force_limit(&self) -> Option<f64> {
        self.force_limit
    }

    fn builder(&self) -> Builder<'_> {
        Builder {
            origin: &self.origin,
            dir: &self.dir,
        }
    }

    /// The same scenario implemented by `imp` (`None`: the continuous, ideal loop), checked as
    /// the file's `[implementation]` is: under the thesis' friction no friction model error
    /// and compensation on, and no online adaptation in a digital loop.
    pub fn with_implementation(
        mut self,
        imp: Option<Implementation>,
    ) -> Result<Self, ScenarioError> {
        if let Some(i) = &imp {
            crate::sim::digital::implementation::check_samples(i, self.options.t_end)
                .map_err(|e| self.builder().in_file(e))?;
        }
        let closed_loop = self.closed_loop.clone().with_implementation(imp);
        self.closed_loop = closed_loop.map_err(|e| self.builder().in_file(e))?;
        Ok(self)
    }

    /// The same scenario with the plant's friction model `friction` (`[robot] friction`),
    /// checked against its implementation as the file's is.
    pub fn with_friction(mut self, friction: FrictionModel) -> Result<Self, ScenarioError> {
        self.closed_loop.friction = friction;
        self.file.robot.friction = friction;
        self.builder().check_friction(&self.closed_loop)?;
        Ok(self)
    }

    /// The same scenario integrated with `options`, validated as `SolverOptions::new` does (the
    /// method's rtol range, the duration, the output interval); the budgets (`max_steps`,
    /// `max_events`, `max_wall_time_s`) and tolerance scales as given.
    pub fn with_solver(mut self, options: SolverOptions) -> Result<Self, ScenarioError> {
        let checked = self.builder().checked_options(
            options.method,
            options.rtol,
            options.t_end,
            options.output_interval,
        )?;
        if options.max_steps == 0 || options.max_events == 0 {
            return Err(self.builder().invalid(
                "solver.max_steps",
                format!("{} steps, {} events", options.max_steps, options.max_events),
                "the step and event budgets must be > 0",
            ));
        }
        if let Some(i) = self.closed_loop.implementation() {
            crate::sim::digital::implementation::check_samples(i, options.t_end)
                .map_err(|e| self.builder().in_file(e))?;
        }
        self.options = SolverOptions {
            rtol: checked.rtol,
            ..options
        };
        Ok(self)
    }

    /// [`Scenario::with_solver`] with only the end time changed, s.
    pub fn with_duration(self, t_end: f64) -> Result<Self, ScenarioError> {
        let o = SolverOptions {
            t_end,
            ..self.options
        };
        self.with_solver(o)
    }

    /// [`Scenario::with_solver`] with `change` applied to a copy of the options (a method, a
    /// tolerance, a step budget), revalidated.
    pub fn with_options(
        self,
        change: impl FnOnce(&mut SolverOptions),
    ) -> Result<Self, ScenarioError> {
        let mut o = self.options;
        change(&mut o);
        self.with_solver(o)
    }
}
