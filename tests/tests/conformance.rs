//! Every plugin the default registry holds, run through the conformance kit
//! (`mopl_core::conformance`, by `mopl_scenarios::conformance::check`) on every bundled
//! scenario that uses it; and every registered plugin must be used by some bundled scenario,
//! so a new plugin is covered without a new test.

use std::time::Duration;

use mopl_scenarios::conformance::{Case, Options, check};
use mopl_scenarios::{PluginKind, Registry, Scenario, bundled};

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

/// Bundled scenarios whose planner runs here with a smaller setting: (name, text, replacement).
const SMALLER: &[(&str, &str, &str)] = &[("rmr_cube_1", "n: 25,", "n: 3,")];

#[test]
fn every_registered_plugin_obeys_the_conformance_laws() {
    let registry = Registry::with_defaults();
    let scenarios: Vec<Scenario> = bundled::names()
        .map(|n| {
            let text = bundled::get(n).expect("bundled");
            // RMR*'s bundled size (n = 25) builds a roadmap for tens of seconds in this profile
            // on a slow machine; the laws hold at any size, so the run is made at a small one.
            let text = match SMALLER.iter().find(|(name, ..)| *name == n) {
                Some((_, from, to)) => {
                    assert!(text.contains(from), "{n} no longer says `{from}`");
                    text.replacen(from, to, 1)
                }
                None => text.to_owned(),
            };
            mopl_scenarios::load_str(&text, &format!("{n}.ron"), None)
                .unwrap_or_else(|e| panic!("{n}: {e}"))
        })
        .collect();
    let cases: Vec<Case> = scenarios
        .iter()
        .map(|s| {
            let seeds = PLANNER_RUNS
                .iter()
                .find(|(n, _)| *n == s.name())
                .map_or(&[][..], |(_, seeds)| seeds);
            Case::new(s).with_planner_seeds(seeds)
        })
        .collect();
    let opts = Options {
        time_limit: Duration::from_secs(30),
        ..Options::default()
    };
    let report = check(&registry, &cases, &opts);
    let mut failures = report.failures.clone();
    for (listed, _) in PLANNER_RUNS {
        if !bundled::names().any(|n| n == *listed) {
            failures.push(format!(
                "PLANNER_RUNS names `{listed}`, not a bundled scenario"
            ));
        }
    }
    for (kind, registered) in report.unexercised(&registry) {
        let how = match kind {
            PluginKind::Planner => {
                "use it in a bundled scenario listed in PLANNER_RUNS of tests/tests/conformance.rs"
            }
            _ => "use it in a bundled scenario (mopl-scenarios/scenarios/)",
        };
        failures.push(format!(
            "{kind} `{registered}` is registered but no bundled scenario exercised it through \
             the conformance kit: {how}"
        ));
    }
    assert!(
        failures.is_empty(),
        "conformance failures:\n{}",
        failures.join("\n")
    );
}
