//! RMR*'s search heuristic: lower bounds of the cost to the goal over the roadmap's transitions
//! alone, collisions ignored. Within a contact any two of its transitions are joined straight
//! (the joint distance between their retreats there), a change of contact costs C_t plus the
//! retreats on either side; a vertex's bound is the cheapest straight way to one of its
//! contact's transitions plus that transition's bound. Admissible and consistent (the joint
//! distance obeys the triangle inequality and every motion is at least as long as the straight
//! line).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rayon::prelude::*;

use super::roadmap::Transition;

/// One contact's transition sides, stored flat for the inner loops.
#[derive(Default)]
struct Sides {
    /// Dense side indices, 2t + s.
    ids: Vec<u32>,
    /// Their configurations, `dof` values each.
    qs: Vec<f64>,
    /// The same by joint: joint j of every side, then joint j + 1. The Dijkstra's relaxation
    /// measures one side's distance to all others, a loop the compiler vectorises this way.
    columns: Vec<f64>,
    /// Their bounds.
    bound: Vec<f64>,
    /// Per side: was its bound its own change of contact's (a source that relaxed the
    /// contact)? The others' came from one of those plus the straight way from it, so no
    /// configuration is nearer to the goal through them: [`Bounds::at`] looks at the sources
    /// alone.
    source: Vec<bool>,
    /// Once built, the sources' bounds, ascending, and their configurations, `dof` each.
    near_bound: Vec<f64>,
    near_qs: Vec<f64>,
}

impl Sides {
    fn len(&self) -> usize {
        self.ids.len()
    }

    fn q(&self, k: usize, dof: usize) -> &[f64] {
        &self.qs[k * dof..(k + 1) * dof]
    }

    /// Fills `columns` from `qs`.
    fn transpose(&mut self, dof: usize) {
        let n = self.len();
        self.columns = vec![0.0; n * dof];
        for k in 0..n {
            for j in 0..dof {
                self.columns[j * n + k] = self.qs[k * dof + j];
            }
        }
    }

    /// Squared distances from side `p` to every side, into `out`.
    fn squared_distances(&self, p: usize, dof: usize, out: &mut Vec<f64>) {
        let n = self.len();
        out.clear();
        out.resize(n, 0.0);
        for j in 0..dof {
            let x = self.qs[p * dof + j];
            for (s, y) in out.iter_mut().zip(&self.columns[j * n..(j + 1) * n]) {
                *s += (x - y) * (x - y);
            }
        }
    }

    /// Relaxes the contact from `sources` (bound, place), taken in ascending order; empties
    /// them. The sides improved, as (side, new bound).
    fn relax(&mut self, sources: &mut Vec<(f64, u32)>, dof: usize) -> Vec<(u32, f64)> {
        sources.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut improved = vec![false; self.len()];
        let mut squared = Vec::new();
        for &(v, p) in sources.iter() {
            // Improved within the contact since.
            if v > self.bound[p as usize] {
                continue;
            }
            self.source[p as usize] = true;
            self.squared_distances(p as usize, dof, &mut squared);
            for (k, (b, &s)) in self.bound.iter_mut().zip(&squared).enumerate() {
                let limit = *b - v;
                if limit > 0.0 && s < limit * limit {
                    *b = v + s.sqrt();
                    improved[k] = true;
                }
            }
        }
        sources.clear();
        (0..self.len())
            .filter(|&k| improved[k])
            .map(|k| (self.ids[k], self.bound[k]))
            .collect()
    }

    /// Lists the sources by ascending bound.
    fn list_sources(&mut self, dof: usize) {
        let mut order: Vec<usize> = (0..self.len()).filter(|&k| self.source[k]).collect();
        order.sort_by(|&a, &b| self.bound[a].total_cmp(&self.bound[b]).then(a.cmp(&b)));
        self.near_bound = order.iter().map(|&k| self.bound[k]).collect();
        self.near_qs = order
            .iter()
            .flat_map(|&k| self.q(k, dof).to_vec())
            .collect();
        self.columns = Vec::new();
    }
}

/// The bounds of one query.
pub(crate) struct Bounds {
    dof: usize,
    nodes: usize,
    contacts: Vec<Sides>,
    /// Per side 2t + s: its contact and its place in that contact's `Sides`.
    at: Vec<(u32, u32)>,
    /// Per contact and node, the node's bound once asked for (NaN: not yet).
    cache: Vec<Vec<f64>>,
}

/// Is the distance from `a` to `b` below `limit`? The distance if so. Stops summing once past
/// the limit.
fn within(a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
    let l2 = limit * limit;
    let mut s = 0.0;
    for (x, y) in a.iter().zip(b) {
        s += (x - y) * (x - y);
        if s >= l2 {
            return None;
        }
    }
    Some(s.sqrt())
}

impl Bounds {
    /// The bounds for `transitions` between `goal.len()` contacts (`goal`: is the contact a goal
    /// placement, bound 0), over a shared roadmap of `nodes` nodes: Dijkstra from the goal
    /// contacts' sides.
    pub(crate) fn new(
        transitions: &[Transition],
        goal: &[bool],
        nodes: usize,
        transition_cost: f64,
    ) -> Bounds {
        let dof = transitions.first().map_or(0, |t| t.q.len());
        let mut contacts: Vec<Sides> = (0..goal.len()).map(|_| Sides::default()).collect();
        // A change of contact through a transition: C_t and the retreats on either side.
        let switch: Vec<f64> = transitions
            .iter()
            .map(|tr| transition_cost + tr.inner())
            .collect();
        let mut at = Vec::with_capacity(2 * transitions.len());
        for (t, tr) in transitions.iter().enumerate() {
            for s in 0..2 {
                let c = tr.contacts[s] as usize;
                let sides = &mut contacts[c];
                at.push((c as u32, sides.ids.len() as u32));
                sides.ids.push((2 * t + s) as u32);
                sides.qs.extend_from_slice(&tr.via[s]);
                sides.bound.push(if goal[c] { 0.0 } else { f64::INFINITY });
                sides.source.push(false);
            }
        }
        for (c, sides) in contacts.iter_mut().enumerate() {
            if !goal[c] {
                sides.transpose(dof);
            }
        }
        // Dijkstra over the sides, in windows as wide as the cheapest change of contact (Δ-
        // stepping). Only the sides whose bounds their changes of contact set (the sources)
        // enter the heap: by the triangle inequality only they can improve their contact's
        // others. A side improved within its contact passes its bound on through its change
        // of contact, which costs at least Δ: the sources of a window are all known when it
        // starts, and its contacts are relaxed in parallel, each by its sources in order.
        let delta = switch.iter().copied().fold(f64::INFINITY, f64::min);
        // Bounds are never negative, so their bit patterns order as they do.
        let mut heap: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
        let across = |i: usize, v: f64, contacts: &mut [Sides], heap: &mut BinaryHeap<_>| {
            let j = i ^ 1;
            let (cj, pj) = at[j];
            let other = &mut contacts[cj as usize].bound[pj as usize];
            let w = v + switch[i / 2];
            if w < *other {
                *other = w;
                heap.push(Reverse((w.to_bits(), j as u32)));
            }
        };
        for i in 0..at.len() {
            if goal[at[i].0 as usize] {
                across(i, 0.0, &mut contacts, &mut heap);
            }
        }
        // Per contact, the window's sources (bound, place).
        let mut window: Vec<Vec<(f64, u32)>> = vec![Vec::new(); contacts.len()];
        while let Some(&Reverse((first, _))) = heap.peek() {
            let end = f64::from_bits(first) + delta;
            while let Some(&Reverse((bits, i))) = heap.peek() {
                let v = f64::from_bits(bits);
                // [first, first + Δ), and at least the first when Δ is 0.
                if v >= end && bits != first {
                    break;
                }
                heap.pop();
                let (c, p) = at[i as usize];
                if !goal[c as usize] && v <= contacts[c as usize].bound[p as usize] {
                    window[c as usize].push((v, p));
                }
            }
            let improved: Vec<Vec<(u32, f64)>> = contacts
                .par_iter_mut()
                .zip(window.par_iter_mut())
                .filter(|(_, sources)| !sources.is_empty())
                .map(|(sides, sources)| sides.relax(sources, dof))
                .collect();
            for (id, b) in improved.into_iter().flatten() {
                across(id as usize, b, &mut contacts, &mut heap);
            }
        }
        for sides in &mut contacts {
            sides.list_sources(dof);
        }
        Bounds {
            dof,
            nodes,
            cache: (0..goal.len()).map(|_| Vec::new()).collect(),
            contacts,
            at,
        }
    }

    /// The bound of transition `t`'s side `s`.
    pub(crate) fn side(&self, t: u32, s: u8) -> f64 {
        let (c, p) = self.at[2 * t as usize + s as usize];
        self.contacts[c as usize].bound[p as usize]
    }

    /// The bound at `q` in contact `c`: the cheapest straight way to one of its transitions plus
    /// that transition's bound (infinite when none leads to the goal). `above`: a value known
    /// to exceed it (a neighbour's bound plus the distance to it, the bounds being consistent),
    /// or infinity; it only prunes, the answer is the same.
    pub(crate) fn at(&self, c: usize, q: &[f64], above: f64) -> f64 {
        let sides = &self.contacts[c];
        let dof = self.dof;
        let mut best = above;
        let mut found = false;
        for (k, &b) in sides.near_bound.iter().enumerate() {
            // Ascending bounds: none after this one does better.
            if b >= best {
                break;
            }
            if let Some(d) = within(q, &sides.near_qs[k * dof..(k + 1) * dof], best - b) {
                (best, found) = (b + d, true);
            }
        }
        if found || above == f64::INFINITY {
            best
        } else {
            self.at(c, q, f64::INFINITY)
        }
    }

    /// [`Bounds::at`] of node `n` (at `q`) in contact `c`, cached.
    pub(crate) fn node(&mut self, c: usize, n: usize, q: &[f64], above: f64) -> f64 {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        if self.cache[c][n].is_nan() {
            self.cache[c][n] = self.at(c, q, above);
        }
        self.cache[c][n]
    }
}
