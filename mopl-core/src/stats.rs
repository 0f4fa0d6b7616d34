//! `Outcome` and `PlanStats`: every row of Table I of the MOPL paper, and a stopwatch that adds
//! elapsed time into one of them without double counting.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::trajectory::Trajectory;

/// Figures of one planning run (Table I rows). Times in seconds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanStats {
    /// Wall time from the planner's start to the returned, post-processed plan.
    pub total_s: f64,
    /// a) drawing samples.
    pub sampling_s: f64,
    /// b) nearest-neighbour search.
    pub nn_s: f64,
    /// c) extending the active tree (ESP propagate + collision checks).
    pub propagate_s: f64,
    /// d) extending the other tree towards the new vertex (connect).
    pub connect_s: f64,
    /// Inverse kinematics; happens inside propagate and sampling, so not part of the split.
    pub ik_s: f64,
    /// Iterations of the main loop.
    pub iterations: u64,
    /// Vertices of both trees.
    pub vertices: u64,
    /// Edges of both trees.
    pub edges: u64,
    /// Collision queries (one per configuration checked).
    pub collision_checks: u64,
    /// Collision queries that found free space.
    pub collision_checks_free: u64,
    /// Configurations along the returned path.
    pub path_vertices: u64,
    /// Cartesian length of the tool's path (m).
    pub path_length_m: f64,
    /// Transit segments in the path.
    pub transits: u64,
    /// Push segments in the path.
    pub pushes: u64,
    /// Transfer (held-object) segments in the path.
    pub transfers: u64,
    /// Times the planner started afresh (planners that restart; vertices and edges count all
    /// attempts).
    #[serde(default)]
    pub restarts: u64,
    /// Roadmap planners: building the roadmap (RMR*'s offline phase).
    #[serde(default)]
    pub roadmap_s: f64,
    /// Roadmap planners: the query (docking, search, lazy checks, simplification).
    #[serde(default)]
    pub query_s: f64,
    /// Planners that optimise: the returned path's cost, which the validator recomputes.
    #[serde(default)]
    pub cost: Option<f64>,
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
    /// Fills the rows that describe a returned plan: its vertices, the tool's path length
    /// (sampled at `resolution`) and the number of transit, push and transfer segments.
    pub fn record_path(&mut self, t: &Trajectory, robot: &dyn crate::Robot, resolution: f64) {
        self.path_vertices = t.vertex_count() as u64;
        self.path_length_m = t.tool_length(robot, resolution);
        let (transits, pushes, transfers) = t.primitive_counts();
        (self.transits, self.pushes, self.transfers) =
            (transits as u64, pushes as u64, transfers as u64);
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
