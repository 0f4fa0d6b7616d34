//! The search graph of one query: the roadmap's nodes in every mode, the transition sides,
//! the start and the goal, with the edges the search may take, what is known of them (free,
//! colliding, screened by probes), and the motions an edge stands for.

use std::cell::OnceCell;
use std::collections::HashSet;

use mopl_core::space::joint_distance;

use super::super::bounds::Bounds;
use super::super::lpa;
use super::super::roadmap::{Roadmap, Transition};
use super::{Test, Vertex};

/// The search graph over a roadmap extended by one query's start (and goal).
pub(super) struct Graph<'r> {
    pub(super) roadmap: &'r Roadmap,
    pub(super) start: Vec<f64>,
    pub(super) start_mode: u32,
    pub(super) start_joins: Vec<u32>,
    pub(super) goal: Option<Vec<f64>>,
    pub(super) goal_joins: Vec<(u32, Vec<u32>)>,
    /// Per mode: is it a placement in the goal region?
    pub(super) goal_modes: Vec<bool>,
    /// Per mode, its transition sides.
    pub(super) sides: Vec<Vec<(u32, u8)>>,
    /// Per mode, the sides joined to each of its nodes, indexed when the search first
    /// expands a node there (few modes are).
    pub(super) joined: Vec<OnceCell<Joined>>,
    pub(super) transition_cost: f64,
    /// Edges found colliding, and edges found free (unordered vertex pairs).
    pub(super) invalid: HashSet<(Vertex, Vertex)>,
    /// Per vertex index: is it an end of an edge in `invalid`? Few are, and the test spares
    /// the search a hash lookup per edge it looks at.
    pub(super) near_invalid: Vec<bool>,
    pub(super) free: HashSet<(Vertex, Vertex)>,
    /// Edges whose probes found no collision (not yet known free).
    pub(super) screened: HashSet<(Vertex, Vertex)>,
    /// The search heuristic.
    pub(super) bounds: Bounds<'r>,
    /// Per shared roadmap node, the lengths of its edges (in `neighbours` order), once asked.
    pub(super) lengths: Vec<OnceCell<Box<[f64]>>>,
}

fn key(a: Vertex, b: Vertex) -> (Vertex, Vertex) {
    if a <= b { (a, b) } else { (b, a) }
}

impl Graph<'_> {
    pub(super) fn q(&self, v: Vertex) -> &[f64] {
        match v {
            Vertex::Node { n, .. } => &self.roadmap.nodes[n as usize],
            Vertex::Side { t, s } => &self.roadmap.transitions[t as usize].retreats[s as usize],
            Vertex::Start => &self.start,
            Vertex::Goal => self.goal.as_deref().unwrap_or(&self.start),
        }
    }

    /// The mode a vertex is in (a transition side: that side's).
    pub(super) fn mode(&self, v: Vertex) -> Option<u32> {
        match v {
            Vertex::Node { c, .. } => Some(c),
            Vertex::Side { t, s } => Some(self.roadmap.transitions[t as usize].modes[s as usize]),
            Vertex::Start => Some(self.start_mode),
            Vertex::Goal => None,
        }
    }

    pub(super) fn terminal(&self, v: Vertex) -> bool {
        match self.goal {
            Some(_) => v == Vertex::Goal,
            None => self.mode(v).is_some_and(|c| self.goal_modes[c as usize]),
        }
    }

    /// Neighbours of `v` with the edge's cost; edges known to collide left out.
    pub(super) fn edges(&self, v: Vertex, out: &mut Vec<(Vertex, f64)>) {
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
                // search asks for a node's edges in every mode it reaches it in).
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
                if c == self.start_mode && self.start_joins.contains(&n) {
                    motion(out, Vertex::Start);
                }
                if self
                    .goal_joins
                    .iter()
                    .any(|(gc, joins)| *gc == c && joins.contains(&n))
                {
                    motion(out, Vertex::Goal);
                }
            }
            Vertex::Side { t, s } => {
                let tr: &Transition = &r.transitions[t as usize];
                let c = tr.modes[s as usize];
                for &m in &tr.joins[s as usize] {
                    motion(out, Vertex::Node { c, n: m });
                }
                let across = Vertex::Side { t, s: 1 - s };
                if !known_invalid(across) {
                    out.push((across, self.transition_cost + tr.inner()));
                }
            }
            Vertex::Start => {
                for &m in &self.start_joins {
                    motion(
                        out,
                        Vertex::Node {
                            c: self.start_mode,
                            n: m,
                        },
                    );
                }
            }
            Vertex::Goal => {
                for (c, joins) in &self.goal_joins {
                    for &m in joins {
                        motion(out, Vertex::Node { c: *c, n: m });
                    }
                }
            }
        }
    }

    /// Dense index of a vertex, for the search's arrays.
    pub(super) fn index(&self, v: Vertex) -> usize {
        let nodes = self.roadmap.modes.len() * self.roadmap.len();
        let sides = 2 * self.roadmap.transitions.len();
        match v {
            Vertex::Node { c, n } => c as usize * self.roadmap.len() + n as usize,
            Vertex::Side { t, s } => nodes + 2 * t as usize + s as usize,
            Vertex::Start => nodes + sides,
            Vertex::Goal => nodes + sides + 1,
        }
    }

    /// The vertex of index `i`: the inverse of [`Graph::index`].
    pub(super) fn vertex_at(&self, i: usize) -> Vertex {
        let (per_mode, nodes) = (
            self.roadmap.len(),
            self.roadmap.modes.len() * self.roadmap.len(),
        );
        let sides = 2 * self.roadmap.transitions.len();
        if i < nodes {
            Vertex::Node {
                c: (i / per_mode) as u32,
                n: (i % per_mode) as u32,
            }
        } else if i < nodes + sides {
            let k = i - nodes;
            Vertex::Side {
                t: (k / 2) as u32,
                s: (k % 2) as u8,
            }
        } else if i == nodes + sides {
            Vertex::Start
        } else {
            Vertex::Goal
        }
    }

    pub(super) fn vertex_count(&self) -> usize {
        self.roadmap.modes.len() * self.roadmap.len() + 2 * self.roadmap.transitions.len() + 2
    }

    /// A lower bound of the cost from `v` to the goal (admissible and consistent): in the goal
    /// mode nothing, or the way to the robot's goal; else the cheapest way to one of its
    /// mode's transitions, straight, plus that transition's bound over the transitions alone
    /// ([`Bounds`]): every change of mode and the straight motions between them,
    /// collisions ignored. Infinite where the transitions lead to no goal placement, so the
    /// search never goes there.
    /// `near`: a neighbour's bound plus the edge's length, at least v's bound by consistency,
    /// or infinity; it only speeds the bound up.
    pub(super) fn bound(&mut self, v: Vertex, near: f64) -> f64 {
        let q = self.q(v);
        let Some(c) = self.mode(v) else {
            return 0.0;
        };
        if self.goal_modes[c as usize] {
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
    pub(super) fn known(&self, a: Vertex, b: Vertex, test: Test) -> bool {
        let e = key(a, b);
        self.free.contains(&e)
            || self.invalid.contains(&e)
            || (test == Test::Probes && self.screened.contains(&e))
    }

    /// Records the edge from `a` to `b` as passing `test` or colliding.
    pub(super) fn record(&mut self, a: Vertex, b: Vertex, test: Test, ok: bool) {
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

    /// The straight motions the edge from `a` to `b` makes: one inside a mode; for a change
    /// of mode the retreat on each side that moves.
    pub(super) fn motions(&self, a: Vertex, b: Vertex) -> [Option<Motion<'_>>; 2] {
        match (a, b) {
            (Vertex::Side { t, .. }, Vertex::Side { t: u, .. }) if t == u => {
                let tr = &self.roadmap.transitions[t as usize];
                [0, 1].map(|s| {
                    (tr.retreats[s] != tr.q).then(|| Motion {
                        mode: tr.modes[s],
                        from: &tr.q,
                        to: &tr.retreats[s],
                        shared: false,
                    })
                })
            }
            _ => {
                let c = match (a, b) {
                    (Vertex::Goal, w) | (w, Vertex::Goal) => self.mode(w),
                    _ => self.mode(a).or_else(|| self.mode(b)),
                };
                // Motions to a transition mostly collide next to it (the fingers sweep
                // through the cube): checked from that end, they fail in a step or two.
                let (a, b) = if matches!(b, Vertex::Side { .. }) {
                    (b, a)
                } else {
                    (a, b)
                };
                let motion = c.map(|mode| Motion {
                    mode,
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

    /// Joins and retreats not yet screened (those known to collide are no edges).
    fn unchecked(&self, from: Vertex, to: Vertex) -> bool {
        is_join(from, to) && !self.known(from, to, Test::Probes)
    }
}

/// The transition sides joined to each node of one mode: node n's are
/// `list[start[n]..start[n + 1]]`, in the order of the mode's sides.
pub(super) struct Joined {
    pub(super) start: Vec<u32>,
    list: Vec<(u32, u8)>,
}

impl Joined {
    fn new(roadmap: &Roadmap, sides: &[(u32, u8)], c: u32) -> Joined {
        let joins = |&(t, s): &(u32, u8)| {
            let tr = &roadmap.transitions[t as usize];
            debug_assert_eq!(tr.modes[s as usize], c);
            &tr.joins[s as usize]
        };
        let mut start = vec![0u32; roadmap.len() + 1];
        for side in sides {
            for &n in joins(side) {
                start[n as usize + 1] += 1;
            }
        }
        for n in 1..start.len() {
            start[n] += start[n - 1];
        }
        let mut fill = start.clone();
        let mut list = vec![(0, 0); *start.last().unwrap_or(&0) as usize];
        for side in sides {
            for &n in joins(side) {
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

/// Is the edge from `a` to `b` a join between a transition and a roadmap, or a change of
/// mode (whose retreats are checked with it)? These are the edges that mostly collide.
pub(super) fn is_join(a: Vertex, b: Vertex) -> bool {
    matches!(a, Vertex::Side { .. }) || matches!(b, Vertex::Side { .. })
}

/// A straight motion in one mode, to be checked.
pub(super) struct Motion<'a> {
    pub(super) mode: u32,
    pub(super) from: &'a [f64],
    pub(super) to: &'a [f64],
    /// An edge of the shared roadmap: free without the object.
    pub(super) shared: bool,
}
