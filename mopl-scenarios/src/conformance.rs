//! One call that runs the plugins a set of scenarios uses through mopl-core's conformance kit
//! (`mopl_core::conformance`): the robot, sampler, metric, index, every primitive and, for the
//! seeds asked, the planner. A plugin crate's tests hand it their registry and scenarios; the
//! workspace's tests hand it the default registry and the bundled scenarios.
//!
//! ```
//! # #[cfg(feature = "defaults")] {
//! use mopl_scenarios::conformance::{Case, Options, check};
//! let registry = mopl_scenarios::Registry::with_defaults();
//! let scenario = mopl_scenarios::load("mobile_blocked").unwrap();
//! let report = check(&registry, &[Case::new(&scenario)], &Options::default());
//! assert!(report.failures.is_empty(), "{:?}", report.failures);
//! assert!(report.exercised(mopl_scenarios::PluginKind::Primitive, "push"));
//! # }
//! ```

use std::collections::BTreeSet;
use std::time::Duration;

use mopl_core::conformance::{
    PlanInputs, UniformSampler, check_index, check_metric, check_planner, check_primitive,
    check_robot, check_sampler,
};
use mopl_core::{Rng, Sampler};
use rand::SeedableRng;

use crate::{PluginKind, Registry, Scenario};

/// A scenario to check its plugins on, and the seeds its planner is run with (none: the
/// planner is not run).
#[derive(Debug, Clone)]
pub struct Case<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Seeds of the planner runs; each must solve within the time limit.
    pub planner_seeds: Vec<u64>,
}

impl<'a> Case<'a> {
    /// The scenario's plugins without its planner.
    pub fn new(scenario: &'a Scenario) -> Self {
        Case {
            scenario,
            planner_seeds: Vec::new(),
        }
    }

    /// The planner too, once per seed.
    pub fn with_planner_seeds(self, seeds: &[u64]) -> Self {
        Case {
            planner_seeds: seeds.to_vec(),
            ..self
        }
    }
}

/// How hard the kit tries.
#[derive(Debug, Clone)]
pub struct Options {
    /// Cases per law for robots, samplers, metrics and indexes.
    pub cases: usize,
    /// Useful pairs each primitive is propagated from (its outputs take longer to check).
    pub primitive_cases: usize,
    /// Budget of each planner run.
    pub time_limit: Duration,
    /// Share of the planner seeds that must solve.
    pub min_success: f64,
    /// Seed of the kit's own draws.
    pub seed: u64,
    /// Check only these plugins, by kind and registered name (a plugin crate's own); every
    /// plugin the scenarios use when `None`.
    pub only: Option<BTreeSet<(PluginKind, String)>>,
}

impl Options {
    /// The same options, checking only the plugins `only` names.
    pub fn only(self, only: &[(PluginKind, &str)]) -> Self {
        Options {
            only: Some(only.iter().map(|(k, n)| (*k, n.to_string())).collect()),
            ..self
        }
    }

    fn wants(&self, kind: PluginKind, name: &str) -> bool {
        self.only
            .as_ref()
            .is_none_or(|o| o.contains(&(kind, name.to_owned())))
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            cases: 20,
            primitive_cases: 12,
            time_limit: Duration::from_secs(30),
            min_success: 1.0,
            seed: 1,
            only: None,
        }
    }
}

/// What [`check`] did: the plugins it ran through the kit (passed or not) and every broken
/// law, naming the scenario and the plugin.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// (kind, registered name) of every plugin checked.
    pub checked: BTreeSet<(PluginKind, String)>,
    /// One line per failure.
    pub failures: Vec<String>,
}

impl Report {
    /// Whether the plugin registered as `name` was run through the kit.
    pub fn exercised(&self, kind: PluginKind, name: &str) -> bool {
        self.checked.contains(&(kind, name.to_owned()))
    }

    /// The plugins of `registry` that no case exercised (planners count only where seeds were
    /// given).
    pub fn unexercised(&self, registry: &Registry) -> Vec<(PluginKind, String)> {
        let kinds = [
            PluginKind::Robot,
            PluginKind::Primitive,
            PluginKind::Sampler,
            PluginKind::Metric,
            PluginKind::Index,
            PluginKind::Planner,
        ];
        kinds
            .into_iter()
            .flat_map(|k| {
                registry
                    .names(k)
                    .into_iter()
                    .map(move |n| (k, n.to_owned()))
            })
            .filter(|(k, n)| !self.exercised(*k, n))
            .collect()
    }
}

/// Runs the plugins of every case's scenario, built with `registry`, through the kit.
pub fn check(registry: &Registry, cases: &[Case<'_>], opts: &Options) -> Report {
    let mut report = Report::default();
    for case in cases {
        check_case(registry, case, opts, &mut report);
    }
    report
}

fn check_case(registry: &Registry, case: &Case<'_>, opts: &Options, report: &mut Report) {
    let name = case.scenario.name();
    let built = match case.scenario.build(registry) {
        Ok(b) => b,
        Err(e) => {
            report.failures.push(format!("{name}: does not build: {e}"));
            return;
        }
    };
    let spec = case.scenario.spec();
    let problem = &built.problem;
    let mut rng = Rng::seed_from_u64(opts.seed);
    let mut record = |kind: PluginKind, registered: &str, result: Result<(), String>| {
        report.checked.insert((kind, registered.to_owned()));
        if let Err(e) = result {
            report
                .failures
                .push(format!("{name}: {e} (registered {kind} `{registered}`)"));
        }
    };
    // Laws that need random configurations draw them from the scenario's sampler, or from a
    // uniform one where the planner uses none.
    let uniform = UniformSampler;
    let sampler: &dyn Sampler = built.sampler.as_deref().unwrap_or(&uniform);

    if opts.wants(PluginKind::Robot, &spec.robot.kind) {
        let robot = check_robot(&*problem.robot, problem, sampler, &mut rng, opts.cases);
        record(PluginKind::Robot, &spec.robot.kind, robot);
    }
    if let (Some(s), Some(spec)) = (&built.sampler, &spec.sampler)
        && opts.wants(PluginKind::Sampler, &spec.kind)
    {
        let r = check_sampler(&**s, problem, &mut rng, opts.cases);
        record(PluginKind::Sampler, &spec.kind, r);
    }
    if let (Some(m), Some(spec)) = (&built.metric, &spec.metric) {
        if opts.wants(PluginKind::Metric, &spec.kind) {
            let r = check_metric(&**m, problem, sampler, &mut rng, opts.cases);
            record(PluginKind::Metric, &spec.kind, r);
        }
        if let (Some(i), Some(kind)) = (&built.index, &spec_index(case.scenario))
            && opts.wants(PluginKind::Index, kind)
        {
            let r = check_index(&**i, problem, sampler, &**m, &mut rng, 8 * opts.cases);
            record(PluginKind::Index, kind, r);
        }
    }
    for p in spec
        .primitives
        .iter()
        .filter(|p| opts.wants(PluginKind::Primitive, &p.kind))
    {
        let instance = p.instance_name();
        let Some(primitive) = problem.primitive(instance) else {
            let missing = Err(format!("`{instance}` is not in the problem"));
            record(PluginKind::Primitive, &p.kind, missing);
            continue;
        };
        let result = check_primitive(primitive, problem, sampler, &mut rng, opts.primitive_cases)
            .and_then(|r| {
                // A primitive that never moved was not exercised, whatever the laws say.
                if r.moved == 0 {
                    Err(format!(
                        "`{instance}` made no motion in {} attempts ({} useful): {r:?}",
                        r.attempts, r.useful
                    ))
                } else {
                    Ok(())
                }
            });
        record(PluginKind::Primitive, &p.kind, result);
    }
    if !case.planner_seeds.is_empty() && opts.wants(PluginKind::Planner, &spec.planner.kind) {
        let inputs = PlanInputs {
            problem,
            sampler: built.sampler.as_deref(),
            metric: built.metric.as_deref(),
            index: built.index.as_deref(),
        };
        let result = check_planner(
            &*built.planner,
            inputs,
            &case.planner_seeds,
            opts.time_limit,
            opts.min_success,
        )
        .map(|_| ());
        record(PluginKind::Planner, &spec.planner.kind, result);
    }
}

/// The index kind the scenario names.
fn spec_index(scenario: &Scenario) -> Option<String> {
    scenario.spec().index.map(|i| i.kind)
}
