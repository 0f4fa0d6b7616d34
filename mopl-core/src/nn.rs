//! The nearest-neighbour index trait and the linear-scan reference every faster index must match.

use crate::Iso3;
use crate::metric::{Metric, Query, VertexView};
use crate::space::Config;

/// An index over a tree's vertices. Ties are broken towards the smallest vertex id, so that all
/// indexes return identical answers.
pub trait NearestIndex: Send {
    /// Registers vertex `id` (ids are dense and increasing) with its tool pose.
    fn insert(&mut self, id: usize, config: &Config, tool: &Iso3);
    /// The vertex nearest to `q` under `metric` and its distance; `None` when empty.
    fn nearest(
        &self,
        q: &Query,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)>;
    /// Number of vertices indexed.
    fn len(&self) -> usize;
    /// True when nothing is indexed.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Makes empty indexes of one kind: what a scenario chooses and a planner builds its trees'
/// indexes with.
pub trait IndexBuilder: Send + Sync {
    /// Registered name.
    fn name(&self) -> &str;
    /// A new, empty index.
    fn build(&self) -> Box<dyn NearestIndex>;
}

/// Builds [`LinearScan`]s.
#[derive(Debug, Clone)]
pub struct LinearScanBuilder {
    name: String,
}

impl LinearScanBuilder {
    /// The builder, registered as `name`.
    pub fn new(name: impl Into<String>) -> Self {
        LinearScanBuilder { name: name.into() }
    }
}

impl IndexBuilder for LinearScanBuilder {
    fn name(&self) -> &str {
        &self.name
    }

    fn build(&self) -> Box<dyn NearestIndex> {
        Box::new(LinearScan::default())
    }
}

/// The tie rule every index shares: is vertex `id` at distance `d` better than `best`? Equal
/// distances go to the smaller id, so different indexes return identical answers.
pub fn better(best: Option<(usize, f64)>, id: usize, d: f64) -> bool {
    best.is_none_or(|(bi, bd)| d < bd || (d == bd && id < bi))
}

/// Measures vertex `id` against `q` and keeps it in `best` when it is better (the shared tie
/// rule); the step every index repeats for the vertices it cannot exclude.
pub fn consider(
    best: &mut Option<(usize, f64)>,
    id: usize,
    q: &Query,
    metric: &dyn Metric,
    configs: &[Config],
    tools: &[Iso3],
) {
    let d = metric.distance(
        VertexView {
            config: &configs[id],
            tool: &tools[id],
        },
        q,
    );
    if better(*best, id, d) {
        *best = Some((id, d));
    }
}

/// The reference: compares against every vertex. Ids are dense, so a count is all it keeps.
#[derive(Debug, Default, Clone)]
pub struct LinearScan {
    len: usize,
}

impl NearestIndex for LinearScan {
    fn insert(&mut self, id: usize, _config: &Config, _tool: &Iso3) {
        debug_assert_eq!(id, self.len, "ids are dense");
        self.len = id + 1;
    }

    fn nearest(
        &self,
        q: &Query,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)> {
        let mut best = None;
        for id in 0..self.len {
            consider(&mut best, id, q, metric, configs, tools);
        }
        best
    }

    fn len(&self) -> usize {
        self.len
    }
}
