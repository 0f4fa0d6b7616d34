//! The `Metric` trait: ρ between a tree vertex and a (possibly partial) sample, in the direction
//! the tree grows, with an optional lower bound that nearest-neighbour indexes may prune with.

use crate::Iso3;
use crate::space::{Config, ObjectPose, Sample};

/// Which way the motion runs between a vertex and a query.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// From the vertex to the query (the forward tree).
    Forward,
    /// From the query to the vertex (the backward tree).
    Backward,
}

/// A tree vertex as a metric sees it: its configuration and its cached tool pose.
#[derive(Debug, Clone, Copy)]
pub struct VertexView<'a> {
    /// The configuration.
    pub config: &'a Config,
    /// `robot.tool_pose(config.robot)`, computed once when the vertex was added.
    pub tool: &'a Iso3,
}

/// A nearest-neighbour query: a sample, its tool pose when its robot is defined, a direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// The sample; undefined subspaces take the vertex's value.
    pub sample: Sample,
    /// Tool pose of the sample's robot configuration, if defined.
    pub tool: Option<Iso3>,
    /// Direction of motion.
    pub direction: Direction,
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
    /// ρ(vertex, query) in the query's direction.
    fn distance(&self, v: VertexView, q: &Query) -> f64;
    /// A lower bound of `distance` over every vertex whose object poses are `objects` and whose
    /// tool position lies in `tools`, whatever its robot configuration. Indexes group vertices
    /// by object poses and skip groups whose bound exceeds the best distance found. 0 is always
    /// correct.
    fn group_lower_bound(&self, objects: &[ObjectPose], tools: &ToolBox, q: &Query) -> f64 {
        let _ = (objects, tools, q);
        0.0
    }

    /// A factor β ≥ 0 such that, whenever the query's tool pose is defined,
    /// `distance(v, q) ≥ β · ‖tool(v) − tool(q)‖` (positions) for every vertex. Indexes over tool
    /// positions prune with it. 0, the default, disables that pruning.
    fn tool_lower_bound_factor(&self) -> f64 {
        0.0
    }
}
