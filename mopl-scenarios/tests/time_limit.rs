//! The planner keeps its time limit: on an unsolvable scenario (tests/data/enclosed_goal.ron,
//! the robot's goal walled in) a run returns "no plan" within the limit + 50 ms. Alone in its
//! test binary, so that no other test competes for the cores while it measures.

use std::time::{Duration, Instant};

use mopl_core::{OutcomeKind, Termination};
use mopl_scenarios::{Registry, load};

const ENCLOSED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/enclosed_goal.ron");

#[test]
fn an_unsolvable_scenario_ends_at_the_time_limit_within_50_ms() {
    let built = load(ENCLOSED)
        .and_then(|s| s.build(&Registry::with_defaults()))
        .expect("the scenario is valid");
    let limit = Duration::from_millis(300);
    for seed in 1..=3 {
        let started = Instant::now();
        let outcome = built.plan(
            Termination {
                time_limit: Some(limit),
                max_iterations: None,
                max_vertices: None,
            },
            seed,
        );
        let took = started.elapsed();
        assert_eq!(outcome.kind, OutcomeKind::TimedOut, "seed {seed}");
        assert!(outcome.trajectory.is_none());
        assert!(
            took <= limit + Duration::from_millis(50),
            "seed {seed}: returned after {took:?}"
        );
    }
}
