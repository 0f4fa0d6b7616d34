//! Same scenario and seed ⇒ the same plan, bit for bit, and the same search (iterations,
//! vertices, edges, collision checks), whether the problem is built afresh or reused; and a
//! different seed gives another search, so the equalities are not vacuous. The binary-level
//! half (bench over 1 and 2 threads) is in mopl-scenarios/tests/determinism.rs.

use mopl_core::{Outcome, PlanStats};
use mopl_tests::{build, run, solved};

/// Seeds that solve quickly (see solve.rs).
const CASES: [(&str, u64); 2] = [("mobile_blocked", 17), ("mobile_blocked_3", 16)];

/// The figures of a run that do not depend on the clock.
fn counts(s: &PlanStats) -> ([u64; 6], Vec<(String, u64)>) {
    (
        [
            s.iterations,
            s.vertices,
            s.edges,
            s.collision_checks,
            s.collision_checks_free,
            s.path_vertices,
        ],
        s.contacts
            .iter()
            .chain(&s.primitives)
            .map(|(k, v)| (k.clone(), *v))
            .collect(),
    )
}

fn assert_same_run(a: &Outcome, b: &Outcome, what: &str) {
    assert_eq!(a.kind, b.kind, "{what}");
    assert_eq!(a.trajectory, b.trajectory, "{what}: the plans differ");
    assert_eq!(
        counts(&a.stats),
        counts(&b.stats),
        "{what}: the searches differ"
    );
    // Computed from the plan, so bit for bit too.
    assert_eq!(
        a.stats.path_length_m.to_bits(),
        b.stats.path_length_m.to_bits(),
        "{what}"
    );
}

#[test]
fn fresh_builds_give_identical_runs() {
    for (scenario, seed) in CASES {
        let what = format!("{scenario} seed {seed}");
        let a = run(&build(scenario), seed);
        let b = run(&build(scenario), seed);
        solved(&a, &what);
        assert_same_run(&a, &b, &what);
    }
}

#[test]
fn a_reused_problem_gives_identical_runs() {
    // The collision counters of a problem keep counting across runs; the planner reports the
    // difference, and must carry no other state from one run to the next.
    for (scenario, seed) in CASES {
        let what = format!("{scenario} seed {seed}, reused");
        let built = build(scenario);
        let a = run(&built, seed);
        let b = run(&built, seed);
        solved(&a, &what);
        assert_same_run(&a, &b, &what);
    }
}

#[test]
fn another_seed_gives_another_search() {
    let (scenario, seed) = CASES[0];
    let built = build(scenario);
    let a = run(&built, seed);
    let b = run(&built, seed + 1);
    assert_ne!(
        counts(&a.stats).0[..5],
        counts(&b.stats).0[..5],
        "seeds {seed} and {} searched identically: is the seed used?",
        seed + 1
    );
}
