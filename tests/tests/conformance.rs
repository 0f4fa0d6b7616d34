//! Every plugin the default registry holds, run through the conformance kit
//! (`mopl_core::conformance`) on every bundled scenario that uses it; and every registered
//! plugin must be used by some bundled scenario, so a new plugin is covered without a new test.

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use mopl_core::Rng;
use mopl_core::conformance::{
    check_metric, check_planner, check_primitive, check_robot, check_sampler,
};
use mopl_scenarios::{PluginKind, Registry, bundled};
use rand::SeedableRng;

/// Cases per check: enough to meet each law on varied inputs, few enough to stay quick.
const CASES: usize = 20;

/// Useful pairs each primitive is propagated from: its outputs are longer to check.
const PRIMITIVE_CASES: usize = 12;

/// Scenarios whose planner is run, with their seeds: runs that solve in at most about 2 s in
/// the dev profile today (well under a second in release), each with a generous budget so
/// planner tuning cannot make the test flaky. A planner is exercised only by a scenario listed
/// here.
const PLANNER_RUNS: &[(&str, &[u64])] = &[
    ("mobile_blocked", &[11, 17]),
    ("kuka_table", &[1, 2]),
    ("kuka_cabinet", &[5]),
    ("rmr_cube_1", &[1]),
    ("ptr_cube_2", &[1]),
];

/// Budget of each planner run.
const TIME_LIMIT: Duration = Duration::from_secs(30);

/// Every listed seed must solve: they are chosen to.
const MIN_SUCCESS: f64 = 1.0;

#[test]
fn every_registered_plugin_obeys_the_conformance_laws() {
    let registry = Registry::with_defaults();
    let mut exercised: BTreeSet<(PluginKind, String)> = BTreeSet::new();
    let mut failures: Vec<String> = Vec::new();
    for name in bundled::names() {
        let started = Instant::now();
        let scenario = mopl_scenarios::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let built = scenario
            .build(&registry)
            .unwrap_or_else(|e| panic!("{name} does not build: {e}"));
        let spec = scenario.spec();
        let problem = &built.problem;
        let mut rng = Rng::seed_from_u64(1);
        // Run through the kit, passed or not: a failure is reported as such, not as a gap.
        let mut record = |kind: PluginKind, registered: &str, result: Result<(), String>| {
            exercised.insert((kind, registered.to_string()));
            if let Err(e) = result {
                failures.push(format!("{name}: {e} (registered {kind} `{registered}`)"));
            }
        };

        let robot = check_robot(&*problem.robot, problem, &*built.sampler, &mut rng, CASES);
        record(PluginKind::Robot, &spec.robot.kind, robot);
        let sampler = check_sampler(&*built.sampler, problem, &mut rng, CASES);
        record(PluginKind::Sampler, &spec.sampler.kind, sampler);
        let metric = check_metric(&*built.metric, problem, &*built.sampler, &mut rng, CASES);
        record(PluginKind::Metric, &spec.metric.kind, metric);

        for p in &spec.primitives {
            let instance = p.instance_name();
            let Some(primitive) = problem.primitive(instance) else {
                let missing = Err(format!("`{instance}` is not in the problem"));
                record(PluginKind::Primitive, &p.kind, missing);
                continue;
            };
            let result = check_primitive(
                primitive,
                problem,
                &*built.sampler,
                &mut rng,
                PRIMITIVE_CASES,
            )
            .and_then(|r| {
                eprintln!("{name}: primitive `{instance}`: {r:?}");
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

        if let Some((_, seeds)) = PLANNER_RUNS.iter().find(|(s, _)| *s == name) {
            let result = check_planner(
                &*built.planner,
                problem,
                &*built.sampler,
                &*built.metric,
                seeds,
                TIME_LIMIT,
                MIN_SUCCESS,
            )
            .map(|r| {
                eprintln!(
                    "{name}: planner solved {}/{} runs, slowest {:.2} s",
                    r.solved, r.runs, r.max_s
                )
            });
            record(PluginKind::Planner, &spec.planner.kind, result);
        }
        eprintln!(
            "{name}: checked in {:.2} s",
            started.elapsed().as_secs_f64()
        );
    }

    for (listed, _) in PLANNER_RUNS {
        if !bundled::names().any(|n| n == *listed) {
            failures.push(format!(
                "PLANNER_RUNS names `{listed}`, not a bundled scenario"
            ));
        }
    }
    let kinds = [
        PluginKind::Robot,
        PluginKind::Primitive,
        PluginKind::Sampler,
        PluginKind::Metric,
        PluginKind::Planner,
    ];
    // A new kind of plugin stops this match from compiling until it is listed above.
    for kind in kinds {
        match kind {
            PluginKind::Robot
            | PluginKind::Primitive
            | PluginKind::Sampler
            | PluginKind::Metric
            | PluginKind::Planner => {}
        }
    }
    for kind in kinds {
        for registered in registry.names(kind) {
            if !exercised.contains(&(kind, registered.to_string())) {
                let how = match kind {
                    PluginKind::Planner => {
                        "use it in a bundled scenario listed in PLANNER_RUNS of \
                         tests/tests/conformance.rs"
                    }
                    _ => "use it in a bundled scenario (mopl-scenarios/scenarios/)",
                };
                failures.push(format!(
                    "{kind} `{registered}` is registered but no bundled scenario exercised it \
                     through the conformance kit: {how}"
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "conformance failures:\n{}",
        failures.join("\n")
    );
}
