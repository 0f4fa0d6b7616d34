//! The planner law: every plan valid, and a minimum share of seeds solved.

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

/// Runs `planner` once per seed with a budget of `time_limit` and checks its contract: a
/// solved outcome carries a plan; the validator accepts every plan (start, collisions,
/// contacts, goal: [`validate`] with default options); every segment names a primitive the
/// problem has; and the planner solves at least the fraction `min_success` (in [0, 1]) of
/// the seeds. Unsolved runs are no violation by themselves: failing to plan is an outcome.
pub fn check_planner(
    planner: &dyn Planner,
    problem: &Problem,
    sampler: &dyn Sampler,
    metric: &dyn Metric,
    seeds: &[u64],
    time_limit: Duration,
    min_success: f64,
) -> Result<PlannerReport, String> {
    let name = planner.name();
    if !(0.0..=1.0).contains(&min_success) {
        return Err(format!(
            "planner `{name}`: min_success must be in [0, 1], got {min_success}"
        ));
    }
    let mut report = PlannerReport::default();
    for &seed in seeds {
        let outcome = planner.plan(&PlanContext {
            problem,
            sampler,
            metric,
            termination: Termination::time(time_limit),
            seed,
        });
        report.runs += 1;
        report.total_s += outcome.stats.total_s;
        report.max_s = report.max_s.max(outcome.stats.total_s);
        let fail = |law: String| Err(format!("planner `{name}`, seed {seed}: {law}"));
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
        if let Some((k, s)) = plan
            .segments
            .iter()
            .enumerate()
            // A planner that moves without primitives (RMR*) labels its motions with its own
            // name.
            .find(|(_, s)| problem.primitive(&s.primitive).is_none() && s.primitive != name)
        {
            return fail(format!(
                "segment {k} names `{}`, neither a primitive of the problem nor the planner",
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
