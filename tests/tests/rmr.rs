//! RMR* on the bundled cube tasks: the laws of its mode sampling (placements rest on a
//! support face down, grasps fit between the fingers), transitions that realise both modes,
//! lazy checking that removes only colliding edges, small tasks solved and validated with
//! their cost recomputed, and the same roadmap and plan whatever the number of threads.

use mopl_core::collision::CheckScope;
use mopl_core::cost::check_cost;
use mopl_core::validate::{ValidationOptions, ViolationKind, validate_motion};
use mopl_core::{Iso3, Rng, Segment, Vec3};
use mopl_planners::rmr::modes::HOLD_TOLERANCE;
use mopl_planners::rmr::{Mode, RmrStar, RmrStarParams, Sizes};
use mopl_scenarios::Built;
use mopl_tests::{build_str, run, solved};
use rand::SeedableRng;

/// Bundled task `k` with the size step `n` instead of the paper's 25: small roadmaps solve the
/// single-grasp tasks in a fraction of a second.
fn task(k: usize, n: usize) -> Built {
    let name = format!("rmr_cube_{k}");
    let text = mopl_scenarios::bundled::get(&name).expect("bundled");
    assert!(text.contains("n: 25,"), "{name} sets n: 25");
    build_str(&text.replace("n: 25,", &format!("n: {n},")), &name)
}

fn planner(n: usize) -> RmrStar {
    RmrStar::new(
        "rmr_star",
        RmrStarParams {
            n,
            placements: vec!["upper".into(), "box".into()],
            ..RmrStarParams::default()
        },
    )
    .expect("valid parameters")
}

#[test]
fn placements_rest_face_down_on_their_support_and_grasps_fit_the_gripper() {
    let b = task(1, 5);
    let p = &b.problem;
    let modes = planner(5).modes(p).expect("a cube");
    assert_eq!(
        modes.counts(),
        (6, 24),
        "six faces to rest on, 24 ways to grasp"
    );
    let mut rng = Rng::seed_from_u64(7);
    let (mut placed, mut held) = (0, 0);
    for _ in 0..400 {
        match modes
            .sample_mode(p, &mut rng)
            .expect("a placement clear of obstacles")
        {
            Mode::Placed { pose, support } => {
                placed += 1;
                let s = &p.supports[support];
                assert!(["upper", "box"].contains(&s.name.as_str()), "{}", s.name);
                assert!(s.holds(&pose, 1e-12), "{pose:?} is off {}", s.name);
                assert!(p.world.object_obstacle_collision(0, &pose).is_none());
                // One of the cube's axes points straight down: it rests on a face.
                let r = pose.rotation();
                let down = [Vec3::x(), Vec3::y(), Vec3::z()]
                    .iter()
                    .flat_map(|a| [r * a, -(r * a)])
                    .map(|a| a.z)
                    .fold(f64::INFINITY, f64::min);
                assert!((down + 1.0).abs() < 1e-9, "no face down at {pose:?}");
            }
            Mode::Held { grasp } => {
                held += 1;
                // The cube's extent across the fingers (the tool's y axis) fits the opening
                // less the margins, and the grasp centre lies inside the cube.
                let grasp = grasp.0;
                let y = grasp.rotation.inverse() * Vec3::y();
                let width = 2.0 * 0.03 * (y.x.abs() + y.y.abs() + y.z.abs());
                assert!(width <= 0.08 - 2.0 * 0.005 + 1e-12, "width {width}");
                let centre = grasp.inverse().translation.vector;
                assert!(centre.iter().all(|c| c.abs() <= 0.03 + 1e-12), "{centre:?}");
            }
        }
    }
    assert!(
        placed > 150 && held > 150,
        "{placed} placements, {held} grasps"
    );
}

#[test]
fn transitions_hold_the_object_where_the_placement_puts_it() {
    let b = task(1, 5);
    let p = &b.problem;
    let modes = planner(5).modes(p).expect("a cube");
    let mut rng = Rng::seed_from_u64(3);
    let mut links = vec![Iso3::identity(); p.robot.links().len()];
    let (mut tried, mut found) = (0, 0);
    while found < 20 && tried < 20_000 {
        tried += 1;
        let (Some(a), b) = (
            modes.sample_placement(p, &mut rng),
            modes.sample_grasp(&mut rng),
        ) else {
            continue;
        };
        let Some(q) = modes.sample_transition(p, &a, &b, &mut rng, &mut links) else {
            continue;
        };
        found += 1;
        let Mode::Placed { pose, .. } = a else {
            unreachable!()
        };
        // The hand holds the cube exactly where it rests, and both modes are valid there.
        let held = modes.object_pose(p, &b, &q);
        assert!(
            held.max_delta(&pose) <= HOLD_TOLERANCE,
            "{held:?} vs {pose:?}"
        );
        assert!(p.robot.within_limits(&q, 0.0));
        assert!(modes.valid(p, &b, &q, &mut links), "not valid holding");
        let allowed = modes.allowed(&b);
        let c = modes.config(p, &a, &q);
        p.robot.link_poses(&q, &mut links);
        let scope = CheckScope {
            moving_objects: None,
            allowed,
            only_object: None,
        };
        assert!(
            p.world.is_free(&links, &c.objects, scope),
            "not valid at rest"
        );
        // Two placements (or two grasps) have no transition.
        assert!(
            modes
                .sample_transition(p, &a, &a, &mut rng, &mut links)
                .is_none()
        );
        assert!(
            modes
                .sample_transition(p, &b, &b, &mut rng, &mut links)
                .is_none()
        );
    }
    assert_eq!(found, 20, "20 transitions in {tried} tries");
}

#[test]
fn stratified_modes_give_every_support_and_face_its_share() {
    let b = task(1, 5);
    let p = &b.problem;
    let modes = planner(5).modes(p).expect("a cube");
    // Two supports (upper, box) × six faces, twice over; as many grasps.
    let mut share = std::collections::BTreeMap::new();
    let mut held = 0;
    let strata = modes.strata(&mut Rng::seed_from_u64(99));
    for i in 0..48 {
        let mut rng = Rng::seed_from_u64(i as u64);
        match modes
            .sample_stratum(p, &strata, i, &mut rng)
            .expect("a placement")
        {
            Mode::Placed { pose, support } => {
                assert!(p.supports[support].holds(&pose, 1e-12));
                // Which of the cube's faces is down: the axis whose image points down.
                let r = pose.rotation();
                let face = [Vec3::x(), Vec3::y(), Vec3::z()]
                    .iter()
                    .flat_map(|a| [r * a, -(r * a)])
                    .position(|a| (a.z + 1.0).abs() < 1e-9)
                    .expect("a face down");
                *share.entry((support, face)).or_insert(0) += 1;
            }
            Mode::Held { .. } => held += 1,
        }
    }
    assert_eq!(held, 24, "every other mode is a grasp");
    assert_eq!(share.len(), 12, "every support and face: {share:?}");
    assert!(share.values().all(|&n| n == 2), "an even share: {share:?}");
}

#[test]
fn transitions_retreat_a_short_straight_way_valid_in_each_mode() {
    let b = task(1, 3);
    let p = &b.problem;
    let rmr = planner(3);
    let modes = rmr.modes(p).expect("a cube");
    let roadmap = rmr.build_roadmap(p, 5).expect("a roadmap");
    let mut links = vec![Iso3::identity(); p.robot.links().len()];
    let (mut sides, mut moved) = (0, 0);
    for tr in &roadmap.transitions {
        let at = p.robot.tool_pose(&tr.q);
        for (retreat, &c) in tr.retreats.iter().zip(&tr.modes) {
            sides += 1;
            if *retreat == tr.q {
                continue;
            }
            moved += 1;
            let sigma = &roadmap.modes[c as usize];
            assert!(
                modes.valid(p, sigma, retreat, &mut links),
                "retreat not valid"
            );
            // The tool keeps its orientation and moves the retreat distance: back along its
            // approach (z) at rest, straight up holding the object, or the other way round.
            let to = p.robot.tool_pose(retreat);
            assert!(to.rotation.angle_to(&at.rotation) < 1e-4);
            let d = to.translation.vector - at.translation.vector;
            assert!((d.norm() - 0.1).abs() < 1e-4, "moved {}", d.norm());
            let back = at.rotation * -Vec3::z();
            let along = |axis: Vec3| (d.normalize() - axis).norm() < 1e-3;
            assert!(along(back) || along(Vec3::z()), "retreat along {d:?}");
        }
    }
    assert!(
        2 * moved > sides,
        "most transitions retreat: {moved} of {sides} sides"
    );
}

#[test]
fn lazy_checking_removes_only_colliding_edges_and_keeps_a_valid_path() {
    // A regrasp task: more of its candidate paths collide than a single grasp's.
    let b = task(2, 6);
    let p = &b.problem;
    let rmr = planner(6);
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
    let b = task(2, 6);
    let p = &b.problem;
    let with = |lazy_rounds: u64| {
        RmrStar::new(
            "rmr_star",
            RmrStarParams {
                shortcuts: 0,
                lazy_rounds,
                ..planner(6).params().clone()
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
                ..planner(6).params().clone()
            },
        )
        .expect("valid parameters")
    };
    for k in [1, 2] {
        let b = task(k, 6);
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
        let b = task(k, n);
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
    let b = task(2, 6);
    let p = &b.problem;
    let (post, raw) = (
        planner(6),
        RmrStar::new(
            "rmr_star",
            RmrStarParams {
                shortcuts: 0,
                ..planner(6).params().clone()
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
    let b = task(1, 4);
    let rmr = planner(4);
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
fn the_shared_roadmap_keeps_the_edges_free_without_the_object_and_only_those() {
    let mut b = task(1, 2);
    let roadmap = planner(2).build_roadmap(&b.problem, 5).expect("a roadmap");
    // The scene without the cube, as the shared roadmap is checked: the cube rests on a
    // support out of the robot's reach.
    let away = vec![mopl_core::ObjectPose::new(1e3, 1e3, 1e3, 0.0)];
    b.problem.supports.push(mopl_core::Support {
        name: "away".into(),
        x: (999.0, 1001.0),
        y: (999.0, 1001.0),
        z: 1e3,
    });
    let p = &b.problem;
    let transit = |i: usize, j: usize| Segment {
        primitive: "rmr_star".into(),
        contact: mopl_core::Contact::FREE,
        waypoints: [i, j]
            .iter()
            .map(|&n| mopl_core::Config {
                robot: roadmap.nodes[n].clone(),
                objects: away.clone(),
            })
            .collect(),
    };
    let opts = ValidationOptions::default();
    let k = mopl_planners::rmr::roadmap::prm_star_k(roadmap.len(), p.robot.dof());
    let (mut kept, mut dropped) = (0, 0);
    for i in (0..roadmap.len()).step_by(7) {
        let near =
            mopl_planners::rmr::roadmap::nearest(&roadmap.nodes, &roadmap.nodes[i], k, |j| j != i);
        for j in near.into_iter().map(|j| j as usize) {
            let result = validate_motion(p, &[transit(i, j)], &opts);
            if roadmap.neighbours[i].contains(&(j as u32)) {
                kept += 1;
                result.unwrap_or_else(|v| panic!("kept edge {i}–{j}: {v}"));
            } else if !roadmap.neighbours[j].contains(&(i as u32)) {
                dropped += 1;
                let v = result.expect_err("a dropped edge collides");
                assert!(matches!(v.kind, ViolationKind::Collision { .. }), "{v}");
            }
        }
    }
    assert!(kept > 100 && dropped > 0, "kept {kept}, dropped {dropped}");
}

#[test]
fn a_roadmap_that_does_not_fit_together_is_refused_not_a_panic() {
    use mopl_core::Planner;
    let b = task(1, 2);
    let p = &b.problem;
    let roadmap = planner(2).build_roadmap(p, 5).expect("a roadmap");
    let accepts = |r: &mopl_planners::rmr::Roadmap| {
        planner(2)
            .with_roadmap(std::sync::Arc::new(r.clone()))
            .check(p)
    };
    accepts(&roadmap).expect("the roadmap as built fits");
    let n = roadmap.len() as u32;
    type Corrupt = Box<dyn Fn(&mut mopl_planners::rmr::Roadmap)>;
    let corruptions: Vec<(&str, Corrupt)> = vec![
        ("neighbour", Box::new(move |r| r.neighbours[0].push(n))),
        (
            "bitsets",
            Box::new(|r| {
                r.valid.pop();
            }),
        ),
        (
            "refers to",
            Box::new(move |r| r.transitions[0].joins[1].push(n)),
        ),
        ("refers to", Box::new(|r| r.transitions[0].q.push(0.0))),
        (
            "two placements",
            Box::new(|r| {
                r.transitions[0].modes[1] = r.transitions[0].modes[0];
            }),
        ),
        (
            "joints",
            Box::new(|r| {
                r.nodes[3].pop();
            }),
        ),
    ];
    for (says, corrupt) in corruptions {
        let mut r = roadmap.clone();
        corrupt(&mut r);
        let e = accepts(&r).expect_err("refused").to_string();
        assert!(e.contains("not whole") && e.contains(says), "{says}: {e}");
    }
}
