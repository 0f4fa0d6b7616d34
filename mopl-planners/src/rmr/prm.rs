//! The shared PRM* of RMR*'s roadmap: the k of k-nearest PRM*, nearest-node scans, the
//! undirected neighbour lists and the edges free without the object, and the bitsets that
//! say which nodes are valid in a mode.

use mopl_core::{Config, Contact, Problem};
use rayon::prelude::*;

use crate::extend::Checker;

/// k of k-nearest PRM* (Karaman and Frazzoli): e (1 + 1/d) ln n, which keeps the roadmap
/// asymptotically optimal.
pub fn prm_star_k(n: usize, dof: usize) -> usize {
    if n < 2 {
        return 0;
    }
    let k = std::f64::consts::E * (1.0 + 1.0 / dof as f64) * (n as f64).ln();
    (k.ceil() as usize).min(n - 1)
}

/// Bit `i` of a bitset.
pub fn bit(set: &[u64], i: usize) -> bool {
    set[i / 64] >> (i % 64) & 1 == 1
}

/// The bits as a bitset.
pub(crate) fn pack(bits: &[bool]) -> Vec<u64> {
    bits.chunks(64)
        .map(|w| {
            w.iter()
                .enumerate()
                .fold(0u64, |acc, (b, &on)| acc | (u64::from(on) << b))
        })
        .collect()
}

/// The `k` nodes nearest to `q` (joint-space Euclidean) among those `keep` accepts, nearest
/// first, ties by index; linear scan (the roadmaps are a few thousand nodes, in 6 or more
/// dimensions, where a tree saves little).
pub fn nearest(nodes: &[Vec<f64>], q: &[f64], k: usize, keep: impl Fn(usize) -> bool) -> Vec<u32> {
    Nodes::new(nodes).nearest(q, k, keep)
}

/// Nodes stored flat, `dof` values each, for [`Nodes::nearest`]'s scans.
pub(crate) struct Nodes {
    dof: usize,
    flat: Vec<f64>,
}

impl Nodes {
    /// The nodes, all of one length.
    pub(crate) fn new(nodes: &[Vec<f64>]) -> Nodes {
        Nodes {
            dof: nodes.first().map_or(0, Vec::len),
            flat: nodes.iter().flatten().copied().collect(),
        }
    }

    /// [`nearest`].
    pub(crate) fn nearest(&self, q: &[f64], k: usize, keep: impl Fn(usize) -> bool) -> Vec<u32> {
        // (distance, node, distance squared), nearest first.
        let mut best: Vec<(f64, u32, f64)> = Vec::with_capacity(k + 1);
        if k == 0 || self.dof == 0 {
            return Vec::new();
        }
        // The k-th distance squared: a node farther is dropped before its square root.
        let mut worst = f64::INFINITY;
        for (i, n) in self.flat.chunks_exact(self.dof).enumerate() {
            let s: f64 = n.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum();
            if s > worst || !keep(i) {
                continue;
            }
            let d = s.sqrt();
            if best.len() == k && d >= best[k - 1].0 {
                continue;
            }
            let at = best.partition_point(|(e, ..)| *e <= d);
            best.insert(at, (d, i as u32, s));
            best.truncate(k);
            if best.len() == k {
                worst = best[k - 1].2;
            }
        }
        best.into_iter().map(|(_, i, _)| i).collect()
    }
}

/// The edges of `neighbours` whose motion is free without the object (obstacles, other
/// objects at `objects`, self-collision; a continuous check), so that queries test only the
/// object's pairs on them. Each edge is checked once, from its lower node.
pub(crate) fn free_edges(
    problem: &Problem,
    nodes: &[Vec<f64>],
    neighbours: &[Vec<u32>],
    objects: &[mopl_core::ObjectPose],
) -> Vec<Vec<u32>> {
    let config = |i: usize| Config {
        robot: nodes[i].clone(),
        objects: objects.to_vec(),
    };
    let upper: Vec<Vec<u32>> = (0..nodes.len())
        .into_par_iter()
        .map_init(
            || Checker::new(problem),
            |checker, i| {
                let scope = checker.scope(&Contact::FREE);
                let a = config(i);
                neighbours[i]
                    .iter()
                    .copied()
                    .filter(|&j| {
                        j as usize > i && checker.line_free(&a, &config(j as usize), &scope)
                    })
                    .collect()
            },
        )
        .collect();
    symmetric(&upper)
}

/// The undirected graph of directed adjacency lists: j in i's list puts each in the other's;
/// every list ascending, without repeats.
pub(crate) fn symmetric(lists: &[Vec<u32>]) -> Vec<Vec<u32>> {
    let mut out = vec![Vec::new(); lists.len()];
    for (i, js) in lists.iter().enumerate() {
        for &j in js {
            out[i].push(j);
            out[j as usize].push(i as u32);
        }
    }
    for n in &mut out {
        n.sort_unstable();
        n.dedup();
    }
    out
}
