//! The bundled humanoid torso and arm (`meka_torso_arm`) and its task MEKA CLEAN-UP: the joints
//! and limits of the original task files, forward kinematics against hand-computed poses, free grasps of
//! the task's bottles from its stance, the 15 % wider limits the task plans with, and the task
//! solved and validated for a few seeds, pushing with the palm and the back of the hand.

use mopl_core::collision::{CheckScope, CollisionWorld};
use mopl_core::{Iso3, ObjectPose, Rng, Robot, Vec3};
use mopl_robots::serial::MEKA_TORSO_ARM_URDF;
use mopl_robots::{SerialChain, SerialChainParams};
use mopl_tests::{build, solved_valid};
use rand::SeedableRng;

fn chain(params: SerialChainParams) -> SerialChain {
    SerialChain::from_urdf_str(MEKA_TORSO_ARM_URDF, None, params).expect("the URDF loads")
}

/// Is `a` at `p` with its z and x axes along `z` and `x`? Within 1e-6: the URDF writes π/2 to
/// eight digits.
fn close(a: &Iso3, p: [f64; 3], z: [f64; 3], x: [f64; 3]) -> bool {
    let v = |q: [f64; 3]| Vec3::new(q[0], q[1], q[2]);
    (a.translation.vector - v(p)).norm() < 1e-6
        && (a.rotation * Vec3::z() - v(z)).norm() < 1e-6
        && (a.rotation * Vec3::x() - v(x)).norm() < 1e-6
}

#[test]
fn joints_and_limits_are_those_of_scenarios_md() {
    let r = chain(SerialChainParams::default());
    let deg: Vec<(f64, f64)> = r
        .limits()
        .iter()
        .map(|l| (l.min.to_degrees().round(), l.max.to_degrees().round()))
        .collect();
    assert_eq!(
        deg,
        [
            (-60.0, 45.0),
            (-6.0, 15.0),
            (-6.0, 15.0),
            (-10.0, 110.0),
            (-24.0, 40.0),
            (-85.0, 0.0),
            (0.0, 45.0),
            (-10.0, 170.0),
            (-45.0, 45.0),
            (-60.0, 60.0),
        ]
    );
}

#[test]
fn the_task_widens_the_limits_by_15_percent_as_the_original_samples() {
    let nominal = chain(SerialChainParams::default());
    let b = build("meka_cleanup");
    for (n, w) in nominal.limits().iter().zip(b.problem.robot.limits()) {
        let widen = 0.15 * n.span();
        assert!((w.min - (n.min - widen)).abs() < 1e-12, "{n:?} → {w:?}");
        assert!((w.max - (n.max + widen)).abs() < 1e-12, "{n:?} → {w:?}");
    }
}

#[test]
fn forward_kinematics_matches_hand_computed_poses() {
    let r = chain(SerialChainParams::default());
    let mut q = vec![0.0; 10];
    // Upright, the arm hanging: shoulder (0, -0.22, 0.86), wrist 0.56 below it, the grasp
    // centre 0.0475 in front of the palm's wrist axis and 0.07 below the wrist; palm facing +x.
    assert!(close(
        &r.tool_pose(&q),
        [0.0475, -0.22, 0.23],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0]
    ));
    // The arm raised forward (j0 = 90°): straight ahead at shoulder height, palm up.
    q[3] = std::f64::consts::FRAC_PI_2;
    assert!(close(
        &r.tool_pose(&q),
        [0.63, -0.22, 0.9075],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0]
    ));
    // The torso turned 0.5 rad, the arm hanging: the first pose turned about z.
    let mut q = vec![0.0; 10];
    q[0] = 0.5;
    let (s, c) = 0.5f64.sin_cos();
    assert!(close(
        &r.tool_pose(&q),
        [0.0475 * c + 0.22 * s, 0.0475 * s - 0.22 * c, 0.23],
        [c, s, 0.0],
        [0.0, 0.0, -1.0]
    ));
}

#[test]
fn the_task_grasps_every_bottle_that_must_change_strips() {
    // From the bundled scenario's stance, with its grasp: the two bottles on the upper strip
    // (which only a carry can bring down) where they start, and every bottle at its goal while
    // the others still stand at their starts; by IK from the start pose (30 tries, each with
    // random restarts) and free of collisions. The lower strip's start may need a push first.
    let b = build("meka_cleanup");
    let p = &b.problem;
    let grasp = mopl_primitives::GraspParams {
        height: 0.08,
        rpy: [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        ..Default::default()
    };
    let at_goal = |i: usize| {
        let mut objects = p.start.objects.clone();
        objects[i] = p.goal.objects[i].project(&objects[i]);
        objects
    };
    let cases: Vec<(Vec<ObjectPose>, usize)> =
        [(p.start.objects.clone(), 1), (p.start.objects.clone(), 2)]
            .into_iter()
            .chain((0..3).map(|i| (at_goal(i), i)))
            .collect();
    let mut rng = Rng::seed_from_u64(1);
    let mut links = vec![Iso3::identity(); p.robot.links().len()];
    let ik = p.robot.ik().expect("the chain offers IK");
    for (objects, i) in &cases {
        let (objects, i) = (objects.as_slice(), *i);
        let o = objects[i];
        let hold = p.contact("hold", i).expect("a held contact");
        let allowed = CollisionWorld::allowed_pairs(&*p.robot, &hold);
        let free = (0..30).any(|_| {
            ik.solve(&grasp.goal(&o), &p.start.robot, &mut rng)
                .is_some_and(|q| {
                    p.robot.link_poses(&q, &mut links);
                    let scope = CheckScope {
                        moving_objects: None,
                        allowed: &allowed,
                        only_object: None,
                    };
                    grasp.grasps(&p.robot.tool_pose(&q), &o)
                        && p.world.first_collision(&links, objects, scope).is_none()
                })
        });
        assert!(free, "{} at {o:?}: no free grasp", p.objects[i].name);
    }
}

/// Seeds that solve within a second or two (release build: 0.46 s, 1.28 s and 0.48 s); the
/// mean is about 1.4 s, see BENCHMARKS.md. All three push the bottle on the lower strip to its
/// goal with the back of the hand, as in the paper's Fig. 4; in seeds 13 and 26 the palm also
/// pushes a bottle along the lower strip.
const SEEDS: [u64; 3] = [3, 13, 26];

#[test]
fn meka_cleanup_solves_and_validates_for_several_seeds() {
    let b = build("meka_cleanup");
    let mut pushed_with = std::collections::BTreeSet::new();
    for seed in SEEDS {
        let plan = solved_valid(&b, seed, &format!("meka_cleanup seed {seed}"));
        let transfers = plan.contact_counts(&b.problem.contact_kinds)["hold"];
        assert!(
            transfers >= 2,
            "seed {seed}: both bottles on the upper strip come down in the hand"
        );
        pushed_with.extend(
            plan.segments
                .iter()
                .filter(|s| b.problem.contact_name(&s.contact) == "push")
                .map(|s| s.primitive.clone()),
        );
    }
    assert_eq!(
        pushed_with.into_iter().collect::<Vec<_>>(),
        ["push_exterior", "push_interior"],
        "the plans of seeds {SEEDS:?} push with the back of the hand and with the palm"
    );
}
