//! RMR*'s query phase: the start's docking roadmap (the shared PRM*'s nodes tested for the start
//! placement, the start joined to its nearest ones, transitions to every sampled grasp), a
//! search for the cheapest path into the goal region with lazy collision checking (the path
//! found is checked, its joins screened by discrete probes first, its colliding edges dropped
//! and the search repaired: Lifelong Planning A*; on the shared roadmap's edges, free without
//! the object, only the object's pairs are tested), and the path's simplification within each
//! mode.

mod check;
mod graph;
mod post;

use std::cell::OnceCell;
use std::collections::HashSet;
use std::time::Instant;

use mopl_core::{Problem, SearchReport, Trajectory};
use rayon::prelude::*;

use self::check::check;
pub(crate) use self::check::{Test, edge_free};
use self::graph::{Graph, is_join};
use self::post::runs;
pub(crate) use self::post::{runs_cost, shortcut, trajectory};

use super::bounds::Bounds;
use super::lengths::untangle;
use super::lpa::{Found, Lpa};
use super::modes::{Mode, RigidModes};
use super::prm::{Nodes, prm_star_k};
use super::roadmap::{Roadmap, Stream, stream};
use super::table::Goalward;
use crate::extend::Checker;

/// A vertex of the search graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Vertex {
    /// Node `n` of the shared PRM* in mode `c`.
    Node { c: u32, n: u32 },
    /// Transition `t` on the side of its mode `modes[s]`.
    Side { t: u32, s: u8 },
    /// The start configuration.
    Start,
    /// The robot's goal configuration (when the goal fixes the robot).
    Goal,
}

/// What a query found: the path's configurations and modes, its cost, figures.
#[derive(Debug, Clone, Default)]
pub struct QueryOutcome {
    /// The plan, when one was found.
    pub trajectory: Option<Trajectory>,
    /// Its cost: joint-space length plus the transition cost per change of mode.
    pub cost: Option<f64>,
    /// Searches run: the first and each repair after edges were dropped.
    pub searches: u64,
    /// Edges found colliding and removed, in the order found.
    pub removed: Vec<RemovedEdge>,
    /// Edges checked.
    pub checked: u64,
    /// Without a plan: how near the vertices the search reached came to the goal (the object
    /// where each one's mode puts it).
    pub search: Option<SearchReport>,
    /// Edges screened by their discrete probes: as the searches settle them, and a path's
    /// joins before they are checked.
    pub screened: u64,
}

/// An edge the lazy search found colliding: the motion from `from` to `to` in `mode`.
#[derive(Debug, Clone, PartialEq)]
pub struct RemovedEdge {
    /// The mode the motion is in.
    pub mode: Mode,
    /// Where it starts.
    pub from: Vec<f64>,
    /// Where it ends.
    pub to: Vec<f64>,
}

/// Settings of a query.
#[derive(Debug, Clone)]
pub struct QueryParams {
    /// Cost of each change of mode.
    pub transition_cost: f64,
    /// Random shortcut attempts per mode of the path (0: no post-processing).
    pub shortcuts: usize,
    /// Searches before the searches also screen joins and retreats as they settle them.
    pub lazy_rounds: u64,
    /// The run's seed (for the docking transitions and the shortcuts).
    pub seed: u64,
    /// When to stop.
    pub deadline: Option<Instant>,
    /// The label of the plan's segments: the planner's registered name (RMR* moves without
    /// the problem's primitives).
    pub label: String,
}

/// Runs one query on `roadmap`, which it extends by the start's mode and transitions for the
/// time of the query and leaves as it was.
pub fn query(
    problem: &Problem,
    modes: &RigidModes,
    roadmap: &mut Roadmap,
    params: &QueryParams,
) -> Result<QueryOutcome, String> {
    let i = modes.object();
    let start_pose = problem.start.objects[i];
    let support = problem
        .support_of(&start_pose)
        .ok_or_else(|| format!("object {i} does not start on a support"))?;
    let robot_goal = super::robot_goal(problem)?;
    let (n_modes, n_transitions) = (roadmap.modes.len(), roadmap.transitions.len());
    let start_sigma = Mode::Placed {
        pose: start_pose,
        support,
    };
    let sc = roadmap.add_mode(problem, modes, start_sigma);
    let grasps: Vec<(usize, usize)> = (0..n_modes)
        .filter(|&c| !roadmap.modes[c].is_placed())
        .map(|g| (sc, g))
        .collect();
    let mut docking = roadmap.connect_pairs(problem, modes, &grasps, params.seed, Stream::Query);
    let lengths = roadmap.goalward().and_then(Goalward::lengths);
    untangle(
        &roadmap.nodes,
        &roadmap.neighbours,
        lengths,
        sc,
        &mut docking,
    );
    roadmap.transitions.extend(docking);

    let outcome = search_and_build(
        problem,
        modes,
        roadmap,
        params,
        (sc, n_transitions),
        robot_goal,
    );
    roadmap.modes.truncate(n_modes);
    roadmap.valid.truncate(n_modes);
    roadmap.transitions.truncate(n_transitions);
    Ok(outcome)
}

fn search_and_build(
    problem: &Problem,
    modes: &RigidModes,
    roadmap: &Roadmap,
    params: &QueryParams,
    (sc, built): (usize, usize),
    robot_goal: Option<Vec<f64>>,
) -> QueryOutcome {
    let i = modes.object();
    let k = prm_star_k(roadmap.len(), problem.robot.dof()).max(1);
    let goal_modes: Vec<bool> = roadmap
        .modes
        .iter()
        .map(|sigma| super::in_goal(problem, i, sigma))
        .collect();
    let mut sides = vec![Vec::new(); roadmap.modes.len()];
    for (t, tr) in roadmap.transitions.iter().enumerate() {
        for s in 0..2 {
            sides[tr.modes[s] as usize].push((t as u32, s as u8));
        }
    }
    let start = problem.start.robot.clone();
    let nodes = Nodes::new(&roadmap.nodes);
    let start_joins = nodes.nearest(&start, k, |n| roadmap.is_valid(sc, n));
    let goal_joins = match &robot_goal {
        None => Vec::new(),
        Some(q) => (0..goal_modes.len())
            .filter(|&c| goal_modes[c])
            .map(|c| (c as u32, nodes.nearest(q, k, |n| roadmap.is_valid(c, n))))
            .collect(),
    };
    let bounds = Bounds::new(
        roadmap,
        roadmap.goalward(),
        &goal_modes,
        built,
        params.transition_cost,
    );
    let mut graph = Graph {
        roadmap,
        start,
        start_mode: sc as u32,
        start_joins,
        goal: robot_goal,
        goal_joins,
        goal_modes,
        joined: (0..sides.len()).map(|_| OnceCell::new()).collect(),
        sides,
        transition_cost: params.transition_cost,
        invalid: HashSet::new(),
        near_invalid: Vec::new(),
        free: HashSet::new(),
        screened: HashSet::new(),
        bounds,
        lengths: (0..roadmap.len()).map(|_| OnceCell::new()).collect(),
    };
    graph.near_invalid = vec![false; graph.vertex_count()];
    let mut search = Lpa::new(&mut graph, Vertex::Start);
    let mut out = QueryOutcome {
        searches: 1,
        ..QueryOutcome::default()
    };
    // Search, check the path found, drop the edges that collide, search again (the search
    // repairing itself where they were): each round drops one, so it ends, with the cheapest
    // path over free edges. After `lazy_rounds` (by default at once) the searches screen the
    // joins and retreats by their probes as they settle them (the edges that mostly collide,
    // and a colliding one nearly always fails a probe), so that the paths found seldom
    // collide: a few rounds instead of hundreds where many joins collide.
    let found = loop {
        if params.deadline.is_some_and(|d| Instant::now() >= d) {
            break None;
        }
        let settle = out.searches > params.lazy_rounds;
        let (path, g) = match search.compute(&mut graph, params.deadline, settle) {
            Found::Path(path, g) => (path, g),
            Found::None | Found::Timeout => break None,
            Found::Check(a, b) => {
                let edge = [(a, b)];
                if !check(problem, modes, &mut graph, &edge, Test::Probes, &mut out).is_empty() {
                    search.remove(&mut graph, a, b);
                }
                continue;
            }
        };
        // The joins between a transition and the roadmap, and the retreats, collide most
        // often: all of them are tested first, in parallel (the search waits on them alone),
        // then the rest two at a time up to the first collision (a fixed number, so the same
        // edges are checked whatever the threads). The joins are screened by their discrete
        // probes before any is checked: a colliding join nearly always fails a probe, and
        // while a free join's full check costs many times its probes, a path with a colliding
        // join would waste the checks of its free ones.
        let join = |&(a, b): &(Vertex, Vertex)| is_join(a, b);
        let edges: Vec<(Vertex, Vertex)> = path.windows(2).map(|w| (w[0], w[1])).collect();
        let joins: Vec<(Vertex, Vertex)> = edges.iter().copied().filter(join).collect();
        let mut colliding = check(problem, modes, &mut graph, &joins, Test::Probes, &mut out);
        if colliding.is_empty() {
            colliding = check(problem, modes, &mut graph, &joins, Test::Full, &mut out);
        }
        if colliding.is_empty() {
            let rest: Vec<(Vertex, Vertex)> = edges.iter().copied().filter(|e| !join(e)).collect();
            for pair in rest.chunks(2) {
                colliding = check(problem, modes, &mut graph, pair, Test::Full, &mut out);
                if !colliding.is_empty() {
                    break;
                }
            }
        }
        if colliding.is_empty() {
            break Some((path, g));
        }
        for (a, b) in colliding {
            search.remove(&mut graph, a, b);
        }
        out.searches += 1;
    };
    let Some((path, _)) = found else {
        let reached = search.reached().filter_map(|i| {
            let v = graph.vertex_at(i);
            debug_assert_eq!(Graph::index(&graph, v), i, "vertex_at inverts index");
            let (c, q) = match v {
                Vertex::Node { c, n } => (c, &roadmap.nodes[n as usize]),
                Vertex::Side { t, s } => {
                    let tr = &roadmap.transitions[t as usize];
                    (tr.modes[s as usize], &tr.q)
                }
                Vertex::Start => (sc as u32, &problem.start.robot),
                Vertex::Goal => return None,
            };
            Some(modes.config(problem, &roadmap.modes[c as usize], q))
        });
        out.search = Some(SearchReport::of(problem, reached, Vec::new()));
        return out;
    };
    let mut runs = runs(&graph, &path);
    // Each mode's run is simplified on its own (its ends stay), so the runs go in parallel,
    // run k drawing from a stream of its own.
    runs.par_iter_mut().enumerate().for_each_init(
        || Checker::new(problem),
        |checker, (k, run)| {
            let sigma = roadmap.modes[run.0 as usize];
            let mut rng = stream(params.seed, Stream::Query, u64::MAX - k as u64);
            shortcut(
                problem,
                modes,
                checker,
                &sigma,
                &mut run.1,
                params.shortcuts,
                &mut rng,
            );
        },
    );
    let cost = runs_cost(&runs, params.transition_cost);
    out.trajectory = Some(trajectory(
        problem,
        modes,
        &roadmap.modes,
        &runs,
        &params.label,
    ));
    out.cost = Some(cost);
    out
}

#[cfg(test)]
mod tests;
