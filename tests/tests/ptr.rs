//! PTR, the RMR* paper's baseline, on the bundled cube tasks: plans that the validator
//! accepts with their cost recomputed, a regrasp when the task needs one, the same plan for
//! the same seed, post-processing that never makes a plan dearer, and clear errors.

use mopl_core::cost::check_cost;
use mopl_core::validate::ValidationOptions;
use mopl_scenarios::Built;
use mopl_tests::{cube_task, run, solved};

/// Bundled cube task `k` with PTR as its planner (`extra`: more of PTR's parameters).
fn task(k: usize, extra: &str) -> Built {
    cube_task(
        k,
        &format!(
            r#"(kind: "ptr", params: (transition_cost: 3.0, placements: ["upper", "box"]{extra}))"#
        ),
    )
}

#[test]
fn ptr_solves_single_grasp_and_regrasp_tasks_with_valid_costed_plans() {
    for (k, seed, min_transfers) in [(1, 1, 1), (3, 2, 1), (2, 1, 2)] {
        let b = task(k, "");
        let outcome = run(&b, seed);
        let what = format!("PTR on rmr_cube_{k}, seed {seed}");
        let plan = solved(&outcome, &what);
        mopl_core::validate(&b.problem, &plan, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("{what}: {v}"));
        let cost = outcome.stats.cost.expect("PTR claims a cost");
        check_cost(&plan, 3.0, cost).unwrap_or_else(|e| panic!("{what}: {e}"));
        let holds = plan.contact_counts(&b.problem.contact_kinds)["hold"];
        assert!(holds >= min_transfers, "{what}");
        // Segments are labelled with the planner's name.
        assert!(plan.segments.iter().all(|s| s.primitive == "ptr"), "{what}");
    }
}

#[test]
fn the_same_seed_gives_the_same_plan_and_shortcuts_only_cut_cost() {
    let b = task(2, "");
    let (one, two) = (run(&b, 4), run(&b, 4));
    assert!(one.solved(), "solved");
    assert_eq!(one.trajectory, two.trajectory);
    assert_eq!(
        one.stats.cost.map(f64::to_bits),
        two.stats.cost.map(f64::to_bits)
    );
    // Without post-processing the same tree gives the same modes, at no lower cost.
    let raw = run(&task(2, ", shortcuts: 0"), 4);
    let plan = solved(&raw, "PTR without shortcuts");
    mopl_core::validate(&b.problem, &plan, &ValidationOptions::default()).expect("valid");
    assert_eq!(
        plan.segments.len(),
        one.trajectory.as_ref().expect("a plan").segments.len()
    );
    assert!(
        raw.stats.cost >= one.stats.cost,
        "{:?} vs {:?}",
        raw.stats.cost,
        one.stats.cost
    );
}

#[test]
fn bad_ptr_parameters_are_clear_scenario_errors() {
    let text = mopl_scenarios::bundled::get("rmr_cube_1").expect("bundled");
    let rmr = r#"(kind: "rmr_star", params: (n: 25, transition_cost: 3.0, placements: ["upper", "box"]))"#;
    let load = |params: &str| {
        let t = text.replace(rmr, &format!(r#"(kind: "ptr", params: ({params}))"#));
        mopl_scenarios::load_str(&t, "cube.ron", None)
            .and_then(|s| s.build(&mopl_scenarios::Registry::with_defaults()))
            .map(|_| ())
            .expect_err("refused")
            .to_string()
    };
    for (params, says) in [
        (
            "step: 0.0",
            "planner.params.step: planner `ptr`: step must be a finite number > 0",
        ),
        ("batch: 0", "batch must be at least 1"),
        ("goal_bias: 1.5", "goal_bias must be in [0, 1]"),
        (
            "transition_cost: -1.0",
            "transition_cost must be a finite number > 0",
        ),
        (r#"placements: ["shelf"]"#, "no support `shelf`"),
        ("n: 25", "unknown field"),
    ] {
        let e = load(params);
        assert!(e.contains("cube.ron:") && e.contains(says), "{params}: {e}");
    }
}

#[test]
fn ptr_stops_at_the_vertex_cap() {
    let b = task(2, "");
    let outcome = b.plan(
        mopl_core::Termination {
            time_limit: Some(std::time::Duration::from_secs(60)),
            max_iterations: None,
            max_vertices: Some(200),
        },
        1,
    );
    assert_eq!(outcome.kind, mopl_core::OutcomeKind::VertexLimit);
    assert!(outcome.trajectory.is_none());
    assert!(outcome.stats.vertices >= 200 && outcome.stats.collision_checks > 0);
}
