//! RMR* queries on the bundled cube tasks: lazy checking that removes only colliding edges,
//! searches that screen as they settle finding the same cheapest path, prepared roadmaps,
//! small tasks solved and validated with their cost recomputed, post-processing, the same
//! plan whatever the number of threads, clear errors, and a timed-out run naming its phase.

use mopl_core::collision::CheckScope;
use mopl_core::cost::check_cost;
use mopl_core::validate::{ValidationOptions, ViolationKind, validate_motion};
use mopl_core::{Iso3, Segment};
use mopl_planners::rmr::{RmrStar, RmrStarParams, Sizes};
use mopl_tests::{rmr_cube, rmr_star, run, solved};

#[test]
fn lazy_checking_removes_only_colliding_edges_and_keeps_a_valid_path() {
    // A regrasp task: more of its candidate paths collide than a single grasp's.
    let b = rmr_cube(2, 6);
    let p = &b.problem;
    let rmr = rmr_star(6);
    let modes = rmr.modes(p).expect("a cube");
    let mut roadmap = rmr.build_roadmap(p, 1).expect("a roadmap");
    let before = roadmap.clone();
    let found = rmr.query(p, &mut roadmap, 1, None).expect("a query");
    assert_eq!(roadmap, before, "a query leaves the roadmap as it was");
    let plan = found.trajectory.expect("task 2 solved");
    mopl_core::validate(p, &plan, &ValidationOptions::default()).expect("a valid plan");
    check_cost(&plan, 3.0, found.cost.expect("a cost")).expect("the claimed cost");
    assert!(
        !found.removed.is_empty(),
        "some edge collided (else the test shows nothing)"
    );
    // Every edge the search dropped collides, as the independent validator sees it, or grazes.
    for e in &found.removed {
        let contact = modes.plan_contact(&e.mode);
        // The motion as the planner checked it: a held object follows the hand, so its
        // motion is cut into pieces half a resolution long.
        let pieces = if e.mode.is_placed() {
            1
        } else {
            let d = e
                .from
                .iter()
                .zip(&e.to)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            (d / (0.5 * p.resolution)).ceil().max(1.0) as usize
        };
        let waypoints = (0..=pieces)
            .map(|k| {
                let t = k as f64 / pieces as f64;
                let q: Vec<f64> = e
                    .from
                    .iter()
                    .zip(&e.to)
                    .map(|(x, y)| x + (y - x) * t)
                    .collect();
                modes.config(p, &e.mode, &q)
            })
            .collect();
        // Labelled as the planner labels its motions.
        let seg = Segment {
            primitive: "rmr_star".into(),
            contact,
            waypoints,
        };
        let opts = ValidationOptions {
            grasp_tolerance: f64::INFINITY,
            ..ValidationOptions::default()
        };
        match validate_motion(p, &[seg], &opts) {
            Err(v) => assert!(
                matches!(v.kind, ViolationKind::Collision { .. }),
                "removed edge fails for another reason: {v}"
            ),
            // The planner's continuous check also refuses passages tighter than its
            // bisections can prove free: such an edge must graze something.
            Ok(_) => {
                let gap = least_clearance(p, &modes, e);
                assert!(gap < 1e-3, "a removed edge is free, {gap} m clear: {e:?}");
            }
        }
    }
}
#[test]
fn searches_that_screen_links_as_they_settle_find_the_lazy_rounds_cheapest_path() {
    // Without post-processing the cost is the search's: every round returns the cheapest path
    // over the edges not known to collide, so screening joins as they settle from the first
    // search on (0 lazy rounds) or never ends at the same cost, with fewer searches or fewer
    // screens.
    let b = rmr_cube(2, 6);
    let p = &b.problem;
    let with = |lazy_rounds: u64| {
        RmrStar::new(
            "rmr_star",
            RmrStarParams {
                shortcuts: 0,
                lazy_rounds,
                ..rmr_star(6).params().clone()
            },
        )
        .expect("valid parameters")
    };
    let mut roadmap = with(0).build_roadmap(p, 1).expect("a roadmap");
    let [settling, lazy] = [0, 1000].map(|rounds| {
        let found = with(rounds)
            .query(p, &mut roadmap, 1, None)
            .expect("a query");
        let plan = found.trajectory.as_ref().expect("task 2 solved");
        mopl_core::validate(p, plan, &ValidationOptions::default()).expect("a valid plan");
        found
    });
    let (a, b) = (settling.cost.expect("a cost"), lazy.cost.expect("a cost"));
    assert!((a - b).abs() < 1e-9, "settling {a}, lazy {b}");
    assert!(
        lazy.searches > 1,
        "the lazy rounds dropped edges (else this shows nothing)"
    );
    let figures = format!(
        "settling: {} searches, {} screened, {} checked; lazy: {} searches, {} screened, {} checked",
        settling.searches,
        settling.screened,
        settling.checked,
        lazy.searches,
        lazy.screened,
        lazy.checked
    );
    assert!(settling.searches < lazy.searches, "{figures}");
    assert!(settling.screened > lazy.screened, "{figures}");
}
#[test]
fn a_prepared_roadmap_finds_the_cost_its_queries_find_unprepared() {
    // Prepared, a roadmap's query bounds come from its table of costs per placement;
    // unprepared, or prepared for another transition cost, each query runs a Dijkstra of its
    // own. Both are lower bounds of the same costs, so without post-processing the searches end
    // at the same cost: the cheapest path over the edges found free.
    let with = |transition_cost: f64| {
        RmrStar::new(
            "rmr_star",
            RmrStarParams {
                shortcuts: 0,
                transition_cost,
                ..rmr_star(6).params().clone()
            },
        )
        .expect("valid parameters")
    };
    for k in [1, 2] {
        let b = rmr_cube(k, 6);
        let p = &b.problem;
        let cost = |rmr: &RmrStar, roadmap: &mut mopl_planners::rmr::Roadmap| {
            let found = rmr.query(p, roadmap, 1, None).expect("a query");
            let plan = found.trajectory.as_ref().expect("solved");
            mopl_core::validate(p, plan, &ValidationOptions::default()).expect("a valid plan");
            found.cost.expect("a cost")
        };
        for c_t in [3.0, 1.5] {
            let rmr = with(c_t);
            let mut roadmap = rmr.build_roadmap(p, 1).expect("a roadmap");
            let unprepared = cost(&rmr, &mut roadmap);
            roadmap.prepare(3.0);
            let prepared = cost(&rmr, &mut roadmap);
            assert!(
                (prepared - unprepared).abs() <= 1e-6 * unprepared,
                "task {k}, C_t {c_t}: prepared {prepared}, unprepared {unprepared}"
            );
        }
    }
}

/// The least clearance along a removed edge's straight motion, sampled finely.
fn least_clearance(
    p: &mopl_core::Problem,
    modes: &mopl_planners::rmr::RigidModes,
    e: &mopl_planners::rmr::query::RemovedEdge,
) -> f64 {
    let contact = modes.plan_contact(&e.mode);
    let allowed = mopl_core::collision::CollisionWorld::allowed_pairs(&*p.robot, &contact);
    let scope = CheckScope {
        moving_objects: None,
        allowed: &allowed,
        only_object: None,
    };
    let mut links = vec![Iso3::identity(); p.robot.links().len()];
    (0..=2000)
        .map(|k| {
            let t = k as f64 / 2000.0;
            let q: Vec<f64> = e
                .from
                .iter()
                .zip(&e.to)
                .map(|(x, y)| x + (y - x) * t)
                .collect();
            p.robot.link_poses(&q, &mut links);
            let c = modes.config(p, &e.mode, &q);
            p.world.clearance(&links, &c.objects, scope, 1.0)
        })
        .fold(f64::INFINITY, f64::min)
}
#[test]
fn single_grasp_and_regrasp_tasks_are_solved_validated_and_costed() {
    // Task 1 (lower → upper table) and task 3 (into the box) with one grasp; task 2 (bottom
    // up) needs a regrasp on a table.
    for (k, n, seed, transfers) in [(1, 5, 1, 1), (3, 5, 2, 1), (2, 6, 1, 2)] {
        let b = rmr_cube(k, n);
        let outcome = run(&b, seed);
        let what = format!("rmr_cube_{k}, n = {n}, seed {seed}");
        let plan = solved(&outcome, &what);
        mopl_core::validate(&b.problem, &plan, &ValidationOptions::default())
            .unwrap_or_else(|v| panic!("{what}: {v}"));
        let cost = outcome.stats.cost.expect("RMR* claims a cost");
        check_cost(&plan, 3.0, cost).unwrap_or_else(|e| panic!("{what}: {e}"));
        // At least as many as the task needs (more when the roadmap has no cheaper way).
        let holds = plan.contact_counts(&b.problem.contact_kinds)["hold"];
        assert!(holds >= transfers, "{what}");
        assert!(outcome.stats.extra("roadmap_s") > 0.0 && outcome.stats.extra("query_s") > 0.0);
    }
}
#[test]
fn post_processing_shortens_the_path_and_keeps_its_changes_of_mode() {
    let b = rmr_cube(2, 6);
    let p = &b.problem;
    let (post, raw) = (
        rmr_star(6),
        RmrStar::new(
            "rmr_star",
            RmrStarParams {
                shortcuts: 0,
                ..rmr_star(6).params().clone()
            },
        )
        .expect("valid parameters"),
    );
    let mut roadmap = post.build_roadmap(p, 1).expect("a roadmap");
    let [short, long] = [&post, &raw].map(|rmr| {
        let found = rmr.query(p, &mut roadmap, 1, None).expect("a query");
        let plan = found.trajectory.expect("task 2 solved");
        mopl_core::validate(p, &plan, &ValidationOptions::default()).expect("a valid plan");
        let cost = found.cost.expect("a cost");
        check_cost(&plan, 3.0, cost).expect("the claimed cost");
        (plan, cost)
    });
    let contacts = |plan: &mopl_core::Trajectory| -> Vec<_> {
        plan.segments.iter().map(|s| s.contact).collect()
    };
    assert_eq!(
        contacts(&short.0),
        contacts(&long.0),
        "the same changes of contact"
    );
    // The shortcuts cut corners at the retreats and the roadmap's nodes.
    assert!(
        short.1 < long.1 - 0.1,
        "{} is not below {}",
        short.1,
        long.1
    );
}
#[test]
fn the_same_seed_gives_the_same_roadmap_and_plan_with_one_and_two_threads() {
    let b = rmr_cube(1, 4);
    let rmr = rmr_star(4);
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            let mut roadmap = rmr.build_roadmap(&b.problem, 5).expect("a roadmap");
            let found = rmr
                .query(&b.problem, &mut roadmap, 5, None)
                .expect("a query");
            (roadmap, found.trajectory, found.cost)
        })
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.0, two.0, "roadmaps differ");
    assert!(one.1.is_some(), "task 1 solved");
    assert_eq!(one.1, two.1, "plans differ");
    assert_eq!(one.2.map(f64::to_bits), two.2.map(f64::to_bits));
    // And the sizes are the paper's: N_c = 10n, N_i = 100n.
    assert_eq!(one.0.sizes, Sizes::sweep(4));
    assert!(one.0.len() == 400 && one.0.modes.len() <= 40);
}
#[test]
fn what_rmr_star_cannot_take_is_a_clear_scenario_error() {
    let text = mopl_scenarios::bundled::get("rmr_cube_1").expect("bundled");
    let load = |t: String| {
        mopl_scenarios::load_str(&t, "cube.ron", None)
            .and_then(|s| s.build(&mopl_scenarios::Registry::with_defaults()))
            .map(|_| ())
            .expect_err("refused")
            .to_string()
    };
    let e = load(text.replace(
        r#"placements: ["upper", "box"]"#,
        r#"placements: ["shelf"]"#,
    ));
    assert!(
        e.contains("cube.ron:") && e.contains("no support `shelf`"),
        "{e}"
    );
    let e = load(text.replace(
        "shape: Cuboid(half_extents: (0.03, 0.03, 0.03))",
        "shape: Cylinder(radius: 0.03, half_height: 0.03)",
    ));
    assert!(e.contains("RMR* grasps and places cuboids"), "{e}");
    let e = load(text.replace(
        r#"placements: ["upper", "box"]"#,
        r#"placements: ["upper", "box"], gripper: (opening: 0.05)"#,
    ));
    assert!(
        e.contains("fits between the gripper's fingers (opening 0.05 m)"),
        "{e}"
    );
    let e = load(text.replace("transition_cost: 3.0", "transition_cost: 0.0"));
    assert!(e.contains("transition_cost must be > 0"), "{e}");
}

#[test]
fn a_run_that_runs_out_of_time_says_in_which_phase() {
    use mopl_core::{OutcomeKind, Termination};
    // No time at all: the roadmap is built (a build is not interrupted) and has overrun its
    // budget, so the run ends there and says so.
    let built = rmr_cube(1, 1);
    let out = built.plan(Termination::time(std::time::Duration::ZERO), 1);
    assert_eq!(out.kind, OutcomeKind::TimedOut);
    assert_eq!(out.stats.timed_out_in.as_deref(), Some("roadmap"));
    assert!(out.trajectory.is_none());
    // With time, the query's budget starts when the roadmap is done; a run that does not run
    // out names no phase.
    let out = run(&built, 1);
    assert_eq!(out.stats.timed_out_in, None, "{:?}", out.kind);
}
