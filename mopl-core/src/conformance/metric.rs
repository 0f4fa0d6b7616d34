//! The metric laws: finite, non-negative, zero on identical configurations, lower bounds below
//! the distance.

use super::*;

/// Checks the metric's contract on `cases` vertices (samples completed with the problem's
/// start), each against a sample, for motions from and to the vertex: the distance is finite and ≥ 0; a
/// vertex is at distance 0 from itself and from every sample that agrees with it where the
/// sample is defined (undefined subspaces take the vertex's value); `group_lower_bound` over
/// the vertex's object poses is at most its distance, for a box holding its tool alone and
/// for a box holding the tools of several vertices with those poses (at most the distance of
/// each of them); `tool_lower_bound_factor` β is finite,
/// ≥ 0, and β · ‖tool(v) − tool(q)‖ ≤ ρ(v, q) whenever the query's tool is defined. Bounds
/// may exceed distances by [`BOUND_SLACK`]. Symmetry is not asked: the trait allows a
/// directional metric.
pub fn check_metric(
    metric: &dyn Metric,
    problem: &Problem,
    sampler: &dyn Sampler,
    rng: &mut Rng,
    cases: usize,
) -> Result<(), String> {
    let name = metric.name();
    let fail = |law: String| Err(format!("metric `{name}`: {law}"));
    let bounds = metric.bounds();
    let beta = bounds.map_or(0.0, |b| b.tool_lower_bound_factor());
    if !(beta.is_finite() && beta >= 0.0) {
        return fail(format!("tool_lower_bound_factor() = {beta}"));
    }
    let distance = |v: &Config, q: &Query| {
        let tool = tool_of(problem, v);
        metric.distance(
            VertexView {
                config: v,
                tool: &tool,
            },
            q,
        )
    };
    for _ in 0..cases {
        let dir = order(rng);
        let v = sample_for(sampler, problem, root(rng), rng).complete(&problem.start);
        let tv = tool_of(problem, &v);
        let itself = query(problem, Sample::full(&v), dir);
        let d = distance(&v, &itself);
        if d != 0.0 {
            return fail(format!("ρ(v, v) = {d:e}, not 0, for v = {v:?} ({dir:?})"));
        }
        let q = query(problem, sample_for(sampler, problem, root(rng), rng), dir);
        let d = distance(&v, &q);
        if !(d.is_finite() && d >= 0.0) {
            return fail(format!("ρ(v, q) = {d} for v = {v:?}, q = {q:?}"));
        }
        let agreeing = q.sample.complete(&v);
        let d0 = distance(&agreeing, &q);
        if d0 != 0.0 {
            return fail(format!(
                "ρ(v, q) = {d0:e}, not 0, for a vertex v = {agreeing:?} that agrees with q = \
                 {q:?} where q is defined"
            ));
        }
        let t = tv.translation.vector;
        let alone = ToolBox::point([t.x, t.y, t.z]);
        let group_bound = |objects: &[ObjectPose], tools: &ToolBox| {
            bounds.map_or(0.0, |b| b.group_lower_bound(objects, tools, &q))
        };
        let lb = group_bound(&v.objects, &alone);
        if !at_most(lb, d) {
            return fail(format!(
                "group_lower_bound = {lb} exceeds ρ(v, q) = {d} for v = {v:?} alone in its \
                 tool box, q = {q:?}"
            ));
        }
        // A group: vertices with v's object poses and other robot configurations.
        let mut group = vec![v.clone()];
        for _ in 0..3 {
            group.push(Config {
                robot: sampler.robot(problem, rng),
                objects: v.objects.clone(),
            });
        }
        let mut tools = alone;
        for w in &group[1..] {
            let t = tool_of(problem, w).translation.vector;
            tools.include([t.x, t.y, t.z]);
        }
        let lb = group_bound(&v.objects, &tools);
        for w in &group {
            let d = distance(w, &q);
            if !at_most(lb, d) {
                return fail(format!(
                    "group_lower_bound = {lb} exceeds ρ(v, q) = {d} for v = {w:?} in the \
                     group's tool box {tools:?}, q = {q:?}"
                ));
            }
            if let Some(tq) = &q.tool {
                let gap = (tool_of(problem, w).translation.vector - tq.translation.vector).norm();
                if !at_most(beta * gap, d) {
                    return fail(format!(
                        "tool_lower_bound_factor {beta} × tool gap {gap} = {} exceeds ρ(v, q) = \
                         {d} for v = {w:?}, q = {q:?}",
                        beta * gap
                    ));
                }
            }
        }
    }
    Ok(())
}
