//! Laws of Cartesian path following on the bundled KUKA arm: every IK point lies on the straight
//! tool path it follows, consecutive points never jump further than allowed, the joint-space
//! piece between two points stays near the path at its middle, and the followed fraction only
//! grows; with the turn about the vertical left free, the tool keeps its tilt.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{Iso3, Point3, PropagateCtx, Rng, Robot, Vec3};
use mopl_primitives::CartesianParams;
use mopl_primitives::cartesian::{follow, interpolate, max_joint_delta, points, pose_goal};
use mopl_tests::build;
use nalgebra::Translation3;
use proptest::prelude::*;
use rand::SeedableRng;

/// Settings of both laws: IK every 2 cm, joint steps up to 0.04, the middle within 0.1 mm.
const PARAMS: CartesianParams = CartesianParams {
    step: 0.02,
    max_joint_step: 0.04,
    max_deviation: 1e-4,
};

/// The tool's pose at `q` and that pose moved by `d`.
fn line(robot: &dyn Robot, q: &[f64], d: [f64; 3]) -> (Iso3, Iso3) {
    let t0 = robot.tool_pose(q);
    (t0, Translation3::new(d[0], d[1], d[2]) * t0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn followed_points_lie_on_the_path_without_jumps(
        q in proptest::collection::vec(-1.2f64..1.2, 7),
        d in proptest::array::uniform3(-0.1f64..0.1),
        seed in 0u64..1000,
    ) {
        let b = build("kuka_table");
        let p = &b.problem;
        let robot = &*p.robot;
        let (t0, t1) = line(robot, &q, d);
        let mut rng = Rng::seed_from_u64(seed);
        let mut ctx = PropagateCtx::new(p, &mut rng);
        let n = points(&t0, &t1, &PARAMS);
        let path = follow(&mut ctx, &q, n, &PARAMS, |s| pose_goal(&interpolate(&t0, &t1, s)));
        let mut last_s = 0.0;
        let mut last_q = q.clone();
        for (s, qk) in &path {
            prop_assert!(*s > last_s && *s <= 1.0);
            prop_assert!(max_joint_delta(&last_q, qk) <= PARAMS.max_joint_step);
            let mid: Vec<f64> = last_q.iter().zip(qk).map(|(a, b)| 0.5 * (a + b)).collect();
            let (at, want) = (robot.tool_pose(&mid), interpolate(&t0, &t1, 0.5 * (last_s + s)));
            prop_assert!((at.translation.vector - want.translation.vector).norm() <= PARAMS.max_deviation);
            prop_assert!(at.rotation.angle_to(&want.rotation) <= PARAMS.max_deviation);
            prop_assert!(robot.within_limits(qk, 0.0));
            let want = interpolate(&t0, &t1, *s);
            let got = robot.tool_pose(qk);
            prop_assert!((got.translation.vector - want.translation.vector).norm() < 1e-5);
            prop_assert!(got.rotation.angle_to(&want.rotation) < 1e-5);
            last_s = *s;
            last_q = qk.clone();
        }
    }

    #[test]
    fn with_a_free_turn_the_tool_keeps_its_tilt_and_its_line(
        q in proptest::collection::vec(-1.2f64..1.2, 7),
        d in proptest::array::uniform3(-0.3f64..0.3),
        seed in 0u64..1000,
    ) {
        let b = build("kuka_table");
        let p = &b.problem;
        let robot = &*p.robot;
        let (t0, t1) = line(robot, &q, d);
        let goal = |s: f64| IkGoal {
            position: Point3::from(interpolate(&t0, &t1, s).translation.vector),
            orientation: Orientation::FreeAbout { axis: Vec3::z_axis(), nominal: t0.rotation },
        };
        let mut rng = Rng::seed_from_u64(seed);
        let mut ctx = PropagateCtx::new(p, &mut rng);
        let path = follow(&mut ctx, &q, points(&t0, &t1, &PARAMS), &PARAMS, goal);
        let (mut last_s, mut last_q) = (0.0, q.clone());
        for (s, qk) in &path {
            prop_assert!(*s > last_s && *s <= 1.0);
            prop_assert!(max_joint_delta(&last_q, qk) <= PARAMS.max_joint_step);
            let (off, tilt) = goal(*s).error(&robot.tool_pose(qk));
            prop_assert!(off < 1e-5 && tilt < 1e-5, "off {off:e}, tilt {tilt:e}");
            let mid: Vec<f64> = last_q.iter().zip(qk).map(|(a, b)| 0.5 * (a + b)).collect();
            let (off, tilt) = goal(0.5 * (last_s + s)).error(&robot.tool_pose(&mid));
            prop_assert!(off <= PARAMS.max_deviation && tilt <= PARAMS.max_deviation);
            // Only a turn about the vertical is free: every tool axis keeps its height.
            let r = robot.tool_pose(qk).rotation;
            for axis in [Vec3::x(), Vec3::y(), Vec3::z()] {
                prop_assert!(((r * axis).z - (t0.rotation * axis).z).abs() < 1e-5);
            }
            last_s = *s;
            last_q = qk.clone();
        }
    }
}

#[test]
fn a_lift_from_a_grasp_is_followed_to_its_end() {
    let b = build("kuka_table");
    let p = &b.problem;
    let robot = &*p.robot;
    let grasp = mopl_primitives::GraspParams {
        height: 0.02,
        rpy: [0.0, 2.3561945, 0.0],
        ..Default::default()
    };
    let mut rng = Rng::seed_from_u64(1);
    let mut ctx = PropagateCtx::new(p, &mut rng);
    let q = ctx
        .solve_ik(&grasp.goal(&p.start.objects[2]), &p.start.robot)
        .expect("the third cylinder can be grasped");
    let t0 = robot.tool_pose(&q);
    let t1: Iso3 = Translation3::new(0.0, 0.0, 0.12) * t0;
    let params = CartesianParams::default();
    let path = follow(&mut ctx, &q, points(&t0, &t1, &params), &params, |s| {
        pose_goal(&interpolate(&t0, &t1, s))
    });
    let (s, q_end) = path.last().expect("the lift starts");
    assert_eq!(*s, 1.0);
    let end = robot.tool_pose(q_end);
    assert!((end.translation.vector - t1.translation.vector).norm() < 1e-5);
}
