//! RMR*'s query phase: the start's docking roadmap (the shared PRM*'s nodes tested for the start
//! placement, the start joined to its nearest ones, transitions to every sampled grasp), a
//! search for the cheapest path into the goal region with lazy collision checking (the path
//! found is checked, its links screened by discrete probes first, its colliding edges dropped
//! and the search repaired: Lifelong Planning A*; on the shared roadmap's edges, free without
//! the object, only the object's pairs are tested), and the path's simplification within each
//! contact.

use std::cell::OnceCell;
use std::collections::HashSet;
use std::time::Instant;

use mopl_core::space::joint_distance;
use mopl_core::{Config, Problem, Rng, Segment, Trajectory};
use rand::RngExt;
use rayon::prelude::*;

use super::bounds::{Bounds, Goalward};
use super::contact::{ContactState, RigidContacts};
use super::hops::untangle;
use super::lpa::{self, Found, Lpa};
use super::roadmap::{Nodes, Roadmap, Stream, Transition, prm_star_k, stream};
use crate::extend::Checker;

/// A vertex of the search graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Vertex {
    /// Node `n` of the shared PRM* in contact `c`.
    Node { c: u32, n: u32 },
    /// Transition `t` on the side of its contact `contacts[s]`.
    Side { t: u32, s: u8 },
    /// The start configuration.
    Start,
    /// The robot's goal configuration (when the goal fixes the robot).
    Goal,
}

/// What a query found: the path's configurations and contacts, its cost, figures.
#[derive(Debug, Clone, Default)]
pub struct QueryOutcome {
    /// The plan, when one was found.
    pub trajectory: Option<Trajectory>,
    /// Its cost: joint-space length plus the transition cost per change of contact.
    pub cost: Option<f64>,
    /// Searches run: the first and each repair after edges were dropped.
    pub searches: u64,
    /// Edges found colliding and removed, in the order found.
    pub removed: Vec<RemovedEdge>,
    /// Edges checked.
    pub checked: u64,
    /// Edges screened by their discrete probes: as the searches settle them, and a path's
    /// links before they are checked.
    pub screened: u64,
}

/// An edge the lazy search found colliding: the motion from `from` to `to` in `contact`.
#[derive(Debug, Clone, PartialEq)]
pub struct RemovedEdge {
    /// The contact the motion is in.
    pub contact: ContactState,
    /// Where it starts.
    pub from: Vec<f64>,
    /// Where it ends.
    pub to: Vec<f64>,
}

/// Settings of a query.
#[derive(Debug, Clone)]
pub struct QueryParams {
    /// Cost of each change of contact.
    pub transition_cost: f64,
    /// Random shortcut attempts per contact of the path (0: no post-processing).
    pub shortcuts: usize,
    /// Searches before the searches also screen links and retreats as they settle them.
    pub lazy_rounds: u64,
    /// The run's seed (for the docking transitions and the shortcuts).
    pub seed: u64,
    /// When to stop.
    pub deadline: Option<Instant>,
    /// The label of the plan's segments: the planner's registered name (RMR* moves without
    /// the problem's primitives).
    pub label: String,
}

/// The search graph over a roadmap extended by one query's start (and goal).
struct Graph<'r> {
    roadmap: &'r Roadmap,
    start: Vec<f64>,
    start_contact: u32,
    start_links: Vec<u32>,
    goal: Option<Vec<f64>>,
    goal_links: Vec<(u32, Vec<u32>)>,
    /// Per contact: is it a placement in the goal region?
    goal_contacts: Vec<bool>,
    /// Per contact, its transition sides.
    sides: Vec<Vec<(u32, u8)>>,
    /// Per contact, the sides joined to each of its nodes, indexed when the search first
    /// expands a node there (few contacts are).
    joined: Vec<OnceCell<Joined>>,
    transition_cost: f64,
    /// Edges found colliding, and edges found free (unordered vertex pairs).
    invalid: HashSet<(Vertex, Vertex)>,
    /// Per vertex index: is it an end of an edge in `invalid`? Few are, and the test spares
    /// the search a hash lookup per edge it looks at.
    near_invalid: Vec<bool>,
    free: HashSet<(Vertex, Vertex)>,
    /// Edges whose probes found no collision (not yet known free).
    screened: HashSet<(Vertex, Vertex)>,
    /// The search heuristic.
    bounds: Bounds<'r>,
    /// Per shared roadmap node, the lengths of its edges (in `neighbours` order), once asked.
    lengths: Vec<OnceCell<Box<[f64]>>>,
}

fn key(a: Vertex, b: Vertex) -> (Vertex, Vertex) {
    if a <= b { (a, b) } else { (b, a) }
}

impl Graph<'_> {
    fn q(&self, v: Vertex) -> &[f64] {
        match v {
            Vertex::Node { n, .. } => &self.roadmap.nodes[n as usize],
            Vertex::Side { t, s } => &self.roadmap.transitions[t as usize].via[s as usize],
            Vertex::Start => &self.start,
            Vertex::Goal => self.goal.as_deref().unwrap_or(&self.start),
        }
    }

    /// The contact a vertex is in (a transition side: that side's).
    fn contact(&self, v: Vertex) -> Option<u32> {
        match v {
            Vertex::Node { c, .. } => Some(c),
            Vertex::Side { t, s } => {
                Some(self.roadmap.transitions[t as usize].contacts[s as usize])
            }
            Vertex::Start => Some(self.start_contact),
            Vertex::Goal => None,
        }
    }

    fn terminal(&self, v: Vertex) -> bool {
        match self.goal {
            Some(_) => v == Vertex::Goal,
            None => self
                .contact(v)
                .is_some_and(|c| self.goal_contacts[c as usize]),
        }
    }

    /// Neighbours of `v` with the edge's cost; edges known to collide left out.
    fn edges(&self, v: Vertex, out: &mut Vec<(Vertex, f64)>) {
        out.clear();
        let r = self.roadmap;
        let v_flagged = self.near_invalid[self.index(v)];
        let known_invalid = |w: Vertex| {
            v_flagged && self.near_invalid[self.index(w)] && self.invalid.contains(&key(v, w))
        };
        let motion = |out: &mut Vec<(Vertex, f64)>, w: Vertex| {
            if !known_invalid(w) {
                out.push((w, joint_distance(self.q(v), self.q(w))));
            }
        };
        match v {
            Vertex::Node { c, n } => {
                // The shared roadmap's edge lengths, measured once per node and query (the
                // search asks for a node's edges in every contact it reaches it in).
                let lengths = self.lengths[n as usize].get_or_init(|| {
                    let q = &r.nodes[n as usize];
                    r.neighbours[n as usize]
                        .iter()
                        .map(|&m| joint_distance(q, &r.nodes[m as usize]))
                        .collect()
                });
                for (&m, &d) in r.neighbours[n as usize].iter().zip(lengths.iter()) {
                    let w = Vertex::Node { c, n: m };
                    if r.is_valid(c as usize, m as usize) && !known_invalid(w) {
                        out.push((w, d));
                    }
                }
                let joined = self.joined[c as usize]
                    .get_or_init(|| Joined::new(r, &self.sides[c as usize], c));
                for &(t, s) in joined.at(n) {
                    motion(out, Vertex::Side { t, s });
                }
                if c == self.start_contact && self.start_links.contains(&n) {
                    motion(out, Vertex::Start);
                }
                if self
                    .goal_links
                    .iter()
                    .any(|(gc, links)| *gc == c && links.contains(&n))
                {
                    motion(out, Vertex::Goal);
                }
            }
            Vertex::Side { t, s } => {
                let tr: &Transition = &r.transitions[t as usize];
                let c = tr.contacts[s as usize];
                for &m in &tr.links[s as usize] {
                    motion(out, Vertex::Node { c, n: m });
                }
                let across = Vertex::Side { t, s: 1 - s };
                if !known_invalid(across) {
                    out.push((across, self.transition_cost + tr.inner()));
                }
            }
            Vertex::Start => {
                for &m in &self.start_links {
                    motion(
                        out,
                        Vertex::Node {
                            c: self.start_contact,
                            n: m,
                        },
                    );
                }
            }
            Vertex::Goal => {
                for (c, links) in &self.goal_links {
                    for &m in links {
                        motion(out, Vertex::Node { c: *c, n: m });
                    }
                }
            }
        }
    }

    /// Dense index of a vertex, for the search's arrays.
    fn index(&self, v: Vertex) -> usize {
        let nodes = self.roadmap.contacts.len() * self.roadmap.len();
        let sides = 2 * self.roadmap.transitions.len();
        match v {
            Vertex::Node { c, n } => c as usize * self.roadmap.len() + n as usize,
            Vertex::Side { t, s } => nodes + 2 * t as usize + s as usize,
            Vertex::Start => nodes + sides,
            Vertex::Goal => nodes + sides + 1,
        }
    }

    fn vertex_count(&self) -> usize {
        self.roadmap.contacts.len() * self.roadmap.len() + 2 * self.roadmap.transitions.len() + 2
    }

    /// A lower bound of the cost from `v` to the goal (admissible and consistent): in the goal
    /// contact nothing, or the way to the robot's goal; else the cheapest way to one of its
    /// contact's transitions, straight, plus that transition's bound over the transitions alone
    /// ([`Bounds`]): every change of contact and the straight motions between them,
    /// collisions ignored. Infinite where the transitions lead to no goal placement, so the
    /// search never goes there.
    /// `near`: a neighbour's bound plus the edge's length, at least v's bound by consistency,
    /// or infinity; it only speeds the bound up.
    fn bound(&mut self, v: Vertex, near: f64) -> f64 {
        let q = self.q(v);
        let Some(c) = self.contact(v) else {
            return 0.0;
        };
        if self.goal_contacts[c as usize] {
            return self.goal.as_ref().map_or(0.0, |g| joint_distance(q, g));
        }
        match v {
            Vertex::Side { t, s } => self.bounds.side(t, s),
            Vertex::Node { n, .. } => {
                let q = &self.roadmap.nodes[n as usize];
                self.bounds.node(c as usize, n as usize, q, near)
            }
            _ => self.bounds.at(c as usize, q),
        }
    }

    /// Is the edge from `a` to `b` known free or colliding (after a `test`)?
    fn known(&self, a: Vertex, b: Vertex, test: Test) -> bool {
        let e = key(a, b);
        self.free.contains(&e)
            || self.invalid.contains(&e)
            || (test == Test::Probes && self.screened.contains(&e))
    }

    /// Records the edge from `a` to `b` as passing `test` or colliding.
    fn record(&mut self, a: Vertex, b: Vertex, test: Test, ok: bool) {
        if ok {
            match test {
                Test::Probes => self.screened.insert(key(a, b)),
                Test::Full => self.free.insert(key(a, b)),
            };
        } else {
            self.invalid.insert(key(a, b));
            let (i, j) = (self.index(a), self.index(b));
            (self.near_invalid[i], self.near_invalid[j]) = (true, true);
        }
    }

    /// The straight motions the edge from `a` to `b` makes: one inside a contact; for a change
    /// of contact the retreat on each side that moves.
    fn motions(&self, a: Vertex, b: Vertex) -> [Option<Motion<'_>>; 2] {
        match (a, b) {
            (Vertex::Side { t, .. }, Vertex::Side { t: u, .. }) if t == u => {
                let tr = &self.roadmap.transitions[t as usize];
                [0, 1].map(|s| {
                    (tr.via[s] != tr.q).then(|| Motion {
                        contact: tr.contacts[s],
                        from: &tr.q,
                        to: &tr.via[s],
                        shared: false,
                    })
                })
            }
            _ => {
                let c = match (a, b) {
                    (Vertex::Goal, w) | (w, Vertex::Goal) => self.contact(w),
                    _ => self.contact(a).or_else(|| self.contact(b)),
                };
                // Motions to a transition mostly collide next to it (the fingers sweep
                // through the cube): checked from that end, they fail in a step or two.
                let (a, b) = if matches!(b, Vertex::Side { .. }) {
                    (b, a)
                } else {
                    (a, b)
                };
                let motion = c.map(|contact| Motion {
                    contact,
                    from: self.q(a),
                    to: self.q(b),
                    // Shared roadmap edges are free without the object: only its pairs are
                    // left to test.
                    shared: matches!((a, b), (Vertex::Node { .. }, Vertex::Node { .. })),
                });
                [motion, None]
            }
        }
    }
}

impl lpa::Graph for Graph<'_> {
    type V = Vertex;

    fn count(&self) -> usize {
        self.vertex_count()
    }

    fn index(&self, v: Vertex) -> usize {
        Graph::index(self, v)
    }

    fn edges(&self, v: Vertex, out: &mut Vec<(Vertex, f64)>) {
        Graph::edges(self, v, out);
    }

    fn terminal(&self, v: Vertex) -> bool {
        Graph::terminal(self, v)
    }

    fn heuristic(&mut self, v: Vertex, near: f64) -> f64 {
        self.bound(v, near)
    }

    /// Links and retreats not yet screened (those known to collide are no edges).
    fn unchecked(&self, from: Vertex, to: Vertex) -> bool {
        is_link(from, to) && !self.known(from, to, Test::Probes)
    }
}

/// The transition sides joined to each node of one contact: node n's are
/// `list[start[n]..start[n + 1]]`, in the order of the contact's sides.
struct Joined {
    start: Vec<u32>,
    list: Vec<(u32, u8)>,
}

impl Joined {
    fn new(roadmap: &Roadmap, sides: &[(u32, u8)], c: u32) -> Joined {
        let links = |&(t, s): &(u32, u8)| {
            let tr = &roadmap.transitions[t as usize];
            debug_assert_eq!(tr.contacts[s as usize], c);
            &tr.links[s as usize]
        };
        let mut start = vec![0u32; roadmap.len() + 1];
        for side in sides {
            for &n in links(side) {
                start[n as usize + 1] += 1;
            }
        }
        for n in 1..start.len() {
            start[n] += start[n - 1];
        }
        let mut fill = start.clone();
        let mut list = vec![(0, 0); *start.last().unwrap_or(&0) as usize];
        for side in sides {
            for &n in links(side) {
                list[fill[n as usize] as usize] = *side;
                fill[n as usize] += 1;
            }
        }
        Joined { start, list }
    }

    fn at(&self, n: u32) -> &[(u32, u8)] {
        &self.list[self.start[n as usize] as usize..self.start[n as usize + 1] as usize]
    }
}

/// Is the edge from `a` to `b` a link between a transition and a roadmap, or a change of
/// contact (whose retreats are checked with it)? These are the edges that mostly collide.
fn is_link(a: Vertex, b: Vertex) -> bool {
    matches!(a, Vertex::Side { .. }) || matches!(b, Vertex::Side { .. })
}

/// A straight motion in one contact, to be checked.
struct Motion<'a> {
    contact: u32,
    from: &'a [f64],
    to: &'a [f64],
    /// An edge of the shared roadmap: free without the object.
    shared: bool,
}

/// Runs one query on `roadmap`, which it extends by the start's contact and transitions for the
/// time of the query and leaves as it was.
pub fn query(
    problem: &Problem,
    contacts: &RigidContacts,
    roadmap: &mut Roadmap,
    params: &QueryParams,
) -> Result<QueryOutcome, String> {
    let i = contacts.object();
    let start_pose = problem.start.objects[i];
    let support = problem
        .support_of(&start_pose)
        .ok_or_else(|| format!("object {i} does not start on a support"))?;
    let robot_goal = super::robot_goal(problem)?;
    let (n_contacts, n_transitions) = (roadmap.contacts.len(), roadmap.transitions.len());
    let start_sigma = ContactState::Placed {
        pose: start_pose,
        support,
    };
    let sc = roadmap.add_contact(problem, contacts, start_sigma);
    let grasps: Vec<(usize, usize)> = (0..n_contacts)
        .filter(|&c| !roadmap.contacts[c].is_placed())
        .map(|g| (sc, g))
        .collect();
    let mut docking = roadmap.connect_pairs(problem, contacts, &grasps, params.seed, Stream::Query);
    let hops = roadmap.goalward().and_then(Goalward::hops);
    untangle(&roadmap.nodes, &roadmap.neighbours, hops, sc, &mut docking);
    roadmap.transitions.extend(docking);

    let outcome = search_and_build(
        problem,
        contacts,
        roadmap,
        params,
        (sc, n_transitions),
        robot_goal,
    );
    roadmap.contacts.truncate(n_contacts);
    roadmap.valid.truncate(n_contacts);
    roadmap.transitions.truncate(n_transitions);
    Ok(outcome)
}

fn search_and_build(
    problem: &Problem,
    contacts: &RigidContacts,
    roadmap: &Roadmap,
    params: &QueryParams,
    (sc, built): (usize, usize),
    robot_goal: Option<Vec<f64>>,
) -> QueryOutcome {
    let i = contacts.object();
    let k = prm_star_k(roadmap.len(), problem.robot.dof()).max(1);
    let goal_contacts: Vec<bool> = roadmap
        .contacts
        .iter()
        .map(|sigma| super::in_goal(problem, i, sigma))
        .collect();
    let mut sides = vec![Vec::new(); roadmap.contacts.len()];
    for (t, tr) in roadmap.transitions.iter().enumerate() {
        for s in 0..2 {
            sides[tr.contacts[s] as usize].push((t as u32, s as u8));
        }
    }
    let start = problem.start.robot.clone();
    let nodes = Nodes::new(&roadmap.nodes);
    let start_links = nodes.nearest(&start, k, |n| roadmap.is_valid(sc, n));
    let goal_links = match &robot_goal {
        None => Vec::new(),
        Some(q) => (0..goal_contacts.len())
            .filter(|&c| goal_contacts[c])
            .map(|c| (c as u32, nodes.nearest(q, k, |n| roadmap.is_valid(c, n))))
            .collect(),
    };
    let bounds = Bounds::new(
        roadmap,
        roadmap.goalward(),
        &goal_contacts,
        built,
        params.transition_cost,
    );
    let mut graph = Graph {
        roadmap,
        start,
        start_contact: sc as u32,
        start_links,
        goal: robot_goal,
        goal_links,
        goal_contacts,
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
    // links and retreats by their probes as they settle them (the edges that mostly collide,
    // and a colliding one nearly always fails a probe), so that the paths found seldom
    // collide: a few rounds instead of hundreds where many links collide.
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
                if !check(problem, contacts, &mut graph, &edge, Test::Probes, &mut out).is_empty() {
                    search.remove(&mut graph, a, b);
                }
                continue;
            }
        };
        // The links between a transition and the roadmap, and the retreats, collide most
        // often: all of them are tested first, in parallel (the search waits on them alone),
        // then the rest two at a time up to the first collision (a fixed number, so the same
        // edges are checked whatever the threads). The links are screened by their discrete
        // probes before any is checked: a colliding link nearly always fails a probe, and
        // while a free link's check costs 15 to 40 times its probes (rmr_cube_7: 0.02 ms
        // against 0.3–1 ms), a path with a colliding link would waste the checks of its free
        // ones.
        let link = |&(a, b): &(Vertex, Vertex)| is_link(a, b);
        let edges: Vec<(Vertex, Vertex)> = path.windows(2).map(|w| (w[0], w[1])).collect();
        let links: Vec<(Vertex, Vertex)> = edges.iter().copied().filter(link).collect();
        let mut colliding = check(
            problem,
            contacts,
            &mut graph,
            &links,
            Test::Probes,
            &mut out,
        );
        if colliding.is_empty() {
            colliding = check(problem, contacts, &mut graph, &links, Test::Full, &mut out);
        }
        if colliding.is_empty() {
            let rest: Vec<(Vertex, Vertex)> = edges.iter().copied().filter(|e| !link(e)).collect();
            for pair in rest.chunks(2) {
                colliding = check(problem, contacts, &mut graph, pair, Test::Full, &mut out);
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
        return out;
    };
    let mut runs = runs(&graph, &path);
    // Each contact's run is simplified on its own (its ends stay), so the runs go in parallel,
    // run k drawing from a stream of its own.
    runs.par_iter_mut().enumerate().for_each_init(
        || Checker::new(problem),
        |checker, (k, run)| {
            let sigma = roadmap.contacts[run.0 as usize];
            let mut rng = stream(params.seed, Stream::Query, u64::MAX - k as u64);
            shortcut(
                problem,
                contacts,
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
        contacts,
        &roadmap.contacts,
        &runs,
        &params.label,
    ));
    out.cost = Some(cost);
    out
}

/// The cost of a path as runs in one contact each: their joint-space lengths plus the
/// transition cost per change of contact.
pub(crate) fn runs_cost(runs: &[(u32, Vec<Vec<f64>>)], transition_cost: f64) -> f64 {
    runs.iter()
        .map(|(_, qs)| {
            qs.windows(2)
                .map(|w| joint_distance(&w[0], &w[1]))
                .sum::<f64>()
        })
        .sum::<f64>()
        + transition_cost * runs.len().saturating_sub(1) as f64
}

/// The path as runs of configurations in one contact each; consecutive runs meet at a
/// transition configuration, each side's retreat next to it.
fn runs(graph: &Graph, path: &[Vertex]) -> Vec<(u32, Vec<Vec<f64>>)> {
    let mut runs: Vec<(u32, Vec<Vec<f64>>)> = Vec::new();
    for (i, &v) in path.iter().enumerate() {
        let qs = match v {
            Vertex::Side { t, s } => {
                let tr = &graph.roadmap.transitions[t as usize];
                let across = |j: Option<usize>| {
                    j.and_then(|j| path.get(j)) == Some(&Vertex::Side { t, s: 1 - s })
                };
                let (q, via) = (tr.q.clone(), tr.via[s as usize].clone());
                if across(Some(i + 1)) {
                    vec![via, q]
                } else if across(i.checked_sub(1)) {
                    vec![q, via]
                } else {
                    vec![via]
                }
            }
            _ => vec![graph.q(v).to_vec()],
        };
        let c = match v {
            Vertex::Goal => match runs.last() {
                Some((c, _)) => *c,
                None => continue,
            },
            _ => graph
                .contact(v)
                .expect("only the goal vertex has no contact"),
        };
        for q in qs {
            match runs.last_mut() {
                Some((rc, run)) if *rc == c => {
                    if run.last() != Some(&q) {
                        run.push(q);
                    }
                }
                // A change of contact happens at one configuration, the transition's.
                _ => runs.push((c, vec![q])),
            }
        }
    }
    runs
}

/// Held motions are cut into pieces this fraction of the resolution long, so that the object
/// interpolated between them stays in the hand well within the validator's grasp tolerance.
const HELD_STEP: f64 = 0.5;

/// The motion from `a` to `b` in contact `sigma` as configurations: its two ends when the object
/// rests; for a held object, points `HELD_STEP` resolutions apart carrying it along.
fn motion(
    problem: &Problem,
    contacts: &RigidContacts,
    sigma: &ContactState,
    a: &[f64],
    b: &[f64],
) -> Vec<Config> {
    let n = match sigma {
        ContactState::Placed { .. } => 1,
        ContactState::Held { .. } => {
            let d = a
                .iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            ((d / (HELD_STEP * problem.resolution)).ceil() as usize).max(1)
        }
    };
    (0..=n)
        .map(|k| {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = a
                .iter()
                .zip(b)
                .map(|(x, y)| mopl_core::space::lerp(*x, *y, t))
                .collect();
            contacts.config(problem, sigma, &q)
        })
        .collect()
}

/// A motion of an edge, owned: its contact, ends, and whether it is a shared roadmap edge.
type Owned = (u32, Vec<f64>, Vec<f64>, bool);

/// How an edge's motions are tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Test {
    /// The discrete probes the check starts with: a failure is a collision, a pass no proof.
    Probes,
    /// The continuous check.
    Full,
}

/// Tests those of `edges` not known yet, in parallel, and records them in `graph` (a change
/// of contact tests the retreats on either side, which the build left to the queries that
/// use them); counts the motions tested and lists the colliding ones in `out`. The edges
/// found colliding.
fn check(
    problem: &Problem,
    contacts: &RigidContacts,
    graph: &mut Graph,
    edges: &[(Vertex, Vertex)],
    test: Test,
    out: &mut QueryOutcome,
) -> Vec<(Vertex, Vertex)> {
    let unknown: Vec<(Vertex, Vertex)> = edges
        .iter()
        .copied()
        .filter(|&(a, b)| !graph.known(a, b, test))
        .collect();
    let motions: Vec<Vec<Owned>> = unknown
        .iter()
        .map(|&(a, b)| {
            let list = graph.motions(a, b).into_iter().flatten();
            list.map(|m| (m.contact, m.from.to_vec(), m.to.to_vec(), m.shared))
                .collect()
        })
        .collect();
    let verdicts = check_all(problem, contacts, &graph.roadmap.contacts, &motions, test);
    let mut colliding = Vec::new();
    for (&(a, b), (count, bad)) in unknown.iter().zip(verdicts) {
        match test {
            Test::Probes => out.screened += count,
            Test::Full => out.checked += count,
        }
        graph.record(a, b, test, bad.is_none());
        if let Some(edge) = bad {
            out.removed.push(edge);
            colliding.push((a, b));
        }
    }
    colliding
}

/// Checks edges, each its motions in order up to the first that collides, the edges in
/// parallel: per edge, the motions checked and the one that collided.
fn check_all(
    problem: &Problem,
    contacts: &RigidContacts,
    states: &[ContactState],
    edges: &[Vec<Owned>],
    test: Test,
) -> Vec<(u64, Option<RemovedEdge>)> {
    edges
        .par_iter()
        .map_init(
            || Checker::new(problem),
            |checker, motions| {
                let mut count = 0;
                for (c, from, to, shared) in motions {
                    count += 1;
                    let sigma = &states[*c as usize];
                    if !edge_passes(problem, contacts, checker, sigma, (from, to), *shared, test) {
                        let (from, to) = (from.clone(), to.clone());
                        return (
                            count,
                            Some(RemovedEdge {
                                contact: *sigma,
                                from,
                                to,
                            }),
                        );
                    }
                }
                (count, None)
            },
        )
        .collect()
}

/// Is the motion from `a` to `b` in contact `sigma` free (continuous check)?
pub(crate) fn edge_free(
    problem: &Problem,
    contacts: &RigidContacts,
    checker: &mut Checker,
    sigma: &ContactState,
    ends: (&[f64], &[f64]),
    shared: bool,
) -> bool {
    edge_passes(problem, contacts, checker, sigma, ends, shared, Test::Full)
}

/// Does the motion from `a` to `b` in contact `sigma` pass `test`?
fn edge_passes(
    problem: &Problem,
    contacts: &RigidContacts,
    checker: &mut Checker,
    sigma: &ContactState,
    (a, b): (&[f64], &[f64]),
    shared: bool,
    test: Test,
) -> bool {
    let contact = contacts.contact(sigma);
    let scope = if shared {
        checker.object_scope(&contact, contacts.object())
    } else {
        checker.scope(&contact)
    };
    let path = motion(problem, contacts, sigma, a, b);
    if test == Test::Probes {
        return checker.motion_passes_probes(&path, &scope);
    }
    match path.as_slice() {
        [from, to] => checker.line_free(from, to, &scope),
        _ => checker.path_free(&path, &scope),
    }
}

/// The least shortening a shortcut must bring to be worth its collision check: smaller ones
/// add up to little of the cost and would take most of the post-processing's checks.
const MIN_GAIN: f64 = 0.01;

/// Random shortcuts inside one contact's run: two points drawn along it (by length, so not
/// only its vertices: a corner at a retreat or a roadmap node is cut too) joined straight when
/// that is free; the run's ends (transitions, start, goal) stay.
pub(crate) fn shortcut(
    problem: &Problem,
    contacts: &RigidContacts,
    checker: &mut Checker,
    sigma: &ContactState,
    qs: &mut Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut Rng,
) {
    let mut along = Vec::new();
    for _ in 0..attempts {
        if qs.len() < 3 {
            return;
        }
        // The length up to each vertex.
        along.clear();
        along.push(0.0);
        for w in qs.windows(2) {
            along.push(along[along.len() - 1] + joint_distance(&w[0], &w[1]));
        }
        let total = along[along.len() - 1];
        let (x, y) = (rng.random_range(0.0..=total), rng.random_range(0.0..=total));
        let (x, y) = (x.min(y), x.max(y));
        // The segments i and j the points fall on, and the points.
        let segment = |s: f64| (along.partition_point(|&l| l <= s).max(1) - 1).min(qs.len() - 2);
        let (i, j) = (segment(x), segment(y));
        if i == j {
            continue;
        }
        let point = |k: usize, s: f64| -> Vec<f64> {
            let len = along[k + 1] - along[k];
            let t = if len > 0.0 {
                ((s - along[k]) / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            qs[k]
                .iter()
                .zip(&qs[k + 1])
                .map(|(a, b)| mopl_core::space::lerp(*a, *b, t))
                .collect()
        };
        let (a, b) = (point(i, x), point(j, y));
        let before = (along[i + 1] - x) + (along[j] - along[i + 1]) + (y - along[j]);
        if joint_distance(&a, &b) > before - MIN_GAIN {
            continue;
        }
        if edge_free(problem, contacts, checker, sigma, (&a, &b), false) {
            // a and b lie on free segments, so the parts before a and after b stay free;
            // a point at a vertex adds none.
            let mut replace = Vec::with_capacity(2);
            if a != qs[i] {
                replace.push(a);
            }
            if b != qs[j + 1] {
                replace.push(b);
            }
            qs.splice(i + 1..=j, replace);
        }
    }
}

/// The runs as a trajectory: a transit per run at rest, a transfer per run in the hand. A held
/// object's first and last poses are the placements it leaves and reaches, exactly, so that
/// consecutive segments meet.
pub(crate) fn trajectory(
    problem: &Problem,
    contacts: &RigidContacts,
    states: &[ContactState],
    runs: &[(u32, Vec<Vec<f64>>)],
    label: &str,
) -> Trajectory {
    let i = contacts.object();
    let mut segments: Vec<Segment> = Vec::new();
    for (k, (c, qs)) in runs.iter().enumerate() {
        let sigma = &states[*c as usize];
        let mut waypoints = vec![contacts.config(problem, sigma, &qs[0])];
        for w in qs.windows(2) {
            waypoints.extend(
                motion(problem, contacts, sigma, &w[0], &w[1])
                    .into_iter()
                    .skip(1),
            );
        }
        if waypoints.len() < 2 {
            waypoints.push(waypoints[0].clone());
        }
        if !sigma.is_placed() {
            let placed = |r: Option<&(u32, Vec<Vec<f64>>)>| {
                r.and_then(|(c, _)| match states[*c as usize] {
                    ContactState::Placed { pose, .. } => Some(pose),
                    ContactState::Held { .. } => None,
                })
            };
            if let Some(p) = placed(k.checked_sub(1).and_then(|j| runs.get(j))) {
                waypoints[0].objects[i] = p;
            }
            if let Some(p) = placed(runs.get(k + 1)) {
                let last = waypoints.len() - 1;
                waypoints[last].objects[i] = p;
            }
        }
        segments.push(Segment {
            primitive: label.to_owned(),
            contact: contacts.contact(sigma),
            waypoints,
        });
    }
    Trajectory { segments }
}
