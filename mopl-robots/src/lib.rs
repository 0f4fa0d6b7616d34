//! Robot kinematics plugins for mopl. For now: a holonomic planar base.
//!
//! The key decision: robots implement `mopl_core::Robot` with forward kinematics that write into
//! caller-owned buffers, so the planner's hot loop never allocates; inverse kinematics is an
//! optional capability (`Robot::ik`), analytic where the robot allows it.

pub mod error;
pub mod planar;

pub use error::RobotError;
pub use planar::{PlanarBase, PlanarBaseParams};
