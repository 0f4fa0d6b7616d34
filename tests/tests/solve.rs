//! Both bundled scenarios solved for three seeds each: every plan passes the independent
//! validator, and the outcome's statistics agree with the plan they describe.

use mopl_core::{Outcome, Problem, ValidationOptions, validate};
use mopl_tests::{TIME_LIMIT, build, run, solved};

/// Seeds that solve each scenario in at most about 0.1 s in a release build today (measured
/// over seeds 1..=20, of which a third to a half need more than 5 s, so the choice matters).
const MOBILE_BLOCKED_SEEDS: [u64; 3] = [11, 17, 16];
const MOBILE_BLOCKED_3_SEEDS: [u64; 3] = [16, 9, 15];

/// Plans `scenario` with `seed`, validates the plan and checks the statistics against it.
fn solve_and_check(scenario: &str, seed: u64) {
    let what = format!("{scenario} seed {seed}");
    let built = build(scenario);
    let problem = &built.problem;
    let outcome = run(&built, seed);
    let plan = solved(&outcome, &what);

    let report = validate(problem, &plan, &ValidationOptions::default())
        .unwrap_or_else(|v| panic!("{what}: the validator rejects the plan: {v}"));
    assert_eq!(report.segments, plan.segments.len(), "{what}");
    assert!(
        report.checks > plan.vertex_count() as u64,
        "{what}: {report:?}"
    );

    // The plan starts at the problem's start, bit for bit, and every segment names a primitive
    // the problem has (a path can only be replayed through primitives it can look up).
    assert_eq!(plan.start(), Some(&problem.start), "{what}");
    for (i, s) in plan.segments.iter().enumerate() {
        assert!(
            problem.primitive(&s.primitive).is_some(),
            "{what}: segment {i} names unknown primitive `{}`",
            s.primitive
        );
    }
    // package3 must be pushed to its goal, so at least one push.
    assert!(
        plan.contact_counts(&problem.contact_kinds)
            .get("push")
            .is_some_and(|&n| n >= 1),
        "{what}: no push in the plan"
    );

    check_stats(&outcome, problem, &what);
}

/// The statistics of a solved `outcome` agree with its plan (recomputed from the plan: vertex
/// count, segment counts per kind, tool path length) and with each other.
fn check_stats(outcome: &Outcome, problem: &Problem, what: &str) {
    let s = &outcome.stats;
    let t = outcome.trajectory.as_ref().expect("a solved outcome");
    let path_vertices = t.vertex_count() as u64;
    let length = t.tool_length(&*problem.robot, problem.resolution);
    assert_eq!(s.path_vertices, path_vertices, "{what}: path vertices");
    assert_eq!(
        s.contacts,
        t.contact_counts(&problem.contact_kinds),
        "{what}: contact counts"
    );
    assert_eq!(
        s.primitives,
        t.primitive_counts(),
        "{what}: primitive counts"
    );
    // This robot only pushes.
    assert_eq!(s.contact_count("hold"), 0, "{what}");
    assert!(
        (s.path_length_m - length).abs() <= 1e-9 * length.max(1.0),
        "{what}: path length {} vs {length} recomputed",
        s.path_length_m
    );
    // The tool has to get from (1.9, 1.9) to the centre at least.
    assert!(s.path_length_m >= 1.9 * 2f64.sqrt(), "{what}: {s:?}");

    assert!(s.iterations >= 1, "{what}: {s:?}");
    // Each tree is a forest (the backward tree gains a root per goal projection): one edge per
    // vertex that is not a root, and the start is one.
    assert!(s.edges < s.vertices, "{what}: {s:?}");
    assert!(s.vertices >= s.path_vertices, "{what}: {s:?}");
    assert!(s.collision_checks > 0, "{what}: {s:?}");
    assert!(
        s.collision_checks_free <= s.collision_checks,
        "{what}: {s:?}"
    );
    // Every vertex on the path was checked free, so there are at least that many free checks.
    assert!(s.collision_checks_free >= s.path_vertices, "{what}: {s:?}");

    // Times are finite and non-negative; the split does not double count, so its parts add
    // up to no more than the total (a little slack for the clock reads between the parts).
    let split = ["sampling_s", "nn_s", "propagate_s", "connect_s"].map(|k| s.extra(k));
    for t in split.iter().chain([&s.total_s, &s.ik_s]) {
        assert!(t.is_finite() && *t >= 0.0, "{what}: {s:?}");
    }
    assert!(s.total_s > 0.0, "{what}: {s:?}");
    assert!(
        split.iter().sum::<f64>() <= s.total_s * 1.001 + 1e-4,
        "{what}: the time split adds up to more than the total: {s:?}"
    );
    assert!(s.ik_s <= s.total_s, "{what}: {s:?}");
    assert!(s.total_s < TIME_LIMIT.as_secs_f64() + 1.0, "{what}: {s:?}");
}

#[test]
fn mobile_blocked_is_solved_with_valid_plans() {
    for seed in MOBILE_BLOCKED_SEEDS {
        solve_and_check("mobile_blocked", seed);
    }
}

#[test]
fn mobile_blocked_3_is_solved_with_valid_plans() {
    for seed in MOBILE_BLOCKED_3_SEEDS {
        solve_and_check("mobile_blocked_3", seed);
    }
}

#[test]
fn stats_checks_catch_a_wrong_count() {
    // The consistency checks above must be able to fail: the same checks on a doctored
    // outcome (one path vertex too many) panic.
    let built = build("mobile_blocked");
    let mut outcome = run(&built, MOBILE_BLOCKED_SEEDS[0]);
    solved(&outcome, "mobile_blocked");
    outcome.stats.path_vertices += 1;
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        check_stats(&outcome, &built.problem, "doctored")
    }));
    assert!(caught.is_err(), "a wrong path vertex count went unnoticed");
}
