//! Property tests of the RMR* bounds: the table and a query's own Dijkstra find the exact
//! costs, and the bounds are admissible and consistent along every edge.

use mopl_core::space::joint_distance;
use mopl_core::{Iso3, ObjectPose, Rng};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};

use super::super::lengths::untangle;
use super::super::modes::Mode;
use super::super::roadmap::Sizes;
use super::*;

const C_T: f64 = 0.7;

/// A random roadmap of `modes` modes (placements and grasps alternating) in 2-D
/// joint space, the last mode a start placement joined by the last `docking`
/// transitions; no nodes (the bounds need none).
fn instance(seed: u64) -> (Roadmap, Vec<bool>, usize) {
    instance_with(seed, 0)
}

/// As [`instance`], with a shared roadmap of `nodes` nodes (random edges) to which every
/// transition side joins a few.
fn instance_with(seed: u64, nodes: usize) -> (Roadmap, Vec<bool>, usize) {
    let mut rng = Rng::seed_from_u64(seed);
    let modes = rng.random_range(2..7usize) * 2;
    let state = |c: usize| {
        if c % 2 == 0 {
            Mode::Placed {
                pose: ObjectPose::new(c as f64, 0.0, 0.0, 0.0),
                support: 0,
            }
        } else {
            Mode::Held {
                grasp: mopl_core::Grasp(Iso3::identity()),
            }
        }
    };
    let point = |rng: &mut Rng| vec![rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
    let transition = |rng: &mut Rng, a: usize, b: usize| {
        let q = point(rng);
        // Retreats near the transition, sometimes none.
        let retreats = [0, 1].map(|_| {
            if rng.random_bool(0.2) {
                q.clone()
            } else {
                q.iter().map(|x| x + rng.random_range(-0.2..0.2)).collect()
            }
        });
        Transition {
            q,
            modes: [a as u32, b as u32],
            retreats,
            joins: [Vec::new(), Vec::new()],
        }
    };
    let mut transitions = Vec::new();
    for _ in 0..rng.random_range(0..25) {
        let a = 2 * rng.random_range(0..modes / 2);
        let b = 2 * rng.random_range(0..modes / 2) + 1;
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
        let b = 2 * rng.random_range(0..modes / 2) + 1;
        transitions.push(transition(&mut rng, modes, b));
    }
    let mut goal: Vec<bool> = (0..=modes)
        .map(|c| c % 2 == 0 && c < modes && rng.random_bool(0.3))
        .collect();
    if rng.random_bool(0.1) {
        goal[modes] = true;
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
            for joins in &mut tr.joins {
                let k = rng.random_range(0..4usize);
                *joins = (0..k).map(|_| rng.random_range(0..nodes as u32)).collect();
                joins.sort_unstable();
                joins.dedup();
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
        modes: (0..=modes).map(state).collect(),
        valid: vec![Vec::new(); modes + 1],
        transitions,
        derived: Default::default(),
    };
    (roadmap, goal, built)
}

/// The relaxed graph's exact costs to the goal: Bellman–Ford over every side, each joined
/// straight to its mode's others and across its change of mode.
fn exact(roadmap: &Roadmap, goal: &[bool], transitions: usize) -> Vec<f64> {
    let trs = &roadmap.transitions[..transitions];
    let mode = |i: usize| trs[i / 2].modes[i % 2] as usize;
    let retreat = |i: usize| &trs[i / 2].retreats[i % 2];
    let mut d: Vec<f64> = (0..2 * trs.len())
        .map(|i| if goal[mode(i)] { 0.0 } else { f64::INFINITY })
        .collect();
    loop {
        let mut changed = false;
        for i in 0..d.len() {
            let mut best = d[i];
            best = best.min(d[i ^ 1] + C_T + trs[i / 2].inner());
            for j in (0..d.len()).filter(|&j| mode(j) == mode(i)) {
                best = best.min(d[j] + joint_distance(retreat(i), retreat(j)));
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

/// Prepares the roadmap as it was before its query added the start mode and the
/// docking transitions (the table is shared by clones): the table then fits it.
fn prepare_without_the_query(roadmap: &Roadmap, built: usize) {
    let mut before = roadmap.clone();
    before.transitions.truncate(built);
    before.modes.pop();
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
        roadmap.modes.pop();
        let n = roadmap.modes.len();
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

    /// A query's bounds, with its start mode and docking transitions, from the table or
    /// from its own Dijkstra: never above the exact relaxed costs, and consistent along
    /// every edge of the relaxed graph (straight within a mode, across a change of
    /// mode), at the sides and at points in the modes.
    #[test]
    fn query_bounds_are_admissible_and_consistent(seed in any::<u64>(), table in any::<bool>()) {
        let (roadmap, goal, built) = instance(seed);
        let all = roadmap.transitions.len();
        let want = exact(&roadmap, &goal, all);
        prepare_without_the_query(&roadmap, built);
        let bounds = Bounds::new(&roadmap, table.then(|| roadmap.goalward()).flatten(), &goal, built, C_T);
        let trs = &roadmap.transitions;
        let mode = |i: usize| trs[i / 2].modes[i % 2] as usize;
        let retreat = |i: usize| trs[i / 2].retreats[i % 2].as_slice();
        // The bounds as the search sees them: 0 in goal modes.
        let h = |i: usize| if goal[mode(i)] { 0.0 } else { bounds.side((i / 2) as u32, (i % 2) as u8) };
        // The table's rows are `f32`s.
        let slack = |x: f64| 1e-6 * (1.0 + x.abs());
        for i in 0..2 * all {
            prop_assert!(h(i) <= want[i] + slack(want[i]), "side {i}: {} above {}", h(i), want[i]);
            let across = C_T + trs[i / 2].inner() + h(i ^ 1);
            prop_assert!(h(i) <= across + slack(across), "side {i} across: {} > {across}", h(i));
            for j in (0..2 * all).filter(|&j| mode(j) == mode(i)) {
                let straight = joint_distance(retreat(i), retreat(j)) + h(j);
                prop_assert!(h(i) <= straight + slack(straight), "sides {i}, {j}: {} > {straight} (built {built})", h(i));
            }
        }
        let mut rng = Rng::seed_from_u64(seed ^ 1);
        for c in (0..roadmap.modes.len()).filter(|&c| !goal[c]) {
            let q = vec![rng.random_range(-1.2..1.2), rng.random_range(-1.2..1.2)];
            let at = bounds.at(c, &q);
            let mut truth = f64::INFINITY;
            for j in (0..2 * all).filter(|&j| mode(j) == c) {
                let d = joint_distance(&q, retreat(j));
                truth = truth.min(d + want[j]);
                prop_assert!(at <= d + h(j) + slack(d + h(j)), "point in {c} against side {j}");
                prop_assert!(h(j) <= d + at + slack(d + at), "side {j} against point in {c}");
            }
            prop_assert!(at <= truth + slack(truth), "point in {c}: {at} above {truth}");
        }
    }

    /// With a shared roadmap, the bounds over its paths: never above the exact costs of
    /// the relaxed graph (every node in every mode, the roadmap's edges, the joins and
    /// the changes of mode, collisions ignored), consistent along its every edge
    /// (within the `f32` tables' rounding), and a node's bound the same whatever the hint.
    #[test]
    fn bounds_over_the_roadmap_are_admissible_and_consistent(seed in any::<u64>()) {
        let (mut roadmap, goal, built) = instance_with(seed, 1 + (seed % 9) as usize);
        prepare_without_the_query(&roadmap, built);
        prop_assert!(roadmap.goalward().is_some_and(|t| t.lengths.is_some()));
        // As a query does with its docking transitions.
        let before = roadmap.clone();
        let mut docking = roadmap.transitions.split_off(built);
        let lengths = before.goalward().and_then(Goalward::lengths);
        let built_modes = before.modes.len() - 1;
        untangle(&before.nodes, &before.neighbours, lengths, built_modes, &mut docking);
        roadmap.transitions.extend(docking);
        let table = roadmap.goalward();
        let mut bounds = Bounds::new(&roadmap, table, &goal, built, C_T);
        let mut hinted = Bounds::new(&roadmap, table, &goal, built, C_T);
        let trs = &roadmap.transitions;
        let (nc, nn, ns) = (roadmap.modes.len(), roadmap.len(), 2 * trs.len());
        // Vertices: the sides, then node n of mode c at ns + c * nn + n.
        let node = |c: usize, n: usize| ns + c * nn + n;
        let mut edges: Vec<(usize, usize, f64)> = Vec::new();
        for (t, tr) in trs.iter().enumerate() {
            edges.push((2 * t, 2 * t + 1, C_T + tr.inner()));
            for s in 0..2 {
                for &m in &tr.joins[s] {
                    let d = joint_distance(&tr.retreats[s], &roadmap.nodes[m as usize]);
                    edges.push((2 * t + s, node(tr.modes[s] as usize, m as usize), d));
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
        let mode = |v: usize| if v < ns { trs[v / 2].modes[v % 2] as usize } else { (v - ns) / nn };
        let mut exact: Vec<f64> = (0..ns + nc * nn)
            .map(|v| if goal[mode(v)] { 0.0 } else { f64::INFINITY })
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
                if goal[mode(v)] {
                    0.0
                } else if v < ns {
                    bounds.side((v / 2) as u32, (v % 2) as u8)
                } else {
                    let n = (v - ns) % nn;
                    bounds.node(mode(v), n, &roadmap.nodes[n], f64::INFINITY)
                }
            })
            .collect();
        let slack = |x: f64| 1e-6 * (1.0 + x.abs());
        for v in 0..h.len() {
            prop_assert!(h[v] <= exact[v] + slack(exact[v]), "vertex {v}: {} above {}", h[v], exact[v]);
        }
        for &(a, b, w) in &edges {
            for (x, y) in [(a, b), (b, a)] {
                prop_assert!(h[x] <= w + h[y] + slack(w + h[y]), "edge {x} to {y}: {} > {w} + {} (sides {ns}, built {built}, modes {nc}, start {}, exact {} {})", h[x], h[y], mode(x).max(mode(y)), exact[x], exact[y]);
                if y >= ns && !goal[mode(y)] && h[x].is_finite() {
                    let n = (y - ns) % nn;
                    let got = hinted.node(mode(y), n, &roadmap.nodes[n], h[x] + w);
                    prop_assert!(got == h[y], "node {y} hinted: {got} against {}", h[y]);
                }
            }
        }
    }
}
