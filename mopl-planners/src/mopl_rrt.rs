//! `MoplRrt`: the bidirectional multi-modal RRT of Algorithm 1 — sample, nearest neighbour (with
//! PROJ SAMP candidates for the backward tree), EXTEND through the empty-space planner, extend
//! the other tree towards the new vertex, swap trees every iteration (unbalanced).

use mopl_core::metric::{Metric, Query, VertexView};
use mopl_core::sampler::{TreeRoot, sample_for};
use mopl_core::stats::{OutcomeKind, Stopwatch};
use mopl_core::{
    Config, Contact, NearestIndex, Outcome, ParamError, PlanContext, PlanStats, Planner,
    PlannerSpecs, PrimitiveKind, PrimitiveTally, Problem, PropagateCtx, Rng, Sample, Sampler,
    SearchReport, Segment, TaskError, Trajectory,
};
use rand::SeedableRng;
use serde::Deserialize;

use crate::esp;
use crate::extend::Extender;
use crate::nn::BucketIndex;
use crate::shortcut::shortcut_transits;
use crate::tree::{Edge, Tree};

/// Parameters of [`MoplRrt`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoplRrtParams {
    /// Distance between successive vertices placed along an extension (coordinate units).
    pub extend_step: f64,
    /// Most primitive applications the empty-space planner chains in one extension.
    pub max_chain: usize,
    /// Random shortcut attempts per run of transit segments in post-processing.
    pub shortcut_attempts: usize,
    /// Whether PROJ SAMP may add backward roots whose subspaces, undefined in both the sample
    /// and the goal, are drawn at random (as the paper describes). Such roots fix free objects
    /// at random poses that the forward tree can rarely match; without them the backward tree
    /// takes its roots only from projections of forward-tree configurations (the connect step),
    /// whose free objects are already where the forward tree put them.
    pub random_goal_roots: bool,
    /// Start afresh (new trees, the random stream continuing) after this many iterations
    /// without a plan. Run times of randomized tree search are heavy-tailed: a run whose trees
    /// have pushed objects into unhelpful places keeps growing them at an ever higher
    /// nearest-neighbour cost, while a fresh start solves quickly with high probability.
    /// `None` (the paper's algorithm) never restarts.
    pub restart_after: Option<u64>,
    /// After the forward tree grows, connect by extending it towards the backward tree's
    /// nearest vertex, rather than the backward tree towards the new vertex (Algorithm 1). The
    /// motion planned is the same, but a forward extension keeps what it gets through when it
    /// falls short, where a backward one, which must end exactly at its vertex, is all or
    /// nothing. Helps where connecting means moving several objects in one chain (MEKA
    /// CLEAN-UP); costs where connections are short (the KUKA tasks).
    pub connect_forward: bool,
    /// Let the backward tree keep the part of a free motion (no object in contact) that is
    /// clear from its vertex, as the forward tree does, instead of only motions clear whole.
    /// The part of a free motion that ends at the vertex is itself a free motion, so what is
    /// kept is valid; motions in contact stay all or nothing (the tail of a push does not
    /// start where a push may).
    pub backward_partial: bool,
}

impl Default for MoplRrtParams {
    fn default() -> Self {
        MoplRrtParams {
            extend_step: 0.35,
            max_chain: 12,
            shortcut_attempts: 100,
            random_goal_roots: true,
            restart_after: None,
            connect_forward: false,
            backward_partial: false,
        }
    }
}

/// The planner.
#[derive(Debug, Clone)]
pub struct MoplRrt {
    name: String,
    p: MoplRrtParams,
}

impl MoplRrt {
    /// Checks the parameters and builds the planner, registered as `name`.
    pub fn new(name: impl Into<String>, p: MoplRrtParams) -> Result<Self, ParamError> {
        ParamError::positive("extend_step", p.extend_step)?;
        if p.restart_after == Some(0) {
            return Err(ParamError::new(
                "restart_after",
                "restart_after must be at least 1 iteration",
            ));
        }
        if p.max_chain == 0 {
            return Err(ParamError::new("max_chain", "max_chain must be at least 1"));
        }
        Ok(MoplRrt {
            name: name.into(),
            p,
        })
    }
}

/// The names of MOPL's figures in [`PlanStats::extras`]: the time split of Table I of the MOPL
/// paper (sampling, nearest neighbour, propagate, connect) and the restarts.
pub mod figures {
    /// Drawing samples (s).
    pub const SAMPLING_S: &str = "sampling_s";
    /// Nearest-neighbour search (s).
    pub const NN_S: &str = "nn_s";
    /// Extending the active tree: the empty-space planner and collision checks (s).
    pub const PROPAGATE_S: &str = "propagate_s";
    /// Extending the other tree towards the new vertex (s).
    pub const CONNECT_S: &str = "connect_s";
    /// Times the search started afresh (vertices and edges count all attempts).
    pub const RESTARTS: &str = "restarts";
}

/// Where one run's time went, for the extras.
#[derive(Debug, Default)]
struct Times {
    sampling_s: f64,
    nn_s: f64,
    propagate_s: f64,
    connect_s: f64,
}

/// Draws of PROJ SAMP's random subspaces before an iteration is given up.
const PROJ_TRIES: usize = 8;

/// The state of one run.
struct Search<'a> {
    problem: &'a Problem,
    sampler: &'a dyn Sampler,
    metric: &'a dyn Metric,
    p: &'a MoplRrtParams,
    rng: Rng,
    ext: Extender<'a>,
    stats: PlanStats,
    times: Times,
    restarts: u64,
    /// What the primitives did, over every extension (lent to each extension's context).
    tallies: Vec<PrimitiveTally>,
}

/// Which timer an extension is charged to.
#[derive(Clone, Copy, PartialEq)]
enum Phase {
    Propagate,
    Connect,
}

impl<'a> Search<'a> {
    fn query(&self, sample: Sample, direction: TreeRoot) -> Query {
        let tool = sample
            .robot
            .as_ref()
            .map(|q| self.problem.robot.tool_pose(q));
        Query {
            sample,
            tool,
            order: crate::tree::order_of(direction),
        }
    }

    /// The vertex to extend from: the nearest one, or for the backward tree the goal projection
    /// of the query when it is nearer (it then becomes a new root).
    fn nearest(&mut self, tree: &mut Tree, q: &Query) -> Option<usize> {
        let sw = Stopwatch::start();
        let best = tree.nearest(q, self.metric);
        let mut pick = best.map(|b| b.0);
        if tree.direction == TreeRoot::Goal {
            let problem = self.problem;
            // Subspaces that neither the sample nor the goal fixes are drawn at random; a draw in
            // collision is retried a few times rather than wasting the iteration.
            let random = q.sample.robot.is_none()
                && !problem.goal.robot.iter().all(|g| g.is_fixed())
                || q.sample
                    .objects
                    .iter()
                    .zip(&problem.goal.objects)
                    .any(|(s, g)| s.is_none() && !g.coords[..3].iter().all(|c| c.is_fixed()));
            let tries = match (random, self.p.random_goal_roots) {
                (false, _) => 1,
                (true, true) => PROJ_TRIES,
                (true, false) => 0,
            };
            for _ in 0..tries {
                let proj = problem
                    .goal
                    .project(&q.sample, self.sampler, problem, &mut self.rng);
                let tool = problem.robot.tool_pose(&proj.robot);
                let d = self.metric.distance(
                    VertexView {
                        config: &proj,
                        tool: &tool,
                    },
                    q,
                );
                if best.is_some_and(|b| d >= b.1) {
                    continue;
                }
                if problem.robot.within_limits(&proj.robot, 0.0) && self.ext.checker.free_all(&proj)
                {
                    pick = Some(tree.add(proj, tool, None, None));
                    break;
                }
            }
        }
        sw.stop(&mut self.times.nn_s);
        pick
    }

    /// EXTEND `tree` from vertex `at` towards `target`; the new vertices' ids and whether the
    /// target was reached collision-free.
    fn extend(
        &mut self,
        tree: &mut Tree,
        at: usize,
        target: &Config,
        robot_free: bool,
        phase: Phase,
    ) -> (Option<usize>, bool) {
        let sw = Stopwatch::start();
        let vertex = tree.configs[at].clone();
        let result = match tree.direction {
            TreeRoot::Start => {
                // Each primitive application is checked and added as soon as it is made, so
                // nothing is computed beyond the first collision.
                let Search {
                    problem, rng, ext, ..
                } = self;
                let mut ctx = PropagateCtx::new(problem, rng);
                // The run's tallies go with the context and come back: no copy per extension.
                ctx.tallies = std::mem::take(&mut self.tallies);
                let mut last = at;
                let mut added_any = false;
                let mut complete = true;
                let mut accept = |segments: &[Segment]| {
                    let e = ext.extend(tree, last, segments);
                    complete = e.complete;
                    // Blocked before the first vertex: nothing of it is in the tree.
                    let Some(&v) = e.added.last() else {
                        return esp::Accepted::Nothing;
                    };
                    last = v;
                    added_any = true;
                    if e.complete {
                        esp::Accepted::All
                    } else {
                        esp::Accepted::Part
                    }
                };
                let plan = esp::plan_checked(
                    problem,
                    &vertex,
                    target,
                    robot_free,
                    self.p.max_chain,
                    &mut ctx,
                    &mut accept,
                );
                self.stats.ik_s += ctx.ik_seconds;
                self.tallies = ctx.tallies;
                (
                    added_any.then_some(last),
                    added_any && complete && plan.reached,
                )
            }
            TreeRoot::Goal => 'backward: {
                // A backward motion is of use only whole, so a primitive application seen to
                // collide is dropped at once and the next useful primitive tried (a push may
                // get in where a carry collides). Discrete probes screen each application;
                // the continuous check of the whole motion follows once it reaches the vertex.
                let Search {
                    problem, rng, ext, ..
                } = self;
                let checker = &mut ext.checker;
                // The motion starts at the target: when that collides, planning it is wasted.
                // (A connection's target is a forward-tree vertex, free already.)
                if phase == Phase::Propagate && !checker.free_all(target) {
                    break 'backward (None, false);
                }
                let mut ctx = PropagateCtx::new(problem, rng);
                // The run's tallies go with the context and come back: no copy per extension.
                ctx.tallies = std::mem::take(&mut self.tallies);
                let partial = self.p.backward_partial;
                let mut usable_part = false;
                let plan = esp::plan_checked(
                    problem,
                    target,
                    &vertex,
                    false,
                    self.p.max_chain,
                    &mut ctx,
                    &mut |segments| {
                        if checker.segments_pass_probes(segments) {
                            esp::Accepted::All
                        } else if partial
                            && segments.last().is_some_and(|s| *s.end() == vertex)
                            && segments.iter().all(|s| s.contact.object.is_none())
                        {
                            // The last application, free of contact: its part clear from
                            // the vertex is kept.
                            usable_part = true;
                            esp::Accepted::Part
                        } else {
                            esp::Accepted::Nothing
                        }
                    },
                );
                self.stats.ik_s += ctx.ik_seconds;
                self.tallies = ctx.tallies;
                // A backward motion that does not end at the vertex cannot join the tree.
                if (plan.reached || usable_part) && !plan.segments.is_empty() {
                    let e = self.ext.extend(tree, at, &plan.segments);
                    (e.added.last().copied(), e.complete)
                } else {
                    (None, false)
                }
            }
        };
        match phase {
            Phase::Propagate => sw.stop(&mut self.times.propagate_s),
            Phase::Connect => sw.stop(&mut self.times.connect_s),
        }
        result
    }

    /// Lines 4–7 of Algorithm 1: sample and extend `tree`; the last vertex added.
    fn grow(&mut self, tree: &mut Tree) -> Option<usize> {
        let sw = Stopwatch::start();
        let sample = sample_for(self.sampler, self.problem, tree.direction, &mut self.rng);
        sw.stop(&mut self.times.sampling_s);
        let robot_free = sample.robot.is_none();
        let q = self.query(sample, tree.direction);
        let at = self.nearest(tree, &q)?;
        let target = q.sample.complete(&tree.configs[at]);
        self.extend(tree, at, &target, robot_free, Phase::Propagate)
            .0
    }

    /// Lines 9–13: extend `tree` towards `target`; the vertex equal to it when they connected.
    fn connect(&mut self, tree: &mut Tree, target: &Config) -> Option<usize> {
        let q = self.query(Sample::full(target), tree.direction);
        let at = self.nearest(tree, &q)?;
        if tree.configs[at] == *target {
            return Some(at);
        }
        match self.extend(tree, at, target, false, Phase::Connect) {
            (Some(v), true) => Some(v),
            _ => None,
        }
    }

    /// The forward tree's side of connecting at its new vertex `v`: it extends from `v` towards
    /// the nearest vertex of the backward tree `bwd`, keeping what it gets through when it falls
    /// short. The pair of vertices (forward, backward) that met.
    fn connect_forward(
        &mut self,
        fwd: &mut Tree,
        v: usize,
        bwd: &mut Tree,
    ) -> Option<(usize, usize)> {
        let q = self.query(Sample::full(&fwd.configs[v]), TreeRoot::Goal);
        let w = self.nearest(bwd, &q)?;
        if bwd.configs[w] == fwd.configs[v] {
            return Some((v, w));
        }
        match self.extend(fwd, v, &bwd.configs[w], false, Phase::Connect) {
            (Some(u), true) => Some((u, w)),
            _ => None,
        }
    }
}

/// Joins the edges of a path into segments, one per empty-space-planner segment.
fn assemble(edges: &[&Edge]) -> Trajectory {
    let mut segments: Vec<Segment> = Vec::new();
    let mut last_origin = None;
    for e in edges {
        match segments.last_mut() {
            Some(s) if last_origin == Some(e.origin) => {
                s.waypoints.extend_from_slice(&e.piece.waypoints[1..]);
            }
            _ => segments.push(e.piece.clone()),
        }
        last_origin = Some(e.origin);
    }
    Trajectory { segments }
}

impl Planner for MoplRrt {
    fn name(&self) -> &str {
        &self.name
    }

    fn specs(&self) -> PlannerSpecs {
        PlannerSpecs {
            sampler: true,
            metric: true,
            index: true,
        }
    }

    fn check(&self, problem: &Problem) -> Result<(), TaskError> {
        if problem.primitives.is_empty() {
            return Err(TaskError::part(
                "primitives",
                "MOPL grows its trees with the scenario's primitives, and `primitives` lists none",
            ));
        }
        Ok(())
    }

    fn plan(&self, ctx: &PlanContext) -> Outcome {
        let run = ctx.termination.start();
        let problem = ctx.problem;
        let (queries0, free0) = problem.world.counts();
        let mut s = Search {
            problem,
            sampler: ctx.sampler(),
            metric: ctx.metric(),
            p: &self.p,
            rng: Rng::seed_from_u64(ctx.seed),
            ext: Extender::new(problem, self.p.extend_step),
            stats: PlanStats::default(),
            times: Times::default(),
            restarts: 0,
            tallies: Vec::new(),
        };
        let start = problem.start.clone();
        // The scenario's index, or the bucketed one: all answer alike, so only speed differs.
        let index = || -> Box<dyn NearestIndex> {
            match ctx.index {
                Some(b) => b.build(),
                None => Box::new(BucketIndex::new()),
            }
        };
        let fresh = || {
            let mut fwd = Tree::new(TreeRoot::Start, index());
            fwd.add(
                start.clone(),
                problem.robot.tool_pose(&start.robot),
                None,
                None,
            );
            (fwd, Tree::new(TreeRoot::Goal, index()))
        };
        let (mut fwd, mut bwd) = fresh();
        // Vertices and edges of the trees of earlier attempts (restarts).
        let (mut old_vertices, mut old_edges) = (0, 0);
        let mut attempt_start = 0;

        let mut found: Option<Trajectory> = None;
        let mut end = OutcomeKind::Solved;
        if problem.goal.contains(&start) {
            // Already there: a motionless segment of the first transit primitive says so.
            let name = problem
                .primitives
                .iter()
                .find(|p| p.kind() == PrimitiveKind::Transit)
                .map_or("transit", |p| p.name());
            found = Some(Trajectory {
                segments: vec![Segment::line(
                    name,
                    Contact::FREE,
                    start.clone(),
                    start.clone(),
                )],
            });
        }
        let mut forward_active = true;
        while found.is_none() {
            let vertices = (old_vertices + fwd.len() + bwd.len()) as u64;
            if let Some(kind) = run.check(s.stats.iterations, vertices) {
                end = kind;
                break;
            }
            if self
                .p
                .restart_after
                .is_some_and(|n| s.stats.iterations - attempt_start >= n)
            {
                // A fresh pair of trees; the random stream goes on, so runs stay reproducible.
                old_vertices += fwd.len() + bwd.len();
                old_edges += fwd.edge_count() + bwd.edge_count();
                (fwd, bwd) = fresh();
                attempt_start = s.stats.iterations;
                s.restarts += 1;
                forward_active = true;
            }
            s.stats.iterations += 1;
            let (a, b) = if forward_active {
                (&mut fwd, &mut bwd)
            } else {
                (&mut bwd, &mut fwd)
            };
            if let Some(v) = s.grow(a) {
                let target = a.configs[v].clone();
                if forward_active && problem.goal.contains(&target) {
                    found = Some(assemble(&fwd.path_edges(v)));
                    break;
                }
                let met = if forward_active && self.p.connect_forward {
                    s.connect_forward(a, v, b)
                } else {
                    s.connect(b, &target)
                        .map(|w| if forward_active { (v, w) } else { (w, v) })
                };
                if let Some((fv, bv)) = met {
                    let mut edges = fwd.path_edges(fv);
                    edges.extend(bwd.path_edges(bv));
                    found = Some(assemble(&edges));
                }
            }
            forward_active = !forward_active;
        }

        let trajectory = found.map(|t| {
            let Search { ext, rng, .. } = &mut s;
            let straight = |name: &str| {
                problem
                    .primitive(name)
                    .is_some_and(|p| p.straight_line_shortcuts())
            };
            shortcut_transits(t, &mut ext.checker, self.p.shortcut_attempts, rng, straight)
        });
        let mut stats = s.stats;
        for (name, value) in [
            (figures::SAMPLING_S, s.times.sampling_s),
            (figures::NN_S, s.times.nn_s),
            (figures::PROPAGATE_S, s.times.propagate_s),
            (figures::CONNECT_S, s.times.connect_s),
            (figures::RESTARTS, s.restarts as f64),
        ] {
            stats.add_extra(name, value);
        }
        stats.vertices = (old_vertices + fwd.len() + bwd.len()) as u64;
        stats.edges = (old_edges + fwd.edge_count() + bwd.edge_count()) as u64;
        let (queries, free) = problem.world.counts();
        stats.collision_checks = queries - queries0;
        stats.collision_checks_free = free - free0;
        match &trajectory {
            Some(t) => stats.record_path(t, problem),
            // No plan: what the forward tree, the one that starts at the start, came to.
            None => stats.search = Some(SearchReport::of(problem, &fwd.configs, s.tallies)),
        }
        stats.total_s = run.started().elapsed().as_secs_f64();
        Outcome {
            kind: if trajectory.is_some() {
                OutcomeKind::Solved
            } else {
                end
            },
            trajectory,
            stats,
        }
    }
}

#[cfg(test)]
mod tests;
