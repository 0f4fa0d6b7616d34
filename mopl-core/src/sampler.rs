//! The `Sampler` trait: random points of X for planners that grow graphs towards samples,
//! possibly with undefined subspaces, and the optional capability of treating trees grown from
//! the start and from the goal differently.

use crate::Rng;
use crate::problem::Problem;
use crate::space::{ObjectPose, Sample};

/// Draws samples of X.
pub trait Sampler: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// A sample of X; subspaces may be left undefined.
    fn sample(&self, problem: &Problem, rng: &mut Rng) -> Sample;
    /// A random joint vector within the limits.
    fn robot(&self, problem: &Problem, rng: &mut Rng) -> Vec<f64>;
    /// A random resting pose for object `i` (on some support surface).
    fn object_pose(&self, problem: &Problem, i: usize, rng: &mut Rng) -> ObjectPose;
    /// Optional capability: samples that depend on which end of the task a tree grows from
    /// (a bidirectional planner's start and goal trees). `None` (the default): every tree is
    /// given [`sample`](Sampler::sample).
    fn per_tree(&self) -> Option<&dyn TreeSampler> {
        None
    }
}

/// Which end of the task a tree grows from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TreeRoot {
    /// A tree rooted at the start, grown forwards.
    Start,
    /// A tree rooted in the goal set, grown backwards.
    Goal,
}

/// A sampler that treats trees rooted at the start and in the goal differently (say, mirroring
/// its biases towards the start and the goal).
pub trait TreeSampler: Send + Sync {
    /// A sample for growing a tree rooted at `root`.
    fn sample_for(&self, problem: &Problem, root: TreeRoot, rng: &mut Rng) -> Sample;
}

/// A sample for a tree rooted at `root`: through the sampler's [`TreeSampler`] when it has one.
pub fn sample_for(
    sampler: &dyn Sampler,
    problem: &Problem,
    root: TreeRoot,
    rng: &mut Rng,
) -> Sample {
    match sampler.per_tree() {
        Some(t) => t.sample_for(problem, root, rng),
        None => sampler.sample(problem, rng),
    }
}
