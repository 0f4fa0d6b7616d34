//! The `Sampler` trait: random points of X for tree growth, possibly with undefined subspaces.

use crate::Rng;
use crate::metric::Direction;
use crate::problem::Problem;
use crate::space::{ObjectPose, Sample};

/// Draws samples of X.
pub trait Sampler: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// A sample for growing a tree that grows in `direction` (forward from the start, or
    /// backward from the goal), so a sampler may treat the start and the goal asymmetrically.
    fn sample(&self, problem: &Problem, direction: Direction, rng: &mut Rng) -> Sample;
    /// A random joint vector within the limits.
    fn robot(&self, problem: &Problem, rng: &mut Rng) -> Vec<f64>;
    /// A random resting pose for object `i` (on some support surface).
    fn object_pose(&self, problem: &Problem, i: usize, rng: &mut Rng) -> ObjectPose;
}
