//! The pull plugin end to end through the library: the alcove scenario builds with a registry
//! that has pull, MOPL solves it with pulls, the independent validator accepts the plans (also
//! against a problem built without the plugin, from the scenario's declared contact kinds),
//! the conformance kit passes the plugin, and without pull no plan is found.

use std::path::{Path, PathBuf};
use std::time::Duration;

use mopl_core::validate::{ValidationOptions, ViolationKind, validate};
use mopl_core::{Outcome, OutcomeKind, Termination};
use mopl_scenarios::conformance::{Case, Options, check};
use mopl_scenarios::planfile::PlanFile;
use mopl_scenarios::{Built, PluginKind, Registry, Scenario, load_path, load_str};

fn alcove_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/alcove.ron")
}

fn registry() -> Registry {
    let mut r = Registry::with_defaults();
    mopl_pull::register(&mut r).unwrap();
    r
}

fn scenario() -> Scenario {
    load_path(&alcove_path()).unwrap_or_else(|e| panic!("{e}"))
}

fn build() -> Built {
    scenario()
        .build(&registry())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn plan(built: &Built, seed: u64, limit: Duration) -> Outcome {
    built.plan(Termination::time(limit), seed)
}

#[test]
fn the_alcove_is_solved_by_pulling_and_the_plans_validate() {
    let built = build();
    for seed in 1..=3 {
        let outcome = plan(&built, seed, Duration::from_secs(60));
        assert!(outcome.solved(), "seed {seed}: {:?}", outcome.kind);
        let t = outcome.trajectory.expect("a solved run has a plan");
        validate(&built.problem, &t, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("seed {seed}: {v}"));
        // The package leaves the alcove in tow, counted as pulls, not as pushes or holds.
        let counts = t.contact_counts(&built.problem.contact_kinds);
        assert!(
            counts.get("pull").is_some_and(|&n| n >= 1),
            "seed {seed}: {counts:?}"
        );
        assert_eq!(counts.get("hold"), None, "seed {seed}: {counts:?}");
        assert_eq!(outcome.stats.contacts, counts);
    }
}

#[test]
fn a_pull_plan_validates_without_the_plugin() {
    // The stock registry knows no pull; the scenario declares the contact kind, and checking
    // a plan needs only the problem, so the validator judges the plan by the same rules.
    let built = build();
    let t = plan(&built, 1, Duration::from_secs(60))
        .trajectory
        .expect("seed 1 solves");
    let stock = scenario()
        .build_problem(&Registry::with_defaults())
        .unwrap_or_else(|e| panic!("{e}"));
    // Through a plan file, which names contact kinds (their numbers are each problem's own).
    let file = PlanFile::new(
        "pull_alcove",
        "mopl_rrt",
        1,
        &t,
        &built.problem.contact_kinds,
    );
    let t = file
        .trajectory(&stock.contact_kinds)
        .expect("the stock problem knows `pull` from the scenario");
    validate(&stock, &t, &ValidationOptions::default()).expect("valid without the plugin");
    // And it is not lenient: a pull turned into a push fails the push's rule.
    let mut pushed = t.clone();
    let k = pushed
        .segments
        .iter()
        .position(|s| stock.contact_name(&s.contact) == "pull")
        .expect("a pull");
    pushed.segments[k].contact = stock
        .contact("push", pushed.segments[k].contact.object.unwrap())
        .unwrap();
    pushed.segments[k].primitive = "push".into();
    let v = validate(&stock, &pushed, &ValidationOptions::default()).unwrap_err();
    assert!(matches!(v.kind, ViolationKind::WrongSide { .. }), "{v}");
}

#[test]
fn without_pull_no_plan_is_found_within_10_s() {
    let text = std::fs::read_to_string(alcove_path()).unwrap();
    let no_pull = text.replace(
        "        (kind: \"pull\", params: (stand_off: 0.41, max_length: 4.0)),\n",
        "",
    );
    assert_ne!(no_pull, text, "the pull entry was removed");
    let built = load_str(&no_pull, "alcove_no_pull.ron", None)
        .and_then(|s| s.build(&registry()))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(built.problem.primitive("pull").is_none());
    let outcome = plan(&built, 1, Duration::from_secs(10));
    assert_eq!(outcome.kind, OutcomeKind::TimedOut, "{:?}", outcome.stats);
    assert!(outcome.trajectory.is_none());
}

#[test]
fn the_plugin_obeys_the_conformance_laws() {
    let registry = registry();
    let scenario = scenario();
    // The crate's own primitive, and the default planner on the scenario it needs pull for.
    let opts = Options::default().only(&[
        (PluginKind::Primitive, "pull"),
        (PluginKind::Planner, "mopl_rrt"),
    ]);
    let report = check(
        &registry,
        &[Case::new(&scenario).with_planner_seeds(&[2])],
        &opts,
    );
    assert!(report.failures.is_empty(), "{:#?}", report.failures);
    assert!(report.exercised(PluginKind::Primitive, "pull"));
    assert!(report.exercised(PluginKind::Planner, "mopl_rrt"));
    assert!(!report.exercised(PluginKind::Primitive, "push"));
}

#[test]
fn bad_parameters_point_into_the_file() {
    let text = std::fs::read_to_string(alcove_path()).unwrap().replace(
        "(kind: \"pull\", params: (stand_off: 0.41",
        "(kind: \"pull\", params: (stand_off: -1.0",
    );
    let e = load_str(&text, "alcove.ron", None)
        .unwrap()
        .build(&registry())
        .unwrap_err();
    let off = text.find("stand_off: -1.0").unwrap();
    let line = text[..off].matches('\n').count() + 1;
    let loc = e.location().expect("a file error has a location");
    assert_eq!((loc.origin.as_str(), loc.line), ("alcove.ron", line), "{e}");
    assert!(loc.path.ends_with("params.stand_off"), "{e}");
    assert!(
        e.to_string()
            .contains("stand_off must be a finite number > 0"),
        "{e}"
    );
}

#[test]
fn a_contact_kind_declared_otherwise_than_the_plugin_is_refused() {
    let text = std::fs::read_to_string(alcove_path())
        .unwrap()
        .replace("side: Ahead", "side: Behind");
    let e = load_str(&text, "alcove.ron", None)
        .unwrap()
        .build(&registry())
        .unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("contacts[0]") && m.contains("a registered plugin declares"),
        "{m}"
    );
}
