//! Cartesian motion for arms: the tool follows a straight line (and a linear turn) by inverse
//! kinematics at closely spaced points, each solve warm-started from the last.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{Config, Contact, Iso3, ParamError, Point3, PropagateCtx, Segment};
use nalgebra::UnitQuaternion;
use serde::Deserialize;

/// How finely a Cartesian motion is followed.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CartesianParams {
    /// Largest tool translation between two IK points (m).
    pub step: f64,
    /// Largest change of any joint between two IK points (rad or m). A larger jump means IK
    /// switched branches or met a singularity; the motion stops there. It also bounds how far
    /// the straight joint-space pieces between IK points stray from the Cartesian path.
    pub max_joint_step: f64,
    /// Largest distance (m, and rad of turn) by which the tool, moving along the straight
    /// joint-space piece between two IK points, may stray from the Cartesian path at the
    /// piece's middle; a step that strays further is halved. Near a singularity the joints
    /// move fast and curve, so the joint step alone does not bound how far a held object
    /// slips from the grasp between points.
    pub max_deviation: f64,
}

impl Default for CartesianParams {
    fn default() -> Self {
        CartesianParams {
            step: 0.01,
            max_joint_step: 0.02,
            max_deviation: 1e-4,
        }
    }
}

impl CartesianParams {
    /// Checks that both values are finite and positive.
    pub fn check(&self) -> Result<(), ParamError> {
        ParamError::positive("step", self.step)?;
        ParamError::positive("max_joint_step", self.max_joint_step)?;
        ParamError::positive("max_deviation", self.max_deviation)
    }
}

/// An IK goal for exactly the pose `t`.
pub fn pose_goal(t: &Iso3) -> IkGoal {
    IkGoal {
        position: Point3::from(t.translation.vector),
        orientation: Orientation::Fixed(t.rotation),
    }
}

/// The tool pose a fraction `s` of the way from `a` to `b` (position linear, rotation slerped).
pub fn interpolate(a: &Iso3, b: &Iso3, s: f64) -> Iso3 {
    if s >= 1.0 {
        return *b;
    }
    let r: UnitQuaternion<f64> = a.rotation.slerp(&b.rotation, s);
    let t = a.translation.vector.lerp(&b.translation.vector, s);
    Iso3::from_parts(t.into(), r)
}

/// Metres of tool travel that one radian of tool turning counts as when spacing IK points.
const TURN_REACH: f64 = 0.3;

/// Number of IK points from tool pose `a` to `b` so that no step translates the tool more
/// than `p.step` or turns it more than `p.step / TURN_REACH` rad.
pub fn points(a: &Iso3, b: &Iso3, p: &CartesianParams) -> usize {
    let d = (b.translation.vector - a.translation.vector).norm();
    let turn = a.rotation.angle_to(&b.rotation) * TURN_REACH;
    ((d.max(turn) / p.step).ceil() as usize).max(1)
}

/// Halvings of a step allowed where joints move faster than `max_joint_step` allows.
const MAX_HALVINGS: u32 = 5;

/// Follows the tool goals `goal(s)` for s from 0 to 1 in at least `n` steps from the joint
/// vector `q0` (whose tool pose meets `goal(0)`); returns the pairs (s, solution) found, halving
/// a step where the joints move too fast or the joint-space piece strays from the path, and
/// stopping at the first IK failure or a jump that halving cannot remove (so the last s may be
/// below 1). A goal may leave a turn free (`FreeAbout`): the path then turns as IK finds best.
pub fn follow(
    ctx: &mut PropagateCtx,
    q0: &[f64],
    n: usize,
    p: &CartesianParams,
    mut goal: impl FnMut(f64) -> IkGoal,
) -> Vec<(f64, Vec<f64>)> {
    let mut out: Vec<(f64, Vec<f64>)> = Vec::with_capacity(n);
    let full = 1.0 / n as f64;
    let (mut s, mut ds, mut halvings) = (0.0_f64, full, 0);
    let mut guess = q0.to_vec();
    let mut mid = q0.to_vec();
    let robot = &*ctx.problem.robot;
    // The tool's turn at the last point kept, and at the candidate point.
    let mut last_turn = robot.tool_pose(q0).rotation;
    let mut turn_at_next = last_turn;
    while s < 1.0 {
        let next = if s + ds > 1.0 - 1e-12 { 1.0 } else { s + ds };
        let last = out.last().map_or(q0, |(_, q)| q.as_slice());
        // The search starts from the last two solutions extrapolated: on a smooth path IK then
        // converges in an iteration or two.
        guess.copy_from_slice(last);
        if let [.., (s1, q1), (s2, q2)] = out.as_slice() {
            let k = (next - s2) / (s2 - s1);
            for ((g, a), b) in guess.iter_mut().zip(q1).zip(q2) {
                *g = b + (b - a) * k;
            }
        }
        let q = ctx
            .solve_ik_near(&goal(next), &guess)
            .filter(|q| max_joint_delta(last, q) <= p.max_joint_step)
            .filter(|q| {
                for ((m, a), b) in mid.iter_mut().zip(last).zip(q) {
                    *m = 0.5 * (a + b);
                }
                // The middle meets the goal there, and turns halfway between the ends (which
                // bounds a free turn's wobble as well as a fixed one's).
                let at = robot.tool_pose(&mid);
                let (off, turn) = goal(0.5 * (s + next)).error(&at);
                turn_at_next = robot.tool_pose(q).rotation;
                let halfway = last_turn.slerp(&turn_at_next, 0.5);
                off <= p.max_deviation
                    && turn <= p.max_deviation
                    && at.rotation.angle_to(&halfway) <= p.max_deviation
            });
        match q {
            Some(q) => {
                // A halved step stays halved: growing it again would fail and halve at every
                // other point where the joints move fast.
                out.push((next, q));
                s = next;
                last_turn = turn_at_next;
            }
            None if halvings < MAX_HALVINGS => {
                halvings += 1;
                ds *= 0.5;
            }
            None => break,
        }
    }
    out
}

/// The straight tool motion from `t0` (where `q0` puts the tool) to `t1` as one segment of
/// primitive `name` in `contact`, each point's configuration made by `config(s, q)`; `None` when
/// not even its first step was followed. True when it reached `t1`.
#[allow(clippy::too_many_arguments)]
pub fn straight_segment(
    ctx: &mut PropagateCtx,
    name: &str,
    contact: Contact,
    q0: &[f64],
    t0: &Iso3,
    t1: &Iso3,
    p: &CartesianParams,
    mut config: impl FnMut(f64, Vec<f64>) -> Config,
) -> (Option<Segment>, bool) {
    let path = follow(ctx, q0, points(t0, t1, p), p, |s| {
        pose_goal(&interpolate(t0, t1, s))
    });
    let complete = path.last().is_some_and(|(s, _)| *s >= 1.0);
    if path.is_empty() {
        return (None, false);
    }
    let mut waypoints = vec![config(0.0, q0.to_vec())];
    waypoints.extend(path.into_iter().map(|(s, q)| config(s, q)));
    let segment = Segment {
        primitive: name.to_owned(),
        contact,
        waypoints,
    };
    (Some(segment), complete)
}

/// Largest absolute difference of two joint vectors.
pub fn max_joint_delta(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
