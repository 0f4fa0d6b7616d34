//! RMR*'s modes and roadmap on the bundled cube tasks: placements rest on a support face
//! down, grasps fit between the fingers, transitions realise both modes and retreat a short
//! straight way, strata share the supports and faces out, and the shared roadmap keeps the
//! edges free without the object and refuses to be used when it does not fit.

use mopl_core::collision::CheckScope;
use mopl_core::validate::{ValidationOptions, ViolationKind, validate_motion};
use mopl_core::{Iso3, Rng, Segment, Vec3};
use mopl_planners::rmr::Mode;
use mopl_planners::rmr::modes::HOLD_TOLERANCE;
use mopl_tests::{rmr_cube, rmr_star};
use rand::SeedableRng;

#[test]
fn placements_rest_face_down_on_their_support_and_grasps_fit_the_gripper() {
    let b = rmr_cube(1, 5);
    let p = &b.problem;
    let modes = rmr_star(5).modes(p).expect("a cube");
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
    let b = rmr_cube(1, 5);
    let p = &b.problem;
    let modes = rmr_star(5).modes(p).expect("a cube");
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
    let b = rmr_cube(1, 5);
    let p = &b.problem;
    let modes = rmr_star(5).modes(p).expect("a cube");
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
    let b = rmr_cube(1, 3);
    let p = &b.problem;
    let rmr = rmr_star(3);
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
fn the_shared_roadmap_keeps_the_edges_free_without_the_object_and_only_those() {
    let mut b = rmr_cube(1, 2);
    let roadmap = rmr_star(2).build_roadmap(&b.problem, 5).expect("a roadmap");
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
    let k = mopl_planners::rmr::prm::prm_star_k(roadmap.len(), p.robot.dof());
    let (mut kept, mut dropped) = (0, 0);
    for i in (0..roadmap.len()).step_by(7) {
        let near =
            mopl_planners::rmr::prm::nearest(&roadmap.nodes, &roadmap.nodes[i], k, |j| j != i);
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
    let b = rmr_cube(1, 2);
    let p = &b.problem;
    let roadmap = rmr_star(2).build_roadmap(p, 5).expect("a roadmap");
    let accepts = |r: &mopl_planners::rmr::Roadmap| {
        rmr_star(2)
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
