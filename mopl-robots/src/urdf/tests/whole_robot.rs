//! Tests of the whole robot: links off the chain hang at held joint values, mimic joints
//! follow, `hold` mistakes are named, and pairs that always touch are found and left out.

use super::*;
use proptest::prelude::*;

/// An arm of two turning joints and a hand with two sliding fingers (the second mimics the
/// first). The arm's cylinder reaches into the base below its joint, so the two always touch.
const GRIPPER: &str = r#"<robot name="g">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.2"/>
    <geometry><cylinder radius="0.04" length="0.5"/></geometry></collision></link>
  <link name="hand"><collision><geometry><box size="0.1 0.2 0.04"/></geometry></collision></link>
  <link name="finger_l"><collision><origin xyz="0 0 0.03"/>
    <geometry><box size="0.02 0.02 0.06"/></geometry></collision></link>
  <link name="finger_r"><collision><origin xyz="0 0 0.03"/>
    <geometry><box size="0.02 0.02 0.06"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" velocity="1"/></joint>
  <joint name="finger_joint1" type="prismatic"><parent link="hand"/><child link="finger_l"/>
    <origin xyz="0 0 0.02"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="1"/></joint>
  <joint name="finger_joint2" type="prismatic"><parent link="hand"/><child link="finger_r"/>
    <origin xyz="0 0 0.02"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" velocity="1"/>
    <mimic joint="finger_joint1"/></joint>
</robot>"#;

fn gripper(hold: &[(&str, f64)], skip: usize) -> Result<SerialChain, RobotError> {
    SerialChain::from_urdf_str(
        GRIPPER,
        None,
        SerialChainParams {
            tip: Some("hand".into()),
            hold: hold.iter().map(|(n, v)| ((*n).to_owned(), *v)).collect(),
            self_collision_skip: skip,
            ..SerialChainParams::default()
        },
    )
}

fn poses(r: &SerialChain, q: &[f64]) -> Vec<Iso3> {
    let mut out = vec![Iso3::identity(); r.links().len()];
    r.link_poses(q, &mut out);
    out
}

#[test]
fn fingers_hang_from_the_hand_at_the_held_value() {
    let r = gripper(&[("finger_joint1", 0.03)], 2).unwrap();
    assert_eq!(r.dof(), 2);
    let names: Vec<&str> = r.links().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["base", "arm", "hand", "finger_l", "finger_r"]);
    assert_eq!(
        r.held_joints(),
        [
            ("finger_joint1".to_owned(), 0.03),
            ("finger_joint2".to_owned(), 0.03)
        ]
    );
    let p = poses(&r, &[0.0, 0.0]);
    let at = |l: usize| p[l].translation.vector;
    assert!((at(3) - at(2) - Vec3::new(0.0, 0.03, 0.02)).norm() < 1e-12);
    assert!((at(4) - at(2) - Vec3::new(0.0, -0.03, 0.02)).norm() < 1e-12);
    // The fingers move with the hand: they are tool links.
    for l in [2, 3, 4] {
        assert!(r.tool_links().contains(&l), "{:?}", r.tool_links());
    }
    // Unheld, a finger rests at its zero (within its limits), its mimic with it.
    let r = gripper(&[], 2).unwrap();
    assert_eq!(
        r.held_joints(),
        [
            ("finger_joint1".to_owned(), 0.0),
            ("finger_joint2".to_owned(), 0.0)
        ]
    );
    assert_eq!(r.joint_name(1), Some("j2"));
    assert!(r.joint_turns(0));
}

#[test]
fn hold_mistakes_are_named() {
    let e = gripper(&[("j1", 0.1)], 2).unwrap_err();
    assert!(e.to_string().contains("on the planned chain"), "{e}");
    let e = gripper(&[("fingr_joint1", 0.01)], 2).unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("hold: joint `fingr_joint1`: the URDF has no such joint"),
        "{text}"
    );
    assert!(text.contains("finger_joint1, finger_joint2"), "{text}");
    let e = gripper(&[("finger_joint1", 0.1)], 2).unwrap_err();
    assert!(
        e.to_string()
            .contains("outside the joint's limits [0, 0.04]"),
        "{e}"
    );
}

#[test]
fn pairs_that_always_touch_are_excluded_and_listed() {
    // Every pair is a candidate at skip 0 except links rigidly joined (the hand and fingers):
    // the arm reaches into the base wherever it turns, so that pair is left out, and only it.
    let r = gripper(&[], 0).unwrap();
    assert_eq!(r.self_collision_exclusions(), [(0, 1)]);
    assert!(!r.self_collision_pairs().contains(&(0, 1)));
    assert!(r.self_collision_pairs().contains(&(1, 2)));
    assert!(!r.self_collision_pairs().contains(&(2, 3)));
    assert!(!r.self_collision_pairs().contains(&(3, 4)));
    // At the default skip, no pair is a candidate: nothing to sample.
    let r = gripper(&[], 2).unwrap();
    assert!(r.self_collision_pairs().is_empty());
    assert!(r.self_collision_exclusions().is_empty());
}

proptest! {
    /// The motion bound covers the fingers, which hang off the chain: no point of a finger
    /// moves further than `max_displacement` says.
    #[test]
    fn the_motion_bound_covers_links_off_the_chain(
        a in prop::array::uniform2(-1.5..1.5_f64),
        b in prop::array::uniform2(-1.5..1.5_f64),
    ) {
        let r = gripper(&[("finger_joint1", 0.04)], 2).unwrap();
        let bound = r.max_displacement(&a, &b);
        let (pa, pb) = (poses(&r, &a), poses(&r, &b));
        // A finger's far corner, in its own frame.
        let corner = mopl_core::Point3::new(0.01, 0.01, 0.06);
        for l in [3, 4] {
            let moved = (pa[l] * corner - pb[l] * corner).norm();
            prop_assert!(moved <= bound + 1e-12, "link {l} moved {moved} > {bound}");
        }
    }
}
