//! Collision checks of a query's edges: an edge's motions cut for a held object, screened by
//! their discrete probes or checked continuously, many edges at once in parallel.

use mopl_core::{Config, Problem};
use rayon::prelude::*;

use super::super::modes::{Mode, RigidModes};
use super::graph::Graph;
use super::{QueryOutcome, RemovedEdge, Vertex};
use crate::extend::Checker;

/// Held motions are cut into pieces this fraction of the resolution long, so that the object
/// interpolated between them stays in the hand well within the validator's grasp tolerance.
const HELD_STEP: f64 = 0.5;

/// The motion from `a` to `b` in mode `sigma` as configurations: its two ends when the object
/// rests; for a held object, points `HELD_STEP` resolutions apart carrying it along.
pub(super) fn motion(
    problem: &Problem,
    modes: &RigidModes,
    sigma: &Mode,
    a: &[f64],
    b: &[f64],
) -> Vec<Config> {
    let n = match sigma {
        Mode::Placed { .. } => 1,
        Mode::Held { .. } => {
            let d = a
                .iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            ((d / (HELD_STEP * problem.resolution)).ceil() as usize).max(1)
        }
    };
    (0..=n)
        .map(|k| {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = a
                .iter()
                .zip(b)
                .map(|(x, y)| mopl_core::space::lerp(*x, *y, t))
                .collect();
            modes.config(problem, sigma, &q)
        })
        .collect()
}

/// A motion of an edge, owned: its mode, ends, and whether it is a shared roadmap edge.
type Owned = (u32, Vec<f64>, Vec<f64>, bool);

/// How an edge's motions are tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Test {
    /// The discrete probes the check starts with: a failure is a collision, a pass no proof.
    Probes,
    /// The continuous check.
    Full,
}

/// Tests those of `edges` not known yet, in parallel, and records them in `graph` (a change
/// of mode tests the retreats on either side, which the build left to the queries that
/// use them); counts the motions tested and lists the colliding ones in `out`. The edges
/// found colliding.
pub(super) fn check(
    problem: &Problem,
    modes: &RigidModes,
    graph: &mut Graph,
    edges: &[(Vertex, Vertex)],
    test: Test,
    out: &mut QueryOutcome,
) -> Vec<(Vertex, Vertex)> {
    let unknown: Vec<(Vertex, Vertex)> = edges
        .iter()
        .copied()
        .filter(|&(a, b)| !graph.known(a, b, test))
        .collect();
    let motions: Vec<Vec<Owned>> = unknown
        .iter()
        .map(|&(a, b)| {
            let list = graph.motions(a, b).into_iter().flatten();
            list.map(|m| (m.mode, m.from.to_vec(), m.to.to_vec(), m.shared))
                .collect()
        })
        .collect();
    let verdicts = check_all(problem, modes, &graph.roadmap.modes, &motions, test);
    let mut colliding = Vec::new();
    for (&(a, b), (count, bad)) in unknown.iter().zip(verdicts) {
        match test {
            Test::Probes => out.screened += count,
            Test::Full => out.checked += count,
        }
        graph.record(a, b, test, bad.is_none());
        if let Some(edge) = bad {
            out.removed.push(edge);
            colliding.push((a, b));
        }
    }
    colliding
}

/// Checks edges, each its motions in order up to the first that collides, the edges in
/// parallel: per edge, the motions checked and the one that collided.
fn check_all(
    problem: &Problem,
    modes: &RigidModes,
    states: &[Mode],
    edges: &[Vec<Owned>],
    test: Test,
) -> Vec<(u64, Option<RemovedEdge>)> {
    edges
        .par_iter()
        .map_init(
            || Checker::new(problem),
            |checker, motions| {
                let mut count = 0;
                for (c, from, to, shared) in motions {
                    count += 1;
                    let sigma = &states[*c as usize];
                    if !edge_passes(problem, modes, checker, sigma, (from, to), *shared, test) {
                        let (from, to) = (from.clone(), to.clone());
                        return (
                            count,
                            Some(RemovedEdge {
                                mode: *sigma,
                                from,
                                to,
                            }),
                        );
                    }
                }
                (count, None)
            },
        )
        .collect()
}

/// Is the motion from `a` to `b` in mode `sigma` free (continuous check)?
pub(crate) fn edge_free(
    problem: &Problem,
    modes: &RigidModes,
    checker: &mut Checker,
    sigma: &Mode,
    ends: (&[f64], &[f64]),
    shared: bool,
) -> bool {
    edge_passes(problem, modes, checker, sigma, ends, shared, Test::Full)
}

/// Does the motion from `a` to `b` in mode `sigma` pass `test`?
fn edge_passes(
    problem: &Problem,
    modes: &RigidModes,
    checker: &mut Checker,
    sigma: &Mode,
    (a, b): (&[f64], &[f64]),
    shared: bool,
    test: Test,
) -> bool {
    let mode = modes.plan_contact(sigma);
    let scope = if shared {
        checker.object_scope(&mode, modes.object())
    } else {
        checker.scope(&mode)
    };
    let path = motion(problem, modes, sigma, a, b);
    if test == Test::Probes {
        return checker.motion_passes_probes(&path, &scope);
    }
    match path.as_slice() {
        [from, to] => checker.line_free(from, to, &scope),
        _ => checker.path_free(&path, &scope),
    }
}
