//! PTR, the Probabilistic Tree of Roadmaps (K. Hauser, AAAI workshop 2010), the baseline of
//! the RMR* paper's Table II, on RMR*'s mode model: a tree over modes grown from
//! the start, each node a mode entered at a transition configuration. Growing it samples an
//! adjacent mode and a transition into it from a random node; the motion inside the node's
//! mode to that transition is a planning query of its own, solved incrementally (a
//! bidirectional RRT given a batch of iterations each time it is picked, abandoned after a
//! limit), so effort is spread over many queries at once. The first path into the goal wins:
//! PTR is feasible, not optimal. Post-processing: RMR*'s shortcuts within each mode.

use std::time::Instant;

use mopl_core::space::joint_distance;
use mopl_core::{
    Iso3, Outcome, OutcomeKind, ParamError, PlanContext, PlanStats, Planner, Problem, Rng,
    TaskError,
};
use rand::{RngExt, SeedableRng};
use serde::Deserialize;

use super::modes::{GripperParams, Mode, RigidModes, uniform};
use super::query::{edge_free, runs_cost, shortcut, trajectory};
use crate::extend::Checker;

/// Settings of [`Ptr`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PtrParams {
    /// Cost of each change of mode, for the reported cost (RMR*'s C_t).
    pub transition_cost: f64,
    /// Random shortcut attempts per mode of the path, the post-processing (0: none).
    pub shortcuts: usize,
    /// The manipulated object (index into the scenario's objects).
    pub object: usize,
    /// The gripper's geometry.
    pub gripper: GripperParams,
    /// Names of the supports placements are sampled on; all of the problem's when empty.
    pub placements: Vec<String>,
    /// Longest step of the in-mode RRT (joint-space distance, rad).
    pub step: f64,
    /// RRT iterations a query gets each time it is picked.
    pub batch: usize,
    /// RRT iterations after which a query is abandoned.
    pub limit: usize,
    /// Probability that a new placement is sampled in the goal region.
    pub goal_bias: f64,
}

impl Default for PtrParams {
    fn default() -> Self {
        PtrParams {
            transition_cost: 3.0,
            shortcuts: 100,
            object: 0,
            gripper: GripperParams::default(),
            placements: Vec::new(),
            step: 0.5,
            batch: 20,
            limit: 400,
            goal_bias: 0.5,
        }
    }
}

/// The PTR planner.
#[derive(Debug, Clone)]
pub struct Ptr {
    name: String,
    params: PtrParams,
}

/// A mode reached: where it was entered, from which node, by which motion in the parent's
/// mode (from the parent's entry to this one's).
struct Node {
    sigma: Mode,
    q: Vec<f64>,
    parent: usize,
    motion: Vec<Vec<f64>>,
}

/// A motion query in node `parent`'s mode, from its entry to the transition `q` into
/// `sigma` (or to the robot's goal when `sigma` is `None`).
struct Query {
    parent: usize,
    sigma: Option<Mode>,
    q: Vec<f64>,
    rrt: Connect,
    spent: usize,
}

/// Adds `q` to the pending queries and its vertices to their count.
fn pend(queries: &mut Vec<Query>, vertices: &mut usize, q: Query) {
    *vertices += q.rrt.size();
    queries.push(q);
}

/// RRT-Connect between two configurations: tree 0 grows from the start, tree 1 from the goal.
struct Connect {
    trees: [Vec<(Vec<f64>, usize)>; 2],
    /// Was the straight motion between the two tried (it is, first)?
    tried_straight: bool,
}

/// What an in-mode search needs.
struct InMode<'a> {
    problem: &'a Problem,
    modes: &'a RigidModes,
    sigma: Mode,
    step: f64,
}

impl InMode<'_> {
    fn free(&self, checker: &mut Checker, a: &[f64], b: &[f64]) -> bool {
        edge_free(
            self.problem,
            self.modes,
            checker,
            &self.sigma,
            (a, b),
            false,
        )
    }

    /// `from` moved towards `to` by at most one step.
    fn steer(&self, from: &[f64], to: &[f64]) -> Vec<f64> {
        let d = joint_distance(from, to);
        if d <= self.step {
            return to.to_vec();
        }
        let t = self.step / d;
        from.iter().zip(to).map(|(a, b)| a + (b - a) * t).collect()
    }
}

fn nearest(tree: &[(Vec<f64>, usize)], q: &[f64]) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (i, (p, _)) in tree.iter().enumerate() {
        let d = joint_distance(p, q);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

impl Connect {
    fn new(from: Vec<f64>, to: Vec<f64>) -> Connect {
        Connect {
            trees: [vec![(from, usize::MAX)], vec![(to, usize::MAX)]],
            tried_straight: false,
        }
    }

    /// Vertices of both trees.
    fn size(&self) -> usize {
        self.trees[0].len() + self.trees[1].len()
    }

    /// Adds one step towards `q` to tree `t`; the new vertex's index when free.
    fn extend(
        &mut self,
        t: usize,
        q: &[f64],
        mode: &InMode,
        checker: &mut Checker,
    ) -> Option<usize> {
        let near = nearest(&self.trees[t], q);
        let new = mode.steer(&self.trees[t][near].0, q);
        if !mode.free(checker, &self.trees[t][near].0, &new) {
            return None;
        }
        self.trees[t].push((new, near));
        Some(self.trees[t].len() - 1)
    }

    /// `iterations` rounds of RRT-Connect; the path from start to goal once they meet.
    fn run(
        &mut self,
        iterations: usize,
        mode: &InMode,
        checker: &mut Checker,
        rng: &mut Rng,
    ) -> Option<Vec<Vec<f64>>> {
        if !self.tried_straight {
            self.tried_straight = true;
            let (a, b) = (self.trees[0][0].0.clone(), self.trees[1][0].0.clone());
            if mode.free(checker, &a, &b) {
                return Some(vec![a, b]);
            }
        }
        for k in 0..iterations {
            let (a, b) = if k % 2 == 0 { (0, 1) } else { (1, 0) };
            let target = uniform(mode.problem, rng);
            let Some(new) = self.extend(a, &target, mode, checker) else {
                continue;
            };
            let goal = self.trees[a][new].0.clone();
            // Connect the other tree to the new vertex, step by step while free.
            while let Some(v) = self.extend(b, &goal, mode, checker) {
                if self.trees[b][v].0 == goal {
                    return Some(self.path(a, new, b, v));
                }
            }
        }
        None
    }

    /// The path through vertex `i` of tree `a` and vertex `j` of tree `b` (the same point).
    fn path(&self, a: usize, i: usize, b: usize, j: usize) -> Vec<Vec<f64>> {
        let walk = |t: usize, mut v: usize| {
            let mut out = Vec::new();
            while v != usize::MAX {
                out.push(self.trees[t][v].0.clone());
                v = self.trees[t][v].1;
            }
            out
        };
        let (mut from_start, from_goal) = if a == 0 {
            (walk(a, i), walk(b, j))
        } else {
            (walk(b, j), walk(a, i))
        };
        from_start.reverse();
        from_start.extend(from_goal.into_iter().skip(1));
        from_start
    }
}

impl Ptr {
    /// A planner registered as `name`.
    pub fn new(name: impl Into<String>, params: PtrParams) -> Result<Ptr, ParamError> {
        ParamError::positive("transition_cost", params.transition_cost)?;
        ParamError::positive("step", params.step)?;
        if params.batch == 0 {
            return Err(ParamError::new("batch", "batch must be at least 1"));
        }
        if params.limit < params.batch {
            return Err(ParamError::new(
                "limit",
                format!(
                    "limit must be at least batch, got {} and {}",
                    params.limit, params.batch
                ),
            ));
        }
        if !(0.0..=1.0).contains(&params.goal_bias) {
            return Err(ParamError::new(
                "goal_bias",
                format!("goal_bias must be in [0, 1], got {}", params.goal_bias),
            ));
        }
        params.gripper.check().map_err(|e| e.within("gripper"))?;
        Ok(Ptr {
            name: name.into(),
            params,
        })
    }

    fn modes(&self, problem: &Problem) -> Result<RigidModes, TaskError> {
        super::mode_model(
            problem,
            &self.params.placements,
            self.params.object,
            &self.params.gripper,
        )
    }

    /// A placement in the goal region, by rejection.
    fn goal_placement(&self, problem: &Problem, modes: &RigidModes, rng: &mut Rng) -> Option<Mode> {
        (0..100).find_map(|_| {
            modes
                .sample_placement(problem, rng)
                .filter(|s| super::in_goal(problem, modes.object(), s))
        })
    }
}

impl Planner for Ptr {
    fn name(&self) -> &str {
        &self.name
    }

    fn transition_cost(&self) -> Option<f64> {
        Some(self.params.transition_cost)
    }

    fn check(&self, problem: &Problem) -> Result<(), TaskError> {
        super::check_task(problem, &self.modes(problem)?, &self.params.gripper)
    }

    fn plan(&self, ctx: &PlanContext) -> Outcome {
        let started = Instant::now();
        let limits = ctx.termination.start();
        let problem = ctx.problem;
        let mut stats = PlanStats::default();
        let failed = |kind, mut stats: PlanStats| {
            stats.total_s = started.elapsed().as_secs_f64();
            (stats.collision_checks, stats.collision_checks_free) = problem.world.counts();
            Outcome {
                kind,
                trajectory: None,
                stats,
            }
        };
        let Ok(modes) = self.modes(problem) else {
            return failed(OutcomeKind::Exhausted, stats);
        };
        let i = modes.object();
        let start = problem.start.objects[i];
        let (Ok(robot_goal), Some(support)) =
            (super::robot_goal(problem), problem.support_of(&start))
        else {
            return failed(OutcomeKind::Exhausted, stats);
        };
        let in_goal = |sigma: &Mode| super::in_goal(problem, i, sigma);
        let mut rng = Rng::seed_from_u64(ctx.seed);
        let mut checker = Checker::new(problem);
        let mut links = vec![Iso3::identity(); problem.robot.links().len()];
        let mut nodes = vec![Node {
            sigma: Mode::Placed {
                pose: start,
                support,
            },
            q: problem.start.robot.clone(),
            parent: usize::MAX,
            motion: Vec::new(),
        }];
        let mut queries: Vec<Query> = Vec::new();
        // The pending queries' RRT vertices, kept up to date rather than summed per iteration.
        let mut rrt_vertices = 0usize;
        let mut finished: Option<(usize, Vec<Vec<f64>>)> = None;
        if in_goal(&nodes[0].sigma) {
            let q = nodes[0].q.clone();
            match &robot_goal {
                None => finished = Some((0, vec![q])),
                Some(g) => pend(
                    &mut queries,
                    &mut rrt_vertices,
                    Query {
                        parent: 0,
                        sigma: None,
                        rrt: Connect::new(q, g.clone()),
                        q: g.clone(),
                        spent: 0,
                    },
                ),
            }
        }
        let p = &self.params;
        while finished.is_none() {
            // Vertices: the tree's modes and every pending query's RRT vertices, which is
            // what a run's memory grows with.
            stats.vertices = (nodes.len() + rrt_vertices) as u64;
            if let Some(kind) = limits.check(stats.iterations, stats.vertices) {
                return failed(kind, stats);
            }
            stats.iterations += 1;
            if queries.is_empty() || rng.random_bool(0.5) {
                // Grow the tree: a random node, an adjacent mode, a transition into it.
                let from = rng.random_range(0..nodes.len());
                let sigma = &nodes[from].sigma;
                let next = if sigma.is_placed() {
                    Some(modes.sample_grasp(&mut rng))
                } else if rng.random_bool(p.goal_bias) {
                    self.goal_placement(problem, &modes, &mut rng)
                } else {
                    modes.sample_placement(problem, &mut rng)
                };
                let Some(next) = next else { continue };
                let Some(q) = modes.sample_transition(problem, sigma, &next, &mut rng, &mut links)
                else {
                    continue;
                };
                pend(
                    &mut queries,
                    &mut rrt_vertices,
                    Query {
                        parent: from,
                        sigma: Some(next),
                        rrt: Connect::new(nodes[from].q.clone(), q.clone()),
                        q,
                        spent: 0,
                    },
                );
                continue;
            }
            // Work on a pending query.
            let k = rng.random_range(0..queries.len());
            let query = &mut queries[k];
            let mode = InMode {
                problem,
                modes: &modes,
                sigma: nodes[query.parent].sigma,
                step: p.step,
            };
            let before = query.rrt.size();
            let found = query.rrt.run(p.batch, &mode, &mut checker, &mut rng);
            rrt_vertices += query.rrt.size() - before;
            query.spent += p.batch;
            let Some(motion) = found else {
                if query.spent >= p.limit {
                    rrt_vertices -= queries.swap_remove(k).rrt.size();
                }
                continue;
            };
            let query = queries.swap_remove(k);
            rrt_vertices -= query.rrt.size();
            let Some(sigma) = query.sigma else {
                finished = Some((query.parent, motion));
                break;
            };
            nodes.push(Node {
                sigma,
                q: query.q.clone(),
                parent: query.parent,
                motion,
            });
            let reached = nodes.len() - 1;
            if in_goal(&sigma) {
                match &robot_goal {
                    None => finished = Some((reached, vec![query.q])),
                    Some(g) => pend(
                        &mut queries,
                        &mut rrt_vertices,
                        Query {
                            parent: reached,
                            sigma: None,
                            rrt: Connect::new(query.q.clone(), g.clone()),
                            q: g.clone(),
                            spent: 0,
                        },
                    ),
                }
            }
        }
        let (last, tail) = finished.expect("the loop ends with a path");
        // The chain of nodes from the root to the last, as runs in one mode each.
        let mut chain = vec![last];
        while nodes[*chain.last().expect("non-empty")].parent != usize::MAX {
            chain.push(nodes[*chain.last().expect("non-empty")].parent);
        }
        chain.reverse();
        let states: Vec<Mode> = chain.iter().map(|&n| nodes[n].sigma).collect();
        let mut runs: Vec<(u32, Vec<Vec<f64>>)> = chain
            .windows(2)
            .enumerate()
            .map(|(j, w)| (j as u32, nodes[w[1]].motion.clone()))
            .collect();
        runs.push(((chain.len() - 1) as u32, tail));
        for (c, qs) in &mut runs {
            shortcut(
                problem,
                &modes,
                &mut checker,
                &states[*c as usize],
                qs,
                p.shortcuts,
                &mut rng,
            );
        }
        let t = trajectory(problem, &modes, &states, &runs, &self.name);
        stats.cost = Some(runs_cost(&runs, p.transition_cost));
        stats.record_path(&t, problem);
        (stats.collision_checks, stats.collision_checks_free) = problem.world.counts();
        stats.total_s = started.elapsed().as_secs_f64();
        Outcome {
            kind: OutcomeKind::Solved,
            trajectory: Some(t),
            stats,
        }
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::cost::path_cost;
    use mopl_core::{PlanContext, Termination, ValidationOptions, validate};

    use super::*;
    use crate::fixtures::table;

    fn plan(ptr: &Ptr, problem: &Problem, seed: u64) -> Outcome {
        ptr.plan(&PlanContext {
            problem,
            sampler: None,
            metric: None,
            index: None,
            termination: Termination {
                time_limit: Some(std::time::Duration::from_secs(60)),
                max_iterations: None,
                max_vertices: None,
            },
            seed,
        })
    }

    #[test]
    fn ptr_plans_a_valid_pick_and_place_the_same_for_a_seed() {
        let problem = table();
        let ptr = Ptr::new("ptr", PtrParams::default()).unwrap();
        ptr.check(&problem).expect("a task PTR takes");
        for seed in 1..=2 {
            let o = plan(&ptr, &problem, seed);
            assert!(o.solved(), "seed {seed}: {:?}", o.kind);
            let t = o.trajectory.clone().expect("a plan");
            validate(&problem, &t, &ValidationOptions::default())
                .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
            assert!(t.segments.iter().any(|s| s.contact.object == Some(0)));
            assert!((o.stats.cost.expect("a cost") - path_cost(&t, 3.0)).abs() < 1e-9);
            assert_eq!(plan(&ptr, &problem, seed).trajectory, o.trajectory);
        }
    }

    #[test]
    fn bad_ptr_parameters_name_themselves() {
        let bad = |p: PtrParams| Ptr::new("ptr", p).unwrap_err().param;
        let d = PtrParams::default;
        assert_eq!(bad(PtrParams { step: 0.0, ..d() }).as_deref(), Some("step"));
        assert_eq!(
            bad(PtrParams {
                goal_bias: 1.5,
                ..d()
            })
            .as_deref(),
            Some("goal_bias")
        );
        assert_eq!(bad(PtrParams { batch: 0, ..d() }).as_deref(), Some("batch"));
    }
}
