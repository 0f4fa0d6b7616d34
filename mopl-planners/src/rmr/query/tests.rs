//! Tests of a query's parts: the cost of runs, shortcuts that only shorten and keep a run's
//! ends, a query's plan whose cost is its runs' and whose held runs carry the cube, and the
//! report of a query without a plan.

use mopl_core::cost::path_cost;
use mopl_core::{ValidationOptions, validate};
use rand::SeedableRng;

use super::*;
use crate::extend::Checker;
use crate::fixtures::table;
use crate::rmr::{RmrStar, RmrStarParams};

fn rmr() -> RmrStar {
    RmrStar::new(
        "rmr_star",
        RmrStarParams {
            n: 2,
            ..RmrStarParams::default()
        },
    )
    .expect("valid parameters")
}

#[test]
fn the_cost_of_runs_is_their_length_and_a_transition_cost_per_change() {
    let runs = vec![
        (0, vec![vec![0.0, 0.0], vec![3.0, 4.0]]),
        (1, vec![vec![3.0, 4.0], vec![3.0, 5.0]]),
    ];
    assert_eq!(runs_cost(&runs, 2.0), 5.0 + 1.0 + 2.0);
    assert_eq!(runs_cost(&runs[..1], 2.0), 5.0);
    assert_eq!(runs_cost(&[], 2.0), 0.0);
}

#[test]
fn shortcuts_only_shorten_a_run_and_keep_its_ends() {
    let problem = table();
    let rmr = rmr();
    let modes = rmr.modes(&problem).unwrap();
    let sigma = Mode::Placed {
        pose: problem.start.objects[0],
        support: 0,
    };
    // A detour with the arm upright, high above the table: its points are free.
    let a = vec![0.0; 7];
    let mid = vec![0.3, 0.2, -0.2, 0.4, 0.1, 0.2, 0.0];
    let b = vec![0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut checker = Checker::new(&problem);
    for q in [&a, &mid, &b] {
        assert!(edge_free(
            &problem,
            &modes,
            &mut checker,
            &sigma,
            (q, q),
            false
        ));
    }
    let mut run = vec![a.clone(), mid, b.clone()];
    let before = runs_cost(&[(0, run.clone())], 0.0);
    let mut rng = mopl_core::Rng::seed_from_u64(1);
    shortcut(
        &problem,
        &modes,
        &mut checker,
        &sigma,
        &mut run,
        50,
        &mut rng,
    );
    let after = runs_cost(&[(0, run.clone())], 0.0);
    assert!(after < before - 0.01, "{after} not below {before}");
    assert_eq!((run.first(), run.last()), (Some(&a), Some(&b)));
    for w in run.windows(2) {
        assert!(edge_free(
            &problem,
            &modes,
            &mut checker,
            &sigma,
            (&w[0], &w[1]),
            false
        ));
    }
    // No attempts, no change.
    let mut same = vec![a.clone(), b.clone()];
    shortcut(
        &problem,
        &modes,
        &mut checker,
        &sigma,
        &mut same,
        0,
        &mut rng,
    );
    assert_eq!(same, vec![a, b]);
}

#[test]
fn a_query_plans_a_pick_and_place_whose_cost_is_its_own() {
    let problem = table();
    let rmr = rmr();
    let mut roadmap = rmr.build_roadmap(&problem, 1).expect("a roadmap");
    let (modes_before, transitions_before) = (roadmap.modes.len(), roadmap.transitions.len());
    let out = rmr.query(&problem, &mut roadmap, 1, None).expect("a query");
    // The roadmap is left as it was.
    assert_eq!(roadmap.modes.len(), modes_before);
    assert_eq!(roadmap.transitions.len(), transitions_before);
    let plan = out.trajectory.expect("a plan");
    validate(&problem, &plan, &ValidationOptions::default()).expect("a valid plan");
    let cost = out.cost.expect("a cost");
    assert!((cost - path_cost(&plan, 3.0)).abs() < 1e-9, "{cost}");
    // Rest, hold, rest: at least one pick and one place.
    let held: Vec<bool> = plan
        .segments
        .iter()
        .map(|s| s.contact.object.is_some())
        .collect();
    assert!(held.first() == Some(&false) && held.last() == Some(&false) && held.contains(&true));
    assert!(plan.segments.iter().all(|s| s.primitive == "rmr_star"));
    assert!(out.searches >= 1 && out.checked > 0);
}

#[test]
fn a_query_without_a_plan_reports_how_near_its_search_came() {
    let problem = table();
    let rmr = rmr();
    let mut roadmap = rmr.build_roadmap(&problem, 1).expect("a roadmap");
    // A goal square of 0.1 mm on the right region: no placement the roadmap holds lies in
    // it, so the search exhausts what it can reach.
    let mut tiny = table();
    tiny.goal.objects[0].coords[0] = mopl_core::CoordGoal::Range(0.5, 0.5001);
    tiny.goal.objects[0].coords[1] = mopl_core::CoordGoal::Range(-0.15, -0.1499);
    let out = rmr.query(&tiny, &mut roadmap, 1, None).expect("a query");
    assert!(out.trajectory.is_none());
    let report = out.search.expect("a report");
    let [(name, gap)] = &report.nearest_goal[..] else {
        panic!("one goal object: {:?}", report.nearest_goal);
    };
    assert_eq!(name, "cube");
    // Nearer than where the cube starts (0.3 m away), and not there.
    let start = problem.start.objects[0];
    let from_start = (start.position() - tiny.goal.objects[0].project(&start).position()).norm();
    assert!(*gap > 0.0 && *gap < from_start - 0.05, "{gap} {from_start}");
    // The robot's goal is free: no robot gap to report.
    assert_eq!(report.robot_goal_gap, None);
}
