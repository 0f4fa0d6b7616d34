//! The `Planner` trait and what a planner is handed for one run.

use crate::error::TaskError;
use crate::metric::Metric;
use crate::nn::IndexBuilder;
use crate::problem::Problem;
use crate::sampler::Sampler;
use crate::stats::Outcome;
use crate::termination::Termination;

/// Everything one run needs besides the planner's own parameters.
pub struct PlanContext<'a> {
    /// The task.
    pub problem: &'a Problem,
    /// How to sample X; there when the planner [uses](PlannerSpecs::sampler) one.
    pub sampler: Option<&'a dyn Sampler>,
    /// How to measure distance in X; there when the planner [uses](PlannerSpecs::metric) one.
    pub metric: Option<&'a dyn Metric>,
    /// The nearest-neighbour index the scenario chose, for a planner that
    /// [uses](PlannerSpecs::index) one; `None` leaves the choice to the planner.
    pub index: Option<&'a dyn IndexBuilder>,
    /// When to give up.
    pub termination: Termination,
    /// Seed of the run's random generator.
    pub seed: u64,
}

/// What a planner takes from the scenario besides the problem: a scenario that names a sampler,
/// metric or index the planner does not use is refused, and one that omits a sampler or metric
/// the planner needs too.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlannerSpecs {
    /// It draws samples from the scenario's [`Sampler`].
    pub sampler: bool,
    /// It measures distances with the scenario's [`Metric`].
    pub metric: bool,
    /// It searches nearest neighbours with an index the scenario may choose (optional: the
    /// planner has its own default).
    pub index: bool,
}

impl<'a> PlanContext<'a> {
    /// The sampler; the planner's [`PlannerSpecs`] said it uses one, so a missing one is a
    /// caller's mistake.
    ///
    /// # Panics
    ///
    /// When there is none.
    pub fn sampler(&self) -> &'a dyn Sampler {
        self.sampler
            .expect("the planner uses a sampler (PlannerSpecs::sampler), none was given")
    }

    /// The metric; see [`sampler`](Self::sampler).
    ///
    /// # Panics
    ///
    /// When there is none.
    pub fn metric(&self) -> &'a dyn Metric {
        self.metric
            .expect("the planner uses a metric (PlannerSpecs::metric), none was given")
    }
}

/// A planner. Failing to find a plan is an [`Outcome`], never a panic.
pub trait Planner: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// Plans one run. The same context and seed give the same outcome, bit for bit (timing
    /// figures aside).
    fn plan(&self, ctx: &PlanContext) -> Outcome;
    /// What it takes from the scenario besides the problem; nothing by default.
    fn specs(&self) -> PlannerSpecs {
        PlannerSpecs::default()
    }
    /// Can this planner take `problem` at all? Planners with demands on the task (RMR*
    /// manipulates one cuboid) say so here, naming the part of the problem or the parameter at
    /// fault, and scenario loading reports it as an error there rather than every run failing.
    fn check(&self, problem: &Problem) -> Result<(), TaskError> {
        let _ = problem;
        Ok(())
    }
    /// For planners that minimise [`path_cost`](crate::cost::path_cost): the cost of a change
    /// of contact, so that a plan's claimed cost can be recomputed.
    fn transition_cost(&self) -> Option<f64> {
        None
    }
}
