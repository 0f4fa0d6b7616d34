//! The vocabulary of mopl: the composed space X = R × O1 × … × On, samples with undefined
//! subspaces, goal sets, the plugin traits (`Robot`, `Primitive`, `Sampler`, `Metric`,
//! `NearestIndex`, `Planner`), the collision world, trajectories, outcomes and statistics.
//!
//! The key decision: every plugin sees the problem only through these types, and this crate does
//! no parsing and no file IO, so a third-party crate can add a primitive, robot, sampler, metric or
//! planner by implementing a trait here and registering a factory in `mopl-scenarios`.

pub mod collision;
pub mod conformance;
pub mod contact;
pub mod cost;
pub mod diagnose;
pub mod error;
pub mod goal;
pub mod grasp;
pub mod metric;
pub mod nn;
pub mod planner;
pub mod primitive;
pub mod problem;
pub mod robot;
pub mod sampler;
pub mod shape;
pub mod space;
pub mod stats;
pub mod termination;
#[cfg(test)]
mod test_ball;
pub mod trajectory;
pub mod validate;

pub use collision::{BodyId, CollisionWorld};
pub use contact::{
    Contact, ContactKind, ContactKindId, ContactKinds, Motion, ObjectRules, Side, Touch, When,
};
pub use diagnose::{Finding, Severity, Subject};
pub use error::{CoreError, ParamError, TaskError};
pub use goal::{CoordGoal, Goal, ObjectGoal};
pub use grasp::{Grasp, GraspFamily, GraspOffset};
pub use metric::{Metric, MetricBounds, Order, Query, ToolBox, VertexView};
pub use nn::{IndexBuilder, LinearScan, LinearScanBuilder, NearestIndex};
pub use planner::{PlanContext, Planner, PlannerSpecs};
pub use primitive::{Primitive, PrimitiveKind, PropagateCtx, Propagation};
pub use problem::{Object, Problem, SamplingBox, Support};
pub use robot::{IkGoal, InverseKinematics, JointLimit, Link, Orientation, Robot};
pub use sampler::{Sampler, TreeRoot, TreeSampler};
pub use shape::{Shape, ShapeError};
pub use space::{Config, ObjectPose, Sample, Space};
pub use stats::{Outcome, OutcomeKind, PlanStats, PrimitiveTally, SearchReport, Stopwatch};
pub use termination::Termination;
pub use trajectory::{Segment, Trajectory};
pub use validate::{
    Report, ValidationOptions, Violation, ViolationKind, validate, validate_motion,
};

/// The random generator every planner and plugin draws from: seeded, portable, reproducible.
pub type Rng = rand_chacha::ChaCha8Rng;

/// Poses and vectors used throughout (nalgebra; parry types appear only inside `collision`).
pub type Iso3 = nalgebra::Isometry3<f64>;
/// A 3-D point.
pub type Point3 = nalgebra::Point3<f64>;
/// A 3-D vector.
pub type Vec3 = nalgebra::Vector3<f64>;
