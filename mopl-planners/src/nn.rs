//! `BucketIndex`: an exact nearest-neighbour index for composed spaces.
//!
//! Vertices are grouped by their object poses (transit runs share them), and every group has
//! a lower bound from the metric. When the query's robot is defined and the metric offers a
//! tool bound (`distance ≥ β·‖Δtool‖`), candidates come from a kd-tree over tool positions
//! (kiddo) in order of tool distance, and the search stops once β·‖Δtool‖ exceeds the best
//! distance found. Otherwise every group whose bound does not exceed the best is scanned.
//! Ties go to the smallest vertex id, as in the linear scan, so answers are identical.

use std::collections::HashMap;
use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use mopl_core::metric::{Metric, MetricBounds, Query, ToolBox};
use mopl_core::nn::consider;
use mopl_core::{Config, IndexBuilder, Iso3, NearestIndex, ObjectPose};

/// Builds [`BucketIndex`]es.
#[derive(Debug, Clone)]
pub struct BucketIndexBuilder {
    name: String,
}

impl BucketIndexBuilder {
    /// The builder, registered as `name`.
    pub fn new(name: impl Into<String>) -> Self {
        BucketIndexBuilder { name: name.into() }
    }
}

impl IndexBuilder for BucketIndexBuilder {
    fn name(&self) -> &str {
        &self.name
    }

    fn build(&self) -> Box<dyn NearestIndex> {
        Box::new(BucketIndex::new())
    }
}

/// The metric's lower bound over a group, 0 when the metric has none.
fn group_bound(bounds: Option<&dyn MetricBounds>, b: &Bucket, q: &Query) -> f64 {
    bounds.map_or(0.0, |m| m.group_lower_bound(&b.objects, &b.tools, q))
}

/// Vertices that share one assignment of object poses.
#[derive(Debug, Clone)]
struct Bucket {
    objects: Vec<ObjectPose>,
    ids: Vec<usize>,
    tools: ToolBox,
}

/// Tail size below which new vertices are scanned rather than put into the kd-tree.
const MIN_TAIL: usize = 64;
/// Neighbours fetched from the kd-tree before falling back to a radius query.
const FIRST_BATCH: usize = 16;

/// The index. Answers equal [`mopl_core::LinearScan`]'s, ties included.
#[derive(Default)]
pub struct BucketIndex {
    buckets: Vec<Bucket>,
    // Only for lookup; iteration always goes through `buckets`, so answers are deterministic.
    by_key: HashMap<Vec<u64>, usize>,
    bucket_of: Vec<u32>,
    tools: Vec<[f64; 3]>,
    // Tool positions of vertices `0..built`; later ones are the tail, scanned directly. The
    // immutable tree is rebuilt as the tail grows (amortised O(log n) per insertion): kiddo's
    // mutable tree refuses buckets of points that share a coordinate, which planar robots and
    // straight pushes produce all the time.
    tree: Option<ImmutableKdTree<f64, 3>>,
    built: usize,
}

impl std::fmt::Debug for BucketIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BucketIndex")
            .field("vertices", &self.tools.len())
            .field("buckets", &self.buckets.len())
            .finish()
    }
}

fn key(objects: &[ObjectPose]) -> Vec<u64> {
    objects
        .iter()
        .flat_map(|o| [o.x, o.y, o.z, o.yaw].map(f64::to_bits))
        .collect()
}

/// Slack for comparing a bound with a distance computed in another order of operations.
fn slack(best: f64) -> f64 {
    1e-9 * (1.0 + best.abs())
}

impl BucketIndex {
    /// An empty index.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of distinct object assignments.
    pub fn bucket_count(&self) -> usize {
        self.buckets.len()
    }

    fn rebuild(&mut self) {
        self.tree = ImmutableKdTree::new_from_slice(&self.tools).ok();
        self.built = if self.tree.is_some() {
            self.tools.len()
        } else {
            0
        };
    }

    fn scan_buckets(
        &self,
        q: &Query,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)> {
        let mb = metric.bounds();
        let bounds: Vec<f64> = self.buckets.iter().map(|b| group_bound(mb, b, q)).collect();
        let scan = |b: usize, best: &mut Option<(usize, f64)>| {
            for &id in &self.buckets[b].ids {
                consider(best, id, q, metric, configs, tools);
            }
        };
        // The most promising bucket first gives a tight bound; then every bucket whose bound
        // does not exceed it (an equal bound may hide a tie with a smaller id).
        let first = bounds
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i)?;
        let mut best = None;
        scan(first, &mut best);
        for (b, lb) in bounds.iter().enumerate() {
            if b != first && !best.is_some_and(|(_, bd)| *lb > bd + slack(bd)) {
                scan(b, &mut best);
            }
        }
        best
    }

    fn by_tool(
        &self,
        q: &Query,
        p: [f64; 3],
        beta: f64,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)> {
        let mb = metric.bounds();
        let mut bounds = vec![f64::NAN; self.buckets.len()];
        let mut best: Option<(usize, f64)> = None;
        let mut eval = |id: usize, best: &mut Option<(usize, f64)>| {
            let b = self.bucket_of[id] as usize;
            if bounds[b].is_nan() {
                bounds[b] = group_bound(mb, &self.buckets[b], q);
            }
            if best.is_some_and(|(_, bd)| bounds[b] > bd + slack(bd)) {
                return;
            }
            consider(best, id, q, metric, configs, tools);
        };
        for id in self.built..self.tools.len() {
            eval(id, &mut best);
        }
        let Some(tree) = &self.tree else {
            return best;
        };
        let beyond = |gap2: f64, best: Option<(usize, f64)>| {
            best.is_some_and(|(_, bd)| beta * gap2.sqrt() > bd + slack(bd))
        };
        // The nearest tools first: often the bound then excludes everything else.
        let batch = tree
            .query(&p)
            .nearest_n::<SquaredEuclidean<f64>>(NonZero::new(FIRST_BATCH).expect("non-zero"))
            .execute();
        for r in &batch {
            if beyond(r.distance, best) {
                return best;
            }
            eval(r.item as usize, &mut best);
        }
        if batch.len() < FIRST_BATCH {
            return best;
        }
        // Otherwise the objects decide (the sample moves objects that the nearest tools
        // would also have to move): one pass over the groups, each pruned by its own bound
        // and each vertex by the tool bound.
        for (b, bucket) in self.buckets.iter().enumerate() {
            if bounds[b].is_nan() {
                bounds[b] = group_bound(mb, bucket, q);
            }
            if best.is_some_and(|(_, bd)| bounds[b] > bd + slack(bd)) {
                continue;
            }
            for &id in &bucket.ids {
                let t = &self.tools[id];
                let gap2 = (t[0] - p[0]).powi(2) + (t[1] - p[1]).powi(2) + (t[2] - p[2]).powi(2);
                if !beyond(gap2, best) {
                    consider(&mut best, id, q, metric, configs, tools);
                }
            }
        }
        best
    }
}

impl NearestIndex for BucketIndex {
    fn insert(&mut self, id: usize, config: &Config, tool: &Iso3) {
        debug_assert_eq!(id, self.tools.len(), "ids are dense");
        let t = tool.translation.vector;
        let t = [t.x, t.y, t.z];
        let k = key(&config.objects);
        let b = *self.by_key.entry(k).or_insert_with(|| {
            self.buckets.push(Bucket {
                objects: config.objects.clone(),
                ids: Vec::new(),
                tools: ToolBox::point(t),
            });
            self.buckets.len() - 1
        });
        self.buckets[b].ids.push(id);
        self.buckets[b].tools.include(t);
        self.bucket_of.push(b as u32);
        self.tools.push(t);
        if self.tools.len() - self.built > MIN_TAIL.max(self.built / 4) {
            self.rebuild();
        }
    }

    fn nearest(
        &self,
        q: &Query,
        metric: &dyn Metric,
        configs: &[Config],
        tools: &[Iso3],
    ) -> Option<(usize, f64)> {
        let beta = metric.bounds().map_or(0.0, |b| b.tool_lower_bound_factor());
        match &q.tool {
            Some(t) if beta > 0.0 && beta.is_finite() => {
                let v = t.translation.vector;
                self.by_tool(q, [v.x, v.y, v.z], beta, metric, configs, tools)
            }
            _ => self.scan_buckets(q, metric, configs, tools),
        }
    }

    fn len(&self) -> usize {
        self.tools.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ApproachParams, SummedMetric, SummedMetricParams};
    use mopl_core::metric::Order;
    use mopl_core::{LinearScan, Sample};
    use proptest::prelude::*;

    /// Configurations on a coarse grid, so that many share object poses and tool positions
    /// (the cases where ties and shared buckets matter).
    fn config() -> impl Strategy<Value = Config> {
        (
            prop::collection::vec(-4i32..4, 2),
            prop::collection::vec(prop::option::of((-3i32..3, -3i32..3)), 3),
        )
            .prop_map(|(q, objs)| Config {
                robot: q.into_iter().map(|v| v as f64 * 0.25).collect(),
                objects: objs
                    .into_iter()
                    .enumerate()
                    .map(|(i, o)| {
                        let (x, y) = o.unwrap_or((i as i32, 0));
                        ObjectPose::new(x as f64 * 0.3, y as f64 * 0.3, 0.5, 0.0)
                    })
                    .collect(),
            })
    }

    fn sample() -> impl Strategy<Value = (Sample, Order)> {
        (
            config(),
            prop::bool::ANY,
            prop::collection::vec(prop::bool::ANY, 3),
            prop::bool::ANY,
        )
            .prop_map(|(c, robot, objs, fwd)| {
                let mut s = Sample::full(&c);
                if !robot {
                    s.robot = None;
                }
                for (o, keep) in s.objects.iter_mut().zip(objs) {
                    if !keep {
                        *o = None;
                    }
                }
                (
                    s,
                    if fwd {
                        Order::FromVertex
                    } else {
                        Order::ToVertex
                    },
                )
            })
    }

    fn tool(q: &[f64]) -> Iso3 {
        Iso3::translation(q[0], q[1], 0.5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn same_answers_as_linear_scan(
            configs in prop::collection::vec(config(), 1..400),
            queries in prop::collection::vec(sample(), 1..20),
            weights in (0.0..2.0_f64, 0.0..2.0_f64, 0.0..2.0_f64, 0.0..0.5_f64),
        ) {
            let metric = SummedMetric::new("summed", SummedMetricParams {
                joint_weight: weights.0,
                position_weight: weights.1,
                move_to_object_factor: weights.2,
                approach: ApproachParams::Behind(weights.3),
                orientation_weight: 0.0,
                ..Default::default()
            }).unwrap();
            let tools: Vec<Iso3> = configs.iter().map(|c| tool(&c.robot)).collect();
            let mut fast = BucketIndex::new();
            let mut slow = LinearScan::default();
            for (id, (c, t)) in configs.iter().zip(&tools).enumerate() {
                fast.insert(id, c, t);
                slow.insert(id, c, t);
                if id % 37 == 0 {
                    // Query while the index grows, across kd-tree rebuilds.
                    for (s, dir) in &queries {
                        let q = Query { sample: s.clone(), tool: s.robot.as_ref().map(|r| tool(r)), order: *dir };
                        prop_assert_eq!(
                            fast.nearest(&q, &metric, &configs[..=id], &tools[..=id]),
                            slow.nearest(&q, &metric, &configs[..=id], &tools[..=id])
                        );
                    }
                }
            }
            for (s, dir) in &queries {
                let q = Query { sample: s.clone(), tool: s.robot.as_ref().map(|r| tool(r)), order: *dir };
                prop_assert_eq!(fast.nearest(&q, &metric, &configs, &tools), slow.nearest(&q, &metric, &configs, &tools));
            }
        }
    }
}
