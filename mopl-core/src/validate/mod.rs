//! The independent plan validator: re-derives from the problem alone that a trajectory is well
//! formed, continuous, within joint limits, collision-free, faithful to the contact state each
//! segment claims, and ends in the goal.
//!
//! It shares no checking code with the planners or primitives (only the collision world itself),
//! so a bug there cannot hide behind the same bug here, and it runs no plugin code: a segment's
//! contact is judged by the rules its contact kind declares ([`crate::contact`]), which this
//! module alone interprets.

mod rules;
mod violation;

pub use violation::{Violation, ViolationKind};

use crate::problem::Problem;
use crate::space::Config;
use crate::trajectory::{Segment, Trajectory};
use rules::Validator;

/// How strictly [`validate`] checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidationOptions {
    /// Check points are spaced so that no coordinate changes by more than
    /// `problem.resolution / refine` between two of them; finer than the planners by default, so
    /// a planner that skips a thin obstacle at its own resolution is caught. Positive, finite.
    pub refine: f64,
    /// Largest gap (m) between an object and the nearest of the robot's tool links where a
    /// contact kind's [`Touch`](crate::contact::Touch) rule asks the tool to touch it: at every
    /// point of a push, at the start of a hold (so it also bounds where a hold may begin).
    pub contact_tolerance: f64,
    /// Largest coordinate difference between configurations that must be equal (segment joints,
    /// objects that must not move).
    pub continuity_tolerance: f64,
    /// Largest distance (m) of an object sliding along a straight line from that line (and
    /// backwards motion along it).
    pub line_tolerance: f64,
    /// Largest drift of an attached object in the grasp at any check point, in metres and in
    /// radians. Arms carry objects along straight tool paths by IK at closely spaced
    /// waypoints; between two of them the joints move on a straight line, so the tool strays
    /// from the path by a second-order amount.
    pub grasp_tolerance: f64,
    /// Whether to test collisions at all. True (the default) for plans; false checks only a
    /// motion's own rules (limits, contact semantics, supports), for motions made in empty
    /// space such as a primitive's output before a planner has checked it against obstacles.
    pub check_collisions: bool,
}

impl Default for ValidationOptions {
    fn default() -> Self {
        Self {
            refine: 4.0,
            contact_tolerance: 0.02,
            continuity_tolerance: 1e-9,
            line_tolerance: 1e-6,
            grasp_tolerance: 5e-4,
            check_collisions: true,
        }
    }
}

/// What a successful validation looked at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    /// Number of segments.
    pub segments: usize,
    /// Number of configurations checked (segment joints count once per segment).
    pub checks: u64,
}

/// Checks `plan` against `problem`; the first violation in path order wins.
///
/// Per segment, in this order: at least two waypoints of the right dimensions with finite
/// numbers; it starts where the previous segment ended (the first at `problem.start`); it is
/// labelled with one of the problem's primitives or the planner's own label
/// ([`Problem::knows_label`]); its contact kind is one of the problem's, with an object exactly
/// when the kind has object rules, and the object exists. Then, at check points spaced
/// `problem.resolution / opts.refine` apart (both ends included): joint limits; no collision
/// except between the tool links and the object in contact (unless `opts.check_collisions` is
/// off); objects not in contact do not move; and the contact kind's rules for its object
/// (still, sliding on one support in its plane, along a straight line and never back, or
/// fixed in the tool frame; the tool within `contact_tolerance` on the declared side, at every
/// point or at the start). Where `problem.tolerance` is the problem's own "unchanged"
/// tolerance, a slide may change height and orientation by that much. At its end every object
/// not attached rests on a support. Last, the final configuration must be in the goal.
///
/// The collision queries go through `problem.world`, so they add to its counters.
///
/// # Panics
///
/// When `opts.refine` is not a finite number > 0.
pub fn validate(
    problem: &Problem,
    plan: &Trajectory,
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    let report = check_segments(problem, Some(&problem.start), &plan.segments, opts)?;
    let last = plan
        .segments
        .last()
        .expect("check_segments rejects an empty plan");
    if !problem.goal.contains(last.end()) {
        return Err(Violation {
            segment: plan.segments.len() - 1,
            primitive: last.primitive.clone(),
            t: 1.0,
            kind: ViolationKind::GoalNotReached {
                what: goal_miss(problem, last.end()),
            },
        });
    }
    Ok(report)
}

/// Checks `segments` as a motion that starts wherever its first segment starts and may end
/// anywhere: every rule of [`validate`] except that the first segment starts at
/// `problem.start` and that the last one ends in the goal. For pieces of plans, such as one
/// primitive application (with `opts.check_collisions` off when it was made in empty space).
/// No segments at all is [`ViolationKind::EmptyPlan`].
///
/// # Panics
///
/// When `opts.refine` is not a finite number > 0.
pub fn validate_motion(
    problem: &Problem,
    segments: &[Segment],
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    check_segments(problem, None, segments, opts)
}

/// The segment rules of [`validate`]; the first segment must start at `from` when given.
fn check_segments(
    problem: &Problem,
    from: Option<&Config>,
    segments: &[Segment],
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    assert!(
        opts.refine.is_finite() && opts.refine > 0.0,
        "ValidationOptions::refine must be a finite number > 0, got {}",
        opts.refine
    );
    if segments.is_empty() {
        return Err(Violation {
            segment: 0,
            primitive: String::new(),
            t: 0.0,
            kind: ViolationKind::EmptyPlan,
        });
    }
    let mut v = Validator::new(problem, opts);
    let mut buf = problem.start.clone();
    let mut previous_end = from;
    for (i, seg) in segments.iter().enumerate() {
        let after = (i > 0).then(|| i - 1);
        v.segment(seg, previous_end, after, &mut buf)
            .map_err(|(t, kind)| Violation {
                segment: i,
                primitive: seg.primitive.clone(),
                t,
                kind,
            })?;
        previous_end = Some(seg.end());
    }
    Ok(Report {
        segments: segments.len(),
        checks: v.checks(),
    })
}

/// The first coordinate of `c` that misses `goal`, in words.
fn goal_miss(problem: &Problem, c: &Config) -> String {
    let goal = &problem.goal;
    let tol = goal.tolerance;
    for (j, (g, v)) in goal.robot.iter().zip(&c.robot).enumerate() {
        if !g.accepts(*v, tol, false) {
            return format!("joint {j} = {v:.6}, goal {g:?}");
        }
    }
    for (i, (g, o)) in goal.objects.iter().zip(&c.objects).enumerate() {
        let coords = [("x", o.x), ("y", o.y), ("z", o.z), ("yaw", o.yaw)];
        for (k, (g, (axis, v))) in g.coords.iter().zip(coords).enumerate() {
            if !g.accepts(v, tol, k == 3) {
                let name = &problem.objects[i].name;
                return format!("`{name}` {axis} = {v:.6}, goal {g:?}");
            }
        }
    }
    "no single coordinate misses, yet the goal set rejects it".into()
}

#[cfg(test)]
mod tests;
