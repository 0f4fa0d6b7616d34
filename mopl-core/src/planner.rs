//! The `Planner` trait and what a planner is handed for one run.

use crate::metric::Metric;
use crate::problem::Problem;
use crate::sampler::Sampler;
use crate::stats::Outcome;
use crate::termination::Termination;

/// Everything one run needs besides the planner's own parameters.
pub struct PlanContext<'a> {
    /// The task.
    pub problem: &'a Problem,
    /// How to sample X.
    pub sampler: &'a dyn Sampler,
    /// How to measure distance in X.
    pub metric: &'a dyn Metric,
    /// When to give up.
    pub termination: Termination,
    /// Seed of the run's random generator.
    pub seed: u64,
}

/// A planner. Failing to find a plan is an [`Outcome`], never a panic.
pub trait Planner: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// Plans one run. The same context and seed give the same outcome, bit for bit (timing
    /// figures aside).
    fn plan(&self, ctx: &PlanContext) -> Outcome;
    /// Can this planner take `problem` at all? Planners with demands on the task (RMR*
    /// manipulates one cuboid) say so here, and scenario loading reports it as an error rather
    /// than every run failing.
    fn check(&self, problem: &Problem) -> Result<(), String> {
        let _ = problem;
        Ok(())
    }
    /// For planners that minimise [`path_cost`](crate::cost::path_cost): the cost of a change
    /// of contact, so that a plan's claimed cost can be recomputed.
    fn transition_cost(&self) -> Option<f64> {
        None
    }
}
