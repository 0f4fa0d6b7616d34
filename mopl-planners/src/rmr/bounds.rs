//! RMR*'s search heuristic: lower bounds of the cost to the goal, collisions ignored. A change
//! of contact costs C_t plus the retreats on either side; within a contact two transitions are
//! joined by the least way through their links and the shared roadmap ([`Inner`], from the
//! roadmap's path lengths, [`Hops`]), or straight (the joint distance between their retreats)
//! where there is no such table. A node's bound is the least, over its contact's transitions,
//! of the roadmap's way to one of the transition's links, the link and the transition's bound
//! ([`Bounds::reached`]), or the cheapest straight way plus that bound. Admissible and
//! consistent: every way is at least as long as the table's lengths, which obey the triangle
//! inequality along every edge, as the joint distance does.
//!
//! The bounds do not depend on the start, only on which placements are goals: the roadmap's
//! [`Goalward`] table holds, per placement, every side's least cost to reach it (a Dijkstra per
//! placement, once per roadmap), and a query's side bounds are the least over its goal
//! placements. The query's own start contact and its docking transitions are bounded on top
//! ([`Bounds::new`]).

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::OnceLock;

use mopl_core::space::joint_distance;
use rayon::prelude::*;

use super::hops::{Hops, f32_below};
use super::roadmap::{Roadmap, Transition};

/// The transition sides grouped by contact, with what every Dijkstra over them shares.
pub(crate) struct Layout {
    dof: usize,
    /// Per contact, where its sides start in the contact-major order (one more at the end).
    offsets: Vec<usize>,
    /// Per position, its side (2t + s).
    ids: Vec<u32>,
    /// Per position, its configuration (`dof` values).
    qs: Vec<f64>,
    /// Per contact, its sides' configurations by joint (joint 0 of every side, then joint 1):
    /// the Dijkstra measures one side's distance to all others of its contact, a loop the
    /// compiler vectorises this way. Contact c's are `dof * offsets[c]..dof * offsets[c + 1]`.
    columns: Vec<f64>,
    /// Per side 2t + s, its position.
    pos: Vec<u32>,
    /// Per transition, what a change of contact through it costs: C_t and the retreats.
    switch: Vec<f64>,
    /// With the shared roadmap's path lengths: per contact, the least length of a way between
    /// each two of its sides, in place of the straight line ([`Inner`]).
    inner: Option<Inner>,
}

/// Per contact, the least length of a way from each of its sides to each other within the
/// contact: links and ways over the shared roadmap ([`Hops`]), through other sides or not
/// (sides join nothing else in a contact). At least the straight line, and much longer where
/// the roadmap winds; a metric, so as with straight lines only the sides whose changes of
/// contact set their bounds need relax their contact.
struct Inner {
    /// Per contact, where its square of lengths starts (row by row, positions in the contact).
    offsets: Vec<usize>,
    /// The lengths, rounded to `f32`.
    lengths: Vec<f32>,
}

impl Inner {
    /// The lengths of `layout`'s contacts, each side's links given per position (`links(p)`:
    /// node and length).
    fn new<'l>(
        layout: &Layout,
        hops: &Hops,
        links: impl Fn(usize) -> &'l [(u32, f32)] + Sync,
    ) -> Inner {
        let contacts = layout.contacts();
        let mut offsets = vec![0];
        for c in 0..contacts {
            let k = layout.range(c).len();
            offsets.push(offsets[c] + k * k);
        }
        let lengths = (0..contacts)
            .into_par_iter()
            .flat_map_iter(|c| {
                let r = layout.range(c);
                let k = r.len();
                let mut out = vec![f32::INFINITY; k * k];
                // From one side to every node: its links, then the roadmap.
                let mut reach = vec![f32::INFINITY; hops.nodes()];
                for (i, p) in r.clone().enumerate() {
                    reach.fill(f32::INFINITY);
                    for &(m, l) in links(p) {
                        for (x, &h) in reach.iter_mut().zip(hops.from(m as usize)) {
                            // A compare and select (`f32::min` keeps the loop from vectorising).
                            let v = h + l;
                            *x = if v < *x { v } else { *x };
                        }
                    }
                    for (j, p2) in r.clone().enumerate() {
                        out[i * k + j] = links(p2)
                            .iter()
                            .map(|&(m, l)| reach[m as usize] + l)
                            .fold(f32::INFINITY, f32::min);
                    }
                    out[i * k + i] = 0.0;
                }
                // Ways through other sides too (Floyd–Warshall): a metric then.
                let mut via = vec![0.0f32; k];
                for m in 0..k {
                    via.copy_from_slice(&out[m * k..(m + 1) * k]);
                    for i in 0..k {
                        let a = out[i * k + m];
                        if a.is_finite() {
                            for (x, &y) in out[i * k..(i + 1) * k].iter_mut().zip(&via) {
                                let v = a + y;
                                *x = if v < *x { v } else { *x };
                            }
                        }
                    }
                }
                out
            })
            .collect();
        Inner { offsets, lengths }
    }
}

impl Layout {
    /// The layout of `transitions` between `contacts` contacts.
    pub(crate) fn new(transitions: &[Transition], contacts: usize, transition_cost: f64) -> Layout {
        let dof = transitions.first().map_or(0, |t| t.q.len());
        let mut count = vec![0usize; contacts + 1];
        for tr in transitions {
            for &c in &tr.contacts {
                count[c as usize + 1] += 1;
            }
        }
        for c in 1..count.len() {
            count[c] += count[c - 1];
        }
        let offsets = count;
        let sides = 2 * transitions.len();
        let (mut ids, mut pos) = (vec![0u32; sides], vec![0u32; sides]);
        let mut qs = vec![0.0; sides * dof];
        let mut fill = offsets.clone();
        for (t, tr) in transitions.iter().enumerate() {
            for s in 0..2 {
                let c = tr.contacts[s] as usize;
                let p = fill[c];
                fill[c] += 1;
                ids[p] = (2 * t + s) as u32;
                pos[2 * t + s] = p as u32;
                qs[p * dof..(p + 1) * dof].copy_from_slice(&tr.via[s]);
            }
        }
        let mut columns = vec![0.0; sides * dof];
        for c in 0..contacts {
            let (a, n) = (offsets[c], offsets[c + 1] - offsets[c]);
            for k in 0..n {
                for j in 0..dof {
                    columns[dof * a + j * n + k] = qs[(a + k) * dof + j];
                }
            }
        }
        Layout {
            dof,
            offsets,
            ids,
            qs,
            columns,
            pos,
            switch: transitions
                .iter()
                .map(|tr| transition_cost + tr.inner())
                .collect(),
            inner: None,
        }
    }

    fn sides(&self) -> usize {
        self.ids.len()
    }

    fn contacts(&self) -> usize {
        self.offsets.len() - 1
    }

    fn range(&self, c: usize) -> std::ops::Range<usize> {
        self.offsets[c]..self.offsets[c + 1]
    }

    /// Squared distances from position `p` of contact `c` to every side of `c`, into `out`.
    fn squared_distances(&self, c: usize, p: usize, out: &mut Vec<f64>) {
        let (a, n, dof) = (self.offsets[c], self.range(c).len(), self.dof);
        let columns = &self.columns[dof * a..dof * (a + n)];
        out.clear();
        out.resize(n, 0.0);
        for j in 0..dof {
            let x = self.qs[p * dof + j];
            for (s, y) in out.iter_mut().zip(&columns[j * n..(j + 1) * n]) {
                *s += (x - y) * (x - y);
            }
        }
    }

    /// Relaxes contact `c` (its bounds `bound`) from `sources` (bound, place in the contact),
    /// taken in ascending order; empties them. The positions improved, with their new bounds.
    fn relax(
        &self,
        c: usize,
        bound: &mut [f64],
        sources: &mut Vec<(f64, u32)>,
        squared: &mut Vec<f64>,
    ) -> Vec<(u32, f64)> {
        sources.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut improved = vec![false; bound.len()];
        if let Some(inner) = &self.inner {
            let k = bound.len();
            let lengths = &inner.lengths[inner.offsets[c]..inner.offsets[c] + k * k];
            for &(v, p) in sources.iter() {
                if v > bound[p as usize] {
                    continue;
                }
                let row = &lengths[p as usize * k..(p as usize + 1) * k];
                for (j, (b, &d)) in bound.iter_mut().zip(row).enumerate() {
                    let w = v + f64::from(d);
                    if w < *b {
                        *b = w;
                        improved[j] = true;
                    }
                }
            }
        } else {
            for &(v, p) in sources.iter() {
                // Improved within the contact since.
                if v > bound[p as usize] {
                    continue;
                }
                self.squared_distances(c, self.offsets[c] + p as usize, squared);
                for (k, (b, &s)) in bound.iter_mut().zip(squared.iter()).enumerate() {
                    let limit = *b - v;
                    if limit > 0.0 && s < limit * limit {
                        *b = v + s.sqrt();
                        improved[k] = true;
                    }
                }
            }
        }
        sources.clear();
        let a = self.offsets[c] as u32;
        (0..bound.len())
            .filter(|&k| improved[k])
            .map(|k| (a + k as u32, bound[k]))
            .collect()
    }

    /// Every side's least cost to reach a contact of `goal` (0 in them), per position:
    /// Dijkstra over the sides, in windows as wide as the cheapest change of contact
    /// (Δ-stepping). Only the sides whose bounds their changes of contact set enter the heap:
    /// by the triangle inequality only they can improve their contact's others. A side
    /// improved within its contact passes its bound on through its change of contact, which
    /// costs at least Δ: the sources of a window are all known when it starts, and its
    /// contacts are relaxed each by its sources in order (in parallel when `parallel`).
    pub(crate) fn costs(&self, goal: &[bool], parallel: bool) -> Vec<f64> {
        let contacts = self.contacts();
        let mut bound = vec![f64::INFINITY; self.sides()];
        for c in (0..contacts).filter(|&c| goal[c]) {
            bound[self.range(c)].fill(0.0);
        }
        let delta = self.switch.iter().copied().fold(f64::INFINITY, f64::min);
        let contact_of: Vec<u32> = (0..contacts)
            .flat_map(|c| std::iter::repeat_n(c as u32, self.range(c).len()))
            .collect();
        // Bounds are never negative, so their bit patterns order as they do.
        let mut heap: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
        let across = |i: usize, v: f64, bound: &mut [f64], heap: &mut BinaryHeap<_>| {
            let j = i ^ 1;
            let pj = self.pos[j] as usize;
            let w = v + self.switch[i / 2];
            if w < bound[pj] {
                bound[pj] = w;
                heap.push(Reverse((w.to_bits(), pj as u32)));
            }
        };
        for p in 0..self.sides() {
            if goal[contact_of[p] as usize] {
                across(self.ids[p] as usize, 0.0, &mut bound, &mut heap);
            }
        }
        // Per contact, the window's sources (bound, place in the contact).
        let mut window: Vec<Vec<(f64, u32)>> = vec![Vec::new(); contacts];
        let mut busy: Vec<usize> = Vec::new();
        while let Some(&Reverse((first, _))) = heap.peek() {
            let end = f64::from_bits(first) + delta;
            while let Some(&Reverse((bits, p))) = heap.peek() {
                let v = f64::from_bits(bits);
                // [first, first + Δ), and at least the first when Δ is 0.
                if v >= end && bits != first {
                    break;
                }
                heap.pop();
                let c = contact_of[p as usize] as usize;
                if !goal[c] && v <= bound[p as usize] {
                    if window[c].is_empty() {
                        busy.push(c);
                    }
                    window[c].push((v, p - self.offsets[c] as u32));
                }
            }
            busy.sort_unstable();
            let improved: Vec<Vec<(u32, f64)>> = {
                // The busy contacts' bounds, split off the whole.
                let mut jobs = Vec::with_capacity(busy.len());
                let (mut rest, mut at) = (&mut bound[..], 0);
                let mut sources = window.iter_mut().enumerate();
                for &c in &busy {
                    let r = self.range(c);
                    let (_, tail) = rest.split_at_mut(r.start - at);
                    let (mine, tail) = tail.split_at_mut(r.len());
                    (rest, at) = (tail, r.end);
                    let list = sources.find(|(k, _)| *k == c).map(|(_, w)| w);
                    jobs.push((c, mine, list.expect("a busy contact has sources")));
                }
                let relax = |(c, b, s): &mut (usize, &mut [f64], &mut Vec<(f64, u32)>)| {
                    self.relax(*c, b, s, &mut Vec::new())
                };
                if parallel {
                    jobs.par_iter_mut().map(relax).collect()
                } else {
                    jobs.iter_mut().map(relax).collect()
                }
            };
            busy.clear();
            for (p, b) in improved.into_iter().flatten() {
                across(self.ids[p as usize] as usize, b, &mut bound, &mut heap);
            }
        }
        bound
    }
}

/// Per placement of a roadmap, every transition side's least cost to reach it (the sides'
/// bounds were it the only goal placement): what a query's bounds are made of, whatever its
/// start and goal region. One Dijkstra per placement, built once per roadmap and transition
/// cost (in parallel, each the same whatever the threads).
pub(crate) struct Goalward {
    transition_cost: f64,
    /// The roadmap's contacts when built.
    contacts: usize,
    layout: Layout,
    /// Per contact, its row (placements only).
    row: Vec<Option<u32>>,
    /// Row r: every position's cost to reach the r-th placement, rounded down to `f32` (half
    /// the memory; a lower bound stays one).
    rows: Vec<f32>,
    /// The shared roadmap's path lengths, when not too large ([`Hops`]), and per position
    /// its side's links with their lengths rounded down: `link_start[p]..link_start[p + 1]`
    /// in `links`.
    hops: Option<Hops>,
    link_start: Vec<u32>,
    links: Vec<(u32, f32)>,
}

impl Goalward {
    /// The table of `roadmap` for changes of contact costing `transition_cost`.
    pub(crate) fn new(roadmap: &Roadmap, transition_cost: f64) -> Goalward {
        let contacts = roadmap.contacts.len();
        let mut layout = Layout::new(&roadmap.transitions, contacts, transition_cost);
        let placements: Vec<usize> = (0..contacts)
            .filter(|&c| roadmap.contacts[c].is_placed())
            .collect();
        let mut row = vec![None; contacts];
        for (r, &c) in placements.iter().enumerate() {
            row[c] = Some(r as u32);
        }
        let hops = Hops::new(&roadmap.nodes, &roadmap.neighbours).filter(|_| {
            let n = roadmap.len() as u32;
            roadmap
                .transitions
                .iter()
                .flat_map(|t| t.links.iter().flatten())
                .all(|&m| m < n)
        });
        let (mut link_start, mut links) = (vec![0], Vec::new());
        if let Some(hops) = &hops {
            for &id in &layout.ids {
                let (t, s) = (id as usize / 2, id as usize % 2);
                let tr = &roadmap.transitions[t];
                links.extend(tr.links[s].iter().map(|&m| {
                    let l = joint_distance(&tr.via[s], &roadmap.nodes[m as usize]);
                    (m, f32_below(l))
                }));
                link_start.push(links.len() as u32);
            }
            let of = |p: usize| &links[link_start[p] as usize..link_start[p + 1] as usize];
            layout.inner = Some(Inner::new(&layout, hops, of));
        }
        let rows: Vec<f32> = placements
            .par_iter()
            .flat_map_iter(|&p| {
                let mut goal = vec![false; contacts];
                goal[p] = true;
                layout
                    .costs(&goal, false)
                    .into_iter()
                    .map(f32_below)
                    .collect::<Vec<_>>()
            })
            .collect();
        // The lengths within contacts served the rows alone (the largest part, 4 bytes per
        // pair of sides of a contact).
        layout.inner = None;
        Goalward {
            transition_cost,
            contacts,
            layout,
            row,
            rows,
            hops,
            link_start,
            links,
        }
    }

    /// Was it built for a roadmap of `contacts` contacts and `transitions` transitions, with
    /// this transition cost?
    pub(crate) fn fits(&self, contacts: usize, transitions: usize, transition_cost: f64) -> bool {
        self.contacts == contacts
            && self.layout.sides() == 2 * transitions
            && self.transition_cost.to_bits() == transition_cost.to_bits()
    }

    /// The shared roadmap's path lengths, if made.
    pub(crate) fn hops(&self) -> Option<&Hops> {
        self.hops.as_ref()
    }

    /// The links of the side at position `p`, with their lengths (with [`Hops`] only).
    fn links(&self, p: usize) -> &[(u32, f32)] {
        &self.links[self.link_start[p] as usize..self.link_start[p + 1] as usize]
    }

    /// The shortest way from the node whose [`Hops`] row is `row` to the side at position
    /// `p`: over the roadmap to one of its links, then the link.
    fn through(&self, p: usize, row: &[f32]) -> f64 {
        self.links(p)
            .iter()
            .map(|&(m, l)| f64::from(row[m as usize]) + f64::from(l))
            .fold(f64::INFINITY, f64::min)
    }

    /// Its memory, in bytes (the rows, the path lengths and the links; the layout is as large
    /// as the transitions' retreats).
    pub(crate) fn bytes(&self) -> usize {
        4 * self.rows.len()
            + 16 * self.layout.qs.len()
            + self.hops.as_ref().map_or(0, Hops::bytes)
            + 4 * self.link_start.len()
            + 8 * self.links.len()
    }
}

/// Where a query's side bounds come from.
enum Source<'a> {
    /// The roadmap's table, and the rows of the goal placements.
    Table(&'a Goalward, Vec<usize>),
    /// A Dijkstra of this query's own (no table fits), per position.
    Direct(Layout, Vec<f64>),
}

impl Source<'_> {
    fn layout(&self) -> &Layout {
        match self {
            Source::Table(t, _) => &t.layout,
            Source::Direct(l, _) => l,
        }
    }

    /// The bound at position `p`.
    fn at(&self, p: usize) -> f64 {
        match self {
            Source::Table(t, goal) => {
                let w = t.layout.sides();
                let v = goal
                    .iter()
                    .map(|&r| t.rows[r * w + p])
                    .fold(f32::INFINITY, f32::min);
                f64::from(v)
            }
            Source::Direct(_, b) => b[p],
        }
    }

    /// The bounds of contact `c`'s positions.
    fn contact(&self, c: usize) -> Vec<f64> {
        let r = self.layout().range(c);
        match self {
            Source::Table(t, goal) => {
                let w = t.layout.sides();
                let mut v = vec![f32::INFINITY; r.len()];
                for &g in goal {
                    let row = &t.rows[g * w + r.start..g * w + r.end];
                    for (a, &b) in v.iter_mut().zip(row) {
                        *a = a.min(b);
                    }
                }
                v.into_iter().map(f64::from).collect()
            }
            Source::Direct(_, b) => b[r].to_vec(),
        }
    }
}

/// One contact's sides that can lower a bound there (whose bounds their changes of contact
/// set: another side's came from one of these and the straight way from it, so no
/// configuration is nearer to the goal through it), by ascending bound, in blocks of
/// [`LANES`] whose configurations are stored by joint: a block's distances are measured at
/// once, a loop the compiler vectorises.
struct Near {
    /// Per side, its bound; the last block padded with infinite ones.
    bound: Vec<f64>,
    /// Per side, the caller's name for it.
    ids: Vec<u32>,
    /// Per block, joint 0 of its sides, then joint 1, and so on.
    columns: Vec<f64>,
}

/// Sides per block of [`Near`].
const LANES: usize = 8;

impl Near {
    /// The sides `(bound, configuration, name)` as a list.
    fn new(mut sides: Vec<(f64, &[f64], u32)>) -> Near {
        sides.retain(|s| s.0.is_finite());
        sides.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        let dof = sides.first().map_or(0, |s| s.1.len());
        let blocks = sides.len().div_ceil(LANES);
        let mut bound = vec![f64::INFINITY; blocks * LANES];
        let mut ids = vec![u32::MAX; blocks * LANES];
        let mut columns = vec![0.0; blocks * LANES * dof];
        for (k, (b, q, id)) in sides.iter().enumerate() {
            let (block, lane) = (k / LANES, k % LANES);
            (bound[k], ids[k]) = (*b, *id);
            for (j, &x) in q.iter().enumerate() {
                columns[(block * dof + j) * LANES + lane] = x;
            }
        }
        Near {
            bound,
            ids,
            columns,
        }
    }

    /// The cheapest straight way from `q` to one of the sides plus its bound, if below
    /// `limit`.
    fn below(&self, q: &[f64], limit: f64) -> Option<f64> {
        self.below_by(q, limit, |_, _, straight| straight)
    }

    /// The least over the sides of `way(name, bound, straight)`, a bound of the way through
    /// that side at least the straight one (`straight`: the straight way plus the side's
    /// bound), if below `limit`: sides whose straight way is no better than the best found
    /// are skipped.
    fn below_by(
        &self,
        q: &[f64],
        limit: f64,
        mut way: impl FnMut(u32, f64, f64) -> f64,
    ) -> Option<f64> {
        let dof = q.len();
        let mut best = limit;
        let mut found = false;
        let mut at = 0;
        for (bounds, columns) in self
            .bound
            .chunks_exact(LANES)
            .zip(self.columns.chunks_exact(LANES * dof))
        {
            // Ascending bounds: no block after this one does better.
            if bounds[0] >= best {
                break;
            }
            let mut squared = [0.0; LANES];
            for (x, column) in q.iter().zip(columns.chunks_exact(LANES)) {
                for (s, y) in squared.iter_mut().zip(column) {
                    *s += (x - y) * (x - y);
                }
            }
            for ((&b, &s), &id) in bounds.iter().zip(&squared).zip(&self.ids[at..]) {
                let gap = best - b;
                if gap > 0.0 && s < gap * gap {
                    let v = way(id, b, b + s.sqrt());
                    if v < best {
                        (best, found) = (v, true);
                    }
                }
            }
            at += LANES;
        }
        found.then_some(best)
    }
}

/// The bounds are scaled down by this: the table's `f32` rounding and the sources' test could
/// each leave a bound a few units in the last place of an `f32` above the exact one. Scaling
/// keeps them consistent.
const SCALE: f64 = 1.0 - 1e-6;

/// A cost stretched by a hair, for rounding.
fn widen(x: f64) -> f64 {
    x * (1.0 + 1e-9) + 1e-9
}

/// The bounds of one query: its roadmap's contacts, then its start contact (the last) joined by
/// its docking transitions (the last ones) to the roadmap's grasps.
///
/// A path that never enters the start contact costs at least its bound over the roadmap's
/// transitions. One that does pays at least C_t to enter it and then at least H, the cheapest
/// way out of it: a docking transition's change of contact and its grasp side's bound. So
/// every vertex outside the start contact is bounded by the lesser of the two (a constant cap
/// keeps the bounds consistent). In the start contact a vertex's bound is the cheapest
/// straight way to a docking transition, its change of contact and its grasp side's bound,
/// capped by the cheapest change of contact plus the cap, which keeps the changes of contact
/// back out consistent.
pub(crate) struct Bounds<'a> {
    source: Source<'a>,
    nodes: usize,
    /// The roadmap's transitions; the docking transitions come after.
    built: usize,
    start_contact: usize,
    /// Per roadmap contact, its [`Near`] sides, made when first asked for.
    near: Vec<OnceLock<Near>>,
    /// The start contact's.
    start: Near,
    /// Per docking transition: the bounds of its sides.
    docking: Vec<[f64; 2]>,
    /// With the roadmap's [`Hops`]: per roadmap contact, every one of its sides, named by
    /// position, made when first asked for ([`Bounds::reached`]).
    reach: Vec<OnceLock<Near>>,
    /// The cap outside the start contact, and inside it.
    cap: f64,
    start_cap: f64,
    /// Per contact and node, the node's bound once asked for (NaN: not yet).
    cache: Vec<Vec<f64>>,
}

impl<'a> Bounds<'a> {
    /// The bounds for `roadmap`, its last contact the start's and its transitions from
    /// `built` on the start's docking ones (`goal`: is a contact a goal placement). From
    /// `table` when it fits, else from a Dijkstra of the query's own.
    pub(crate) fn new(
        roadmap: &Roadmap,
        table: Option<&'a Goalward>,
        goal: &[bool],
        built: usize,
        transition_cost: f64,
    ) -> Bounds<'a> {
        let start_contact = roadmap.contacts.len() - 1;
        let built_transitions = &roadmap.transitions[..built];
        let source = match table {
            Some(t) if t.fits(start_contact, built, transition_cost) => {
                let rows = (0..start_contact)
                    .filter(|&c| goal[c])
                    .filter_map(|c| t.row[c].map(|r| r as usize))
                    .collect();
                Source::Table(t, rows)
            }
            _ => {
                let layout = Layout::new(built_transitions, start_contact, transition_cost);
                let costs = layout.costs(&goal[..start_contact], true);
                Source::Direct(layout, costs)
            }
        };
        let mut bounds = Bounds {
            source,
            nodes: roadmap.len(),
            built,
            start_contact,
            near: (0..start_contact).map(|_| OnceLock::new()).collect(),
            start: Near::new(Vec::new()),
            docking: Vec::new(),
            reach: (0..start_contact).map(|_| OnceLock::new()).collect(),
            cap: f64::INFINITY,
            start_cap: f64::INFINITY,
            cache: (0..goal.len()).map(|_| Vec::new()).collect(),
        };
        // The docking transitions: their grasp sides' bounds over the roadmap (a), then H.
        // With the roadmap's path lengths a grasp side's way on is over one of its links
        // (their ways between each other no longer than through the side, [`super::hops::
        // untangle`], so it offers no shortcut the roadmap's bounds miss).
        let docking = &roadmap.transitions[built..];
        let grasp_side = |tr: &Transition| usize::from(tr.contacts[0] as usize == start_contact);
        if let Some(hops) = bounds.hops() {
            // The bounds of the grasp sides' links, in parallel, then cached: the search meets
            // the same nodes.
            let mut links: Vec<(u32, u32)> = docking
                .iter()
                .flat_map(|tr| {
                    let g = grasp_side(tr);
                    tr.links[g].iter().map(move |&m| (tr.contacts[g], m))
                })
                .collect();
            links.sort_unstable();
            links.dedup();
            let found: Vec<f64> = links
                .par_iter()
                .map(|&(c, m)| {
                    let q = &roadmap.nodes[m as usize];
                    bounds.reached(hops, c as usize, m as usize, q, f64::INFINITY)
                })
                .collect();
            for (&(c, m), b) in links.iter().zip(found) {
                bounds.cache_raw(c as usize, m as usize, b);
            }
        }
        let mut exits: Vec<(f64, f64)> = Vec::with_capacity(docking.len());
        for tr in docking {
            let g = grasp_side(tr);
            let c = tr.contacts[g] as usize;
            let mut a = bounds.raw(c, &tr.via[g], f64::INFINITY);
            if bounds.hops().is_some() {
                let mut over = f64::INFINITY;
                for &m in &tr.links[g] {
                    let q = &roadmap.nodes[m as usize];
                    let b = bounds.raw_node(c, m as usize, q, f64::INFINITY);
                    over = over.min(joint_distance(&tr.via[g], q) + b);
                }
                a = a.max(over);
            }
            let switch = transition_cost + tr.inner();
            exits.push((a, switch + a));
        }
        let h = if goal[start_contact] {
            0.0
        } else {
            exits.iter().map(|e| e.1).fold(f64::INFINITY, f64::min)
        };
        bounds.cap = transition_cost + h;
        let cheapest = docking
            .iter()
            .map(|tr| transition_cost + tr.inner())
            .fold(f64::INFINITY, f64::min);
        bounds.start_cap = cheapest + bounds.cap;
        bounds.start = Near::new(
            docking
                .iter()
                .zip(&exits)
                .map(|(tr, e)| (e.1, tr.via[1 - grasp_side(tr)].as_slice(), 0))
                .collect(),
        );
        bounds.docking = docking
            .iter()
            .zip(&exits)
            .map(|(tr, e)| {
                let g = grasp_side(tr);
                let inside = bounds
                    .start
                    .below(&tr.via[1 - g], bounds.start_cap)
                    .unwrap_or(bounds.start_cap);
                let mut b = [0.0; 2];
                (b[g], b[1 - g]) = (e.0.min(bounds.cap), inside);
                b
            })
            .collect();
        bounds
    }

    /// The roadmap's path lengths, if its table has them.
    fn hops(&self) -> Option<&'a Hops> {
        match &self.source {
            Source::Table(t, _) => t.hops.as_ref(),
            Source::Direct(..) => None,
        }
    }

    /// Every side of roadmap contact `c`, named by position (with [`Hops`] only).
    fn reach(&self, c: usize) -> &Near {
        self.reach[c].get_or_init(|| {
            let layout = self.source.layout();
            let (r, dof) = (layout.range(c), layout.dof);
            let bound = self.source.contact(c);
            let sides = r
                .zip(bound)
                .map(|(p, b)| (b, &layout.qs[p * dof..(p + 1) * dof], p as u32))
                .collect();
            Near::new(sides)
        })
    }

    /// The unscaled bound of node `n` at `q` in roadmap contact `c` over the roadmap's paths,
    /// if below `limit` (as [`Bounds::raw`]): the least over the contact's sides of the way
    /// over the roadmap to one of the side's links, the link, and the side's bound. The first
    /// side a way from the node reaches is one of them, whatever it does after, so the least
    /// is a bound; and it is consistent, the roadmap's lengths obeying the triangle
    /// inequality along its edges.
    fn reached(&self, hops: &Hops, c: usize, n: usize, q: &[f64], limit: f64) -> f64 {
        let Source::Table(t, _) = &self.source else {
            unreachable!("path lengths come with the table");
        };
        let (sides, row) = (self.reach(c), hops.from(n));
        // The straight way is a bound too, and keeps the rounded lengths from undercutting it.
        let way = |p: u32, b: f64, straight: f64| straight.max(t.through(p as usize, row) + b);
        let below = |l: f64| sides.below_by(q, l, way);
        if limit >= self.cap {
            return below(self.cap).unwrap_or(self.cap);
        }
        below(limit).unwrap_or_else(|| below(self.cap).unwrap_or(self.cap))
    }

    /// Contact `c`'s [`Near`] sides (a roadmap contact): those whose bound is their change of
    /// contact's (within a hair, for the table's rounding).
    fn near(&self, c: usize) -> &Near {
        self.near[c].get_or_init(|| {
            let layout = self.source.layout();
            let bound = self.source.contact(c);
            let start = layout.offsets[c];
            let dof = layout.dof;
            let sides = bound
                .iter()
                .enumerate()
                .filter(|&(k, &b)| {
                    let id = layout.ids[start + k] as usize;
                    let across =
                        layout.switch[id / 2] + self.source.at(layout.pos[id ^ 1] as usize);
                    b >= across * (1.0 - 1e-6) - 1e-9
                })
                .map(|(k, &b)| (b, &layout.qs[(start + k) * dof..(start + k + 1) * dof], 0))
                .collect();
            Near::new(sides)
        })
    }

    /// The unscaled bound at `q` in contact `c`, if below `limit` (`limit` otherwise, when
    /// that is one of the caps).
    fn raw(&self, c: usize, q: &[f64], limit: f64) -> f64 {
        let (near, cap) = if c == self.start_contact {
            (&self.start, self.start_cap)
        } else {
            (self.near(c), self.cap)
        };
        if limit >= cap {
            return near.below(q, cap).unwrap_or(cap);
        }
        near.below(q, limit)
            .unwrap_or_else(|| near.below(q, cap).unwrap_or(cap))
    }

    /// The bound of transition `t`'s side `s`.
    pub(crate) fn side(&self, t: u32, s: u8) -> f64 {
        let t = t as usize;
        if t >= self.built {
            return SCALE * self.docking[t - self.built][s as usize];
        }
        let layout = self.source.layout();
        let b = self.source.at(layout.pos[2 * t + s as usize] as usize);
        SCALE * b.min(self.cap)
    }

    /// The bound at `q` in contact `c`.
    pub(crate) fn at(&self, c: usize, q: &[f64]) -> f64 {
        SCALE * self.raw(c, q, f64::INFINITY)
    }

    /// The bound of node `n` (at `q`) in contact `c`, cached. `above`: a value known to
    /// exceed it (a neighbour's bound plus the distance to it, the bounds being consistent),
    /// or infinity; it only prunes, the answer is the same.
    pub(crate) fn node(&mut self, c: usize, n: usize, q: &[f64], above: f64) -> f64 {
        let limit = if above.is_finite() {
            widen(above / SCALE)
        } else {
            above
        };
        let raw = self.raw_node(c, n, q, limit);
        // The cache may hold a bound made before the cap was known.
        SCALE
            * if c == self.start_contact {
                raw
            } else {
                raw.min(self.cap)
            }
    }

    /// Caches `raw` as the unscaled bound of node `n` in contact `c`.
    fn cache_raw(&mut self, c: usize, n: usize, raw: f64) {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        self.cache[c][n] = raw;
    }

    /// The unscaled bound of node `n` (at `q`) in contact `c`, if below `limit` (as
    /// [`Bounds::raw`]), cached.
    fn raw_node(&mut self, c: usize, n: usize, q: &[f64], limit: f64) -> f64 {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        if self.cache[c][n].is_nan() {
            self.cache[c][n] = match self.hops() {
                Some(hops) if c != self.start_contact && n < hops.nodes() => {
                    self.reached(hops, c, n, q, limit)
                }
                _ => self.raw(c, q, limit),
            };
        }
        self.cache[c][n]
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::space::joint_distance;
    use mopl_core::{Iso3, ObjectPose, Rng};
    use proptest::prelude::*;
    use rand::{RngExt, SeedableRng};

    use super::super::contact::ContactState;
    use super::super::hops::untangle;
    use super::super::roadmap::Sizes;
    use super::*;

    const C_T: f64 = 0.7;

    /// A random roadmap of `contacts` contacts (placements and grasps alternating) in 2-D
    /// joint space, the last contact a start placement joined by the last `docking`
    /// transitions; no nodes (the bounds need none).
    fn instance(seed: u64) -> (Roadmap, Vec<bool>, usize) {
        instance_with(seed, 0)
    }

    /// As [`instance`], with a shared roadmap of `nodes` nodes (random edges) to which every
    /// transition side links a few.
    fn instance_with(seed: u64, nodes: usize) -> (Roadmap, Vec<bool>, usize) {
        let mut rng = Rng::seed_from_u64(seed);
        let contacts = rng.random_range(2..7usize) * 2;
        let state = |c: usize| {
            if c % 2 == 0 {
                ContactState::Placed {
                    pose: ObjectPose::new(c as f64, 0.0, 0.0, 0.0),
                    support: 0,
                }
            } else {
                ContactState::Held {
                    grasp: mopl_core::Grasp(Iso3::identity()),
                }
            }
        };
        let point = |rng: &mut Rng| vec![rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let transition = |rng: &mut Rng, a: usize, b: usize| {
            let q = point(rng);
            // Retreats near the transition, sometimes none.
            let via = [0, 1].map(|_| {
                if rng.random_bool(0.2) {
                    q.clone()
                } else {
                    q.iter().map(|x| x + rng.random_range(-0.2..0.2)).collect()
                }
            });
            Transition {
                q,
                contacts: [a as u32, b as u32],
                via,
                links: [Vec::new(), Vec::new()],
            }
        };
        let mut transitions = Vec::new();
        for _ in 0..rng.random_range(0..25) {
            let a = 2 * rng.random_range(0..contacts / 2);
            let b = 2 * rng.random_range(0..contacts / 2) + 1;
            transitions.push(transition(&mut rng, a, b));
        }
        let built = transitions.len();
        // With a roadmap, half the instances have no docking: the caps are then infinite and
        // every bound is the roadmap's own.
        let docking = if nodes > 0 && rng.random_bool(0.5) {
            0
        } else {
            rng.random_range(0..6)
        };
        for _ in 0..docking {
            let b = 2 * rng.random_range(0..contacts / 2) + 1;
            transitions.push(transition(&mut rng, contacts, b));
        }
        let mut goal: Vec<bool> = (0..=contacts)
            .map(|c| c % 2 == 0 && c < contacts && rng.random_bool(0.3))
            .collect();
        if rng.random_bool(0.1) {
            goal[contacts] = true;
        }
        let points: Vec<Vec<f64>> = (0..nodes).map(|_| point(&mut rng)).collect();
        let mut neighbours = vec![Vec::new(); nodes];
        for a in 0..nodes {
            for b in a + 1..nodes {
                if rng.random_bool(0.3) {
                    neighbours[a].push(b as u32);
                    neighbours[b].push(a as u32);
                }
            }
        }
        if nodes > 0 {
            for tr in &mut transitions {
                for links in &mut tr.links {
                    let k = rng.random_range(0..4usize);
                    *links = (0..k).map(|_| rng.random_range(0..nodes as u32)).collect();
                    links.sort_unstable();
                    links.dedup();
                }
            }
        }
        let roadmap = Roadmap {
            scene: String::new(),
            seed,
            sizes: Sizes::sweep(1),
            retreat: 0.0,
            nodes: points,
            neighbours,
            contacts: (0..=contacts).map(state).collect(),
            valid: vec![Vec::new(); contacts + 1],
            transitions,
            derived: Default::default(),
        };
        (roadmap, goal, built)
    }

    /// The relaxed graph's exact costs to the goal: Bellman–Ford over every side, each joined
    /// straight to its contact's others and across its change of contact.
    fn exact(roadmap: &Roadmap, goal: &[bool], transitions: usize) -> Vec<f64> {
        let trs = &roadmap.transitions[..transitions];
        let contact = |i: usize| trs[i / 2].contacts[i % 2] as usize;
        let via = |i: usize| &trs[i / 2].via[i % 2];
        let mut d: Vec<f64> = (0..2 * trs.len())
            .map(|i| if goal[contact(i)] { 0.0 } else { f64::INFINITY })
            .collect();
        loop {
            let mut changed = false;
            for i in 0..d.len() {
                let mut best = d[i];
                best = best.min(d[i ^ 1] + C_T + trs[i / 2].inner());
                for j in (0..d.len()).filter(|&j| contact(j) == contact(i)) {
                    best = best.min(d[j] + joint_distance(via(i), via(j)));
                }
                if best < d[i] - 1e-12 {
                    (d[i], changed) = (best, true);
                }
            }
            if !changed {
                return d;
            }
        }
    }

    /// Prepares the roadmap as it was before its query added the start contact and the
    /// docking transitions (the table is shared by clones): the table then fits it.
    fn prepare_without_the_query(roadmap: &Roadmap, built: usize) {
        let mut before = roadmap.clone();
        before.transitions.truncate(built);
        before.contacts.pop();
        before.valid.pop();
        before.prepare(C_T);
        assert!(roadmap.goalward().is_some());
    }

    fn close(a: f64, b: f64) -> bool {
        (a.is_infinite() && b.is_infinite()) || (a - b).abs() <= 1e-6 * (1.0 + b.abs())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// The Dijkstra finds the exact costs; the table's rows, least over the goal
        /// placements, find them too (rounded down, within a hair).
        #[test]
        fn the_table_and_the_dijkstra_find_the_exact_costs(seed in any::<u64>()) {
            let (mut roadmap, goal, built) = instance(seed);
            roadmap.transitions.truncate(built);
            roadmap.contacts.pop();
            let n = roadmap.contacts.len();
            let want = exact(&roadmap, &goal, built);
            let layout = Layout::new(&roadmap.transitions, n, C_T);
            let costs = layout.costs(&goal[..n], true);
            let table = Goalward::new(&roadmap, C_T);
            let rows = (0..n).filter(|&c| goal[c]).map(|c| table.row[c].unwrap() as usize).collect();
            let source = Source::Table(&table, rows);
            for (i, &w) in want.iter().enumerate() {
                let p = layout.pos[i] as usize;
                prop_assert!(close(costs[p], w), "side {i}: {} against {w}", costs[p]);
                let t = source.at(p);
                prop_assert!(t <= w && close(t, w), "side {i}: table {t}, exact {w}");
            }
        }

        /// A query's bounds, with its start contact and docking transitions, from the table or
        /// from its own Dijkstra: never above the exact relaxed costs, and consistent along
        /// every edge of the relaxed graph (straight within a contact, across a change of
        /// contact), at the sides and at points in the contacts.
        #[test]
        fn query_bounds_are_admissible_and_consistent(seed in any::<u64>(), table in any::<bool>()) {
            let (roadmap, goal, built) = instance(seed);
            let all = roadmap.transitions.len();
            let want = exact(&roadmap, &goal, all);
            prepare_without_the_query(&roadmap, built);
            let bounds = Bounds::new(&roadmap, table.then(|| roadmap.goalward()).flatten(), &goal, built, C_T);
            let trs = &roadmap.transitions;
            let contact = |i: usize| trs[i / 2].contacts[i % 2] as usize;
            let via = |i: usize| trs[i / 2].via[i % 2].as_slice();
            // The bounds as the search sees them: 0 in goal contacts.
            let h = |i: usize| if goal[contact(i)] { 0.0 } else { bounds.side((i / 2) as u32, (i % 2) as u8) };
            // The table's rows are `f32`s.
            let slack = |x: f64| 1e-6 * (1.0 + x.abs());
            for i in 0..2 * all {
                prop_assert!(h(i) <= want[i] + slack(want[i]), "side {i}: {} above {}", h(i), want[i]);
                let across = C_T + trs[i / 2].inner() + h(i ^ 1);
                prop_assert!(h(i) <= across + slack(across), "side {i} across: {} > {across}", h(i));
                for j in (0..2 * all).filter(|&j| contact(j) == contact(i)) {
                    let straight = joint_distance(via(i), via(j)) + h(j);
                    prop_assert!(h(i) <= straight + slack(straight), "sides {i}, {j}: {} > {straight} (built {built})", h(i));
                }
            }
            let mut rng = Rng::seed_from_u64(seed ^ 1);
            for c in (0..roadmap.contacts.len()).filter(|&c| !goal[c]) {
                let q = vec![rng.random_range(-1.2..1.2), rng.random_range(-1.2..1.2)];
                let at = bounds.at(c, &q);
                let mut truth = f64::INFINITY;
                for j in (0..2 * all).filter(|&j| contact(j) == c) {
                    let d = joint_distance(&q, via(j));
                    truth = truth.min(d + want[j]);
                    prop_assert!(at <= d + h(j) + slack(d + h(j)), "point in {c} against side {j}");
                    prop_assert!(h(j) <= d + at + slack(d + at), "side {j} against point in {c}");
                }
                prop_assert!(at <= truth + slack(truth), "point in {c}: {at} above {truth}");
            }
        }

        /// With a shared roadmap, the bounds over its paths: never above the exact costs of
        /// the relaxed graph (every node in every contact, the roadmap's edges, the links and
        /// the changes of contact, collisions ignored), consistent along its every edge
        /// (within the `f32` tables' rounding), and a node's bound the same whatever the hint.
        #[test]
        fn bounds_over_the_roadmap_are_admissible_and_consistent(seed in any::<u64>()) {
            let (mut roadmap, goal, built) = instance_with(seed, 1 + (seed % 9) as usize);
            prepare_without_the_query(&roadmap, built);
            prop_assert!(roadmap.goalward().is_some_and(|t| t.hops.is_some()));
            // As a query does with its docking transitions.
            let before = roadmap.clone();
            let mut docking = roadmap.transitions.split_off(built);
            let hops = before.goalward().and_then(Goalward::hops);
            let built_contacts = before.contacts.len() - 1;
            untangle(&before.nodes, &before.neighbours, hops, built_contacts, &mut docking);
            roadmap.transitions.extend(docking);
            let table = roadmap.goalward();
            let mut bounds = Bounds::new(&roadmap, table, &goal, built, C_T);
            let mut hinted = Bounds::new(&roadmap, table, &goal, built, C_T);
            let trs = &roadmap.transitions;
            let (nc, nn, ns) = (roadmap.contacts.len(), roadmap.len(), 2 * trs.len());
            // Vertices: the sides, then node n of contact c at ns + c * nn + n.
            let node = |c: usize, n: usize| ns + c * nn + n;
            let mut edges: Vec<(usize, usize, f64)> = Vec::new();
            for (t, tr) in trs.iter().enumerate() {
                edges.push((2 * t, 2 * t + 1, C_T + tr.inner()));
                for s in 0..2 {
                    for &m in &tr.links[s] {
                        let d = joint_distance(&tr.via[s], &roadmap.nodes[m as usize]);
                        edges.push((2 * t + s, node(tr.contacts[s] as usize, m as usize), d));
                    }
                }
            }
            for c in 0..nc {
                for a in 0..nn {
                    for &b in &roadmap.neighbours[a] {
                        let d = joint_distance(&roadmap.nodes[a], &roadmap.nodes[b as usize]);
                        edges.push((node(c, a), node(c, b as usize), d));
                    }
                }
            }
            let contact = |v: usize| if v < ns { trs[v / 2].contacts[v % 2] as usize } else { (v - ns) / nn };
            let mut exact: Vec<f64> = (0..ns + nc * nn)
                .map(|v| if goal[contact(v)] { 0.0 } else { f64::INFINITY })
                .collect();
            loop {
                let mut changed = false;
                for &(a, b, w) in &edges {
                    for (x, y) in [(a, b), (b, a)] {
                        if exact[y] + w < exact[x] - 1e-12 {
                            (exact[x], changed) = (exact[y] + w, true);
                        }
                    }
                }
                if !changed {
                    break;
                }
            }
            let h: Vec<f64> = (0..ns + nc * nn)
                .map(|v| {
                    if goal[contact(v)] {
                        0.0
                    } else if v < ns {
                        bounds.side((v / 2) as u32, (v % 2) as u8)
                    } else {
                        let n = (v - ns) % nn;
                        bounds.node(contact(v), n, &roadmap.nodes[n], f64::INFINITY)
                    }
                })
                .collect();
            let slack = |x: f64| 1e-6 * (1.0 + x.abs());
            for v in 0..h.len() {
                prop_assert!(h[v] <= exact[v] + slack(exact[v]), "vertex {v}: {} above {}", h[v], exact[v]);
            }
            for &(a, b, w) in &edges {
                for (x, y) in [(a, b), (b, a)] {
                    prop_assert!(h[x] <= w + h[y] + slack(w + h[y]), "edge {x} to {y}: {} > {w} + {} (sides {ns}, built {built}, contacts {nc}, start {}, exact {} {})", h[x], h[y], contact(x).max(contact(y)), exact[x], exact[y]);
                    if y >= ns && !goal[contact(y)] && h[x].is_finite() {
                        let n = (y - ns) % nn;
                        let got = hinted.node(contact(y), n, &roadmap.nodes[n], h[x] + w);
                        prop_assert!(got == h[y], "node {y} hinted: {got} against {}", h[y]);
                    }
                }
            }
        }
    }
}
