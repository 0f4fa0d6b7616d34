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
    /// For planners whose time budget applies per phase (RMR*'s roadmap and query): the phase
    /// a run that ran out of time was in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timed_out_in: Option<String>,
    /// What a run that found no plan saw, from planners that say.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchReport>,
}

/// What a search that found no plan saw: how near it came to the goal, what each primitive
/// did when asked, and what was in the way.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SearchReport {
    /// Per object with a goal, by name: the least distance of its centre from the goal any
    /// vertex of the search reached (m).
    pub nearest_goal: Vec<(String, f64)>,
    /// The least joint-space distance from the robot's goal any vertex reached, where the goal
    /// constrains the robot.
    pub robot_goal_gap: Option<f64>,
    /// What each of the problem's primitives did, in the problem's order.
    pub primitives: Vec<PrimitiveTally>,
    /// The pairs of bodies the search found colliding most often, by name, with their counts.
    pub collisions: Vec<(String, String, u64)>,
}

impl SearchReport {
    /// The report of a search over `problem` that reached the configurations `reached` and
    /// whose primitives did `primitives`; the colliding pairs are the problem's world's.
    /// `reached` is walked once, so a large search's configurations need not be gathered.
    pub fn of<C: std::borrow::Borrow<crate::Config>>(
        problem: &Problem,
        reached: impl IntoIterator<Item = C>,
        primitives: Vec<PrimitiveTally>,
    ) -> SearchReport {
        let goal = &problem.goal;
        let objects: Vec<usize> = (0..problem.objects.len())
            .filter(|&i| !goal.objects[i].is_free())
            .collect();
        let robot_goal = goal
            .robot
            .iter()
            .any(|g| !matches!(g, crate::CoordGoal::Free));
        let mut gaps = vec![f64::INFINITY; objects.len()];
        let mut robot_gap = f64::INFINITY;
        for c in reached {
            let c = c.borrow();
            for (gap, &i) in gaps.iter_mut().zip(&objects) {
                let p = c.objects[i];
                let g = goal.objects[i].project(&p);
                *gap = gap.min((p.position() - g.position()).norm());
            }
            if robot_goal {
                let d = c
                    .robot
                    .iter()
                    .zip(&goal.robot)
                    .map(|(v, g)| (v - g.project(*v)).powi(2))
                    .sum::<f64>()
                    .sqrt();
                robot_gap = robot_gap.min(d);
            }
        }
        let nearest_goal = objects
            .iter()
            .zip(gaps)
            .map(|(&i, gap)| (problem.objects[i].name.clone(), gap))
            .collect();
        let robot_goal_gap = robot_goal.then_some(robot_gap);
        SearchReport {
            nearest_goal,
            robot_goal_gap,
            primitives,
            collisions: problem.world.top_collisions(5),
        }
    }
}

/// What one primitive did when a search asked it: how often it was in its domain, tried, and
/// what came of its motions.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PrimitiveTally {
    /// The primitive's name.
    pub name: String,
    /// Times it was asked whether it could help.
    pub asked: u64,
    /// Times it said it could (`Primitive::is_useful`).
    pub useful: u64,
    /// Times it was applied.
    pub tried: u64,
    /// Applications during which inverse kinematics failed at least once.
    pub ik_failed: u64,
    /// Applications that made no motion at all.
    pub no_motion: u64,
    /// Motions blocked by a collision before their first step.
    pub blocked: u64,
    /// Motions used in part: a collision or a limit cut them short.
    pub cut_short: u64,
    /// Motions used whole.
    pub whole: u64,
}

impl PrimitiveTally {
    /// A zero tally for the primitive `name`.
    pub fn new(name: impl Into<String>) -> PrimitiveTally {
        PrimitiveTally {
            name: name.into(),
            ..PrimitiveTally::default()
        }
    }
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
