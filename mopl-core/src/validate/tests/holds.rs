//! The rules of a held object: it moves with the hand, a round one may turn in it, and it is
//! released on a support.

use super::*;

#[test]
fn slipping_grasp_is_rejected() {
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        hold(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(0.59, 0.0, 1.1, 0.0)]),
    ]);
    assert_eq!(v.segment, 1);
    assert!(
        matches!(&v.kind, ViolationKind::Slipped { object, .. } if object == "can"),
        "{v}"
    );
}

#[test]
fn a_round_object_may_turn_in_the_hand_a_box_may_not() {
    // The ball does not turn; the held object turns 1 rad about its axis on the way.
    let turned = |rx: f64, ry: f64| {
        let mut c = cfg(rx, ry, 1.0, 0.0);
        c.objects[0].yaw = 1.0;
        c
    };
    let segments = vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        hold(vec![cfg(-0.41, 0.0, 0.0, 0.0), turned(0.59, 0.0)]),
        transit(vec![turned(0.59, 0.0), turned(0.59, -0.6)]),
    ];
    let plan = Trajectory { segments };
    let opts = ValidationOptions::default();
    validate(&problem(), &plan, &opts).expect("the can turns freely in the hand");
    let boxed = problem_with(Shape::Cuboid {
        half_extents: [0.2, 0.2, 0.25],
    });
    let v = validate(&boxed, &plan, &opts).expect_err("a box turned in the hand slipped");
    assert_eq!(v.segment, 1, "{v}");
    assert!(
        matches!(&v.kind, ViolationKind::Slipped { angle, .. } if *angle > opts.grasp_tolerance),
        "{v}"
    );
}

#[test]
fn object_released_off_its_support_is_rejected() {
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        hold(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(1.29, 0.0, 1.7, 0.0)]),
        transit(vec![cfg(1.29, 0.0, 1.7, 0.0), cfg(1.29, -0.6, 1.7, 0.0)]),
    ]);
    assert_eq!((v.segment, v.t), (2, 1.0));
    assert!(
        matches!(&v.kind, ViolationKind::NotSupported { object } if object == "can"),
        "{v}"
    );
}

#[test]
fn grasp_out_of_the_hands_reach_is_rejected() {
    let v = violation(vec![hold(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-1.0, 0.5, 0.0, 0.5),
    ])]);
    assert_eq!((v.segment, v.t), (0, 0.0));
    assert!(
        matches!(&v.kind, ViolationKind::OutOfReach { object, gap, .. } if object == "can" && (gap - 0.6).abs() < 1e-9),
        "{v}"
    );
}

#[test]
fn drift_cannot_add_up_over_consecutive_carries() {
    // Each carry lets the can slip 0.4 mm from the ball, under the 0.5 mm tolerance; the
    // second one measured from the grasp at pickup slips 0.8 mm.
    let start = transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]);
    let first = hold(vec![
        cfg(-0.41, 0.0, 0.0, 0.0),
        cfg(-0.41, 0.0, 0.0004, 0.0),
    ]);
    let v = violation(vec![start.clone(), first.clone()]);
    assert!(
        matches!(v.kind, ViolationKind::GoalNotReached { .. }),
        "{v}"
    );
    let second = hold(vec![
        cfg(-0.41, 0.0, 0.0004, 0.0),
        cfg(-0.41, 0.0, 0.0008, 0.0),
    ]);
    let v = violation(vec![start, first, second]);
    assert_eq!(v.segment, 2);
    assert!(
        matches!(&v.kind, ViolationKind::Slipped { offset, .. } if *offset > 5e-4),
        "{v}"
    );
}
