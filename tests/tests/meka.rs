//! The bundled humanoid torso and arm (`meka_torso_arm`, MEKA CLEAN-UP): the joints and limits of
//! SCENARIOS.md, forward kinematics against hand-computed poses, and inverse kinematics that
//! grasps the task's bottles where they start and end, from the stance the task will use.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{Iso3, Point3, Rng, Robot, Vec3};
use mopl_robots::serial::MEKA_TORSO_ARM_URDF;
use mopl_robots::{SerialChain, SerialChainParams};
use nalgebra::{Unit, UnitQuaternion};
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
fn every_bottle_of_the_task_can_be_grasped_from_the_stance() {
    // Standing at the table edge facing -x (the table frame of SCENARIOS.md), the palm level
    // and facing the bottle from any side, fingers down.
    let r = chain(SerialChainParams {
        base: ([0.6, 0.0, -0.3], [0.0, 0.0, std::f64::consts::PI]),
        ..SerialChainParams::default()
    });
    let ik = r.ik().expect("the chain offers IK");
    let nominal = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0);
    let mut rng = Rng::seed_from_u64(1);
    let bottles = [
        (0.16, -0.35, 0.146),
        (0.0, -0.2, 0.196),
        (-0.1, 0.4, 0.196),
        (0.13, -0.3, 0.146),
        (0.13, -0.2, 0.146),
        (0.13, -0.1, 0.146),
    ];
    let mid: Vec<f64> = r.limits().iter().map(|l| 0.5 * (l.min + l.max)).collect();
    for b in bottles {
        let goal = IkGoal {
            position: Point3::new(b.0, b.1, b.2),
            orientation: Orientation::FreeAbout {
                axis: Unit::new_normalize(Vec3::z()),
                nominal,
            },
        };
        let q = (0..5)
            .find_map(|_| ik.solve(&goal, &mid, &mut rng))
            .unwrap_or_else(|| panic!("bottle at {b:?} out of reach"));
        assert!(r.within_limits(&q, 1e-9));
        let t = r.tool_pose(&q);
        assert!(
            (t.translation.vector - goal.position.coords).norm() < 1e-4,
            "{b:?}"
        );
        // The palm stays level: its normal horizontal, the fingers straight down.
        assert!((t.rotation * Vec3::z()).z.abs() < 1e-3, "{b:?}");
        assert!((t.rotation * Vec3::x() - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-3);
    }
}
