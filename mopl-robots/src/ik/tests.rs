//! Tests of the damped-least-squares solver on planar, LWR-like and six-joint chains: round
//! trips, free-axis targets, limits that exclude a target, malformed targets, determinism.

use super::*;
use mopl_core::{Point3, Rng};
use nalgebra::{Translation3, Unit};
use proptest::prelude::*;
use rand::SeedableRng;
use std::time::{Duration, Instant};

/// A test chain: per joint a fixed offset from the previous frame, then a rotation about a
/// local axis; a fixed tool offset at the end.
struct Chain {
    joints: Vec<(Iso3, Unit<Vec3>)>,
    tool: Iso3,
    limits: Vec<JointLimit>,
}

fn lim(deg: f64) -> JointLimit {
    JointLimit {
        min: -deg.to_radians(),
        max: deg.to_radians(),
    }
}

fn up(z: f64) -> Iso3 {
    Iso3::from_parts(Translation3::new(0.0, 0.0, z), UnitQuaternion::identity())
}

/// Three links of 1.0, 0.8 and 0.6 m in the xy plane, revolute about z.
fn planar(limit: JointLimit) -> Chain {
    let along = |x: f64| Iso3::from_parts(Translation3::new(x, 0.0, 0.0), Default::default());
    Chain {
        joints: vec![
            (Iso3::identity(), Vec3::z_axis()),
            (along(1.0), Vec3::z_axis()),
            (along(0.8), Vec3::z_axis()),
        ],
        tool: along(0.6),
        limits: vec![limit; 3],
    }
}

/// A KUKA-LWR-like 7-DoF arm: z, y, z, y, z, y, z.
fn lwr() -> Chain {
    let (z, y) = (Vec3::z_axis(), Vec3::y_axis());
    Chain {
        joints: vec![
            (up(0.31), z),
            (Iso3::identity(), y),
            (up(0.2), z),
            (up(0.2), y),
            (up(0.2), z),
            (up(0.19), y),
            (Iso3::identity(), z),
        ],
        tool: up(0.178),
        limits: vec![
            lim(170.0),
            lim(120.0),
            lim(170.0),
            lim(120.0),
            lim(170.0),
            lim(120.0),
            lim(170.0),
        ],
    }
}

/// A 6-DoF arm with an elbow and a spherical wrist: z, y, y, z, y, z.
fn six() -> Chain {
    let (z, y) = (Vec3::z_axis(), Vec3::y_axis());
    Chain {
        joints: vec![
            (up(0.3), z),
            (Iso3::identity(), y),
            (up(0.4), y),
            (up(0.35), z),
            (Iso3::identity(), y),
            (Iso3::identity(), z),
        ],
        tool: up(0.1),
        limits: vec![
            lim(170.0),
            lim(120.0),
            lim(150.0),
            lim(170.0),
            lim(120.0),
            lim(170.0),
        ],
    }
}

impl Kinematics for Chain {
    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    fn tool_pose(&self, q: &[f64]) -> Iso3 {
        let mut t = Iso3::identity();
        for ((off, axis), v) in self.joints.iter().zip(q) {
            t = t * off * Iso3::rotation(axis.into_inner() * *v);
        }
        t * self.tool
    }

    fn tool_jacobian(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Iso3 {
        let tool = self.tool_pose(q);
        let tip = tool.translation.vector;
        let mut t = Iso3::identity();
        for (i, ((off, axis), v)) in self.joints.iter().zip(q).enumerate() {
            t *= off;
            let a = t.rotation * axis.into_inner();
            let lin = a.cross(&(tip - t.translation.vector));
            out.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            out.fixed_view_mut::<3, 1>(3, i).copy_from(&a);
            t *= Iso3::rotation(axis.into_inner() * *v);
        }
        tool
    }
}

fn fixed_goal(t: &Iso3) -> IkGoal {
    IkGoal {
        position: Point3::from(t.translation.vector),
        orientation: Orientation::Fixed(t.rotation),
    }
}

/// `u` in [-1, 1] per joint mapped into the limits.
fn in_limits(k: &Chain, u: &[f64]) -> Vec<f64> {
    k.limits
        .iter()
        .zip(u)
        .map(|(l, u)| 0.5 * (l.min + l.max) + 0.5 * u * l.span())
        .collect()
}

fn within(k: &Chain, q: &[f64]) -> bool {
    q.len() == k.dof() && k.limits.iter().zip(q).all(|(l, v)| l.contains(*v, 0.0))
}

/// The round trip: FK pose of `q`, IK from `q + perturbation`, FK of the result at the target.
fn round_trip(
    k: &Chain,
    ik: &DlsIk,
    q: &[f64],
    perturb: &[f64],
    seed: u64,
) -> Result<(), TestCaseError> {
    let target = k.tool_pose(q);
    let start: Vec<f64> = q.iter().zip(perturb).map(|(a, b)| a + b).collect();
    let mut rng = Rng::seed_from_u64(seed);
    let s = ik.solve(k, &fixed_goal(&target), &start, &mut rng);
    prop_assert!(s.is_some(), "no solution for q = {q:?}");
    let s = s.unwrap();
    prop_assert!(within(k, &s));
    let got = k.tool_pose(&s);
    let dp = (got.translation.vector - target.translation.vector).norm();
    let da = got.rotation.angle_to(&target.rotation);
    prop_assert!(dp <= 1e-4 && da <= 1e-3, "dp {dp}, da {da}");
    Ok(())
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = Rng::seed_from_u64(7);
    for k in [lwr(), six(), planar(lim(170.0))] {
        let n = k.dof();
        let mut j = Matrix6xX::zeros(n);
        for _ in 0..20 {
            let q: Vec<f64> = k
                .limits
                .iter()
                .map(|l| rng.random_range(l.min..=l.max))
                .collect();
            k.tool_jacobian(&q, &mut j);
            let h = 1e-6;
            for i in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[i] += h;
                qm[i] -= h;
                let (tp, tm) = (k.tool_pose(&qp), k.tool_pose(&qm));
                let lin = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let ang = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
                assert!((lin - j.fixed_view::<3, 1>(0, i)).norm() < 1e-6);
                assert!((ang - j.fixed_view::<3, 1>(3, i)).norm() < 1e-6);
            }
        }
    }
}

proptest! {
    #[test]
    fn round_trip_7dof(
        u in prop::collection::vec(-1.0..1.0_f64, 7),
        d in prop::collection::vec(-0.2..0.2_f64, 7),
        seed in any::<u64>(),
    ) {
        let k = lwr();
        round_trip(&k, &DlsIk::default(), &in_limits(&k, &u), &d, seed)?;
    }

    #[test]
    fn round_trip_6dof(
        u in prop::collection::vec(-1.0..1.0_f64, 6),
        d in prop::collection::vec(-0.2..0.2_f64, 6),
        seed in any::<u64>(),
    ) {
        let k = six();
        // A non-redundant arm has up to eight solution branches and its limits may leave
        // only one: when the perturbed start crosses a singularity (a straight elbow, a
        // straight wrist) into a branch whose solution lies outside the limits, only a
        // restart in the right branch helps, about one in eight. Hence more restarts.
        let ik = DlsIk::new(DlsParams { restarts: 60, ..DlsParams::default() });
        round_trip(&k, &ik, &in_limits(&k, &u), &d, seed)?;
    }

    #[test]
    fn position_only_on_planar_arm(
        u in prop::collection::vec(-1.0..1.0_f64, 3),
        d in prop::collection::vec(-0.2..0.2_f64, 3),
        seed in any::<u64>(),
    ) {
        let k = planar(lim(150.0));
        let q = in_limits(&k, &u);
        let target = k.tool_pose(&q).translation.vector;
        let start: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + b).collect();
        let goal = IkGoal { position: Point3::from(target), orientation: Orientation::Free };
        let mut rng = Rng::seed_from_u64(seed);
        let s = DlsIk::default().solve(&k, &goal, &start, &mut rng);
        prop_assert!(s.is_some());
        let s = s.unwrap();
        prop_assert!(within(&k, &s));
        prop_assert!((k.tool_pose(&s).translation.vector - target).norm() <= 1e-4);
    }

    /// 5-D targets: the nominal orientation is the reached one turned about the free axis by
    /// a random angle; the result keeps the axis fixed in the tool frame.
    #[test]
    fn free_about_axis_7dof(
        u in prop::collection::vec(-1.0..1.0_f64, 7),
        d in prop::collection::vec(-0.2..0.2_f64, 7),
        yaw in -3.1..3.1_f64,
        ax in prop::collection::vec(-1.0..1.0_f64, 3),
        seed in any::<u64>(),
    ) {
        let axis = Vec3::new(ax[0], ax[1], ax[2]);
        prop_assume!(axis.norm() > 0.1);
        let axis = Unit::new_normalize(axis);
        let k = lwr();
        let q = in_limits(&k, &u);
        let t = k.tool_pose(&q);
        let nominal = UnitQuaternion::from_axis_angle(&axis, yaw) * t.rotation;
        let goal = IkGoal {
            position: Point3::from(t.translation.vector),
            orientation: Orientation::FreeAbout { axis, nominal },
        };
        let start: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + b).collect();
        let mut rng = Rng::seed_from_u64(seed);
        let s = DlsIk::default().solve(&k, &goal, &start, &mut rng);
        prop_assert!(s.is_some());
        let s = s.unwrap();
        prop_assert!(within(&k, &s));
        let got = k.tool_pose(&s);
        prop_assert!((got.translation.vector - t.translation.vector).norm() <= 1e-4);
        // The axis seen from the tool is what a rotation about the world axis preserves.
        let want = nominal.inverse() * axis.into_inner();
        let have = got.rotation.inverse() * axis.into_inner();
        prop_assert!(want.angle(&have) <= 1e-3 + 1e-9);
    }

    /// Whatever the target, a returned solution is inside the limits and reaches it.
    #[test]
    fn solutions_respect_limits(
        x in -2.0..2.0_f64,
        y in -2.0..2.0_f64,
        s in prop::collection::vec(-4.0..4.0_f64, 3),
        seed in any::<u64>(),
    ) {
        let k = planar(JointLimit { min: -0.3, max: 1.2 });
        let goal = IkGoal {
            position: Point3::new(x, y, 0.0),
            orientation: Orientation::Free,
        };
        let mut rng = Rng::seed_from_u64(seed);
        if let Some(q) = DlsIk::default().solve(&k, &goal, &s, &mut rng) {
            prop_assert!(within(&k, &q));
            let p = k.tool_pose(&q).translation.vector;
            prop_assert!((p - goal.position.coords).norm() <= 1e-4);
        }
    }
}

#[test]
fn yaw_about_free_axis_is_accepted_as_is() {
    // Tool pointing down (a top grasp); the nominal is turned 90° about the world z axis.
    let k = lwr();
    let q = [0.3, 0.7, -0.2, -1.2, 0.1, 0.9, 0.4];
    let t = k.tool_pose(&q);
    let axis = Vec3::z_axis();
    let nominal = UnitQuaternion::from_axis_angle(&axis, 1.5) * t.rotation;
    let goal = IkGoal {
        position: Point3::from(t.translation.vector),
        orientation: Orientation::FreeAbout { axis, nominal },
    };
    let mut rng = Rng::seed_from_u64(1);
    let s = DlsIk::default().solve(&k, &goal, &q, &mut rng).unwrap();
    // Already at an acceptable pose: the warm start is returned untouched.
    assert_eq!(s, q.to_vec());
    let got = k.tool_pose(&s);
    assert!(got.rotation.angle_to(&nominal) > 1.4);
    // The same target with a fixed orientation is not met by that configuration.
    let fixed = IkGoal {
        orientation: Orientation::Fixed(nominal),
        ..goal
    };
    let s = DlsIk::default().solve(&k, &fixed, &q, &mut rng).unwrap();
    assert!(k.tool_pose(&s).rotation.angle_to(&nominal) <= 1e-3);
    assert_ne!(s, q.to_vec());
}

#[test]
fn limits_that_exclude_the_target_give_none() {
    // With every joint in [0, π/2] and the first link along +x at q₁ = 0, the arm cannot
    // bend back below the x axis near the base.
    let k = planar(JointLimit {
        min: 0.0,
        max: std::f64::consts::FRAC_PI_2,
    });
    let goal = IkGoal {
        position: Point3::new(0.2, -0.8, 0.0),
        orientation: Orientation::Free,
    };
    let mut rng = Rng::seed_from_u64(3);
    assert!(
        DlsIk::default()
            .solve(&k, &goal, &[0.0; 3], &mut rng)
            .is_none()
    );
}

#[test]
fn unreachable_and_malformed_targets_give_none_quickly() {
    let k = lwr();
    let mut rng = Rng::seed_from_u64(5);
    let ik = DlsIk::default();
    let started = Instant::now();
    for orientation in [
        Orientation::Free,
        Orientation::Fixed(UnitQuaternion::identity()),
        Orientation::FreeAbout {
            axis: Vec3::z_axis(),
            nominal: UnitQuaternion::identity(),
        },
    ] {
        let goal = IkGoal {
            position: Point3::new(5.0, -3.0, 10.0),
            orientation,
        };
        assert!(ik.solve(&k, &goal, &[0.0; 7], &mut rng).is_none());
    }
    assert!(started.elapsed() < Duration::from_secs(2));
    let nan = IkGoal {
        position: Point3::new(f64::NAN, 0.0, 0.5),
        orientation: Orientation::Free,
    };
    assert!(ik.solve(&k, &nan, &[0.0; 7], &mut rng).is_none());
    // A seed of the wrong length is ignored, not a panic.
    let t = k.tool_pose(&[0.1; 7]);
    let s = ik.solve(&k, &fixed_goal(&t), &[0.0; 3], &mut rng).unwrap();
    assert!(within(&k, &s));
}

#[test]
fn deterministic_for_a_seed() {
    let k = six();
    let t = k.tool_pose(&[0.5, -0.4, 1.0, 0.3, -0.8, 0.2]);
    let goal = fixed_goal(&t);
    // A far seed so the restarts and the rng come into play.
    let seed = [-2.5, 1.5, -2.0, 2.5, 1.5, -2.5];
    let a = DlsIk::default().solve(&k, &goal, &seed, &mut Rng::seed_from_u64(9));
    let b = DlsIk::default().solve(&k, &goal, &seed, &mut Rng::seed_from_u64(9));
    assert!(a.is_some());
    assert_eq!(a, b);
}

#[test]
fn chain_ik_is_an_inverse_kinematics() {
    let k = lwr();
    let t = k.tool_pose(&[0.2; 7]);
    let ik: &dyn InverseKinematics = &ChainIk {
        kinematics: k,
        ik: DlsIk::default(),
    };
    let mut rng = Rng::seed_from_u64(2);
    assert!(ik.solve(&fixed_goal(&t), &[0.0; 7], &mut rng).is_some());
}
