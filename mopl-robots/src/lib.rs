//! Robot kinematics plugins for mopl: a holonomic planar base, and serial chains loaded from
//! URDF with damped-least-squares inverse kinematics.
//!
//! The key decision: robots implement `mopl_core::Robot` with forward kinematics that write into
//! caller-owned buffers, so the planner's hot loop never allocates; inverse kinematics is an
//! optional capability (`Robot::ik`), analytic where the robot allows it (the planar base) and
//! numeric otherwise (serial chains).

pub mod error;
pub mod ik;
pub mod limits;
pub mod mesh;
pub mod packages;
pub mod planar;
mod self_collision;
pub mod serial;
mod urdf;

pub use error::RobotError;
pub use ik::{ChainIk, DlsIk, DlsParams, Kinematics};
pub use mesh::MeshParams;
pub use packages::Packages;
pub use planar::{PlanarBase, PlanarBaseParams};
pub use serial::{SerialChain, SerialChainParams};
