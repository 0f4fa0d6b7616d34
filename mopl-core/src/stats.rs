//! `Outcome` and `PlanStats`: the figures every planner reports, named extras for those of one
//! planner alone, and a stopwatch that adds elapsed time into a figure without double counting.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::problem::Problem;
use crate::trajectory::Trajectory;

/// Figures of one planning run: what every planner reports, and the figures of one planner
/// alone as named [`extras`](PlanStats::extras). Times in seconds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanStats {
    /// Wall time from the planner's start to the returned, post-processed plan.
    pub total_s: f64,
    /// Inverse kinematics, wherever it happened (so part of the other times too).
    pub ik_s: f64,
    /// Iterations of the planner's main loop.
    pub iterations: u64,
    /// Vertices of the planner's graphs (trees, roadmaps).
    pub vertices: u64,
    /// Edges of those graphs.
    pub edges: u64,
    /// Collision queries (one per configuration checked).
    pub collision_checks: u64,
    /// Collision queries that found free space.
    pub collision_checks_free: u64,
    /// Configurations along the returned path.
    pub path_vertices: u64,
    /// Cartesian length of the tool's path (m).
    pub path_length_m: f64,
    /// Applications of each contact kind in the path, by name
    /// ([`Trajectory::contact_counts`]).
    #[serde(default)]
    pub contacts: BTreeMap<String, u64>,
    /// Segments of each primitive (or planner) label in the path.
    #[serde(default)]
    pub primitives: BTreeMap<String, u64>,
    /// Planners that optimise: the returned path's cost, which the validator recomputes.
    #[serde(default)]
    pub cost: Option<f64>,
    /// Figures only some planner reports, by name (MOPL's time split, RMR*'s phases), which
    /// benchmarks and reports carry as they do the fields above. A name must not be one of
    /// those fields'.
    #[serde(default)]
    pub extras: BTreeMap<String, f64>,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutcomeKind {
    /// A plan was found.
    Solved,
    /// The time budget ran out.
    TimedOut,
    /// The iteration cap was reached.
    IterationLimit,
    /// The vertex cap was reached.
    VertexLimit,
    /// The planner searched everything it had built and found no plan (a roadmap that does not
    /// join start and goal): infeasible as far as it knows.
    Exhausted,
}

/// The result of a planning run: not an error when no plan was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub kind: OutcomeKind,
    /// The plan, when solved.
    pub trajectory: Option<Trajectory>,
    /// The figures.
    pub stats: PlanStats,
}

impl PlanStats {
    /// Fills the figures that describe a returned plan: its vertices, the tool's path length
    /// (sampled at the problem's resolution) and the applications of each contact kind and
    /// primitive.
    pub fn record_path(&mut self, t: &Trajectory, problem: &Problem) {
        self.path_vertices = t.vertex_count() as u64;
        self.path_length_m = t.tool_length(&*problem.robot, problem.resolution);
        self.contacts = t.contact_counts(&problem.contact_kinds);
        self.primitives = t.primitive_counts();
    }

    /// Adds `value` to the extra figure `name`.
    pub fn add_extra(&mut self, name: &str, value: f64) {
        *self.extras.entry(name.to_owned()).or_insert(0.0) += value;
    }

    /// The extra figure `name`, 0 when the planner did not report it.
    pub fn extra(&self, name: &str) -> f64 {
        self.extras.get(name).copied().unwrap_or(0.0)
    }

    /// Applications of contact kind `name` in the path.
    pub fn contact_count(&self, name: &str) -> u64 {
        self.contacts.get(name).copied().unwrap_or(0)
    }
}

impl Outcome {
    /// True when a plan was found.
    pub fn solved(&self) -> bool {
        self.kind == OutcomeKind::Solved
    }
}

/// Adds elapsed seconds into a field when stopped.
#[derive(Debug)]
pub struct Stopwatch(Instant);

impl Stopwatch {
    /// Starts timing.
    pub fn start() -> Self {
        Stopwatch(Instant::now())
    }

    /// Adds the elapsed time to `into`.
    pub fn stop(self, into: &mut f64) {
        *into += self.0.elapsed().as_secs_f64();
    }
}
