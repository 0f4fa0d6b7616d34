//! Lifelong Planning A* (Koenig, Likhachev and Furcy 2004) for RMR*'s lazy searches: the
//! search is kept between rounds, and when the caller removes the edges it found colliding only
//! the vertices whose best way in went through them are searched again, not the whole graph.
//! Over a query's rounds that costs a fraction of one A* per round.
//!
//! The graph is undirected with non-negative costs; a vertex is terminal where the goal region
//! is reached, and paths end at the first terminal they meet (a terminal leads nowhere else,
//! being already in the goal). The heuristic must be consistent. Ties are broken by vertex, so
//! the path found depends on nothing but the graph.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// What the search needs of a graph.
pub(crate) trait Graph {
    /// A vertex.
    type V: Copy + Eq + Ord;
    /// Vertices are `0..count()` through [`Graph::index`].
    fn count(&self) -> usize;
    fn index(&self, v: Self::V) -> usize;
    /// Neighbours of `v` and the edges' costs, edges removed left out.
    fn edges(&self, v: Self::V, out: &mut Vec<(Self::V, f64)>);
    /// Does `v` lie in the goal region?
    fn terminal(&self, v: Self::V) -> bool;
    /// A consistent lower bound of the cost from `v` to the goal region. `near`: a
    /// neighbour's bound plus the edge's cost, by consistency at least v's, or infinity (it
    /// may only speed the bound up).
    fn heuristic(&mut self, v: Self::V, near: f64) -> f64;
    /// In a search that checks as it goes: must the edge from `from` to `to` be checked
    /// before `to` is settled through it?
    fn unchecked(&self, from: Self::V, to: Self::V) -> bool;
}

/// What [`Lpa::compute`] ended with.
pub(crate) enum Found<V> {
    /// The cheapest path from the start to a terminal vertex, and its cost.
    Path(Vec<V>, f64),
    /// None is left.
    None,
    /// The deadline passed.
    Timeout,
    /// The search would settle `to` through this edge, which [`Graph::unchecked`] asks to be
    /// checked first: check it, [`Lpa::remove`] it if it collides, and compute again.
    Check(V, V),
}

/// One vertex's search state.
#[derive(Clone, Copy)]
struct State<V> {
    g: f64,
    rhs: f64,
    h: f64,
    /// The best neighbour to come from (rhs = its g plus the edge's cost).
    from: V,
    /// The key it is queued with; NaN when not queued.
    key: (f64, f64),
}

/// A queue entry, ordered by smallest key first, then vertex.
struct Entry<V> {
    key: (f64, f64),
    v: V,
}

impl<V: Ord> PartialEq for Entry<V> {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl<V: Ord> Eq for Entry<V> {}
impl<V: Ord> PartialOrd for Entry<V> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl<V: Ord> Ord for Entry<V> {
    fn cmp(&self, o: &Self) -> Ordering {
        compare(o.key, self.key).then_with(|| o.v.cmp(&self.v))
    }
}

/// Keys in lexicographic order.
fn compare(a: (f64, f64), b: (f64, f64)) -> Ordering {
    a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))
}

/// The search over one graph, kept across rounds.
pub(crate) struct Lpa<V> {
    start: V,
    /// Per vertex index, its place in `states` (`u32::MAX`: not met yet). Most of the graph
    /// is never met, so the states are stored compactly in the order met.
    slot: Vec<u32>,
    states: Vec<State<V>>,
    heap: BinaryHeap<Entry<V>>,
    /// The terminal vertices settled, and the best of them: the goal region's rhs.
    terminals: Vec<V>,
    goal: f64,
    goal_from: Option<V>,
    out: Vec<(V, f64)>,
    /// Vertices expanded, over all rounds (for the deadline's checks).
    expansions: u64,
}

/// A cost stretched by a hair, for rounding.
fn widen(x: f64) -> f64 {
    x * (1.0 + 1e-9) + 1e-9
}

impl<V: Copy + Eq + Ord> Lpa<V> {
    /// A search from `start` over `graph`.
    pub(crate) fn new<G: Graph<V = V>>(graph: &mut G, start: V) -> Lpa<V> {
        let mut lpa = Lpa {
            start,
            slot: vec![u32::MAX; graph.count()],
            states: Vec::new(),
            heap: BinaryHeap::new(),
            terminals: Vec::new(),
            goal: f64::INFINITY,
            goal_from: None,
            out: Vec::new(),
            expansions: 0,
        };
        let s = lpa.state(graph, start, f64::INFINITY);
        lpa.states[s].rhs = 0.0;
        lpa.queue(s, start);
        lpa
    }

    /// The state of `v`, made when first met (its heuristic computed then, `near` helping).
    fn state<G: Graph<V = V>>(&mut self, graph: &mut G, v: V, near: f64) -> usize {
        let i = graph.index(v);
        if self.slot[i] == u32::MAX {
            self.slot[i] = self.states.len() as u32;
            let h = graph.heuristic(v, near);
            self.states.push(State {
                g: f64::INFINITY,
                rhs: f64::INFINITY,
                h,
                from: v,
                key: (f64::NAN, f64::NAN),
            });
        }
        self.slot[i] as usize
    }

    /// The indices ([`Graph::index`]) of the vertices the search has reached: met, with a
    /// path from the start over the edges not (yet) found colliding.
    pub(crate) fn reached(&self) -> impl Iterator<Item = usize> + '_ {
        self.slot.iter().enumerate().filter_map(|(i, &s)| {
            let st = self.states.get(s as usize)?;
            st.g.min(st.rhs).is_finite().then_some(i)
        })
    }

    fn met<G: Graph<V = V>>(&self, graph: &G, v: V) -> Option<usize> {
        let s = self.slot[graph.index(v)];
        (s != u32::MAX).then_some(s as usize)
    }

    /// Queues state `s` (vertex `v`) if inconsistent, with its current key; else takes it out.
    fn queue(&mut self, s: usize, v: V) {
        let st = &mut self.states[s];
        if st.g == st.rhs {
            st.key = (f64::NAN, f64::NAN);
        } else {
            let k = st.g.min(st.rhs);
            let key = (k + st.h, k);
            if compare(key, st.key) != Ordering::Equal {
                st.key = key;
                self.heap.push(Entry { key, v });
            }
        }
    }

    /// Sets rhs of `v` afresh from its neighbours (a terminal leads nowhere, so none comes
    /// from one).
    fn recompute<G: Graph<V = V>>(&mut self, graph: &mut G, v: V, s: usize) {
        if v == self.start {
            return;
        }
        let mut out = std::mem::take(&mut self.out);
        graph.edges(v, &mut out);
        let mut best = (f64::INFINITY, v);
        for &(u, c) in &out {
            if let Some(su) = self.met(graph, u) {
                let g = self.states[su].g + c;
                if g < best.0 && !graph.terminal(u) {
                    best = (g, u);
                }
            }
        }
        self.out = out;
        (self.states[s].rhs, self.states[s].from) = best;
    }

    /// Takes out the edge between `a` and `b`, which the graph no longer lists.
    pub(crate) fn remove<G: Graph<V = V>>(&mut self, graph: &mut G, a: V, b: V) {
        for (x, y) in [(a, b), (b, a)] {
            if let Some(s) = self.met(graph, x)
                && self.states[s].from == y
                && x != self.start
            {
                self.recompute(graph, x, s);
                self.queue(s, x);
            }
        }
    }

    /// Searches until the cheapest path to the goal region is known (or until a check is
    /// asked for, when `settle`).
    pub(crate) fn compute<G: Graph<V = V>>(
        &mut self,
        graph: &mut G,
        deadline: Option<Instant>,
        settle: bool,
    ) -> Found<V> {
        let mut out = std::mem::take(&mut self.out);
        let found = loop {
            // The first live entry.
            let (s, u) = loop {
                match self.heap.peek() {
                    None => break (usize::MAX, self.start),
                    Some(e) => {
                        let s = self.met(graph, e.v).expect("queued vertices are met");
                        if compare(self.states[s].key, e.key) == Ordering::Equal {
                            break (s, e.v);
                        }
                        self.heap.pop();
                    }
                }
            };
            // Done when every key up to the goal's is settled, ties included (a terminal that
            // lost its way in ties with the goal, its bound being 0) and widened for rounding
            // (a vertex on the path may add up to a hair above the goal). Every vertex on the
            // path is then consistent.
            let goal = (widen(self.goal), f64::INFINITY);
            if s == usize::MAX || compare(self.states[s].key, goal) == Ordering::Greater {
                break match self.goal_from {
                    Some(t) if self.goal.is_finite() => match self.path(graph, t) {
                        Some(path) => Found::Path(path, self.goal),
                        None => Found::None,
                    },
                    _ => Found::None,
                };
            }
            self.expansions += 1;
            if self.expansions % 1024 == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
                break Found::Timeout;
            }
            let st = self.states[s];
            if st.g > st.rhs {
                if settle && u != self.start && graph.unchecked(st.from, u) {
                    break Found::Check(st.from, u);
                }
                self.heap.pop();
                self.states[s].g = st.rhs;
                self.states[s].key = (f64::NAN, f64::NAN);
                if graph.terminal(u) {
                    if !self.terminals.contains(&u) {
                        self.terminals.push(u);
                    }
                    if st.rhs < self.goal {
                        (self.goal, self.goal_from) = (st.rhs, Some(u));
                    }
                    continue;
                }
                graph.edges(u, &mut out);
                for &(w, c) in &out {
                    if w == self.start {
                        continue;
                    }
                    let sw = self.state(graph, w, st.h + c);
                    if st.rhs + c < self.states[sw].rhs {
                        (self.states[sw].rhs, self.states[sw].from) = (st.rhs + c, u);
                        self.queue(sw, w);
                    }
                }
            } else {
                self.heap.pop();
                self.states[s].g = f64::INFINITY;
                self.states[s].key = (f64::NAN, f64::NAN);
                self.recompute(graph, u, s);
                self.queue(s, u);
                if graph.terminal(u) {
                    if self.goal_from == Some(u) {
                        self.regoal(graph);
                    }
                    continue;
                }
                graph.edges(u, &mut out);
                for &(w, _) in &out {
                    if let Some(sw) = self.met(graph, w)
                        && self.states[sw].from == u
                        && w != self.start
                    {
                        self.recompute(graph, w, sw);
                        self.queue(sw, w);
                    }
                }
            }
        };
        self.out = out;
        found
    }

    /// The best settled terminal again, after the best one lost its way in.
    fn regoal<G: Graph<V = V>>(&mut self, graph: &G) {
        (self.goal, self.goal_from) = (f64::INFINITY, None);
        for &t in &self.terminals {
            let g = self.states[self.met(graph, t).expect("terminals are met")].g;
            if g < self.goal {
                (self.goal, self.goal_from) = (g, Some(t));
            }
        }
    }

    /// The way from the start to `t`, following each vertex's best neighbour back (costs fall
    /// along it, so it ends; None if it did not, which would be a bug).
    fn path<G: Graph<V = V>>(&self, graph: &G, t: V) -> Option<Vec<V>> {
        let mut path = vec![t];
        let mut at = t;
        while at != self.start {
            at = self.states[self.met(graph, at)?].from;
            path.push(at);
            if path.len() > self.states.len() {
                debug_assert!(false, "a cycle of best neighbours");
                return None;
            }
        }
        path.reverse();
        Some(path)
    }
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeSet, BinaryHeap};

    use proptest::prelude::*;

    use super::*;

    /// A grid of `w` × `h` vertices, edges to the right and down with the given costs (at
    /// least the straight distance 1, so the distance to the goal column is consistent),
    /// terminal in the last column; some edges removed, some colliding when checked.
    struct Grid {
        w: u32,
        h: u32,
        cost: Vec<f64>,
        removed: BTreeSet<(u32, u32)>,
        colliding: BTreeSet<(u32, u32)>,
        checked: BTreeSet<(u32, u32)>,
    }

    fn key(a: u32, b: u32) -> (u32, u32) {
        (a.min(b), a.max(b))
    }

    impl Grid {
        fn neighbours(&self, v: u32) -> Vec<(u32, f64)> {
            let (x, y) = (v % self.w, v / self.w);
            let mut out = Vec::new();
            let mut add = |u: u32, e: usize| {
                if !self.removed.contains(&key(v, u)) {
                    out.push((u, self.cost[e]));
                }
            };
            // Edge 2v is v's to the right, 2v + 1 v's downwards.
            if x + 1 < self.w {
                add(v + 1, 2 * v as usize);
            }
            if x > 0 {
                add(v - 1, 2 * (v - 1) as usize);
            }
            if y + 1 < self.h {
                add(v + self.w, 2 * v as usize + 1);
            }
            if y > 0 {
                add(v - self.w, 2 * (v - self.w) as usize + 1);
            }
            out
        }

        /// Dijkstra from vertex 0 to the nearest terminal.
        fn cheapest(&self) -> Option<f64> {
            let mut best = vec![f64::INFINITY; (self.w * self.h) as usize];
            let mut heap = BinaryHeap::new();
            best[0] = 0.0;
            heap.push((std::cmp::Reverse(0u64), 0u32));
            while let Some((std::cmp::Reverse(bits), v)) = heap.pop() {
                let g = f64::from_bits(bits);
                if g > best[v as usize] {
                    continue;
                }
                if Graph::terminal(self, v) {
                    return Some(g);
                }
                for (u, c) in self.neighbours(v) {
                    if g + c < best[u as usize] {
                        best[u as usize] = g + c;
                        heap.push((std::cmp::Reverse((g + c).to_bits()), u));
                    }
                }
            }
            None
        }
    }

    impl Graph for Grid {
        type V = u32;
        fn count(&self) -> usize {
            (self.w * self.h) as usize
        }
        fn index(&self, v: u32) -> usize {
            v as usize
        }
        fn edges(&self, v: u32, out: &mut Vec<(u32, f64)>) {
            *out = self.neighbours(v);
        }
        fn terminal(&self, v: u32) -> bool {
            v % self.w == self.w - 1
        }
        fn heuristic(&mut self, v: u32, near: f64) -> f64 {
            let h = f64::from(self.w - 1 - v % self.w);
            assert!(h <= near + 1e-9, "consistency");
            h
        }
        fn unchecked(&self, from: u32, to: u32) -> bool {
            !self.checked.contains(&key(from, to))
        }
    }

    fn grid(w: u32, h: u32, costs: &[f64]) -> Grid {
        Grid {
            w,
            h,
            cost: costs
                .iter()
                .cycle()
                .take((2 * w * h) as usize)
                .copied()
                .collect(),
            removed: BTreeSet::new(),
            colliding: BTreeSet::new(),
            checked: BTreeSet::new(),
        }
    }

    fn cost_of(g: &Grid, path: &[u32]) -> f64 {
        path.windows(2)
            .map(|e| {
                g.neighbours(e[0])
                    .iter()
                    .find(|(u, _)| *u == e[1])
                    .expect("the path's edges exist")
                    .1
            })
            .sum()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// After every removal the repaired search finds what a search from scratch finds.
        #[test]
        fn repairs_find_the_cheapest_path_as_a_new_search_would(
            w in 2u32..7,
            h in 1u32..7,
            costs in prop::collection::vec(1.0f64..4.0, 1..40),
            cuts in prop::collection::vec(any::<prop::sample::Index>(), 1..30),
        ) {
            let mut g = grid(w, h, &costs);
            let mut search = Lpa::new(&mut g, 0);
            for cut in cuts {
                match search.compute(&mut g, None, false) {
                    Found::Path(path, cost) => {
                        prop_assert_eq!(path[0], 0);
                        prop_assert!(g.terminal(*path.last().unwrap()));
                        prop_assert!((cost_of(&g, &path) - cost).abs() < 1e-9);
                        let fresh = g.cheapest().expect("a path");
                        prop_assert!((cost - fresh).abs() < 1e-9, "{} against {}", cost, fresh);
                        if path.len() < 2 {
                            break;
                        }
                        // Remove an edge of the path, as a lazy round does.
                        let e = cut.index(path.len() - 1);
                        let (a, b) = (path[e], path[e + 1]);
                        g.removed.insert(key(a, b));
                        search.remove(&mut g, a, b);
                    }
                    Found::None => {
                        prop_assert_eq!(g.cheapest(), None);
                        break;
                    }
                    Found::Timeout | Found::Check(..) => prop_assert!(false, "not asked for"),
                }
            }
        }

        /// Checking as it settles, the search asks for every edge it would settle through
        /// and ends with the cheapest path over the edges that do not collide.
        #[test]
        fn checking_as_it_settles_finds_the_cheapest_free_path(
            w in 2u32..7,
            h in 1u32..7,
            costs in prop::collection::vec(1.0f64..4.0, 1..40),
            colliding in prop::collection::vec(any::<prop::sample::Index>(), 0..20),
        ) {
            let mut g = grid(w, h, &costs);
            for i in colliding {
                let v = i.index((w * h) as usize) as u32;
                if let Some(&(u, _)) = g.neighbours(v).first() {
                    g.colliding.insert(key(u, v));
                }
            }
            let mut search = Lpa::new(&mut g, 0);
            let found = loop {
                match search.compute(&mut g, None, true) {
                    Found::Check(a, b) => {
                        prop_assert!(g.checked.insert(key(a, b)), "asked twice");
                        if g.colliding.contains(&key(a, b)) {
                            g.removed.insert(key(a, b));
                            search.remove(&mut g, a, b);
                        }
                    }
                    Found::Path(path, cost) => {
                        for e in path.windows(2) {
                            prop_assert!(g.checked.contains(&key(e[0], e[1])));
                        }
                        break Some(cost);
                    }
                    Found::None => break None,
                    Found::Timeout => prop_assert!(false, "no deadline"),
                }
            };
            // Against all colliding edges removed at once.
            let mut all = grid(w, h, &costs);
            all.removed = g.colliding.clone();
            match (found, all.cheapest()) {
                (Some(a), Some(b)) => prop_assert!((a - b).abs() < 1e-9, "{} against {}", a, b),
                (a, b) => prop_assert_eq!(a, b),
            }
        }
    }
}
