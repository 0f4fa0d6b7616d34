//! RMR*, the random manipulation roadmap of Schmitt et al., "Optimal, Sampling-Based
//! Manipulation Planning" (ICRA 2017): an asymptotically optimal planner for picking and
//! placing one rigid object, regrasping as often as pays, and [`Ptr`], Hauser's Probabilistic
//! Tree of Roadmaps, the paper's baseline, on the same modes. An offline phase samples modes,
//! one shared PRM* and transitions between modes ([`roadmap`]); a query docks the start,
//! searches the cheapest path into the goal region with lazy collision checks and simplifies
//! it ([`query`]).
//!
//! Cost: joint-space path length plus `transition_cost` per change of mode (eq. 1 of the
//! paper with C_p the Euclidean length and C_t constant). The motions are straight joint-space
//! lines with the object resting or held, labelled with the planner's name; no primitive,
//! sampler or metric of the scenario is used.
//!
//! # Words
//!
//! - A *mode* σ ([`Mode`]) is a placement of the object on a support or a grasp of it (its
//!   pose in the tool frame). In the plan a placement is contact `free` and a grasp `hold`.
//! - A *transition* joins two modes at one configuration; each of its two *sides* has a
//!   *retreat* (the empty hand backed off along its approach, or the held object lifted) and
//!   *joins*: the shared roadmap's nearest nodes valid in that side's mode, reached from the
//!   retreat, so that no join sweeps the fingers through the object.
//! - The *shared roadmap* is one PRM* without the object; per mode a bit per node says
//!   whether the node is valid with the object in that mode.
//!
//! # How it is built
//!
//! - [`modes`]: [`RigidModes`], the cuboid's resting faces and 24 grasp families (approach
//!   face × closing face pair × way round) with continuous offsets; the paper's three
//!   operations (`sample_mode`, `sample_free`, `sample_transition`), and stratified samples so
//!   that a small roadmap misses no support, face or grasp family and favours none.
//! - [`roadmap`]: [`Roadmap::build`]: the shared PRM* (k-nearest, k = e(1 + 1/d) ln n), its
//!   edges checked once, continuously, without the object; node validity per mode (the
//!   object's pairs only); transitions per (placement, grasp) pair. Every draw has a ChaCha
//!   stream of its own (node i, mode i, pair i) and rayon gathers in index order, so the
//!   roadmap is the same for any thread count. Its `scene` ([`roadmap::scene_key`]) says what
//!   it depends on, so one roadmap serves every task of its scene and can be saved.
//! - `lengths`, `table`, `bounds`: the search heuristic, the graph relaxed with collisions
//!   ignored. The shared roadmap's all-pairs path lengths; per mode the least way between
//!   every two transition sides; per placement every side's least cost to reach it (a
//!   Δ-stepping Dijkstra, once per roadmap and transition cost); a query's bounds are the
//!   least over its goal placements, with its own start mode bounded straight through its
//!   docking transitions. Admissible and consistent, checked by property tests against
//!   Bellman–Ford on random roadmaps.
//! - `lpa` and [`query`]: the search is Lifelong Planning A* (Koenig, Likhachev and Furcy),
//!   kept between the rounds of lazy checking: the path found is checked (joins and
//!   retreats first, screened by their discrete probes, in parallel), the colliding edges
//!   are dropped, and the search repairs only what went through them. Then random shortcuts
//!   inside each mode's run, and the trajectory, a held object's poses snapped to the
//!   placements at a run's ends so that segments meet exactly.
//! - [`ptr`]: a tree of modes grown from the start, each motion inside a mode an
//!   RRT-Connect query of its own given a few iterations at a time; the first path into the
//!   goal, shortcut as RMR*'s.

mod bounds;
mod lengths;
mod lpa;
pub mod modes;
pub mod prm;
pub mod ptr;
pub mod query;
pub mod roadmap;
mod table;

use std::sync::Arc;
use std::time::Instant;

use mopl_core::{
    Outcome, OutcomeKind, ParamError, PlanContext, PlanStats, Planner, Problem, TaskError,
};
use serde::Deserialize;

pub use modes::{GripperParams, Mode, RigidModes, Strata};
pub use ptr::{Ptr, PtrParams};
pub use query::{QueryOutcome, QueryParams};
pub use roadmap::{Roadmap, Sizes};

/// The names of RMR*'s figures in [`PlanStats::extras`]: its two phases.
pub mod figures {
    /// Building (or copying) the roadmap, the offline phase (s).
    pub const ROADMAP_S: &str = "roadmap_s";
    /// The query: docking, search, lazy checks, simplification (s).
    pub const QUERY_S: &str = "query_s";
}

/// Settings of [`RmrStar`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RmrStarParams {
    /// The paper's size step n: N_c = 10n modes, N_i = 100n nodes, N_t = n transition
    /// attempts per pair of modes.
    pub n: usize,
    /// Cost of each change of mode (the paper: 3.0).
    pub transition_cost: f64,
    /// Random shortcut attempts per mode of the path, the post-processing (0: none).
    pub shortcuts: usize,
    /// The manipulated object (index into the scenario's objects).
    pub object: usize,
    /// The gripper's geometry.
    pub gripper: GripperParams,
    /// Names of the supports placements are sampled on (the paper: the goal regions); all of
    /// the problem's when empty.
    pub placements: Vec<String>,
    /// How far each transition retreats in both its modes before it joins their roadmaps
    /// (m): the empty hand backs off along its approach, the held object is lifted. 0: joins
    /// start at the transition itself, as in the paper.
    pub retreat: f64,
    /// Searches a query runs that only check the path they find before its searches also
    /// screen the joins and retreats by their discrete probes as they settle them; by default
    /// none, `u64::MAX` for purely lazy searches as in the paper. Either way the path found is
    /// checked and the answer is the same, the cheapest path over free edges. Where many
    /// joins collide, screening as they settle drops them before they make a path, in a few
    /// rounds instead of hundreds (BENCHMARKS.md has the figures).
    pub lazy_rounds: u64,
    /// A roadmap file (written by `mopl roadmap`, relative to the scenario file) to query
    /// instead of building a roadmap per run. The scenario loader reads it.
    pub roadmap: Option<String>,
}

impl Default for RmrStarParams {
    fn default() -> Self {
        RmrStarParams {
            n: 10,
            transition_cost: 3.0,
            shortcuts: 100,
            object: 0,
            gripper: GripperParams::default(),
            placements: Vec::new(),
            retreat: 0.1,
            lazy_rounds: 0,
            roadmap: None,
        }
    }
}

/// The RMR* planner: each run builds a roadmap from its seed (or copies the one it was given)
/// and queries it once.
#[derive(Debug, Clone)]
pub struct RmrStar {
    name: String,
    params: RmrStarParams,
    /// A roadmap built beforehand: every run queries a copy of it.
    roadmap: Option<Arc<Roadmap>>,
}

impl RmrStar {
    /// A planner registered as `name`.
    pub fn new(name: impl Into<String>, params: RmrStarParams) -> Result<RmrStar, ParamError> {
        if params.n == 0 {
            return Err(ParamError::new("n", "n must be at least 1"));
        }
        if !(params.transition_cost.is_finite() && params.transition_cost > 0.0) {
            return Err(ParamError::new(
                "transition_cost",
                format!(
                    "transition_cost must be > 0 (the optimality proof needs a positive lower \
                     bound), got {}",
                    params.transition_cost
                ),
            ));
        }
        params.gripper.check().map_err(|e| e.within("gripper"))?;
        ParamError::non_negative("retreat", params.retreat)?;
        Ok(RmrStar {
            name: name.into(),
            params,
            roadmap: None,
        })
    }

    /// The planner querying `roadmap` (built for the scene by [`RmrStar::build_roadmap`],
    /// perhaps saved and loaded) instead of building one per run. [`Planner::check`] refuses
    /// a problem in another scene.
    pub fn with_roadmap(self, roadmap: Arc<Roadmap>) -> RmrStar {
        RmrStar {
            roadmap: Some(roadmap),
            ..self
        }
    }

    /// The roadmap it queries, when it was given one.
    pub fn roadmap(&self) -> Option<&Roadmap> {
        self.roadmap.as_deref()
    }

    /// Its settings.
    pub fn params(&self) -> &RmrStarParams {
        &self.params
    }

    /// The mode model of `problem`'s object.
    pub fn modes(&self, problem: &Problem) -> Result<RigidModes, TaskError> {
        mode_model(
            problem,
            &self.params.placements,
            self.params.object,
            &self.params.gripper,
        )
    }

    /// The offline phase alone: the roadmap for `problem`'s robot, obstacles and object.
    pub fn build_roadmap(&self, problem: &Problem, seed: u64) -> Result<Roadmap, TaskError> {
        let modes = self.modes(problem)?;
        Ok(Roadmap::build(
            problem,
            &modes,
            Sizes::sweep(self.params.n),
            self.params.retreat,
            seed,
        ))
    }

    fn query_params(&self, seed: u64, deadline: Option<Instant>) -> QueryParams {
        QueryParams {
            transition_cost: self.params.transition_cost,
            shortcuts: self.params.shortcuts,
            lazy_rounds: self.params.lazy_rounds,
            seed,
            deadline,
            label: self.name.clone(),
        }
    }

    /// One query of a roadmap built (or loaded) for `problem`.
    pub fn query(
        &self,
        problem: &Problem,
        roadmap: &mut Roadmap,
        seed: u64,
        deadline: Option<Instant>,
    ) -> Result<QueryOutcome, TaskError> {
        let modes = self.modes(problem)?;
        query::query(problem, &modes, roadmap, &self.query_params(seed, deadline))
            .map_err(|e| TaskError::part("objects", e))
    }
}

impl Planner for RmrStar {
    fn name(&self) -> &str {
        &self.name
    }

    fn transition_cost(&self) -> Option<f64> {
        Some(self.params.transition_cost)
    }

    fn check(&self, problem: &Problem) -> Result<(), TaskError> {
        let modes = self.modes(problem)?;
        check_task(problem, &modes, &self.params.gripper)?;
        let Some(r) = &self.roadmap else {
            return Ok(());
        };
        let key = roadmap::scene_key(problem, &modes);
        if r.scene != key {
            let at = r
                .scene
                .chars()
                .zip(key.chars())
                .take_while(|(a, b)| a == b)
                .count();
            let near = |s: &str| {
                s.chars()
                    .skip(at.saturating_sub(20))
                    .take(60)
                    .collect::<String>()
            };
            return Err(ParamError::new(
                "roadmap",
                format!(
                    "the roadmap was built for another scene: it has `…{}…` where this scene \
                     has `…{}…`",
                    near(&r.scene),
                    near(&key)
                ),
            )
            .into());
        }
        r.check_whole(problem).map_err(|e| {
            ParamError::new("roadmap", format!("the roadmap is not whole: {e}")).into()
        })
    }

    fn plan(&self, ctx: &PlanContext) -> Outcome {
        let started = Instant::now();
        let problem = ctx.problem;
        let mut stats = PlanStats::default();
        let failed = |kind, stats| Outcome {
            kind,
            trajectory: None,
            stats,
        };
        let Ok(modes) = self.modes(problem) else {
            return failed(OutcomeKind::Exhausted, stats);
        };
        let mut roadmap = match &self.roadmap {
            Some(r) => {
                r.prepare(self.params.transition_cost);
                Roadmap::clone(r)
            }
            None => Roadmap::build(
                problem,
                &modes,
                Sizes::sweep(self.params.n),
                self.params.retreat,
                ctx.seed,
            ),
        };
        roadmap.prepare(self.params.transition_cost);
        stats.add_extra(figures::ROADMAP_S, started.elapsed().as_secs_f64());
        // The build is not interrupted; one that overran the budget ends the run.
        if ctx
            .termination
            .time_limit
            .is_some_and(|t| started.elapsed() >= t)
        {
            stats.total_s = started.elapsed().as_secs_f64();
            stats.timed_out_in = Some("roadmap".into());
            return failed(OutcomeKind::TimedOut, stats);
        }
        // The budget is per phase: a roadmap that was slow to build (a busy machine) does not
        // eat the query's time.
        let q0 = Instant::now();
        let deadline = ctx.termination.time_limit.map(|t| q0 + t);
        let result = query::query(
            problem,
            &modes,
            &mut roadmap,
            &self.query_params(ctx.seed, deadline),
        );
        stats.add_extra(figures::QUERY_S, q0.elapsed().as_secs_f64());
        stats.total_s = started.elapsed().as_secs_f64();
        stats.vertices = (roadmap.len() * roadmap.modes.len() + roadmap.transitions.len()) as u64;
        stats.edges = roadmap.neighbours.iter().map(Vec::len).sum::<usize>() as u64 / 2;
        let (q, f) = problem.world.counts();
        (stats.collision_checks, stats.collision_checks_free) = (q, f);
        let Ok(found) = result else {
            return failed(OutcomeKind::Exhausted, stats);
        };
        stats.iterations = found.searches;
        stats.search = found.search;
        match found.trajectory {
            Some(t) => {
                stats.cost = found.cost;
                stats.record_path(&t, problem);
                Outcome {
                    kind: OutcomeKind::Solved,
                    trajectory: Some(t),
                    stats,
                }
            }
            None if deadline.is_some_and(|d| Instant::now() >= d) => {
                stats.timed_out_in = Some("query".into());
                failed(OutcomeKind::TimedOut, stats)
            }
            None => failed(OutcomeKind::Exhausted, stats),
        }
    }
}

/// The mode model of `problem`'s object `object` for a gripper, placements sampled on the
/// supports named (all when none are).
fn mode_model(
    problem: &Problem,
    placements: &[String],
    object: usize,
    gripper: &GripperParams,
) -> Result<RigidModes, TaskError> {
    let supports = placements
        .iter()
        .enumerate()
        .map(|(k, name)| {
            problem
                .supports
                .iter()
                .position(|s| &s.name == name)
                .ok_or_else(|| {
                    let known: Vec<&str> =
                        problem.supports.iter().map(|s| s.name.as_str()).collect();
                    ParamError::new(
                        format!("placements[{k}]"),
                        format!("no support `{name}` (the scenario has {known:?})"),
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    RigidModes::new(problem, object, gripper.clone(), supports)
}

/// What RMR* and PTR demand of a task: inverse kinematics, an object the gripper can take,
/// starting on a support, and a robot goal that is all free or all fixed.
fn check_task(
    problem: &Problem,
    modes: &RigidModes,
    gripper: &GripperParams,
) -> Result<(), TaskError> {
    if problem.robot.ik().is_none() {
        return Err(TaskError::part(
            "robot",
            "RMR* and PTR sample transitions by inverse kinematics; the robot has none",
        ));
    }
    let object = modes.object();
    if modes.counts().1 == 0 {
        return Err(TaskError::part(
            format!("objects[{object}].shape"),
            format!(
                "no face pair of `{}` fits between the gripper's fingers (opening {} m)",
                problem.objects[object].name, gripper.opening
            ),
        ));
    }
    let start = problem.start.objects[object];
    if problem.support_of(&start).is_none() {
        return Err(TaskError::part(
            format!("objects[{object}].start"),
            "the object must start on a support",
        ));
    }
    robot_goal(problem)
        .map(|_| ())
        .map_err(|e| TaskError::part("goal", e))
}

/// The robot's goal configuration when the goal fixes every joint, `None` when it leaves every
/// joint free; anything between is refused (neither planner plans to a partial robot goal).
fn robot_goal(problem: &Problem) -> Result<Option<Vec<f64>>, String> {
    let g = &problem.goal.robot;
    if g.iter().all(|c| matches!(c, mopl_core::CoordGoal::Free)) {
        Ok(None)
    } else if g.iter().all(mopl_core::CoordGoal::is_fixed) {
        Ok(Some(g.iter().map(|c| c.project(0.0)).collect()))
    } else {
        Err("the robot goal must be all free or all fixed".into())
    }
}

/// Is `sigma` a placement of `object` in its goal region?
fn in_goal(problem: &Problem, object: usize, sigma: &Mode) -> bool {
    match sigma {
        Mode::Placed { pose, .. } => {
            problem.goal.objects[object].accepts(pose, problem.goal.tolerance)
        }
        Mode::Held { .. } => false,
    }
}
