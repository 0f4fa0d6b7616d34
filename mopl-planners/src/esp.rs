//! The empty-space planner: chains propagate steps of randomly ordered useful primitives from one
//! configuration towards another, ignoring obstacles; stops early when no primitive progresses.

use mopl_core::{Config, Primitive, Problem, PropagateCtx, Segment};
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
    let mut useful: Vec<&dyn Primitive> = Vec::with_capacity(problem.primitives.len());
    for _ in 0..max_chain {
        if at_target(&cur, target, robot_free, tol) {
            break;
        }
        useful.clear();
        useful.extend(
            problem
                .primitives
                .iter()
                .map(|p| &**p)
                .filter(|p| p.is_useful(&cur, target, problem))
                .filter(|p| !(robot_free && p.kind() == mopl_core::PrimitiveKind::Transit)),
        );
        useful.shuffle(ctx.rng);
        let mut progressed = false;
        for p in &useful {
            let prop = p.propagate(&cur, target, ctx);
            let Some(last) = prop.segments.last() else {
                continue;
            };
            let end = last.end().clone();
            match accept(&prop.segments) {
                Accepted::Nothing => continue,
                Accepted::Part => {
                    out.segments.extend(prop.segments);
                    return out;
                }
                Accepted::All => {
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
