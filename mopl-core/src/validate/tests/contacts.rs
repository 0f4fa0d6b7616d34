//! The rules of contact: pushes along their line, from behind and on the floor; segments whose
//! object, label or contact kind does not fit; a tow's and a steady hold's own rules.

use super::*;

#[test]
fn push_leaving_its_line_is_rejected() {
    let mut s = valid_segments();
    s[1] = push(vec![
        cfg(-0.41, 0.0, 0.0, 0.0),
        cfg(0.09, 0.1, 0.5, 0.1),
        cfg(0.59, 0.0, 1.0, 0.0),
    ]);
    let v = violation(s);
    assert_eq!(v.segment, 1);
    assert!(
        matches!(&v.kind, ViolationKind::OffLine { deviation, .. } if *deviation > 1e-6),
        "{v}"
    );
}

#[test]
fn push_with_the_robot_far_away_loses_contact() {
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.6, 0.0, 0.0, 0.0)]),
        push(vec![cfg(-0.6, 0.0, 0.0, 0.0), cfg(0.4, 0.0, 1.0, 0.0)]),
    ]);
    assert_eq!((v.segment, v.t), (1, 0.0));
    assert!(
        matches!(&v.kind, ViolationKind::LostContact { gap, .. } if (gap - 0.2).abs() < 1e-9),
        "{v}"
    );
}

#[test]
fn push_from_the_front_is_rejected() {
    let v = violation(vec![
        transit(vec![
            cfg(-1.0, 0.0, 0.0, 0.0),
            cfg(-1.0, -0.6, 0.0, 0.0),
            cfg(0.41, -0.6, 0.0, 0.0),
            cfg(0.41, 0.0, 0.0, 0.0),
        ]),
        push(vec![cfg(0.41, 0.0, 0.0, 0.0), cfg(1.41, 0.0, 1.0, 0.0)]),
    ]);
    assert_eq!((v.segment, v.t), (1, 0.0));
    assert!(
        matches!(&v.kind, ViolationKind::WrongSide { lead, .. } if *lead < 0.0),
        "{v}"
    );
}

#[test]
fn push_going_backwards_is_rejected() {
    let mut s = valid_segments();
    s[1] = push(vec![
        cfg(-0.41, 0.0, 0.0, 0.0),
        cfg(0.39, 0.0, 0.8, 0.0),
        cfg(0.19, 0.0, 0.6, 0.0),
        cfg(0.59, 0.0, 1.0, 0.0),
    ]);
    let v = violation(s);
    assert!(matches!(v.kind, ViolationKind::Backwards { .. }), "{v}");
    assert!(v.t > 1.0 / 3.0 && v.t < 0.4, "{v}");
}

#[test]
fn push_off_the_floor_is_rejected() {
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        push(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(1.29, 0.0, 1.7, 0.0)]),
    ]);
    assert!(matches!(v.kind, ViolationKind::OffSupport { .. }), "{v}");
    assert!((v.t - 1.5 / 1.7).abs() < 0.01, "{v}");
}

#[test]
fn a_push_without_its_object_or_a_transit_with_one_is_rejected() {
    let mut s = valid_segments();
    s[1].contact.object = None;
    let v = violation(s);
    assert_eq!(v.segment, 1);
    assert_eq!(
        v.kind,
        ViolationKind::ContactObject {
            contact: "push".into(),
            object: None
        }
    );
    let mut s = valid_segments();
    s[0].contact.object = Some(0);
    let v = violation(s);
    assert_eq!(v.segment, 0);
    assert!(matches!(v.kind, ViolationKind::ContactObject { .. }), "{v}");
    assert!(
        v.to_string()
            .ends_with("contact `free` involves no object, but object 0 is named"),
        "{v}"
    );
}

#[test]
fn a_segment_labelled_with_no_primitive_of_the_problem_is_rejected() {
    let mut s = valid_segments();
    s[1].primitive = "teleport".into();
    let v = violation(s);
    assert_eq!(v.segment, 1);
    assert!(
        matches!(&v.kind, ViolationKind::UnknownPrimitive { label, known } if label == "teleport" && known.len() == 5),
        "{v}"
    );
}

#[test]
fn a_contact_kind_of_another_table_is_rejected() {
    let mut s = valid_segments();
    let other = ContactKinds::new([
        ContactKind::push(),
        ContactKind::hold(),
        tow_kind(),
        steady_kind(),
        ContactKind::with_object(
            "x",
            ObjectRules {
                motion: Motion::Still,
                touch: None,
            },
        ),
    ])
    .unwrap();
    s[1].contact = Contact::with(other.id("x").unwrap(), 0);
    let v = violation(s);
    assert_eq!(
        v.kind,
        ViolationKind::UnknownContactKind { index: 5, count: 5 }
    );
}

#[test]
fn a_tow_needs_the_tool_ahead_of_the_object() {
    // The ball stands in front of the can (at +x) and backs away along +x dragging it.
    let tow = |w| seg("tow", contact("tow"), w);
    let to_front = transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-1.0, -0.6, 0.0, 0.0),
        cfg(0.41, -0.6, 0.0, 0.0),
        cfg(0.41, 0.0, 0.0, 0.0),
    ]);
    let towed = tow(vec![cfg(0.41, 0.0, 0.0, 0.0), cfg(1.41, 0.0, 1.0, 0.0)]);
    let away = transit(vec![cfg(1.41, 0.0, 1.0, 0.0), cfg(1.41, -0.6, 1.0, 0.0)]);
    check(vec![to_front.clone(), towed, away]).expect("a tow from the front is valid");
    // From behind, the same motion pushes: a tow's rule rejects it.
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        tow(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(0.59, 0.0, 1.0, 0.0)]),
    ]);
    assert!(
        matches!(&v.kind, ViolationKind::WrongSide { side: Side::Ahead, lead, contact, .. } if *lead > 0.0 && contact == "tow"),
        "{v}"
    );
    assert!(
        v.to_string()
            .contains("the tool is not ahead of `can` in contact `tow`"),
        "{v}"
    );
}

#[test]
fn an_object_kept_still_may_not_move() {
    let steady = |w| seg("steady", contact("steady"), w);
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        steady(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.1, 0.0)]),
    ]);
    assert_eq!(v.segment, 1);
    assert!(
        matches!(&v.kind, ViolationKind::ObjectMoved { object, .. } if object == "can"),
        "{v}"
    );
    // Touching it without moving it is fine (the goal is another matter).
    let v = violation(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        steady(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(-0.42, 0.0, 0.0, 0.0)]),
    ]);
    assert!(
        matches!(v.kind, ViolationKind::GoalNotReached { .. }),
        "{v}"
    );
}

#[test]
fn contact_with_a_missing_object_is_rejected() {
    let mut s = valid_segments();
    s[1].contact.object = Some(3);
    let v = violation(s);
    assert_eq!(
        v.kind,
        ViolationKind::ObjectOutOfRange {
            object: 3,
            objects: 1
        }
    );
}
