//! Manipulation primitives for mopl: `Transit` and `Push`.
//!
//! The key decision: primitives plan in empty space only (no collision checks); the planner
//! checks and truncates what they return. Primitives may nest others (`Push` reaches its
//! pushing pose through `Transit`), and each labels its segments with its name and contact
//! state, so the validator can re-check every motion independently.

pub mod push;
pub mod transit;

pub use push::{Push, PushParams};
pub use transit::{Transit, TransitParams};
