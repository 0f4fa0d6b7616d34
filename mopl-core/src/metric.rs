//! The `Metric` trait: ρ between a graph vertex and a (possibly partial) sample, for a motion
//! that starts at either of them, with optional lower bounds that nearest-neighbour indexes may
//! prune with.

use crate::Iso3;
use crate::space::{Config, ObjectPose, Sample};

/// Which end of the measured motion the vertex is: a metric need not be symmetric (moving an
/// object costs the travel to it, from wherever the motion starts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Order {
    /// The motion runs from the vertex to the query.
    FromVertex,
    /// The motion runs from the query to the vertex.
    ToVertex,
}

/// A graph vertex as a metric sees it: its configuration and its cached tool pose.
#[derive(Debug, Clone, Copy)]
pub struct VertexView<'a> {
    /// The configuration.
    pub config: &'a Config,
    /// `robot.tool_pose(config.robot)`, computed once when the vertex was added.
    pub tool: &'a Iso3,
}

/// A nearest-neighbour query: a sample, its tool pose when its robot is defined, the order of
/// the motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// The sample; undefined subspaces take the vertex's value.
    pub sample: Sample,
    /// Tool pose of the sample's robot configuration, if defined.
    pub tool: Option<Iso3>,
    /// Which end of the motion the vertex is.
    pub order: Order,
}

/// An axis-aligned box holding the tool positions of a group of vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolBox {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl ToolBox {
    /// The box of one point.
    pub fn point(p: [f64; 3]) -> ToolBox {
        ToolBox { min: p, max: p }
    }

    /// Grows the box to hold `p`.
    pub fn include(&mut self, p: [f64; 3]) {
        for ((lo, hi), v) in self.min.iter_mut().zip(&mut self.max).zip(p) {
            *lo = lo.min(v);
            *hi = hi.max(v);
        }
    }

    /// Euclidean distance from `p` to the box (0 inside).
    pub fn distance_to(&self, p: &crate::Vec3) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let e = (self.min[k] - p[k]).max(p[k] - self.max[k]).max(0.0);
            d2 += e * e;
        }
        d2.sqrt()
    }
}

/// A distance ρ on X. Need not be symmetric (moving objects costs travel), must be ≥ 0 and 0
/// between identical configurations.
pub trait Metric: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// ρ between the vertex and the query, for a motion in the query's order.
    fn distance(&self, v: VertexView, q: &Query) -> f64;
    /// Optional capability: lower bounds that exact indexes prune with. `None` (the default)
    /// leaves indexes to measure every vertex.
    fn bounds(&self) -> Option<&dyn MetricBounds> {
        None
    }
    /// Called once the problem exists, before any distance is measured, for a metric whose
    /// terms depend on it (say, on where the problem's primitives approach objects from). The
    /// default does nothing.
    fn prepare(&mut self, problem: &crate::Problem) {
        let _ = problem;
    }
}

/// Lower bounds of a [`Metric`]'s distance, for indexes that skip whole groups of vertices.
pub trait MetricBounds: Send + Sync {
    /// A lower bound of `distance` over every vertex whose object poses are `objects` and whose
    /// tool position lies in `tools`, whatever its robot configuration. Indexes group vertices
    /// by object poses and skip groups whose bound exceeds the best distance found. 0 is always
    /// correct.
    fn group_lower_bound(&self, objects: &[ObjectPose], tools: &ToolBox, q: &Query) -> f64;

    /// A factor β ≥ 0 such that, whenever the query's tool pose is defined,
    /// `distance(v, q) ≥ β · ‖tool(v) − tool(q)‖` (positions) for every vertex. Indexes over tool
    /// positions prune with it. 0 disables that pruning.
    fn tool_lower_bound_factor(&self) -> f64;
}
