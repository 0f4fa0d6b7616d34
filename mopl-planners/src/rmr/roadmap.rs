//! RMR*'s offline phase, `buildRoadmap(N_c, N_i, N_t)` with the paper's Section IV-B speed-ups:
//! one PRM* of N_i nodes in the scene without the object, whose nodes are then tested per
//! sampled mode for the object's pairs only, and N_t transition attempts per pair of
//! modes, each joined to both modes' roadmaps. The shared PRM*'s edges are checked here
//! once without the object; queries check the object's pairs on them, and the transitions'
//! joins, lazily.
//!
//! Determinism: every random draw comes from a ChaCha stream of its own — node i, mode i,
//! the pair (a, b) — keyed by the seed, and results are gathered in index order, so the
//! roadmap is the same bit for bit whatever the number of threads rayon runs.

use std::sync::{Arc, OnceLock};

use mopl_core::collision::CheckScope;
use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::space::joint_distance;
use mopl_core::{Iso3, Problem, Rng};
use nalgebra::Translation3;
use rand::SeedableRng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::modes::{Mode, RigidModes, uniform};
use super::prm::{Nodes, bit, free_edges, pack, prm_star_k, symmetric};
use super::table::Goalward;

/// The random streams of the build, one per kind of draw.
#[derive(Clone, Copy)]
#[repr(u64)]
pub(crate) enum Stream {
    Node = 1,
    Mode = 2,
    Transition = 3,
    Query = 4,
}

/// The generator of draw `index` of kind `kind` for `seed`.
pub(crate) fn stream(seed: u64, kind: Stream, index: u64) -> Rng {
    let mut rng = Rng::seed_from_u64(seed);
    rng.set_stream(((kind as u64) << 56) ^ index);
    rng
}

/// Sizes of the roadmap: N_c modes, N_i nodes, N_t transition attempts per pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sizes {
    /// N_c.
    pub modes: usize,
    /// N_i.
    pub nodes: usize,
    /// N_t.
    pub transitions: usize,
}

impl Sizes {
    /// The paper's sweep: N_c = 10n, N_i = 100n, N_t = n.
    pub fn sweep(n: usize) -> Sizes {
        Sizes {
            modes: 10 * n,
            nodes: 100 * n,
            transitions: n,
        }
    }
}

/// A transition configuration between two modes, where it leaves for each, and the roadmap
/// nodes it is joined to in each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// The robot's joints.
    pub q: Vec<f64>,
    /// The two modes (indices into the roadmap's modes).
    pub modes: [u32; 2],
    /// Per side, the configuration the side's joins start from: the retreat from `q` in that
    /// mode (the empty hand backed off along its approach, or the held object lifted; its
    /// straight motion from `q` checked by the queries that take it); `q` itself when none
    /// was found.
    pub retreats: [Vec<f64>; 2],
    /// Per side, the nodes valid in that mode it connects to (from `retreats`).
    pub joins: [Vec<u32>; 2],
}

impl Transition {
    /// The joint distance from side 0's retreat to the transition and on to side 1's: what a
    /// change of mode through it moves.
    pub fn inner(&self) -> f64 {
        joint_distance(&self.retreats[0], &self.q) + joint_distance(&self.q, &self.retreats[1])
    }
}

/// The manipulation roadmap (V, E) of Algorithm `buildRoadmap`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Roadmap {
    /// The scene it was built for ([`scene_key`]): a roadmap serves any task in that scene.
    pub scene: String,
    /// The seed it was built from.
    pub seed: u64,
    /// Its sizes.
    pub sizes: Sizes,
    /// How far transitions retreat before their joins (m; 0: not at all).
    pub retreat: f64,
    /// The shared PRM*'s nodes, free of obstacles and of self-collision without the object.
    pub nodes: Vec<Vec<f64>>,
    /// The shared PRM*'s neighbours of every node (symmetric, ascending), joined by motions
    /// free without the object.
    pub neighbours: Vec<Vec<u32>>,
    /// The sampled modes Σ_S.
    pub modes: Vec<Mode>,
    /// Per mode, a bit per node: is it valid with the object in that mode?
    pub valid: Vec<Vec<u64>>,
    /// Sampled transitions between pairs of modes.
    pub transitions: Vec<Transition>,
    /// What queries derive from the rest ([`Roadmap::prepare`]); not saved, shared by clones.
    #[serde(skip)]
    pub(crate) derived: Derived,
}

/// A roadmap's derived table, made once and shared by its clones (a query's copy of a roadmap
/// needs it as much as the roadmap does). Not part of the roadmap's value: two roadmaps equal
/// in everything else are equal.
#[derive(Clone, Default)]
pub(crate) struct Derived(Arc<OnceLock<Goalward>>);

impl PartialEq for Derived {
    fn eq(&self, _: &Derived) -> bool {
        true
    }
}

impl std::fmt::Debug for Derived {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.get() {
            Some(t) => write!(f, "prepared ({} bytes)", t.bytes()),
            None => f.write_str("not prepared"),
        }
    }
}

/// What a roadmap depends on, as text: the robot (limits, link shapes, self-collision pairs,
/// link poses at mid-range) and the collision resolution; the obstacles; the supports, the
/// object and the gripper model; the other objects where they start. Two problems with the same key can share a roadmap (tasks in one
/// scene differ in the object's start and goal only).
pub fn scene_key(problem: &Problem, modes: &RigidModes) -> String {
    use std::fmt::Write;
    let robot = &problem.robot;
    let mut key = format!("robot {} (", robot.name());
    for l in robot.limits() {
        let _ = write!(key, "[{}, {}]", l.min, l.max);
    }
    // The links' shapes, the self-collision pairs and where the links are at the joints'
    // midpoints stand for the kinematics, the base pose and the tool frame.
    let mid: Vec<f64> = robot
        .limits()
        .iter()
        .map(|l| 0.5 * (l.min + l.max))
        .collect();
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&mid, &mut poses);
    let _ = write!(
        key,
        "), links {:?}, self pairs {:?}, at mid-range {:?}; resolution {}; obstacles",
        robot.links(),
        robot.self_collision_pairs(),
        poses
            .iter()
            .map(|p| (p.translation.vector, p.rotation.scaled_axis()))
            .collect::<Vec<_>>(),
        problem.resolution
    );
    for (name, pose, shape) in problem.world.obstacles() {
        let t = pose.translation.vector;
        let r = pose.rotation.scaled_axis();
        let _ = write!(
            key,
            " {name} at ({}, {}, {}) turned ({}, {}, {}) {shape:?};",
            t.x, t.y, t.z, r.x, r.y, r.z
        );
    }
    let i = modes.object();
    let _ = write!(key, " supports {:?};", problem.supports);
    let _ = write!(key, " object {:?}; {:?}", problem.objects[i], modes);
    for (k, o) in problem.objects.iter().enumerate().filter(|(k, _)| *k != i) {
        let _ = write!(key, "; {o:?} at {:?}", problem.start.objects[k]);
    }
    key
}

impl Roadmap {
    /// buildRoadmap(N_c, N_i, N_t) for the object of `modes` in `problem`, transitions
    /// retreating `retreat` metres before they join the roadmap.
    pub fn build(
        problem: &Problem,
        modes: &RigidModes,
        sizes: Sizes,
        retreat: f64,
        seed: u64,
    ) -> Roadmap {
        let robot = &*problem.robot;
        let links = || vec![Iso3::identity(); robot.links().len()];
        // The shared PRM*: nodes free without the object (it is tested per mode below).
        let mut empty = problem.start.objects.clone();
        empty[modes.object()] = far_away();
        let nodes: Vec<Vec<f64>> = (0..sizes.nodes as u64)
            .into_par_iter()
            .map_init(links, |buf, i| {
                let mut rng = stream(seed, Stream::Node, i);
                (0..1000).find_map(|_| {
                    let q = uniform(problem, &mut rng);
                    robot.link_poses(&q, buf);
                    problem
                        .world
                        .is_free(buf, &empty, CheckScope::ALL)
                        .then_some(q)
                })
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect();
        let k = prm_star_k(nodes.len(), robot.dof());
        let flat = Nodes::new(&nodes);
        let near: Vec<Vec<u32>> = (0..nodes.len())
            .into_par_iter()
            .map(|i| flat.nearest(&nodes[i], k, |j| j != i))
            .collect();
        let neighbours = free_edges(problem, &nodes, &symmetric(&near), &empty);

        let strata = modes.strata(&mut stream(seed, Stream::Mode, u64::MAX));
        let sampled: Vec<Mode> = (0..sizes.modes as u64)
            .into_par_iter()
            .map(|i| {
                let mut rng = stream(seed, Stream::Mode, i);
                modes.sample_stratum(problem, &strata, i as usize, &mut rng)
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect();
        let valid: Vec<Vec<u64>> = sampled
            .iter()
            .map(|sigma| validity(problem, modes, sigma, &nodes))
            .collect();

        let mut roadmap = Roadmap {
            scene: scene_key(problem, modes),
            seed,
            sizes,
            retreat,
            nodes,
            neighbours,
            modes: sampled,
            valid,
            transitions: Vec::new(),
            derived: Derived::default(),
        };
        let placed: Vec<usize> = (0..roadmap.modes.len())
            .filter(|&c| roadmap.modes[c].is_placed())
            .collect();
        let held: Vec<usize> = (0..roadmap.modes.len())
            .filter(|&c| !roadmap.modes[c].is_placed())
            .collect();
        let pairs: Vec<(usize, usize)> = placed
            .iter()
            .flat_map(|&p| held.iter().map(move |&g| (p, g)))
            .collect();
        roadmap.transitions =
            roadmap.connect_pairs(problem, modes, &pairs, seed, Stream::Transition);
        roadmap
    }

    /// Does the roadmap fit `problem` whole — every configuration as long as the robot's
    /// joints, every index in range, a validity bitset per mode covering every node, every
    /// transition between a placement and a grasp? A roadmap read from a file may not, and a
    /// query must not index out of it.
    pub fn check_whole(&self, problem: &Problem) -> Result<(), String> {
        let (dof, n, modes) = (problem.robot.dof(), self.nodes.len(), self.modes.len());
        if let Some(i) = self.nodes.iter().position(|q| q.len() != dof) {
            return Err(format!(
                "node {i} has {} joints, the robot {dof}",
                self.nodes[i].len()
            ));
        }
        if self.neighbours.len() != n {
            return Err(format!(
                "{} neighbour lists for {n} nodes",
                self.neighbours.len()
            ));
        }
        for (i, ns) in self.neighbours.iter().enumerate() {
            if let Some(j) = ns.iter().find(|&&j| j as usize >= n) {
                return Err(format!("node {i}'s neighbour {j} is not a node"));
            }
        }
        if self.valid.len() != modes || self.valid.iter().any(|v| v.len() != n.div_ceil(64)) {
            return Err("the validity bitsets do not match the modes and nodes".into());
        }
        for (c, sigma) in self.modes.iter().enumerate() {
            if let Mode::Placed { support, .. } = sigma
                && *support >= problem.supports.len()
            {
                return Err(format!(
                    "mode {c} rests on support {support}, which the scene lacks"
                ));
            }
        }
        for (t, tr) in self.transitions.iter().enumerate() {
            let whole = tr.q.len() == dof
                && tr.retreats.iter().all(|v| v.len() == dof)
                && tr.modes.iter().all(|&c| (c as usize) < modes)
                && tr.joins.iter().flatten().all(|&m| (m as usize) < n);
            if !whole {
                return Err(format!("transition {t} refers to what the roadmap lacks"));
            }
            let [a, b] = tr.modes.map(|c| self.modes[c as usize].is_placed());
            if a == b {
                return Err(format!("transition {t} joins two placements or two grasps"));
            }
        }
        Ok(())
    }

    /// Prepares the roadmap's queries for changes of mode costing `transition_cost`: the
    /// shared roadmap's all-pairs path lengths, each mode's least ways between its
    /// transitions over them, and per placement every transition side's least cost to reach
    /// it, which a query's bounds are then made of (kept are
    /// 4 bytes per pair of nodes and per side and placement, and the joins; roadmaps of more
    /// than 8192 nodes keep straight lines within modes). A query of an unprepared roadmap,
    /// or of one prepared for another transition cost, computes straight-line bounds itself
    /// and searches far more of the graph. The first preparation holds
    /// for the roadmap and its clones; the roadmap must not change after it. A roadmap that
    /// does not hold together ([`Roadmap::check_whole`]) is left unprepared.
    pub fn prepare(&self, transition_cost: f64) {
        if self.derived.0.get().is_some() {
            return;
        }
        let dof = self.transitions.first().map_or(0, |t| t.q.len());
        let whole = self.transitions.iter().all(|t| {
            t.modes.iter().all(|&c| (c as usize) < self.modes.len())
                && t.retreats.iter().all(|v| v.len() == dof)
        });
        if whole {
            self.derived
                .0
                .get_or_init(|| Goalward::new(self, transition_cost));
        }
    }

    /// The table [`Roadmap::prepare`] made, if it did.
    pub(crate) fn goalward(&self) -> Option<&Goalward> {
        self.derived.0.get()
    }

    /// Number of nodes of the shared PRM*.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the shared PRM* has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Is node `n` valid in mode `c`?
    pub fn is_valid(&self, c: usize, n: usize) -> bool {
        bit(&self.valid[c], n)
    }

    /// Adds mode `sigma` (for example a query's start) with its node validity; its index.
    pub fn add_mode(&mut self, problem: &Problem, modes: &RigidModes, sigma: Mode) -> usize {
        self.valid
            .push(validity(problem, modes, &sigma, &self.nodes));
        self.modes.push(sigma);
        self.modes.len() - 1
    }

    /// connectRoadmaps for each pair: up to N_t transition attempts, each success retreating in
    /// both modes ([`retreat`]) and joined from there to the k nearest valid nodes of each.
    /// A pair whose first attempts all fail is given up (IK's reach hardly depends on the
    /// seed). Pair `i`'s draws come from stream `(kind, i)`.
    pub(crate) fn connect_pairs(
        &self,
        problem: &Problem,
        modes: &RigidModes,
        pairs: &[(usize, usize)],
        seed: u64,
        kind: Stream,
    ) -> Vec<Transition> {
        let k = prm_star_k(self.nodes.len(), problem.robot.dof()).max(1);
        let tries = self.sizes.transitions;
        let nodes = Nodes::new(&self.nodes);
        let links = || vec![Iso3::identity(); problem.robot.links().len()];
        pairs
            .par_iter()
            .enumerate()
            .map_init(links, |buf, (i, &(a, b))| {
                let mut rng = stream(seed, kind, i as u64);
                let (sa, sb) = (&self.modes[a], &self.modes[b]);
                let mut out = Vec::new();
                let mut failed = 0;
                for _ in 0..tries {
                    match modes.sample_transition(problem, sa, sb, &mut rng, buf) {
                        Some(q) => {
                            let retreats = [sa, sb].map(|sigma| {
                                retreat(problem, modes, sigma, &q, self.retreat, buf)
                                    .unwrap_or_else(|| q.clone())
                            });
                            let side = |s: usize, c: usize| {
                                nodes.nearest(&retreats[s], k, |n| self.is_valid(c, n))
                            };
                            let joins = [side(0, a), side(1, b)];
                            out.push(Transition {
                                joins,
                                retreats,
                                q,
                                modes: [a as u32, b as u32],
                            });
                        }
                        None => failed += 1,
                    }
                    if out.is_empty() && failed >= GIVE_UP {
                        break;
                    }
                }
                out
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect()
    }
}

/// Where the robot at transition `q` retreats to in mode `sigma`, `distance` metres: in a
/// placement the empty hand backs off along its approach (else straight up), holding the
/// object it lifts it straight up (else backs off). The first whose inverse kinematics, solved
/// from `q`, stays near `q` and is valid there and halfway. Links from there to the roadmap
/// need not sweep the fingers past the object. The straight motion from `q` is checked by
/// the queries whose paths take it: most are free, and checking them all, so close to the
/// object, would cost more than the rest of the build.
fn retreat(
    problem: &Problem,
    modes: &RigidModes,
    sigma: &Mode,
    q: &[f64],
    distance: f64,
    links: &mut [Iso3],
) -> Option<Vec<f64>> {
    if distance <= 0.0 {
        return None;
    }
    let ik = problem.robot.ik()?;
    let tool = problem.robot.tool_pose(q);
    let back = tool * Translation3::new(0.0, 0.0, -distance);
    let up = Translation3::new(0.0, 0.0, distance) * tool;
    let order = if sigma.is_placed() {
        [back, up]
    } else {
        [up, back]
    };
    // IK from `q` needs no randomness; a fixed stream keeps the roadmap reproducible.
    let mut rng = Rng::seed_from_u64(0);
    order.into_iter().find_map(|target| {
        let goal = IkGoal {
            position: target.translation.vector.into(),
            orientation: Orientation::Fixed(target.rotation),
        };
        let r = ik.solve_near(&goal, q, &mut rng)?;
        let half: Vec<f64> = q.iter().zip(&r).map(|(a, b)| 0.5 * (a + b)).collect();
        let ok = joint_distance(q, &r) <= RETREAT_REACH * distance / 0.1
            && modes.valid(problem, sigma, &r, links)
            && modes.valid(problem, sigma, &half, links);
        ok.then_some(r)
    })
}

/// Largest joint distance (rad) a retreat of 0.1 m may take, in proportion: beyond it IK has
/// swung the arm round, and the straight motion would not follow the hand's line.
const RETREAT_REACH: f64 = 1.0;

/// Failed transition attempts after which a pair with none is given up.
const GIVE_UP: usize = 3;

/// Which nodes are valid with the object in `sigma`: the object's pairs only, the robot being
/// free already.
fn validity(problem: &Problem, modes: &RigidModes, sigma: &Mode, nodes: &[Vec<f64>]) -> Vec<u64> {
    let allowed = modes.allowed(sigma);
    let links = || vec![Iso3::identity(); problem.robot.links().len()];
    let ok: Vec<bool> = nodes
        .par_iter()
        .map_init(links, |buf, q| {
            modes.object_free(problem, sigma, q, allowed, buf)
        })
        .collect();
    pack(&ok)
}

/// An object pose no link can reach: the object left out of the scene.
fn far_away() -> mopl_core::ObjectPose {
    mopl_core::ObjectPose::new(1e6, 1e6, 1e6, 0.0)
}

#[cfg(test)]
mod tests;
