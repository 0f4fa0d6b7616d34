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
        &mut |_| true,
    )
}

/// As [`plan`], handing each primitive application's segments to `accept` as soon as they
/// are made; chaining stops when it returns false (the motion was blocked), so no primitive
/// works on a motion that cannot be used.
pub fn plan_checked(
    problem: &Problem,
    from: &Config,
    target: &Config,
    robot_free: bool,
    max_chain: usize,
    ctx: &mut PropagateCtx,
    accept: &mut dyn FnMut(&[Segment]) -> bool,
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
            if let Some(last) = prop.segments.last() {
                cur = last.end().clone();
                let free = accept(&prop.segments);
                out.segments.extend(prop.segments);
                if !free {
                    return out;
                }
                progressed = true;
                break;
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
