//! The conformance kit: the laws every robot, sampler, metric, primitive, nearest-neighbour index
//! and planner must obey, checked on a built problem, so that one test can run every registered
//! plugin through them and a new plugin is covered without a test of its own.
//!
//! It is always compiled (no feature to enable), so a third-party crate that takes it from its
//! tests builds mopl-core once, not a second time with other features.
//!
//! Each check takes the plugin as a trait object, the problem it was built for and a generator,
//! and returns the first violated law, with the offending values, as `Err(String)`. A violation
//! never panics, so a caller running many plugins can report which one failed and go on.
//! The laws are the ones the traits document; where a law needs a tolerance, the constant
//! below says why.

use std::time::Duration;

use rand::RngExt;

use crate::metric::{Metric, Order, Query, ToolBox, VertexView};
use crate::nn::{IndexBuilder, LinearScan, NearestIndex};
use crate::planner::{PlanContext, Planner};
use crate::primitive::{Primitive, PrimitiveKind, PropagateCtx, Propagation};
use crate::problem::Problem;
use crate::robot::{IkGoal, Orientation, Robot};
use crate::sampler::{Sampler, TreeRoot, sample_for};
use crate::space::{Config, ObjectPose, Sample};
use crate::termination::Termination;
use crate::validate::{ValidationOptions, validate, validate_motion};
use crate::{Iso3, Point3, Rng, Vec3};

/// Tolerance of the joint-limit laws, the one `Problem::new` and the validator use.
const LIMIT_TOLERANCE: f64 = 1e-9;

/// Relative slack of the laws that compare a bound with what it bounds: both sides are sums of
/// a few rounded terms, so they may differ by rounding where the bound is tight.
pub const BOUND_SLACK: f64 = 1e-9;

/// Largest position error (m) of an IK solution. The trait asks for the tool "at" the goal;
/// numerical solvers meet it to within their own tolerance, far below this.
pub const IK_POSITION_TOLERANCE: f64 = 1e-3;

/// Largest orientation error (rad) of an IK solution, for the same reason.
pub const IK_ANGLE_TOLERANCE: f64 = 1e-2;

/// Steps along a straight joint-space motion at which link points are measured for the
/// displacement law; the travel summed over steps never exceeds the true path length, so a
/// sum above the bound is a real violation.
pub const DISPLACEMENT_STEPS: usize = 32;

/// How many attempts per requested case [`check_primitive`] may make: from most start-like
/// configurations towards most targets a given primitive is not useful.
pub const ATTEMPTS_PER_CASE: usize = 25;

/// The most configurations [`check_primitive`] keeps to start propagations from.
const POOL_CAPACITY: usize = 64;

/// `a ≤ b` up to [`BOUND_SLACK`].
fn at_most(a: f64, b: f64) -> bool {
    a <= b + BOUND_SLACK * b.abs().max(1.0)
}

/// Every coordinate of `c` is finite.
fn finite_config(c: &Config) -> bool {
    c.robot.iter().all(|v| v.is_finite()) && c.objects.iter().all(finite_pose)
}

/// Every coordinate of `p` is finite.
fn finite_pose(p: &ObjectPose) -> bool {
    [p.x, p.y, p.z, p.yaw].iter().all(|v| v.is_finite())
}

/// Translation and rotation of `t` are finite.
fn finite_iso(t: &Iso3) -> bool {
    t.translation.vector.iter().all(|v| v.is_finite())
        && t.rotation.coords.iter().all(|v| v.is_finite())
}

/// `q` has the robot's dimension and lies within its limits; the first joint outside if not.
fn joints_within(robot: &dyn Robot, q: &[f64]) -> Result<(), String> {
    if q.len() != robot.dof() {
        return Err(format!("{} joints, the robot has {}", q.len(), robot.dof()));
    }
    for (j, (l, v)) in robot.limits().iter().zip(q).enumerate() {
        if !v.is_finite() || !l.contains(*v, LIMIT_TOLERANCE) {
            return Err(format!("joint {j} = {v} outside [{}, {}]", l.min, l.max));
        }
    }
    Ok(())
}

/// The tool pose of `c`, as a tree caches it for a vertex.
fn tool_of(problem: &Problem, c: &Config) -> Iso3 {
    problem.robot.tool_pose(&c.robot)
}

/// The query a planner would make for sample `s`: the tool pose of its robot part when defined.
fn query(problem: &Problem, s: Sample, order: Order) -> Query {
    let tool = s.robot.as_ref().map(|q| problem.robot.tool_pose(q));
    Query {
        sample: s,
        tool,
        order,
    }
}

/// A random order, so metrics are tried for motions from and to a vertex.
fn order(rng: &mut Rng) -> Order {
    if rng.random_bool(0.5) {
        Order::FromVertex
    } else {
        Order::ToVertex
    }
}

/// A random tree root, so samplers are tried for both trees of a bidirectional planner.
fn root(rng: &mut Rng) -> TreeRoot {
    if rng.random_bool(0.5) {
        TreeRoot::Start
    } else {
        TreeRoot::Goal
    }
}

/// Joint vectors uniform within the limits (±π for an unbounded joint) and objects uniform on a
/// random support, for checks of a scenario whose planner uses no sampler.
#[derive(Debug, Clone, Copy, Default)]
pub struct UniformSampler;

impl Sampler for UniformSampler {
    fn name(&self) -> &str {
        "uniform"
    }

    fn sample(&self, problem: &Problem, rng: &mut Rng) -> Sample {
        Sample {
            robot: Some(self.robot(problem, rng)),
            objects: (0..problem.objects.len())
                .map(|i| (!problem.supports.is_empty()).then(|| self.object_pose(problem, i, rng)))
                .collect(),
        }
    }

    fn robot(&self, problem: &Problem, rng: &mut Rng) -> Vec<f64> {
        problem
            .robot
            .limits()
            .iter()
            .map(|l| {
                let (lo, hi) = (
                    l.min.max(-std::f64::consts::PI),
                    l.max.min(std::f64::consts::PI),
                );
                let (lo, hi) = if lo <= hi { (lo, hi) } else { (l.min, l.min) };
                if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    lo
                }
            })
            .collect()
    }

    fn object_pose(&self, problem: &Problem, i: usize, rng: &mut Rng) -> ObjectPose {
        let start = problem.start.objects[i];
        let Some(s) = problem
            .supports
            .get(rng.random_range(0..problem.supports.len().max(1)))
        else {
            return start;
        };
        let within = |rng: &mut Rng, (lo, hi): (f64, f64)| {
            if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            }
        };
        ObjectPose::new(within(rng, s.x), within(rng, s.y), s.z, start.yaw)
            .with_attitude(start.attitude)
    }
}

mod index;
mod metric;
mod planner;
mod primitive;
mod robot;
mod sampler;
#[cfg(test)]
mod tests;

pub use index::check_index;
pub use metric::check_metric;
pub use planner::{PlanInputs, PlannerReport, check_planner};
pub use primitive::{PrimitiveReport, check_primitive};
pub use robot::check_robot;
pub use sampler::check_sampler;
