//! The validator's rules, each broken once by a hand-made plan of a ball robot and a can.

use std::sync::Arc;

use super::*;
use crate::Iso3;
use crate::contact::{Contact, ContactKind, ContactKinds, Motion, ObjectRules, Side, Touch, When};
use crate::goal::{CoordGoal, Goal, ObjectGoal};
use crate::primitive::{Primitive, PrimitiveKind, PropagateCtx, Propagation};
use crate::problem::{Object, ProblemParts, Support};
use crate::shape::Shape;
use crate::space::ObjectPose;
use crate::test_ball::Ball;

mod contacts;
mod holds;

/// A primitive that only has a name: the validator reads segment labels, never primitives.
struct Named(&'static str);

impl Primitive for Named {
    fn name(&self) -> &str {
        self.0
    }
    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transit
    }
    fn is_useful(&self, _: &Config, _: &Config, _: &Problem) -> bool {
        false
    }
    fn propagate(&self, _: &Config, _: &Config, _: &mut PropagateCtx) -> Propagation {
        Propagation::default()
    }
}

/// A tow: the object slides along a straight line, the tool ahead of it throughout.
fn tow_kind() -> ContactKind {
    ContactKind::with_object(
        "tow",
        ObjectRules {
            motion: Motion::Slides { straight: true },
            touch: Some(Touch {
                when: When::Throughout,
                side: Side::Ahead,
            }),
        },
    )
}

/// The tool steadies the object, which must not move.
fn steady_kind() -> ContactKind {
    ContactKind::with_object(
        "steady",
        ObjectRules {
            motion: Motion::Still,
            touch: None,
        },
    )
}

fn kinds() -> ContactKinds {
    ContactKinds::new([
        ContactKind::push(),
        ContactKind::hold(),
        tow_kind(),
        steady_kind(),
    ])
    .unwrap()
}

fn contact(name: &str) -> Contact {
    Contact::with(kinds().id(name).unwrap(), 0)
}

/// The ball at (−1, 0); a wall at (−1, 1); a can (r 0.2) at the origin that must go to
/// (1, 0); the floor holds object centres at z 0.5 within |x|, |y| ≤ 1.5.
fn problem() -> Problem {
    problem_with(Shape::Cylinder {
        radius: 0.2,
        half_height: 0.25,
    })
}

/// As [`problem`], the can's shape replaced by `shape`.
fn problem_with(shape: Shape) -> Problem {
    Problem::new(ProblemParts {
        name: "test".into(),
        robot: Arc::new(Ball::new()),
        obstacles: vec![(
            "wall".into(),
            Iso3::translation(-1.0, 1.0, 0.5),
            Shape::Cuboid {
                half_extents: [0.3, 0.3, 0.5],
            },
        )],
        objects: vec![Object {
            name: "can".into(),
            shape,
        }],
        supports: vec![Support {
            name: "floor".into(),
            x: (-1.5, 1.5),
            y: (-1.5, 1.5),
            z: 0.5,
        }],
        sampling_box: None,
        primitives: ["transit", "push", "carry", "tow", "steady"]
            .into_iter()
            .map(|n| Box::new(Named(n)) as Box<dyn Primitive>)
            .collect(),
        contact_kinds: kinds(),
        labels: Vec::new(),
        start: cfg(-1.0, 0.0, 0.0, 0.0),
        goal: Goal {
            robot: vec![CoordGoal::Free; 2],
            objects: vec![ObjectGoal::at(1.0, 0.0, 0.5)],
            tolerance: 1e-3,
        },
        resolution: 0.05,
    })
    .unwrap()
}

/// Robot at (rx, ry), can at (ox, oy) on the floor.
fn cfg(rx: f64, ry: f64, ox: f64, oy: f64) -> Config {
    Config {
        robot: vec![rx, ry],
        objects: vec![ObjectPose::new(ox, oy, 0.5, 0.0)],
    }
}

fn seg(primitive: &str, contact: Contact, w: Vec<Config>) -> Segment {
    Segment {
        primitive: primitive.into(),
        contact,
        waypoints: w,
    }
}

fn transit(w: Vec<Config>) -> Segment {
    seg("transit", Contact::FREE, w)
}

fn push(w: Vec<Config>) -> Segment {
    seg("push", contact("push"), w)
}

fn hold(w: Vec<Config>) -> Segment {
    seg("carry", contact("hold"), w)
}

/// Up to the can (gap 0.01), push it 1 m along +x, step aside.
fn valid_segments() -> Vec<Segment> {
    vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        push(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(0.59, 0.0, 1.0, 0.0)]),
        transit(vec![cfg(0.59, 0.0, 1.0, 0.0), cfg(0.59, -0.6, 1.0, 0.0)]),
    ]
}

fn check(segments: Vec<Segment>) -> Result<Report, Violation> {
    validate(
        &problem(),
        &Trajectory { segments },
        &ValidationOptions::default(),
    )
}

fn violation(segments: Vec<Segment>) -> Violation {
    check(segments).expect_err("the plan must be rejected")
}

#[test]
fn valid_transit_push_transit_passes() {
    let r = check(valid_segments()).unwrap();
    assert_eq!(r.segments, 3);
    // 0.59 + 1.0 + 0.6 of travel at 0.0125 per check, segment joints checked twice.
    assert!((170..=185).contains(&r.checks), "{} checks", r.checks);
    let finer = validate(
        &problem(),
        &Trajectory {
            segments: valid_segments(),
        },
        &ValidationOptions {
            refine: 8.0,
            ..ValidationOptions::default()
        },
    )
    .unwrap();
    assert!(finer.checks > 2 * r.checks - 10);
}

#[test]
fn valid_carry_passes() {
    let r = check(vec![
        transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
        hold(vec![
            cfg(-0.41, 0.0, 0.0, 0.0),
            cfg(-0.41, 0.5, 0.0, 0.5),
            cfg(0.59, 0.0, 1.0, 0.0),
        ]),
    ]);
    assert_eq!(r.unwrap().segments, 2);
}

#[test]
fn empty_plan_is_rejected() {
    let v = violation(vec![]);
    assert_eq!(v.kind, ViolationKind::EmptyPlan);
    assert_eq!(v.to_string(), "the plan has no segments");
}

#[test]
fn transit_through_the_wall_collides() {
    let v = violation(vec![transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-1.0, 1.8, 0.0, 0.0),
    ])]);
    assert!(
        matches!(&v.kind, ViolationKind::Collision { a, b } if a == "ball" && b == "wall"),
        "{v}"
    );
    // The ball touches the wall's face (y = 0.7) with its centre at y = 0.5.
    assert!(v.t > 0.5 / 1.8 - 0.01 && v.t <= 0.5 / 1.8 + 0.01, "{v}");
    let text = v.to_string();
    assert!(text.starts_with("segment 0 (transit, t = 0.2"), "{text}");
    assert!(text.ends_with("`ball` collides with `wall`"), "{text}");
}

#[test]
fn collisions_are_skipped_only_when_asked() {
    // Through the wall: a collision for a plan, a valid motion for a primitive's output in
    // empty space, which `validate_motion` takes from anywhere to anywhere.
    let through = vec![transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-1.0, 1.8, 0.0, 0.0),
    ])];
    let empty_space = ValidationOptions {
        check_collisions: false,
        ..ValidationOptions::default()
    };
    let p = problem();
    let v = validate_motion(&p, &through, &ValidationOptions::default()).unwrap_err();
    assert!(matches!(v.kind, ViolationKind::Collision { .. }), "{v}");
    assert_eq!(
        validate_motion(&p, &through, &empty_space)
            .unwrap()
            .segments,
        1
    );
    // The goal still counts for a plan.
    let plan = Trajectory { segments: through };
    let v = validate(&p, &plan, &empty_space).unwrap_err();
    assert!(
        matches!(v.kind, ViolationKind::GoalNotReached { .. }),
        "{v}"
    );
}

#[test]
fn a_motion_starts_anywhere_but_must_be_continuous() {
    let p = problem();
    let opts = ValidationOptions::default();
    let mut s = valid_segments();
    s.remove(0);
    assert_eq!(validate_motion(&p, &s, &opts).unwrap().segments, 2);
    s[1].waypoints[0].robot[1] = 0.1;
    let v = validate_motion(&p, &s, &opts).unwrap_err();
    assert_eq!(v.segment, 1);
    assert!(matches!(v.kind, ViolationKind::Discontinuity { .. }), "{v}");
    let v = validate_motion(&p, &[], &opts).unwrap_err();
    assert_eq!(v.kind, ViolationKind::EmptyPlan);
    // Contact rules hold without collision checks: a push from afar loses contact.
    let far = vec![push(vec![
        cfg(-0.6, 0.0, 0.0, 0.0),
        cfg(0.4, 0.0, 1.0, 0.0),
    ])];
    let no_collisions = ValidationOptions {
        check_collisions: false,
        ..opts
    };
    let v = validate_motion(&p, &far, &no_collisions).unwrap_err();
    assert!(matches!(v.kind, ViolationKind::LostContact { .. }), "{v}");
}

#[test]
fn object_moving_during_transit_is_rejected() {
    let v = violation(vec![transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-0.41, 0.0, 0.1, 0.0),
    ])]);
    assert!(
        matches!(&v.kind, ViolationKind::ObjectMoved { object, .. } if object == "can"),
        "{v}"
    );
    assert!(v.t > 0.0 && v.t < 0.05, "{v}");
}

#[test]
fn skipped_piece_is_a_discontinuity() {
    let mut s = valid_segments();
    s[0] = transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.5, 0.0, 0.0, 0.0)]);
    let v = violation(s);
    assert_eq!((v.segment, v.t), (1, 0.0));
    assert!(
        matches!(v.kind, ViolationKind::Discontinuity { gap, .. } if (gap - 0.09).abs() < 1e-9),
        "{v}"
    );
    assert!(v.to_string().contains("where segment 0 ended"), "{v}");
}

#[test]
fn plan_not_starting_at_the_start_is_a_discontinuity() {
    let v = violation(vec![transit(vec![
        cfg(-0.9, 0.0, 0.0, 0.0),
        cfg(-0.41, 0.0, 0.0, 0.0),
    ])]);
    assert!(matches!(v.kind, ViolationKind::Discontinuity { .. }), "{v}");
    assert_eq!(v.segment, 0);
}

#[test]
fn joint_limit_violation_is_rejected() {
    let v = violation(vec![transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(-2.5, 0.0, 0.0, 0.0),
    ])]);
    assert!(
        matches!(
            v.kind,
            ViolationKind::JointLimit { joint: 0, value, min, .. }
                if value < -2.0 && value > -2.02 && min == -2.0
        ),
        "{v}"
    );
    // Crossing x = −2 happens two thirds of the way.
    assert!(v.t > 2.0 / 3.0 && v.t < 2.0 / 3.0 + 0.01, "{v}");
}

#[test]
fn plan_missing_the_goal_is_rejected() {
    let mut s = valid_segments();
    s.truncate(1);
    let v = violation(s);
    assert_eq!((v.segment, v.t), (0, 1.0));
    assert!(
        matches!(&v.kind, ViolationKind::GoalNotReached { what } if what.contains("`can` x")),
        "{v}"
    );
}

#[test]
fn malformed_segments_are_rejected() {
    let mut s = valid_segments();
    s[1].waypoints.truncate(1);
    let v = violation(s);
    assert_eq!(v.kind, ViolationKind::TooFewWaypoints { count: 1 });

    let mut s = valid_segments();
    s[2].waypoints[1].objects.clear();
    let v = violation(s);
    assert_eq!(
        v.kind,
        ViolationKind::Dimension {
            waypoint: 1,
            subspace: "objects",
            expected: 1,
            got: 0
        }
    );
    assert_eq!((v.segment, v.t), (2, 1.0));

    let mut s = valid_segments();
    s[0].waypoints[1].robot[1] = f64::NAN;
    let v = violation(s);
    assert_eq!(v.kind, ViolationKind::NotFinite { waypoint: 1 });
}

#[test]
fn absurdly_long_piece_is_refused() {
    let v = violation(vec![transit(vec![
        cfg(-1.0, 0.0, 0.0, 0.0),
        cfg(1e300, 0.0, 0.0, 0.0),
    ])]);
    assert!(matches!(v.kind, ViolationKind::TooLong { .. }), "{v}");
}
