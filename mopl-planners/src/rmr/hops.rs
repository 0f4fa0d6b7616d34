//! The shared roadmap's all-pairs path lengths (collisions with the object ignored): a lower
//! bound of every way between two nodes inside any one contact, which tightens the search's
//! bounds where the straight line between a node and a transition is far shorter than the
//! roadmap's way there.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use mopl_core::space::joint_distance;
use rayon::prelude::*;

/// The largest roadmap (in nodes) whose table is made: its memory grows with the square
/// (4 bytes per pair, 256 MiB at this size); larger roadmaps keep the straight-line bounds.
pub(crate) const MAX_NODES: usize = 8192;

/// Per pair of nodes, the length of the shortest way between them over the shared roadmap's
/// edges, rounded down to `f32` (infinite when none joins them).
pub(crate) struct Hops {
    nodes: usize,
    lengths: Vec<f32>,
}

/// `x` rounded down to an `f32`.
pub(crate) fn f32_below(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        // Positive and finite here: the next float down.
        f32::from_bits(f.to_bits() - 1)
    } else {
        f
    }
}

impl Hops {
    /// The table of the roadmap of `nodes` and `neighbours` (symmetric), or None when it is
    /// empty, too large or does not hold together: a Dijkstra per node, in parallel (each row the
    /// same whatever the threads).
    pub(crate) fn new(nodes: &[Vec<f64>], neighbours: &[Vec<u32>]) -> Option<Hops> {
        let n = nodes.len();
        if n == 0
            || n > MAX_NODES
            || neighbours.len() != n
            || neighbours.iter().flatten().any(|&m| m as usize >= n)
        {
            return None;
        }
        // The edges as one flat list, with their lengths.
        let mut start = Vec::with_capacity(n + 1);
        let mut edges: Vec<(u32, f64)> = Vec::new();
        start.push(0);
        for (a, list) in neighbours.iter().enumerate() {
            edges.extend(
                list.iter()
                    .map(|&m| (m, joint_distance(&nodes[a], &nodes[m as usize]))),
            );
            start.push(edges.len());
        }
        let lengths = (0..n)
            .into_par_iter()
            .flat_map_iter(|source| {
                let mut best = vec![f64::INFINITY; n];
                // Lengths are never negative, so their bit patterns order as they do.
                let mut heap = BinaryHeap::new();
                best[source] = 0.0;
                heap.push(Reverse((0u64, source as u32)));
                while let Some(Reverse((bits, v))) = heap.pop() {
                    let g = f64::from_bits(bits);
                    let v = v as usize;
                    if g > best[v] {
                        continue;
                    }
                    for &(m, l) in &edges[start[v]..start[v + 1]] {
                        let w = g + l;
                        if w < best[m as usize] {
                            best[m as usize] = w;
                            heap.push(Reverse((w.to_bits(), m)));
                        }
                    }
                }
                best.into_iter().map(f32_below)
            })
            .collect();
        Some(Hops { nodes: n, lengths })
    }

    /// The number of nodes.
    pub(crate) fn nodes(&self) -> usize {
        self.nodes
    }

    /// The lengths from node `n` to every node.
    pub(crate) fn from(&self, n: usize) -> &[f32] {
        &self.lengths[n * self.nodes..(n + 1) * self.nodes]
    }

    /// Its memory, in bytes.
    pub(crate) fn bytes(&self) -> usize {
        4 * self.lengths.len()
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The table holds the shortest paths' lengths (Floyd–Warshall's, within the
        /// rounding), never shorter than the straight line.
        #[test]
        fn hops_are_shortest_path_lengths(
            points in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 1..24),
            pairs in prop::collection::vec((0..24usize, 0..24usize), 0..60),
        ) {
            let n = points.len();
            let nodes: Vec<Vec<f64>> = points.iter().map(|&(x, y)| vec![x, y]).collect();
            let mut neighbours = vec![Vec::new(); n];
            for (a, b) in pairs.into_iter().map(|(a, b)| (a % n, b % n)).filter(|(a, b)| a != b) {
                neighbours[a].push(b as u32);
                neighbours[b].push(a as u32);
            }
            for list in &mut neighbours {
                list.sort_unstable();
                list.dedup();
            }
            let mut want = vec![vec![f64::INFINITY; n]; n];
            for a in 0..n {
                want[a][a] = 0.0;
                for &m in &neighbours[a] {
                    want[a][m as usize] = joint_distance(&nodes[a], &nodes[m as usize]);
                }
            }
            for k in 0..n {
                for a in 0..n {
                    for b in 0..n {
                        want[a][b] = want[a][b].min(want[a][k] + want[k][b]);
                    }
                }
            }
            let hops = Hops::new(&nodes, &neighbours).unwrap();
            for a in 0..n {
                for b in 0..n {
                    let (d, w) = (f64::from(hops.from(a)[b]), want[a][b]);
                    prop_assert!(d <= w, "{a} to {b}: {d} above {w}");
                    prop_assert!(d == w || (w - d).abs() <= 1e-6 * (1.0 + w), "{a} to {b}: {d} against {w}");
                    prop_assert!(d >= joint_distance(&nodes[a], &nodes[b]) * (1.0 - 1e-6) - 1e-9);
                }
            }
        }
    }
}
