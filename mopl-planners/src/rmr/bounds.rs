//! RMR*'s search heuristic: lower bounds of the cost to the goal, collisions ignored. A change
//! of mode costs C_t plus the retreats on either side; within a mode two transitions are
//! joined by the least way through their joins and the shared roadmap (the table's inner
//! lengths, from the roadmap's [`PathLengths`]), or straight (the joint distance between
//! their retreats) where there is no such table. A node's bound is the least, over its mode's transitions,
//! of the roadmap's way to one of the transition's joins, the join and the transition's bound
//! ([`Bounds::reached`]), or the cheapest straight way plus that bound. Admissible and
//! consistent: every way is at least as long as the table's lengths, which obey the triangle
//! inequality along every edge, as the joint distance does.
//!
//! A query's side bounds are the least over its goal placements in the roadmap's table
//! ([`Goalward`]); its own start mode and its docking transitions are bounded on top
//! ([`Bounds::new`]).

use std::sync::OnceLock;

use mopl_core::space::joint_distance;
use rayon::prelude::*;

use super::lengths::PathLengths;
use super::roadmap::{Roadmap, Transition};
use super::table::{Goalward, Layout};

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

    /// The bounds of mode `c`'s positions.
    fn mode(&self, c: usize) -> Vec<f64> {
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

/// One mode's sides that can lower a bound there (whose bounds their changes of mode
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

/// The bounds of one query: its roadmap's modes, then its start mode (the last) joined by
/// its docking transitions (the last ones) to the roadmap's grasps.
///
/// A path that never enters the start mode costs at least its bound over the roadmap's
/// transitions. One that does pays at least C_t to enter it and then at least H, the cheapest
/// way out of it: a docking transition's change of mode and its grasp side's bound. So
/// every vertex outside the start mode is bounded by the lesser of the two (a constant cap
/// keeps the bounds consistent). In the start mode a vertex's bound is the cheapest
/// straight way to a docking transition, its change of mode and its grasp side's bound,
/// capped by the cheapest change of mode plus the cap, which keeps the changes of mode
/// back out consistent.
pub(crate) struct Bounds<'a> {
    source: Source<'a>,
    nodes: usize,
    /// The roadmap's transitions; the docking transitions come after.
    built: usize,
    start_mode: usize,
    /// Per roadmap mode, its [`Near`] sides, made when first asked for.
    near: Vec<OnceLock<Near>>,
    /// The start mode's.
    start: Near,
    /// Per docking transition: the bounds of its sides.
    docking: Vec<[f64; 2]>,
    /// With the roadmap's [`PathLengths`]: per roadmap mode, every one of its sides, named by
    /// position, made when first asked for ([`Bounds::reached`]).
    reach: Vec<OnceLock<Near>>,
    /// The cap outside the start mode, and inside it.
    cap: f64,
    start_cap: f64,
    /// Per mode and node, the node's bound once asked for (NaN: not yet).
    cache: Vec<Vec<f64>>,
}

impl<'a> Bounds<'a> {
    /// The bounds for `roadmap`, its last mode the start's and its transitions from
    /// `built` on the start's docking ones (`goal`: is a mode a goal placement). From
    /// `table` when it fits, else from a Dijkstra of the query's own.
    pub(crate) fn new(
        roadmap: &Roadmap,
        table: Option<&'a Goalward>,
        goal: &[bool],
        built: usize,
        transition_cost: f64,
    ) -> Bounds<'a> {
        let start_mode = roadmap.modes.len() - 1;
        let built_transitions = &roadmap.transitions[..built];
        let source = match table {
            Some(t) if t.fits(start_mode, built, transition_cost) => {
                let rows = (0..start_mode)
                    .filter(|&c| goal[c])
                    .filter_map(|c| t.row[c].map(|r| r as usize))
                    .collect();
                Source::Table(t, rows)
            }
            _ => {
                let layout = Layout::new(built_transitions, start_mode, transition_cost);
                let costs = layout.costs(&goal[..start_mode], true);
                Source::Direct(layout, costs)
            }
        };
        let mut bounds = Bounds {
            source,
            nodes: roadmap.len(),
            built,
            start_mode,
            near: (0..start_mode).map(|_| OnceLock::new()).collect(),
            start: Near::new(Vec::new()),
            docking: Vec::new(),
            reach: (0..start_mode).map(|_| OnceLock::new()).collect(),
            cap: f64::INFINITY,
            start_cap: f64::INFINITY,
            cache: (0..goal.len()).map(|_| Vec::new()).collect(),
        };
        // The docking transitions: their grasp sides' bounds over the roadmap (a), then H.
        // With the roadmap's path lengths a grasp side's way on is over one of its joins
        // (their ways between each other no longer than through the side, [`super::lengths::
        // untangle`], so it offers no shortcut the roadmap's bounds miss).
        let docking = &roadmap.transitions[built..];
        let grasp_side = |tr: &Transition| usize::from(tr.modes[0] as usize == start_mode);
        if let Some(lengths) = bounds.lengths() {
            // The bounds of the grasp sides' joins, in parallel, then cached: the search meets
            // the same nodes.
            let mut joins: Vec<(u32, u32)> = docking
                .iter()
                .flat_map(|tr| {
                    let g = grasp_side(tr);
                    tr.joins[g].iter().map(move |&m| (tr.modes[g], m))
                })
                .collect();
            joins.sort_unstable();
            joins.dedup();
            let found: Vec<f64> = joins
                .par_iter()
                .map(|&(c, m)| {
                    let q = &roadmap.nodes[m as usize];
                    bounds.reached(lengths, c as usize, m as usize, q, f64::INFINITY)
                })
                .collect();
            for (&(c, m), b) in joins.iter().zip(found) {
                bounds.cache_raw(c as usize, m as usize, b);
            }
        }
        let mut exits: Vec<(f64, f64)> = Vec::with_capacity(docking.len());
        for tr in docking {
            let g = grasp_side(tr);
            let c = tr.modes[g] as usize;
            let mut a = bounds.raw(c, &tr.retreats[g], f64::INFINITY);
            if bounds.lengths().is_some() {
                let mut over = f64::INFINITY;
                for &m in &tr.joins[g] {
                    let q = &roadmap.nodes[m as usize];
                    let b = bounds.raw_node(c, m as usize, q, f64::INFINITY);
                    over = over.min(joint_distance(&tr.retreats[g], q) + b);
                }
                a = a.max(over);
            }
            let switch = transition_cost + tr.inner();
            exits.push((a, switch + a));
        }
        let h = if goal[start_mode] {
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
                .map(|(tr, e)| (e.1, tr.retreats[1 - grasp_side(tr)].as_slice(), 0))
                .collect(),
        );
        bounds.docking = docking
            .iter()
            .zip(&exits)
            .map(|(tr, e)| {
                let g = grasp_side(tr);
                let inside = bounds
                    .start
                    .below(&tr.retreats[1 - g], bounds.start_cap)
                    .unwrap_or(bounds.start_cap);
                let mut b = [0.0; 2];
                (b[g], b[1 - g]) = (e.0.min(bounds.cap), inside);
                b
            })
            .collect();
        bounds
    }

    /// The roadmap's path lengths, if its table has them.
    fn lengths(&self) -> Option<&'a PathLengths> {
        match &self.source {
            Source::Table(t, _) => t.lengths.as_ref(),
            Source::Direct(..) => None,
        }
    }

    /// Every side of roadmap mode `c`, named by position (with [`PathLengths`] only).
    fn reach(&self, c: usize) -> &Near {
        self.reach[c].get_or_init(|| {
            let layout = self.source.layout();
            let (r, dof) = (layout.range(c), layout.dof);
            let bound = self.source.mode(c);
            let sides = r
                .zip(bound)
                .map(|(p, b)| (b, &layout.qs[p * dof..(p + 1) * dof], p as u32))
                .collect();
            Near::new(sides)
        })
    }

    /// The unscaled bound of node `n` at `q` in roadmap mode `c` over the roadmap's paths,
    /// if below `limit` (as [`Bounds::raw`]): the least over the mode's sides of the way
    /// over the roadmap to one of the side's joins, the join, and the side's bound. The first
    /// side a way from the node reaches is one of them, whatever it does after, so the least
    /// is a bound; and it is consistent, the roadmap's lengths obeying the triangle
    /// inequality along its edges.
    fn reached(&self, lengths: &PathLengths, c: usize, n: usize, q: &[f64], limit: f64) -> f64 {
        let Source::Table(t, _) = &self.source else {
            unreachable!("path lengths come with the table");
        };
        let (sides, row) = (self.reach(c), lengths.from(n));
        // The straight way is a bound too, and keeps the rounded lengths from undercutting it.
        let way = |p: u32, b: f64, straight: f64| straight.max(t.through(p as usize, row) + b);
        let below = |l: f64| sides.below_by(q, l, way);
        if limit >= self.cap {
            return below(self.cap).unwrap_or(self.cap);
        }
        below(limit).unwrap_or_else(|| below(self.cap).unwrap_or(self.cap))
    }

    /// Mode `c`'s [`Near`] sides (a roadmap mode): those whose bound is their change of
    /// mode's (within a hair, for the table's rounding).
    fn near(&self, c: usize) -> &Near {
        self.near[c].get_or_init(|| {
            let layout = self.source.layout();
            let bound = self.source.mode(c);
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

    /// The unscaled bound at `q` in mode `c`, if below `limit` (`limit` otherwise, when
    /// that is one of the caps).
    fn raw(&self, c: usize, q: &[f64], limit: f64) -> f64 {
        let (near, cap) = if c == self.start_mode {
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

    /// The bound at `q` in mode `c`.
    pub(crate) fn at(&self, c: usize, q: &[f64]) -> f64 {
        SCALE * self.raw(c, q, f64::INFINITY)
    }

    /// The bound of node `n` (at `q`) in mode `c`, cached. `above`: a value known to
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
            * if c == self.start_mode {
                raw
            } else {
                raw.min(self.cap)
            }
    }

    /// Caches `raw` as the unscaled bound of node `n` in mode `c`.
    fn cache_raw(&mut self, c: usize, n: usize, raw: f64) {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        self.cache[c][n] = raw;
    }

    /// The unscaled bound of node `n` (at `q`) in mode `c`, if below `limit` (as
    /// [`Bounds::raw`]), cached.
    fn raw_node(&mut self, c: usize, n: usize, q: &[f64], limit: f64) -> f64 {
        if self.cache[c].is_empty() {
            self.cache[c] = vec![f64::NAN; self.nodes];
        }
        if self.cache[c][n].is_nan() {
            self.cache[c][n] = match self.lengths() {
                Some(lengths) if c != self.start_mode && n < lengths.nodes() => {
                    self.reached(lengths, c, n, q, limit)
                }
                _ => self.raw(c, q, limit),
            };
        }
        self.cache[c][n]
    }
}

#[cfg(test)]
mod tests;
