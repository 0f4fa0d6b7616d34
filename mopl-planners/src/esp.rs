//! The empty-space planner: chains propagate steps of randomly ordered useful primitives from one
//! configuration towards another, ignoring obstacles; stops early when no primitive progresses.

use mopl_core::{Config, Primitive, PrimitiveTally, Problem, PropagateCtx, Segment};
use rand::seq::SliceRandom;

/// What the ESP produced.
#[derive(Debug, Default)]
pub struct EspResult {
    /// The chained motion (possibly empty).
    pub segments: Vec<Segment>,
    /// True when the end satisfies the target.
    pub reached: bool,
}

/// Is `c` at the target? With `robot_free`, the robot may be anywhere.
pub fn at_target(c: &Config, target: &Config, robot_free: bool, tol: f64) -> bool {
    (robot_free || c.robot == target.robot)
        && c.objects
            .iter()
            .zip(&target.objects)
            .all(|(a, b)| a.approx_eq(b, tol))
}

/// Plans from `from` towards `target` with the problem's primitives. With `robot_free`, the
/// target's robot configuration does not matter (the sample left it undefined), so no final
/// transit is made.
pub fn plan(
    problem: &Problem,
    from: &Config,
    target: &Config,
    robot_free: bool,
    max_chain: usize,
    ctx: &mut PropagateCtx,
) -> EspResult {
    plan_checked(
        problem,
        from,
        target,
        robot_free,
        max_chain,
        ctx,
        &mut |_| Accepted::All,
    )
}

/// How much of a primitive application's motion the caller could use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accepted {
    /// All of it: chaining goes on from its end.
    All,
    /// A first part: chaining stops there.
    Part,
    /// Nothing (blocked at once): the next useful primitive is tried instead.
    Nothing,
}

/// As [`plan`], handing each primitive application's segments to `accept` as soon as they
/// are made. A motion used only in part ends the chain, so no primitive works on a motion that
/// cannot be used; a motion blocked at once counts as no progress, so the next useful
/// primitive gets its turn (a push may get in where a carry collides).
pub fn plan_checked(
    problem: &Problem,
    from: &Config,
    target: &Config,
    robot_free: bool,
    max_chain: usize,
    ctx: &mut PropagateCtx,
    accept: &mut dyn FnMut(&[Segment]) -> Accepted,
) -> EspResult {
    let tol = problem.tolerance;
    let mut cur = from.clone();
    let mut out = EspResult::default();
    if ctx.tallies.len() != problem.primitives.len() {
        ctx.tallies = problem
            .primitives
            .iter()
            .map(|p| PrimitiveTally::new(p.name()))
            .collect();
    }
    let mut useful: Vec<(usize, &dyn Primitive)> = Vec::with_capacity(problem.primitives.len());
    for _ in 0..max_chain {
        if at_target(&cur, target, robot_free, tol) {
            break;
        }
        useful.clear();
        for (i, p) in problem.primitives.iter().enumerate() {
            if robot_free && p.kind() == mopl_core::PrimitiveKind::Transit {
                continue;
            }
            ctx.tallies[i].asked += 1;
            if p.is_useful(&cur, target, problem) {
                ctx.tallies[i].useful += 1;
                useful.push((i, &**p));
            }
        }
        useful.shuffle(ctx.rng);
        let mut progressed = false;
        for &(i, p) in &useful {
            ctx.tallies[i].tried += 1;
            let failures = ctx.ik_failures;
            let prop = p.propagate(&cur, target, ctx);
            if ctx.ik_failures > failures {
                ctx.tallies[i].ik_failed += 1;
            }
            let Some(last) = prop.segments.last() else {
                ctx.tallies[i].no_motion += 1;
                continue;
            };
            let end = last.end().clone();
            match accept(&prop.segments) {
                Accepted::Nothing => {
                    ctx.tallies[i].blocked += 1;
                    continue;
                }
                Accepted::Part => {
                    ctx.tallies[i].cut_short += 1;
                    out.segments.extend(prop.segments);
                    return out;
                }
                Accepted::All => {
                    ctx.tallies[i].whole += 1;
                    cur = end;
                    out.segments.extend(prop.segments);
                    progressed = true;
                    break;
                }
            }
        }
        if !progressed {
            break;
        }
    }
    // Reached means exactly: a path is joined at this configuration, and the validator
    // accepts no gap between segments.
    out.reached = at_target(&cur, target, robot_free, 0.0);
    out
}

#[cfg(test)]
mod tests {
    use mopl_core::{ObjectPose, Rng};
    use rand::SeedableRng;

    use super::*;
    use crate::fixtures::{STAND_OFF, room};

    /// The room's start with the can at (x, 0).
    fn can_at(problem: &Problem, x: f64) -> Config {
        let mut c = problem.start.clone();
        c.objects[0] = ObjectPose::new(x, 0.0, 0.5, 0.0);
        c
    }

    #[test]
    fn chaining_walks_behind_the_can_and_pushes_it_to_the_target() {
        let p = room();
        let target = can_at(&p, -0.5);
        let mut rng = Rng::seed_from_u64(1);
        let out = plan(
            &p,
            &p.start,
            &target,
            true,
            12,
            &mut PropagateCtx::new(&p, &mut rng),
        );
        assert!(out.reached);
        assert_eq!(out.segments[0].start(), &p.start);
        for w in out.segments.windows(2) {
            assert_eq!(w[0].end(), w[1].start(), "segments join exactly");
        }
        let end = out.segments.last().expect("a motion").end();
        assert!(at_target(end, &target, true, p.tolerance));
        // Pushed from the far side: the base ends the stand-off beyond the can's target.
        assert!((end.robot[0] - (-0.5 + STAND_OFF)).abs() < 1e-9, "{end:?}");
        // Empty space: the walk ignores the wall between the base and the can.
        assert!(!at_target(&p.start, &target, true, p.tolerance));
    }

    #[test]
    fn a_motion_used_in_part_ends_the_chain_and_one_refused_gives_the_next_its_turn() {
        let p = room();
        let target = can_at(&p, -0.5);
        let mut rng = Rng::seed_from_u64(2);
        let mut calls = 0;
        let out = plan_checked(
            &p,
            &p.start,
            &target,
            true,
            12,
            &mut PropagateCtx::new(&p, &mut rng),
            &mut |_| {
                calls += 1;
                Accepted::Part
            },
        );
        assert_eq!(calls, 1);
        assert!(!out.reached && !out.segments.is_empty());
        // Refusing everything: each useful primitive is tried once, then the chain gives up.
        let mut calls = 0;
        let out = plan_checked(
            &p,
            &p.start,
            &target,
            true,
            12,
            &mut PropagateCtx::new(&p, &mut rng),
            &mut |_| {
                calls += 1;
                Accepted::Nothing
            },
        );
        // With the robot free only the push is useful (a transit cannot move the can).
        assert_eq!(calls, 1);
        assert!(!out.reached && out.segments.is_empty());
    }

    #[test]
    fn the_robot_counts_at_the_target_unless_it_is_free() {
        let p = room();
        let mut moved = p.start.clone();
        moved.robot[0] += 0.1;
        assert!(at_target(&moved, &p.start, true, p.tolerance));
        assert!(!at_target(&moved, &p.start, false, p.tolerance));
        assert!(!at_target(&can_at(&p, 0.1), &p.start, true, p.tolerance));
    }
}
