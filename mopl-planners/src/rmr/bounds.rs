//! RMR*'s search heuristic: lower bounds of the cost to the goal over the roadmap's transitions
//! alone, collisions ignored. Within a contact any two of its transitions are joined straight
//! (the joint distance between their retreats there), a change of contact costs C_t plus the
//! retreats on either side; a vertex's bound is the cheapest
//! straight way to one of its contact's transitions plus that transition's bound. Admissible
//! and consistent (the joint distance obeys the triangle inequality and every motion is at
//! least as long as the straight line).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::roadmap::Transition;

/// One contact's transition sides, stored flat for the inner loops.
#[derive(Default)]
struct Sides {
    /// Dense side indices, 2t + s.
    ids: Vec<u32>,
    /// Their configurations, `dof` values each.
    qs: Vec<f64>,
    /// Their bounds.
    bound: Vec<f64>,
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
            }
        }
        // Per side: was its bound reached by its change of contact (or is it a source)? By the
        // triangle inequality only such sides can improve their contact's others.
        let mut switched = vec![true; at.len()];
        // Bounds are never negative, so their bit patterns order as they do.
        let mut heap: BinaryHeap<Reverse<(u64, u32)>> = at
            .iter()
            .enumerate()
            .filter(|(_, (c, _))| goal[*c as usize])
            .map(|(i, _)| Reverse((0f64.to_bits(), i as u32)))
            .collect();
        while let Some(Reverse((bits, i))) = heap.pop() {
            let v = f64::from_bits(bits);
            let (c, p) = at[i as usize];
            if v > contacts[c as usize].bound[p as usize] {
                continue;
            }
            // The change of contact, from one side's retreat to the other's.
            let j = i ^ 1;
            let (cj, pj) = at[j as usize];
            let other = &mut contacts[cj as usize].bound[pj as usize];
            let w = v + switch[i as usize / 2];
            if w < *other {
                *other = w;
                switched[j as usize] = true;
                heap.push(Reverse((w.to_bits(), j)));
            }
            if goal[c as usize] || !switched[i as usize] {
                continue;
            }
            let Sides { ids, qs, bound } = &mut contacts[c as usize];
            let q = &qs[p as usize * dof..(p as usize + 1) * dof];
            for (k, b) in bound.iter_mut().enumerate() {
                if *b <= v {
                    continue;
                }
                if let Some(d) = within(q, &qs[k * dof..(k + 1) * dof], *b - v) {
                    *b = v + d;
                    let id = ids[k];
                    switched[id as usize] = false;
                    heap.push(Reverse(((v + d).to_bits(), id)));
                }
            }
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
    /// that transition's bound (infinite when none leads to the goal).
    pub(crate) fn at(&self, c: usize, q: &[f64]) -> f64 {
        let sides = &self.contacts[c];
        let mut best = f64::INFINITY;
        for (k, &b) in sides.bound.iter().enumerate() {
            if b >= best {
                continue;
            }
            let qs = &sides.qs[k * self.dof..(k + 1) * self.dof];
            if let Some(d) = within(q, qs, best - b) {
                best = b + d;
            }
        }
        best
    }

    /// [`Bounds::at`] of node `n` (at `q`) in contact `c`, cached.
    pub(crate) fn node(&mut self, c: usize, n: usize, q: &[f64]) -> f64 {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        if self.cache[c][n].is_nan() {
            self.cache[c][n] = self.at(c, q);
        }
        self.cache[c][n]
    }
}
