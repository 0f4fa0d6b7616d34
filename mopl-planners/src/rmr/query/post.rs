//! A found path made a plan: cut into runs of one mode each, each run shortened by random
//! shortcuts, costed, and labelled as a trajectory whose held runs carry the object.

use mopl_core::space::joint_distance;
use mopl_core::{Problem, Rng, Segment, Trajectory};
use rand::RngExt;

use super::super::modes::{Mode, RigidModes};
use super::Vertex;
use super::check::{edge_free, motion};
use super::graph::Graph;
use crate::extend::Checker;

/// The cost of a path as runs in one mode each: their joint-space lengths plus the
/// transition cost per change of mode.
pub(crate) fn runs_cost(runs: &[(u32, Vec<Vec<f64>>)], transition_cost: f64) -> f64 {
    runs.iter()
        .map(|(_, qs)| {
            qs.windows(2)
                .map(|w| joint_distance(&w[0], &w[1]))
                .sum::<f64>()
        })
        .sum::<f64>()
        + transition_cost * runs.len().saturating_sub(1) as f64
}

/// The path as runs of configurations in one mode each; consecutive runs meet at a
/// transition configuration, each side's retreat next to it.
pub(super) fn runs(graph: &Graph, path: &[Vertex]) -> Vec<(u32, Vec<Vec<f64>>)> {
    let mut runs: Vec<(u32, Vec<Vec<f64>>)> = Vec::new();
    for (i, &v) in path.iter().enumerate() {
        let qs = match v {
            Vertex::Side { t, s } => {
                let tr = &graph.roadmap.transitions[t as usize];
                let across = |j: Option<usize>| {
                    j.and_then(|j| path.get(j)) == Some(&Vertex::Side { t, s: 1 - s })
                };
                let (q, via) = (tr.q.clone(), tr.retreats[s as usize].clone());
                if across(Some(i + 1)) {
                    vec![via, q]
                } else if across(i.checked_sub(1)) {
                    vec![q, via]
                } else {
                    vec![via]
                }
            }
            _ => vec![graph.q(v).to_vec()],
        };
        let c = match v {
            Vertex::Goal => match runs.last() {
                Some((c, _)) => *c,
                None => continue,
            },
            _ => graph.mode(v).expect("only the goal vertex has no mode"),
        };
        for q in qs {
            match runs.last_mut() {
                Some((rc, run)) if *rc == c => {
                    if run.last() != Some(&q) {
                        run.push(q);
                    }
                }
                // A change of mode happens at one configuration, the transition's.
                _ => runs.push((c, vec![q])),
            }
        }
    }
    runs
}

/// The least shortening a shortcut must bring to be worth its collision check: smaller ones
/// add up to little of the cost and would take most of the post-processing's checks.
const MIN_GAIN: f64 = 0.01;

/// Random shortcuts inside one mode's run: two points drawn along it (by length, so not
/// only its vertices: a corner at a retreat or a roadmap node is cut too) joined straight when
/// that is free; the run's ends (transitions, start, goal) stay.
pub(crate) fn shortcut(
    problem: &Problem,
    modes: &RigidModes,
    checker: &mut Checker,
    sigma: &Mode,
    qs: &mut Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut Rng,
) {
    let mut along = Vec::new();
    for _ in 0..attempts {
        if qs.len() < 3 {
            return;
        }
        // The length up to each vertex.
        along.clear();
        along.push(0.0);
        for w in qs.windows(2) {
            along.push(along[along.len() - 1] + joint_distance(&w[0], &w[1]));
        }
        let total = along[along.len() - 1];
        let (x, y) = (rng.random_range(0.0..=total), rng.random_range(0.0..=total));
        let (x, y) = (x.min(y), x.max(y));
        // The segments i and j the points fall on, and the points.
        let segment = |s: f64| (along.partition_point(|&l| l <= s).max(1) - 1).min(qs.len() - 2);
        let (i, j) = (segment(x), segment(y));
        if i == j {
            continue;
        }
        let point = |k: usize, s: f64| -> Vec<f64> {
            let len = along[k + 1] - along[k];
            let t = if len > 0.0 {
                ((s - along[k]) / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            qs[k]
                .iter()
                .zip(&qs[k + 1])
                .map(|(a, b)| mopl_core::space::lerp(*a, *b, t))
                .collect()
        };
        let (a, b) = (point(i, x), point(j, y));
        let before = (along[i + 1] - x) + (along[j] - along[i + 1]) + (y - along[j]);
        if joint_distance(&a, &b) > before - MIN_GAIN {
            continue;
        }
        if edge_free(problem, modes, checker, sigma, (&a, &b), false) {
            // a and b lie on free segments, so the parts before a and after b stay free;
            // a point at a vertex adds none.
            let mut replace = Vec::with_capacity(2);
            if a != qs[i] {
                replace.push(a);
            }
            if b != qs[j + 1] {
                replace.push(b);
            }
            qs.splice(i + 1..=j, replace);
        }
    }
}

/// The runs as a trajectory: a transit per run at rest, a transfer per run in the hand. A held
/// object's first and last poses are the placements it leaves and reaches, exactly, so that
/// consecutive segments meet.
pub(crate) fn trajectory(
    problem: &Problem,
    modes: &RigidModes,
    states: &[Mode],
    runs: &[(u32, Vec<Vec<f64>>)],
    label: &str,
) -> Trajectory {
    let i = modes.object();
    let mut segments: Vec<Segment> = Vec::new();
    for (k, (c, qs)) in runs.iter().enumerate() {
        let sigma = &states[*c as usize];
        let mut waypoints = vec![modes.config(problem, sigma, &qs[0])];
        for w in qs.windows(2) {
            waypoints.extend(
                motion(problem, modes, sigma, &w[0], &w[1])
                    .into_iter()
                    .skip(1),
            );
        }
        if waypoints.len() < 2 {
            waypoints.push(waypoints[0].clone());
        }
        if !sigma.is_placed() {
            let placed = |r: Option<&(u32, Vec<Vec<f64>>)>| {
                r.and_then(|(c, _)| match states[*c as usize] {
                    Mode::Placed { pose, .. } => Some(pose),
                    Mode::Held { .. } => None,
                })
            };
            if let Some(p) = placed(k.checked_sub(1).and_then(|j| runs.get(j))) {
                waypoints[0].objects[i] = p;
            }
            if let Some(p) = placed(runs.get(k + 1)) {
                let last = waypoints.len() - 1;
                waypoints[last].objects[i] = p;
            }
        }
        segments.push(Segment {
            primitive: label.to_owned(),
            contact: modes.plan_contact(sigma),
            waypoints,
        });
    }
    Trajectory { segments }
}
