//! The planner laws: every plan valid, its claimed cost its own, a seed's plan the same every
//! time, and a minimum share of seeds solved.

use super::*;

/// What [`check_planner`] measured.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlannerReport {
    /// Runs made, one per seed.
    pub runs: usize,
    /// Runs that returned a plan (each one valid).
    pub solved: usize,
    /// Seeds of the runs that did not solve.
    pub unsolved_seeds: Vec<u64>,
    /// Planning time of every run (s), from its statistics.
    pub total_s: f64,
    /// The slowest run (s).
    pub max_s: f64,
}

impl PlannerReport {
    /// Solved runs over runs (1 for no runs).
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            1.0
        } else {
            self.solved as f64 / self.runs as f64
        }
    }
}

/// What a planner is run with besides its seeds: the problem and the plugins the scenario
/// gives it (those its [`PlannerSpecs`](crate::PlannerSpecs) say it uses).
#[derive(Clone, Copy)]
pub struct PlanInputs<'a> {
    /// The task.
    pub problem: &'a Problem,
    /// The sampler, if the planner uses one.
    pub sampler: Option<&'a dyn Sampler>,
    /// The metric, if the planner uses one.
    pub metric: Option<&'a dyn Metric>,
    /// The index, if the scenario chose one.
    pub index: Option<&'a dyn IndexBuilder>,
}

/// Runs `planner` once per seed with a budget of `time_limit` and checks its contract: it is
/// given the sampler and metric its specs ask for; a solved outcome carries a plan; the
/// validator accepts every plan (start, collisions, contacts, goal: [`validate`] with default
/// options); every segment is labelled with a primitive of the problem or the planner's own
/// label; a claimed cost (`PlanStats::cost`) is the plan's cost recomputed with the planner's
/// [`transition_cost`](Planner::transition_cost), and only a planner with one claims a cost;
/// the first seed planned again gives the same outcome and the same plan, bit for bit; and the
/// planner solves at least the fraction `min_success` (in [0, 1]) of the seeds. Unsolved runs
/// are no violation by themselves: failing to plan is an outcome.
pub fn check_planner(
    planner: &dyn Planner,
    inputs: PlanInputs<'_>,
    seeds: &[u64],
    time_limit: Duration,
    min_success: f64,
) -> Result<PlannerReport, String> {
    let name = planner.name();
    let problem = inputs.problem;
    if !(0.0..=1.0).contains(&min_success) {
        return Err(format!(
            "planner `{name}`: min_success must be in [0, 1], got {min_success}"
        ));
    }
    let specs = planner.specs();
    if specs.sampler && inputs.sampler.is_none() || specs.metric && inputs.metric.is_none() {
        return Err(format!(
            "planner `{name}`: its specs ask for a sampler ({}) and a metric ({}), not given",
            specs.sampler, specs.metric
        ));
    }
    let run = |seed: u64| {
        planner.plan(&PlanContext {
            problem,
            sampler: inputs.sampler.filter(|_| specs.sampler),
            metric: inputs.metric.filter(|_| specs.metric),
            index: inputs.index.filter(|_| specs.index),
            termination: Termination::time(time_limit),
            seed,
        })
    };
    let mut report = PlannerReport::default();
    for (k, &seed) in seeds.iter().enumerate() {
        let outcome = run(seed);
        report.runs += 1;
        report.total_s += outcome.stats.total_s;
        report.max_s = report.max_s.max(outcome.stats.total_s);
        let fail = |law: String| Err(format!("planner `{name}`, seed {seed}: {law}"));
        if k == 0 {
            let again = run(seed);
            // A run cut short by the clock may end elsewhere; a solved one may not.
            if outcome.solved()
                && (again.kind != outcome.kind || again.trajectory != outcome.trajectory)
            {
                return fail(format!(
                    "the same seed gave another outcome ({:?}, then {:?}) or another plan",
                    outcome.kind, again.kind
                ));
            }
        }
        if !outcome.solved() {
            report.unsolved_seeds.push(seed);
            continue;
        }
        let Some(plan) = &outcome.trajectory else {
            return fail("solved, but the outcome carries no plan".into());
        };
        if let Err(v) = validate(problem, plan, &ValidationOptions::default()) {
            return fail(format!("the validator rejects the plan: {v}"));
        }
        match (outcome.stats.cost, planner.transition_cost()) {
            (Some(claimed), Some(tc)) => {
                if let Err(e) = crate::cost::check_cost(plan, tc, claimed) {
                    return fail(e);
                }
            }
            (Some(claimed), None) => {
                return fail(format!(
                    "claims a cost of {claimed}, but has no transition cost to recompute it with"
                ));
            }
            (None, _) => {}
        }
        if let Some((k, s)) = plan
            .segments
            .iter()
            .enumerate()
            .find(|(_, s)| !problem.knows_label(&s.primitive))
        {
            return fail(format!(
                "segment {k} names `{}`, neither a primitive of the problem nor the planner's label",
                s.primitive
            ));
        }
        report.solved += 1;
    }
    if report.success_rate() < min_success {
        return Err(format!(
            "planner `{name}` solved {} of {} runs ({:.0} %), fewer than {:.0} %, within {:?} \
             each; unsolved seeds {:?}",
            report.solved,
            report.runs,
            100.0 * report.success_rate(),
            100.0 * min_success,
            time_limit,
            report.unsolved_seeds
        ));
    }
    Ok(report)
}
