//! The shared roadmap's all-pairs path lengths (collisions with the object ignored): a lower
//! bound of every way between two nodes inside any one mode, which tightens the search's
//! bounds where the straight line between a node and a transition is far shorter than the
//! roadmap's way there.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use mopl_core::space::joint_distance;
use rayon::prelude::*;

use super::roadmap::Transition;

/// The largest roadmap (in nodes) whose table is made: its memory grows with the square
/// (4 bytes per pair, 256 MiB at this size); larger roadmaps keep the straight-line bounds.
pub(crate) const MAX_NODES: usize = 8192;

/// Per pair of nodes, the length of the shortest way between them over the shared roadmap's
/// edges, rounded down to `f32` (infinite when none joins them).
pub(crate) struct PathLengths {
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

/// The shared roadmap's edges, flat, with their lengths.
struct Edges {
    start: Vec<usize>,
    edges: Vec<(u32, f64)>,
}

impl Edges {
    /// The edges of `nodes` and `neighbours`, or None when they do not hold together.
    fn new(nodes: &[Vec<f64>], neighbours: &[Vec<u32>]) -> Option<Edges> {
        let n = nodes.len();
        if neighbours.len() != n || neighbours.iter().flatten().any(|&m| m as usize >= n) {
            return None;
        }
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
        Some(Edges { start, edges })
    }

    /// The shortest ways' lengths from `source` to every node up to `radius` (those beyond it
    /// are longer than `radius`, not necessarily exact), by Dijkstra into `best`.
    fn from(&self, source: usize, radius: f64, best: &mut Vec<f64>) {
        best.clear();
        best.resize(self.start.len() - 1, f64::INFINITY);
        // Lengths are never negative, so their bit patterns order as they do.
        let mut heap = BinaryHeap::new();
        best[source] = 0.0;
        heap.push(Reverse((0u64, source as u32)));
        while let Some(Reverse((bits, v))) = heap.pop() {
            let g = f64::from_bits(bits);
            let v = v as usize;
            if g > radius {
                break;
            }
            if g > best[v] {
                continue;
            }
            for &(m, l) in &self.edges[self.start[v]..self.start[v + 1]] {
                let w = g + l;
                if w < best[m as usize] {
                    best[m as usize] = w;
                    heap.push(Reverse((w.to_bits(), m)));
                }
            }
        }
    }
}

impl PathLengths {
    /// The table of the roadmap of `nodes` and `neighbours` (symmetric), or None when it is
    /// empty, too large or does not hold together: a Dijkstra per node, in parallel (each row
    /// the same whatever the threads).
    pub(crate) fn new(nodes: &[Vec<f64>], neighbours: &[Vec<u32>]) -> Option<PathLengths> {
        let n = nodes.len();
        if n == 0 || n > MAX_NODES {
            return None;
        }
        let edges = Edges::new(nodes, neighbours)?;
        let lengths = (0..n)
            .into_par_iter()
            .flat_map_iter(|source| {
                let mut best = Vec::new();
                edges.from(source, f64::INFINITY, &mut best);
                best.into_iter().map(f32_below)
            })
            .collect();
        Some(PathLengths { nodes: n, lengths })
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

/// Keeps of the joins of `transitions` (a query's docking transitions) in the roadmap's
/// modes (those below `modes`) those whose ways over the roadmap to each other are no
/// longer than through their side, nearest first. A side whose joins the roadmap joins poorly
/// would otherwise be a shortcut between them, one the bounds over the roadmap's paths do not
/// know of. The lengths come from `lengths` when given, else from Dijkstras of their own, up to
/// the distance that matters: the same decisions (the same `f32` lengths), so a query searches
/// the same graph whether its roadmap is prepared or not.
pub(crate) fn untangle(
    nodes: &[Vec<f64>],
    neighbours: &[Vec<u32>],
    lengths: Option<&PathLengths>,
    modes: usize,
    transitions: &mut [Transition],
) {
    let own = match lengths {
        Some(_) => None,
        None => match Edges::new(nodes, neighbours) {
            Some(edges) => Some(edges),
            None => return,
        },
    };
    let mut best = Vec::new();
    for tr in transitions {
        for s in 0..2 {
            if tr.modes[s] as usize >= modes {
                continue;
            }
            let via = &tr.retreats[s];
            let mut joins: Vec<(f64, u32)> = tr.joins[s]
                .iter()
                .filter(|&&m| (m as usize) < nodes.len())
                .map(|&m| (joint_distance(via, &nodes[m as usize]), m))
                .collect();
            joins.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut kept: Vec<(f64, u32)> = Vec::new();
            for (d, m) in joins {
                let fits = match (lengths, &own) {
                    (Some(lengths), _) => {
                        let row = lengths.from(m as usize);
                        kept.iter()
                            .all(|&(e, k)| f64::from(row[k as usize]) <= d + e)
                    }
                    (None, Some(edges)) => {
                        // Far enough that every length within rounding of a limit is exact.
                        let far = kept.iter().map(|k| k.0).fold(0.0, f64::max);
                        edges.from(m as usize, (d + far) * (1.0 + 1e-6) + 1e-9, &mut best);
                        kept.iter()
                            .all(|&(e, k)| f64::from(f32_below(best[k as usize])) <= d + e)
                    }
                    (None, None) => unreachable!("the lengths are made above"),
                };
                if fits {
                    kept.push((d, m));
                }
            }
            let mut keep: Vec<u32> = kept.into_iter().map(|k| k.1).collect();
            keep.sort_unstable();
            tr.joins[s] = keep;
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// Nodes at `points`, joined by the `pairs` (indices taken modulo their number).
    fn roadmap(points: &[(f64, f64)], pairs: &[(usize, usize)]) -> (Vec<Vec<f64>>, Vec<Vec<u32>>) {
        let n = points.len();
        let nodes: Vec<Vec<f64>> = points.iter().map(|&(x, y)| vec![x, y]).collect();
        let mut neighbours = vec![Vec::new(); n];
        for (a, b) in pairs
            .iter()
            .map(|(a, b)| (a % n, b % n))
            .filter(|(a, b)| a != b)
        {
            neighbours[a].push(b as u32);
            neighbours[b].push(a as u32);
        }
        for list in &mut neighbours {
            list.sort_unstable();
            list.dedup();
        }
        (nodes, neighbours)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The table holds the shortest paths' lengths (Floyd–Warshall's, within the
        /// rounding), never shorter than the straight line.
        #[test]
        fn path_lengths_are_shortest(
            points in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 1..24),
            pairs in prop::collection::vec((0..24usize, 0..24usize), 0..60),
        ) {
            let (nodes, neighbours) = roadmap(&points, &pairs);
            let n = nodes.len();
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
            let lengths = PathLengths::new(&nodes, &neighbours).unwrap();
            for a in 0..n {
                for b in 0..n {
                    let (d, w) = (f64::from(lengths.from(a)[b]), want[a][b]);
                    prop_assert!(d <= w, "{a} to {b}: {d} above {w}");
                    prop_assert!(d == w || (w - d).abs() <= 1e-6 * (1.0 + w), "{a} to {b}: {d} against {w}");
                    prop_assert!(d >= joint_distance(&nodes[a], &nodes[b]) * (1.0 - 1e-6) - 1e-9);
                }
            }
        }

        /// Untangling keeps joins whose roadmap ways to each other are no longer than through
        /// their side, the nearest always, and decides the same with the table as without.
        #[test]
        fn untangled_joins_are_no_shortcut_with_the_table_or_without(
            points in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 2..16),
            pairs in prop::collection::vec((0..16usize, 0..16usize), 0..40),
            sides in prop::collection::vec(((-1.0..1.0f64, -1.0..1.0f64), prop::collection::vec(0..16u32, 0..6)), 1..6),
        ) {
            let (nodes, neighbours) = roadmap(&points, &pairs);
            let n = nodes.len();
            let transitions: Vec<Transition> = sides
                .into_iter()
                .map(|((x, y), joins)| {
                    let mut joins: Vec<u32> = joins.into_iter().map(|m| m % n as u32).collect();
                    joins.sort_unstable();
                    joins.dedup();
                    Transition {
                        q: vec![x, y],
                        modes: [0, 1],
                        retreats: [vec![x, y], vec![x, y]],
                        joins: [joins.clone(), joins],
                    }
                })
                .collect();
            let lengths = PathLengths::new(&nodes, &neighbours).unwrap();
            let (mut with, mut without) = (transitions.clone(), transitions.clone());
            untangle(&nodes, &neighbours, Some(&lengths), 1, &mut with);
            untangle(&nodes, &neighbours, None, 1, &mut without);
            for ((w, o), t) in with.iter().zip(&without).zip(&transitions) {
                prop_assert_eq!(&w.joins, &o.joins);
                // Mode 1 is the query's own: left alone.
                prop_assert_eq!(&w.joins[1], &t.joins[1]);
                prop_assert_eq!(w.joins[0].is_empty(), t.joins[0].is_empty());
                for &a in &w.joins[0] {
                    for &b in &w.joins[0] {
                        let through = joint_distance(&w.retreats[0], &nodes[a as usize])
                            + joint_distance(&w.retreats[0], &nodes[b as usize]);
                        prop_assert!(f64::from(lengths.from(a as usize)[b as usize]) <= through);
                    }
                }
            }
        }
    }
}
