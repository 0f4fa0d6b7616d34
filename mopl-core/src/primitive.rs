//! The `Primitive` trait: `is_useful` and `propagate` of the empty-space planner, for transit
//! and transport primitives alike.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::Rng;
use crate::problem::Problem;
use crate::robot::IkGoal;
use crate::space::{Config, ObjectPose};
use crate::trajectory::Segment;

/// Transit primitives leave every object where it is (their segments are in contact kinds that
/// move no object); transport primitives move one, pushed, pulled or held. (A *transfer*, as
/// the MOPL paper and `PlanStats` count them, is one held run only.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PrimitiveKind {
    /// Objects unchanged throughout.
    Transit,
    /// An object moves.
    Transport,
}

/// Where a primitive's tool goes to move an object: so far ahead of the object's centre along
/// the object's horizontal motion (negative: behind, as a push stands; positive: ahead, as a
/// pull does; 0: at the centre, as a grasp does). Metrics that charge the tool's travel to an
/// object may measure it to this point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Distance ahead of the centre along the motion (m).
    pub ahead: f64,
}

/// What `propagate` returns: segments in empty space (no collision checks yet) from the start
/// towards the target, and whether the target was reached.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Propagation {
    /// The motion, possibly empty or partial.
    pub segments: Vec<Segment>,
    /// True when the last segment ends exactly at the target (every coordinate equal, not
    /// within a tolerance), so that a planner may join the motion to a vertex at the target.
    /// A primitive that comes only near the target says false.
    pub reached: bool,
}

/// What a primitive may use while propagating.
pub struct PropagateCtx<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The planner's random generator (for IK restarts, redundancy sampling).
    pub rng: &'a mut Rng,
    /// Seconds spent in inverse kinematics so far.
    pub ik_seconds: f64,
    /// Number of IK calls so far.
    pub ik_calls: u64,
    /// Number of IK calls that found no solution.
    pub ik_failures: u64,
    /// What each of the problem's primitives did, for planners that report it (kept by
    /// `mopl_planners::esp`); empty until then.
    pub tallies: Vec<crate::stats::PrimitiveTally>,
}

impl<'a> PropagateCtx<'a> {
    /// A fresh context.
    pub fn new(problem: &'a Problem, rng: &'a mut Rng) -> Self {
        Self {
            problem,
            rng,
            ik_seconds: 0.0,
            ik_calls: 0,
            ik_failures: 0,
            tallies: Vec::new(),
        }
    }

    /// Solves IK with the robot's solver, timing it; `None` when the robot has none or it fails.
    pub fn solve_ik(&mut self, goal: &IkGoal, seed: &[f64]) -> Option<Vec<f64>> {
        self.timed_ik(|ik, rng| ik.solve(goal, seed, rng))
    }

    /// As [`solve_ik`](Self::solve_ik), searching only near `seed` (no random restarts): for
    /// following a path in small steps, where a far solution would be a jump anyway.
    pub fn solve_ik_near(&mut self, goal: &IkGoal, seed: &[f64]) -> Option<Vec<f64>> {
        self.timed_ik(|ik, rng| ik.solve_near(goal, seed, rng))
    }

    fn timed_ik(
        &mut self,
        f: impl FnOnce(&dyn crate::robot::InverseKinematics, &mut Rng) -> Option<Vec<f64>>,
    ) -> Option<Vec<f64>> {
        let ik = self.problem.robot.ik()?;
        let t = Instant::now();
        let q = f(ik, self.rng);
        self.ik_seconds += t.elapsed().as_secs_f64();
        self.ik_calls += 1;
        self.ik_failures += u64::from(q.is_none());
        q
    }
}

/// A manipulation primitive (Definition III.1).
pub trait Primitive: Send + Sync {
    /// The name it is registered under; segments carry it.
    fn name(&self) -> &str;
    /// Transit or transport.
    fn kind(&self) -> PrimitiveKind;
    /// The contact kinds its segments may be in besides `free` (and those of the primitives it
    /// nests), by name; the problem must declare each. None by default.
    fn contact_kinds(&self) -> Vec<&str> {
        Vec::new()
    }
    /// Where the tool goes to move an object, for transport primitives that say; `None` (the
    /// default) says nothing.
    fn approach(&self) -> Option<Approach> {
        None
    }
    /// True when every straight joint-space line with the objects left in place is a motion
    /// this primitive could have made, so post-processing may replace runs of its segments by
    /// shorter straight lines under its name. False (the default) keeps its segments as made.
    fn straight_line_shortcuts(&self) -> bool {
        false
    }
    /// Cheap test: is the pair (from, towards) in the primitive's domain, so that propagating
    /// could make progress? No IK here.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool;
    /// A motion in empty space from `from` towards `towards`; partial when, for example, IK
    /// fails or a maximum length applies.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation;
    /// Static findings about this primitive in `problem`, for `mopl check`: why it can never
    /// act (a push with no object it can push), or which starts and goals it cannot reach (an
    /// object out of the arm's reach for a grasp). Findings about the primitive itself take the
    /// subject `Subject::Primitive(usize::MAX)`, which the caller replaces by its index. The
    /// default finds nothing.
    fn diagnose(&self, problem: &Problem, rng: &mut Rng) -> Vec<crate::diagnose::Finding> {
        let _ = (problem, rng);
        Vec::new()
    }
    /// A robot configuration, found from `seed`, in which this primitive holds `object` at
    /// `pose` in free space, for samplers that place held objects in the free-space box. `None`
    /// (the default) when the primitive does not hold objects or no such configuration was found.
    fn hold_config(
        &self,
        object: usize,
        pose: &ObjectPose,
        seed: &[f64],
        ctx: &mut PropagateCtx,
    ) -> Option<Vec<f64>> {
        let _ = (object, pose, seed, ctx);
        None
    }
}
