//! Planners for mopl: `MoplRrt`, the bidirectional multi-modal RRT of Algorithm 1 of Jentzsch,
//! Gaschler, Khatib and Knoll, "MOPL: A Multi-Modal Path Planner for Generic Manipulation
//! Tasks" (IROS 2015), with its summed metric and sampler, nearest-neighbour indexes and path
//! shortcutting; `RmrStar`, the asymptotically optimal manipulation roadmap of Schmitt et al.,
//! "Optimal, Sampling-Based Manipulation Planning" (ICRA 2017), and `Ptr`, Hauser's
//! Probabilistic Tree of Roadmaps, its baseline.
//!
//! The key decision: the planner knows no primitive, robot or scenario format; it chains the
//! problem's primitives through the empty-space planner and checks what they return against the
//! collision world, so new primitives and robots need no change here.

pub mod esp;
pub mod extend;
#[cfg(test)]
mod fixtures;
pub mod focus;
pub mod metric;
pub mod mopl_rrt;
pub mod nn;
pub mod rmr;
pub mod shortcut;
pub mod tree;

pub use metric::{ApproachParams, SummedMetric, SummedMetricParams};
pub use mopl_rrt::{MoplRrt, MoplRrtParams};
pub use nn::{BucketIndex, BucketIndexBuilder};
pub use rmr::{Ptr, PtrParams, RmrStar, RmrStarParams};

pub use focus::{FocusSampler, FocusSamplerParams};
