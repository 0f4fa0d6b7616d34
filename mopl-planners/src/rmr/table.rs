//! RMR*'s per-roadmap table of lower bounds: the transition sides grouped by mode
//! ([`Layout`]), the least ways between the sides of one mode over the shared roadmap
//! ([`Inner`]), and [`Goalward`], per placement, every side's least cost to reach it (a
//! Dijkstra per placement, once per roadmap). The bounds do not depend on the start, only on
//! which placements are goals, so one table serves every query of a roadmap.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use mopl_core::space::joint_distance;
use rayon::prelude::*;

use super::lengths::{PathLengths, f32_below};
use super::roadmap::{Roadmap, Transition};

/// The transition sides grouped by mode, with what every Dijkstra over them shares.
pub(crate) struct Layout {
    pub(super) dof: usize,
    /// Per mode, where its sides start in the mode-major order (one more at the end).
    pub(super) offsets: Vec<usize>,
    /// Per position, its side (2t + s).
    pub(super) ids: Vec<u32>,
    /// Per position, its configuration (`dof` values).
    pub(super) qs: Vec<f64>,
    /// Per mode, its sides' configurations by joint (joint 0 of every side, then joint 1):
    /// the Dijkstra measures one side's distance to all others of its mode, a loop the
    /// compiler vectorises this way. Mode c's are `dof * offsets[c]..dof * offsets[c + 1]`.
    columns: Vec<f64>,
    /// Per side 2t + s, its position.
    pub(super) pos: Vec<u32>,
    /// Per transition, what a change of mode through it costs: C_t and the retreats.
    pub(super) switch: Vec<f64>,
    /// With the shared roadmap's path lengths: per mode, the least length of a way between
    /// each two of its sides, in place of the straight line ([`Inner`]).
    inner: Option<Inner>,
}

/// Per mode, the least length of a way from each of its sides to each other within the
/// mode: joins and ways over the shared roadmap ([`PathLengths`]), through other sides or not
/// (sides join nothing else in a mode). At least the straight line, and much longer where
/// the roadmap winds; a metric, so as with straight lines only the sides whose changes of
/// mode set their bounds need relax their mode.
struct Inner {
    /// Per mode, where its square of lengths starts (row by row, positions in the mode).
    offsets: Vec<usize>,
    /// The lengths, rounded to `f32`.
    lengths: Vec<f32>,
}

impl Inner {
    /// The lengths of `layout`'s modes, each side's joins given per position (`joins(p)`:
    /// node and length).
    fn new<'l>(
        layout: &Layout,
        paths: &PathLengths,
        joins: impl Fn(usize) -> &'l [(u32, f32)] + Sync,
    ) -> Inner {
        let modes = layout.modes();
        let mut offsets = vec![0];
        for c in 0..modes {
            let k = layout.range(c).len();
            offsets.push(offsets[c] + k * k);
        }
        let lengths = (0..modes)
            .into_par_iter()
            .flat_map_iter(|c| {
                let r = layout.range(c);
                let k = r.len();
                let mut out = vec![f32::INFINITY; k * k];
                // From one side to every node: its joins, then the roadmap.
                let mut reach = vec![f32::INFINITY; paths.nodes()];
                for (i, p) in r.clone().enumerate() {
                    reach.fill(f32::INFINITY);
                    for &(m, l) in joins(p) {
                        for (x, &h) in reach.iter_mut().zip(paths.from(m as usize)) {
                            // A compare and select (`f32::min` keeps the loop from vectorising).
                            let v = h + l;
                            *x = if v < *x { v } else { *x };
                        }
                    }
                    for (j, p2) in r.clone().enumerate() {
                        out[i * k + j] = joins(p2)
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
    /// The layout of `transitions` between `modes` modes.
    pub(crate) fn new(transitions: &[Transition], modes: usize, transition_cost: f64) -> Layout {
        let dof = transitions.first().map_or(0, |t| t.q.len());
        let mut count = vec![0usize; modes + 1];
        for tr in transitions {
            for &c in &tr.modes {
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
                let c = tr.modes[s] as usize;
                let p = fill[c];
                fill[c] += 1;
                ids[p] = (2 * t + s) as u32;
                pos[2 * t + s] = p as u32;
                qs[p * dof..(p + 1) * dof].copy_from_slice(&tr.retreats[s]);
            }
        }
        let mut columns = vec![0.0; sides * dof];
        for c in 0..modes {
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

    pub(super) fn sides(&self) -> usize {
        self.ids.len()
    }

    pub(super) fn modes(&self) -> usize {
        self.offsets.len() - 1
    }

    pub(super) fn range(&self, c: usize) -> std::ops::Range<usize> {
        self.offsets[c]..self.offsets[c + 1]
    }

    /// Squared distances from position `p` of mode `c` to every side of `c`, into `out`.
    pub(super) fn squared_distances(&self, c: usize, p: usize, out: &mut Vec<f64>) {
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

    /// Relaxes mode `c` (its bounds `bound`) from `sources` (bound, place in the mode),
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
                // Improved within the mode since.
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

    /// Every side's least cost to reach a mode of `goal` (0 in them), per position:
    /// Dijkstra over the sides, in windows as wide as the cheapest change of mode
    /// (Δ-stepping). Only the sides whose bounds their changes of mode set enter the heap:
    /// by the triangle inequality only they can improve their mode's others. A side
    /// improved within its mode passes its bound on through its change of mode, which
    /// costs at least Δ: the sources of a window are all known when it starts, and its
    /// modes are relaxed each by its sources in order (in parallel when `parallel`).
    pub(crate) fn costs(&self, goal: &[bool], parallel: bool) -> Vec<f64> {
        let modes = self.modes();
        let mut bound = vec![f64::INFINITY; self.sides()];
        for c in (0..modes).filter(|&c| goal[c]) {
            bound[self.range(c)].fill(0.0);
        }
        let delta = self.switch.iter().copied().fold(f64::INFINITY, f64::min);
        let mode_of: Vec<u32> = (0..modes)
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
            if goal[mode_of[p] as usize] {
                across(self.ids[p] as usize, 0.0, &mut bound, &mut heap);
            }
        }
        // Per mode, the window's sources (bound, place in the mode).
        let mut window: Vec<Vec<(f64, u32)>> = vec![Vec::new(); modes];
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
                let c = mode_of[p as usize] as usize;
                if !goal[c] && v <= bound[p as usize] {
                    if window[c].is_empty() {
                        busy.push(c);
                    }
                    window[c].push((v, p - self.offsets[c] as u32));
                }
            }
            busy.sort_unstable();
            let improved: Vec<Vec<(u32, f64)>> = {
                // The busy modes' bounds, split off the whole.
                let mut jobs = Vec::with_capacity(busy.len());
                let (mut rest, mut at) = (&mut bound[..], 0);
                let mut sources = window.iter_mut().enumerate();
                for &c in &busy {
                    let r = self.range(c);
                    let (_, tail) = rest.split_at_mut(r.start - at);
                    let (mine, tail) = tail.split_at_mut(r.len());
                    (rest, at) = (tail, r.end);
                    let list = sources.find(|(k, _)| *k == c).map(|(_, w)| w);
                    jobs.push((c, mine, list.expect("a busy mode has sources")));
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
    /// The roadmap's modes when built.
    modes: usize,
    pub(super) layout: Layout,
    /// Per mode, its row (placements only).
    pub(super) row: Vec<Option<u32>>,
    /// Row r: every position's cost to reach the r-th placement, rounded down to `f32` (half
    /// the memory; a lower bound stays one).
    pub(super) rows: Vec<f32>,
    /// The shared roadmap's path lengths, when not too large ([`PathLengths`]), and per position
    /// its side's joins with their lengths rounded down: `join_start[p]..join_start[p + 1]`
    /// in `joins`.
    pub(super) lengths: Option<PathLengths>,
    join_start: Vec<u32>,
    joins: Vec<(u32, f32)>,
}

impl Goalward {
    /// The table of `roadmap` for changes of mode costing `transition_cost`.
    pub(crate) fn new(roadmap: &Roadmap, transition_cost: f64) -> Goalward {
        let modes = roadmap.modes.len();
        let mut layout = Layout::new(&roadmap.transitions, modes, transition_cost);
        let placements: Vec<usize> = (0..modes)
            .filter(|&c| roadmap.modes[c].is_placed())
            .collect();
        let mut row = vec![None; modes];
        for (r, &c) in placements.iter().enumerate() {
            row[c] = Some(r as u32);
        }
        let lengths = PathLengths::new(&roadmap.nodes, &roadmap.neighbours).filter(|_| {
            let n = roadmap.len() as u32;
            roadmap
                .transitions
                .iter()
                .flat_map(|t| t.joins.iter().flatten())
                .all(|&m| m < n)
        });
        let (mut join_start, mut joins) = (vec![0], Vec::new());
        if let Some(lengths) = &lengths {
            for &id in &layout.ids {
                let (t, s) = (id as usize / 2, id as usize % 2);
                let tr = &roadmap.transitions[t];
                joins.extend(tr.joins[s].iter().map(|&m| {
                    let l = joint_distance(&tr.retreats[s], &roadmap.nodes[m as usize]);
                    (m, f32_below(l))
                }));
                join_start.push(joins.len() as u32);
            }
            let of = |p: usize| &joins[join_start[p] as usize..join_start[p + 1] as usize];
            layout.inner = Some(Inner::new(&layout, lengths, of));
        }
        let rows: Vec<f32> = placements
            .par_iter()
            .flat_map_iter(|&p| {
                let mut goal = vec![false; modes];
                goal[p] = true;
                layout
                    .costs(&goal, false)
                    .into_iter()
                    .map(f32_below)
                    .collect::<Vec<_>>()
            })
            .collect();
        // The lengths within modes served the rows alone (the largest part, 4 bytes per
        // pair of sides of a mode).
        layout.inner = None;
        Goalward {
            transition_cost,
            modes,
            layout,
            row,
            rows,
            lengths,
            join_start,
            joins,
        }
    }

    /// Was it built for a roadmap of `modes` modes and `transitions` transitions, with
    /// this transition cost?
    pub(crate) fn fits(&self, modes: usize, transitions: usize, transition_cost: f64) -> bool {
        self.modes == modes
            && self.layout.sides() == 2 * transitions
            && self.transition_cost.to_bits() == transition_cost.to_bits()
    }

    /// The shared roadmap's path lengths, if made.
    pub(crate) fn lengths(&self) -> Option<&PathLengths> {
        self.lengths.as_ref()
    }

    /// The joins of the side at position `p`, with their lengths (with [`PathLengths`] only).
    pub(super) fn joins(&self, p: usize) -> &[(u32, f32)] {
        &self.joins[self.join_start[p] as usize..self.join_start[p + 1] as usize]
    }

    /// The shortest way from the node whose [`PathLengths`] row is `row` to the side at position
    /// `p`: over the roadmap to one of its joins, then the join.
    pub(super) fn through(&self, p: usize, row: &[f32]) -> f64 {
        self.joins(p)
            .iter()
            .map(|&(m, l)| f64::from(row[m as usize]) + f64::from(l))
            .fold(f64::INFINITY, f64::min)
    }

    /// Its memory, in bytes (the rows, the path lengths and the joins; the layout is as large
    /// as the transitions' retreats).
    pub(crate) fn bytes(&self) -> usize {
        4 * self.rows.len()
            + 16 * self.layout.qs.len()
            + self.lengths.as_ref().map_or(0, PathLengths::bytes)
            + 4 * self.join_start.len()
            + 8 * self.joins.len()
    }
}
