//! A search tree: vertices (configurations with cached tool poses), parent links, the motion on
//! each edge, and the nearest-neighbour index over the vertices.

use mopl_core::metric::{Metric, Order, Query};
use mopl_core::sampler::TreeRoot;
use mopl_core::{Config, Iso3, NearestIndex, Segment};

/// The motion between a vertex and its parent, forward in time, and which ESP segment it came
/// from (pieces of one segment are joined again when a path is extracted).
#[derive(Debug, Clone)]
pub struct Edge {
    /// The piece of motion.
    pub piece: Segment,
    /// Id of the empty-space-planner segment it is part of.
    pub origin: u64,
}

/// One tree of the bidirectional search.
pub struct Tree {
    /// Forward trees grow from the start; backward trees from goal configurations.
    pub direction: TreeRoot,
    /// Vertex configurations.
    pub configs: Vec<Config>,
    /// Tool pose of each vertex.
    pub tools: Vec<Iso3>,
    /// Parent of each vertex (`None` for roots).
    pub parent: Vec<Option<usize>>,
    /// Edge from the parent (forward tree) or to the parent (backward tree).
    pub edge: Vec<Option<Edge>>,
    nn: Box<dyn NearestIndex>,
}

impl Tree {
    /// An empty tree.
    pub fn new(direction: TreeRoot, nn: Box<dyn NearestIndex>) -> Tree {
        Tree {
            direction,
            configs: Vec::new(),
            tools: Vec::new(),
            parent: Vec::new(),
            edge: Vec::new(),
            nn,
        }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.configs.len()
    }

    /// True when the tree has no vertex.
    pub fn is_empty(&self) -> bool {
        self.configs.is_empty()
    }

    /// Adds a vertex and returns its id.
    pub fn add(
        &mut self,
        config: Config,
        tool: Iso3,
        parent: Option<usize>,
        edge: Option<Edge>,
    ) -> usize {
        let id = self.configs.len();
        self.nn.insert(id, &config, &tool);
        self.configs.push(config);
        self.tools.push(tool);
        self.parent.push(parent);
        self.edge.push(edge);
        id
    }

    /// The order of motions between this tree's vertices and new configurations: away from
    /// the vertices in a forward tree, towards them in a backward one.
    pub fn order(&self) -> Order {
        order_of(self.direction)
    }

    /// The nearest vertex to `q` (whose order must be this tree's).
    pub fn nearest(&self, q: &Query, metric: &dyn Metric) -> Option<(usize, f64)> {
        debug_assert_eq!(q.order, self.order());
        self.nn.nearest(q, metric, &self.configs, &self.tools)
    }

    /// Edges from the root to `v`, in the order of motion (forward tree) or from `v` to the root
    /// (backward tree).
    pub fn path_edges(&self, v: usize) -> Vec<&Edge> {
        let mut out = Vec::new();
        let mut cur = v;
        while let (Some(p), Some(e)) = (self.parent[cur], &self.edge[cur]) {
            out.push(e);
            cur = p;
        }
        if self.direction == TreeRoot::Start {
            out.reverse();
        }
        out
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edge.iter().filter(|e| e.is_some()).count()
    }
}

/// The order of motions of a tree rooted at `root`: from its vertices when it grows forwards
/// from the start, towards them when it grows backwards from the goal.
pub fn order_of(root: TreeRoot) -> Order {
    match root {
        TreeRoot::Start => Order::FromVertex,
        TreeRoot::Goal => Order::ToVertex,
    }
}
