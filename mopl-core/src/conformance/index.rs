//! The nearest-neighbour index law: an index answers every query exactly as [`LinearScan`], the
//! reference, does: the same vertex and the same distance, ties to the smaller id.

use super::*;

/// Checks the index `builder` makes against [`LinearScan`] on `cases` vertices drawn by
/// `sampler` (completed with the problem's start, and some sharing object poses, as tree
/// vertices do), inserted one by one: after each insertion a query for a fresh sample, in
/// either order and with the robot part defined or not, must get the same answer (vertex id
/// and distance, bit for bit) from both. Also `len` must count the insertions.
pub fn check_index(
    builder: &dyn IndexBuilder,
    problem: &Problem,
    sampler: &dyn Sampler,
    metric: &dyn Metric,
    rng: &mut Rng,
    cases: usize,
) -> Result<(), String> {
    let name = builder.name();
    let fail = |law: String| Err(format!("index `{name}`: {law}"));
    let mut index = builder.build();
    let mut reference = LinearScan::default();
    if !index.is_empty() {
        return fail(format!("a new index holds {} vertices", index.len()));
    }
    let mut configs: Vec<Config> = Vec::new();
    let mut tools: Vec<Iso3> = Vec::new();
    for id in 0..cases {
        // Every third vertex keeps the previous one's objects: groups of equal poses.
        let mut c = sample_for(sampler, problem, root(rng), rng).complete(&problem.start);
        if id % 3 == 2 {
            c.objects = configs[id - 1].objects.clone();
        }
        let t = tool_of(problem, &c);
        index.insert(id, &c, &t);
        reference.insert(id, &c, &t);
        configs.push(c);
        tools.push(t);
        if index.len() != id + 1 {
            return fail(format!(
                "len() is {} after {} insertions",
                index.len(),
                id + 1
            ));
        }
        let mut s = sample_for(sampler, problem, root(rng), rng);
        if rng.random_bool(0.3) {
            s.robot = None;
        }
        // Now and then the query is a vertex itself: a distance of 0, and ties.
        if rng.random_bool(0.2) {
            s = Sample::full(&configs[rng.random_range(0..configs.len())]);
        }
        let q = query(problem, s, order(rng));
        let got = index.nearest(&q, metric, &configs, &tools);
        let want = reference.nearest(&q, metric, &configs, &tools);
        let same = match (got, want) {
            (Some((a, da)), Some((b, db))) => a == b && da.to_bits() == db.to_bits(),
            (None, None) => true,
            _ => false,
        };
        if !same {
            return fail(format!(
                "with {} vertices, query {q:?} gets {got:?}; the linear scan says {want:?}",
                id + 1
            ));
        }
    }
    Ok(())
}
