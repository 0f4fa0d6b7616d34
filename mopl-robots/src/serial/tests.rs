//! Tests of serial chains: structure, forward kinematics by hand (the KUKA arm, the iiwa 14),
//! the Jacobian against finite differences, the motion bound against sampled points, and IK
//! round trips.

use super::*;
use mopl_core::{CollisionWorld, Point3, collision::CheckScope};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

fn kuka() -> SerialChain {
    SerialChain::kuka_lwr4(DlsParams::default())
}

/// Two links of lengths 1 and 0.5 along x, both turning about z.
const PLANAR: &str = r#"<robot name="planar2">
    <link name="base"/>
    <link name="upper"><collision><origin xyz="0.5 0 0"/>
        <geometry><box size="1 0.1 0.1"/></geometry></collision></link>
    <link name="fore"><collision><origin xyz="0.25 0 0"/>
        <geometry><sphere radius="0.25"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/>
        <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/>
        <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1"/></joint>
</robot>"#;

fn planar() -> SerialChain {
    SerialChain::from_urdf_str(
        PLANAR,
        None,
        SerialChainParams {
            tool: ([0.5, 0.0, 0.0], [0.0; 3]),
            ..SerialChainParams::default()
        },
    )
    .unwrap()
}

fn close(a: &Iso3, p: [f64; 3]) -> bool {
    (a.translation.vector - Vec3::from(p)).norm() < 1e-9
}

#[test]
fn kuka_structure() {
    let r = kuka();
    assert_eq!(r.dof(), 7);
    assert_eq!(r.links().len(), 9);
    assert_eq!(r.tool_links(), &[7, 8]);
    assert_eq!(r.link_index("gripper"), Some(8));
    assert_eq!(
        r.dof_names().collect::<Vec<_>>(),
        ["a1", "a2", "a3", "a4", "a5", "a6", "a7"]
    );
    let deg = |d: f64| d.to_radians();
    for (l, d) in r
        .limits()
        .iter()
        .zip([170., 120., 170., 120., 170., 120., 170.])
    {
        assert!((l.max - deg(d)).abs() < 1e-6 && (l.min + deg(d)).abs() < 1e-6);
    }
    // Pairs skip neighbours within two moving joints; the first pair is base vs link_3.
    assert_eq!(r.self_collision_pairs()[0], (0, 3));
    assert!(r.self_collision_pairs().iter().all(|&(a, b)| b >= a + 3));
    // At q = 0 the arm is free of self-collision.
    let world = CollisionWorld::new(&r, &[], &[]).unwrap();
    let mut poses = vec![Iso3::identity(); r.links().len()];
    r.link_poses(&[0.0; 7], &mut poses);
    assert!(world.is_free(&poses, &[], CheckScope::ALL));
}

#[test]
fn kuka_fk_hand_computed() {
    let r = kuka();
    let top = 0.31 + 0.40 + 0.39 + 0.078 + 0.285;
    let t = r.tool_pose(&[0.0; 7]);
    assert!(close(&t, [0.0, 0.0, top]));
    assert!(t.rotation.angle() < 1e-12);
    // Shoulder at 90°: everything beyond it lies along +x at the shoulder's height.
    let mut q = [0.0; 7];
    q[1] = FRAC_PI_2;
    let t = r.tool_pose(&q);
    assert!(close(&t, [top - 0.31, 0.0, 0.31]));
    assert!((t.rotation * Vec3::z() - Vec3::x()).norm() < 1e-12);
    // Then a1 at 90° swings it to +y.
    q[0] = FRAC_PI_2;
    assert!(close(&r.tool_pose(&q), [0.0, top - 0.31, 0.31]));
    // Elbow at 90°: upper arm up, forearm along +x at the elbow's height.
    let mut q = [0.0; 7];
    q[3] = FRAC_PI_2;
    assert!(close(&r.tool_pose(&q), [top - 0.71, 0.0, 0.71]));
    // Elbow at -90° and wrist at +90°: forearm along -x, the hand pointing up again.
    q[3] = -FRAC_PI_2;
    q[5] = FRAC_PI_2;
    let t = r.tool_pose(&q);
    assert!(close(&t, [-0.39, 0.0, 0.71 + 0.078 + 0.285]));
    assert!((t.rotation * Vec3::z() - Vec3::z()).norm() < 1e-12);
    // Link poses agree with the tool pose, and the joints sit where the file says.
    let mut poses = vec![Iso3::identity(); 9];
    r.link_poses(&q, &mut poses);
    assert!(
        ((poses[8] * r.tool_offset()).translation.vector - t.translation.vector).norm() < 1e-12
    );
    assert!(close(&poses[2], [0.0, 0.0, 0.31]));
    assert!(close(&poses[4], [0.0, 0.0, 0.71]));
    assert!(close(&poses[6], [-0.39, 0.0, 0.71]));
}

#[test]
fn iiwa14_has_the_published_lengths_and_limits_and_is_free_at_rest() {
    let tip = SerialChainParams {
        tip: Some("iiwa_link_ee".into()),
        ..SerialChainParams::default()
    };
    let r = SerialChain::from_urdf_str(IIWA14_URDF, None, tip).unwrap();
    assert_eq!(r.dof(), 7);
    for (l, d) in r
        .limits()
        .iter()
        .zip([170.0_f64, 120., 170., 120., 170., 120., 175.])
    {
        assert!((l.max - d.to_radians()).abs() < 1e-6 && (l.min + d.to_radians()).abs() < 1e-6);
    }
    // Base to A2 0.36 m, A2 to A4 0.42 m, A4 to A6 0.40 m, A6 to the flange 0.126 m.
    let top = 0.36 + 0.42 + 0.40 + 0.126;
    let t0 = r.tool_pose(&[0.0; 7]);
    assert!(close(&t0, [0.0, 0.0, top]), "{t0}");
    // A2 at 90°: the rest of the arm lies horizontal at the shoulder's height.
    let mut q = [0.0; 7];
    q[1] = FRAC_PI_2;
    let p = r.tool_pose(&q).translation.vector;
    assert!(
        (p.x.abs() - (top - 0.36)).abs() < 1e-9 && p.y.abs() < 1e-9 && (p.z - 0.36).abs() < 1e-9
    );
    // A4 at 90°: the forearm horizontal at the elbow's height, 0.40 + 0.126 out.
    let mut q = [0.0; 7];
    q[3] = FRAC_PI_2;
    let p = r.tool_pose(&q).translation.vector;
    assert!((p.x.hypot(p.y) - 0.526).abs() < 1e-9 && (p.z - 0.78).abs() < 1e-9);
    let world = CollisionWorld::new(&r, &[], &[]).unwrap();
    let mut poses = vec![Iso3::identity(); r.links().len()];
    for q in [[0.0; 7], [0.0, 0.3, 0.0, -1.2, 0.0, 0.8, 0.0]] {
        r.link_poses(&q, &mut poses);
        assert!(world.is_free(&poses, &[], CheckScope::ALL), "{q:?}");
    }
}

#[test]
fn kuka_from_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/kuka_lwr4.urdf");
    let r = SerialChain::from_urdf_file(&path, SerialChainParams::default()).unwrap();
    assert_eq!(r.name(), "kuka_lwr4");
    // Without a tool offset the tool frame is the flange.
    assert!(close(&r.tool_pose(&[0.0; 7]), [0.0, 0.0, 1.178]));
}

#[test]
fn planar_fk_hand_computed() {
    let r = planar();
    assert_eq!(r.dof(), 2);
    assert!(r.self_collision_pairs().is_empty());
    for (a, b) in [(0.0, 0.0), (FRAC_PI_2, 0.0), (0.3, -1.2), (-2.0, 2.5)] {
        let t = r.tool_pose(&[a, b]);
        let x = a.cos() + 0.5 * (a + b).cos();
        let y = a.sin() + 0.5 * (a + b).sin();
        assert!(close(&t, [x, y, 0.0]), "{a} {b}: {t}");
        assert!((t.rotation.angle() - (a + b).abs()).abs() < 1e-9 || (a + b).abs() > 3.1);
    }
    // The Jacobian of a planar two-link arm, by hand.
    let (a, b) = (0.3, -1.2);
    let j = r.jacobian(&[a, b]);
    let s = (a + b).sin();
    let c = (a + b).cos();
    assert!((j[(0, 0)] - (-a.sin() - 0.5 * s)).abs() < 1e-12);
    assert!((j[(1, 0)] - (a.cos() + 0.5 * c)).abs() < 1e-12);
    assert!((j[(0, 1)] + 0.5 * s).abs() < 1e-12);
    assert!((j[(1, 1)] - 0.5 * c).abs() < 1e-12);
    assert!((j[(5, 0)] - 1.0).abs() < 1e-12 && (j[(5, 1)] - 1.0).abs() < 1e-12);
}

#[test]
fn prismatic_and_continuous() {
    let text = r#"<robot name="lift">
        <link name="a"/><link name="b"/><link name="c"/>
        <joint name="lift" type="prismatic"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 2"/><limit lower="0" upper="0.5" velocity="1"/></joint>
        <joint name="spin" type="continuous"><parent link="b"/><child link="c"/>
            <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/></joint>
    </robot>"#;
    let r = SerialChain::from_urdf_str(text, None, SerialChainParams::default()).unwrap();
    assert_eq!(r.limits()[1].max, std::f64::consts::PI);
    let t = r.tool_pose(&[0.3, FRAC_PI_2]);
    assert!(close(&t, [0.1, 0.0, 0.3]));
    let j = r.jacobian(&[0.3, FRAC_PI_2]);
    assert!((j.column(0) - nalgebra::Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)).norm() < 1e-12);
    assert_eq!(r.tool_links(), &[2]);
}

#[test]
fn limit_margin_widens_bounded_joints_only() {
    // j1 revolute [-3, 3]; j2 made continuous, which keeps its one turn.
    let text = PLANAR.replacen(
        r#"name="j2" type="revolute""#,
        r#"name="j2" type="continuous""#,
        1,
    );
    let with = |limit_margin| {
        SerialChain::from_urdf_str(
            &text,
            None,
            SerialChainParams {
                limit_margin,
                ..SerialChainParams::default()
            },
        )
    };
    let r = with(0.15).unwrap();
    let l = Robot::limits(&r);
    assert!(
        (l[0].min + 3.9).abs() < 1e-12 && (l[0].max - 3.9).abs() < 1e-12,
        "{l:?}"
    );
    assert_eq!(
        (l[1].min, l[1].max),
        (-std::f64::consts::PI, std::f64::consts::PI)
    );
    assert_eq!(Robot::limits(&with(0.0).unwrap())[0].max, 3.0);
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let e = with(bad).unwrap_err();
        assert!(
            matches!(&e, RobotError::BadParams(m) if m.contains("limit_margin")),
            "{e}"
        );
    }
}

fn within_limits(r: &SerialChain) -> impl Strategy<Value = Vec<f64>> + use<> {
    r.limits().iter().map(|l| l.min..l.max).collect::<Vec<_>>()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Through the `Robot` trait, as primitives will call it: random joints → tool pose →
    /// IK from a perturbed start → the same tool pose, inside the limits.
    #[test]
    fn kuka_ik_round_trip(
        u in prop::collection::vec(0.05..0.95_f64, 7),
        d in prop::collection::vec(-0.2..0.2_f64, 7),
        seed in 0..1000u64,
    ) {
        use rand::SeedableRng;
        let r = kuka();
        let q: Vec<f64> = Robot::limits(&r).iter().zip(&u).map(|(l, t)| l.min + t * l.span()).collect();
        let target = Robot::tool_pose(&r, &q);
        let start: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + b).collect();
        let goal = IkGoal {
            position: Point3::from(target.translation.vector),
            orientation: mopl_core::robot::Orientation::Fixed(target.rotation),
        };
        let mut rng = mopl_core::Rng::seed_from_u64(seed);
        let sol = r.ik().unwrap().solve(&goal, &start, &mut rng);
        prop_assert!(sol.is_some(), "no IK solution for {q:?}");
        let sol = sol.unwrap();
        prop_assert!(r.within_limits(&sol, 0.0));
        let got = Robot::tool_pose(&r, &sol);
        prop_assert!((got.translation.vector - target.translation.vector).norm() < 1e-4);
        prop_assert!(got.rotation.angle_to(&target.rotation) < 1e-3);
    }
}

proptest! {
    #[test]
    fn jacobian_matches_finite_differences(q in within_limits(&kuka())) {
        let r = kuka();
        let j = r.jacobian(&q);
        let h = 1e-6;
        for d in 0..7 {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[d] += h;
            qm[d] -= h;
            let (tp, tm) = (r.tool_pose(&qp), r.tool_pose(&qm));
            let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let w = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
            prop_assert!((j.fixed_view::<3, 1>(0, d) - v).norm() < 1e-6, "dof {d}: {v}");
            prop_assert!((j.fixed_view::<3, 1>(3, d) - w).norm() < 1e-6, "dof {d}: {w}");
        }
    }

    #[test]
    fn max_displacement_bounds_sampled_points(a in within_limits(&kuka()), b in within_limits(&kuka()), s in 0.01..1.0_f64) {
        // Short motions as well as long ones: scale b towards a.
        let r = kuka();
        let b: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * s).collect();
        let bound = r.max_displacement(&a, &b);
        // Points on every shape's bounding sphere, and the tool point.
        let mut points: Vec<(usize, Point3)> = vec![(8, Point3::from(KUKA_LWR4_TOOL.0))];
        for (i, l) in r.links().iter().enumerate() {
            for (p, sh) in &l.shapes {
                let c = p.translation.vector;
                let rad = sh.bounding_radius();
                for o in [Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z(), -Vec3::z()] {
                    points.push((i, Point3::from(c + o * rad)));
                }
            }
        }
        let steps = 32;
        let mut prev = vec![Iso3::identity(); 9];
        let mut cur = prev.clone();
        r.link_poses(&a, &mut prev);
        let mut travelled = vec![0.0; points.len()];
        for k in 1..=steps {
            let t = k as f64 / steps as f64;
            let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * t).collect();
            r.link_poses(&m, &mut cur);
            for (n, (i, p)) in points.iter().enumerate() {
                travelled[n] += (cur[*i] * p - prev[*i] * p).norm();
            }
            std::mem::swap(&mut prev, &mut cur);
        }
        for d in travelled {
            prop_assert!(d <= bound + 1e-12, "{d} > {bound}");
        }
    }
}
