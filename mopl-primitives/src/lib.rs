//! Manipulation primitives for mopl: `Transit`, `Push`, and for arms `Pickup` and
//! `TransferRigid`.
//!
//! The key decision: primitives plan in empty space only (no collision checks); the planner
//! checks and truncates what they return. Primitives may nest others (`Push` reaches its
//! pushing pose through `Transit`), and each labels its segments with its name and contact
//! state, so the validator can re-check every motion independently.

pub mod cartesian;
#[cfg(test)]
mod fixtures;
pub mod grasp;
pub mod pickup;
pub mod push;
pub mod transfer;
pub mod transit;

pub use cartesian::CartesianParams;
pub use grasp::GraspParams;
pub use pickup::{Pickup, PickupParams};
pub use push::{Push, PushParams};
pub use transfer::{TransferRigid, TransferRigidParams};
pub use transit::{Transit, TransitParams};
