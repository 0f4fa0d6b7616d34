//! The validator rejects corrupted versions of a real plan of `mobile_blocked`, each with the
//! violation that names what was broken: a waypoint inside a box, an object that moves during a
//! transit, a skipped segment, a push off its line, a plan that misses the goal, a joint limit.
//! The plan is made once; each test mutates a copy.

use std::sync::OnceLock;

use mopl_core::{
    Config, Contact, Problem, Trajectory, ValidationOptions, Violation, ViolationKind, validate,
};
use mopl_tests::{build, build_str, run, solved};

const SCENARIO: &str = "mobile_blocked";
/// A seed that solves quickly (see solve.rs).
const SEED: u64 = 11;
/// Radius of the robot's body and of every package (m).
const RADIUS: f64 = 0.2;

/// The real plan, made once for all tests of this file.
fn plan() -> &'static Trajectory {
    static PLAN: OnceLock<Trajectory> = OnceLock::new();
    PLAN.get_or_init(|| {
        let built = build(SCENARIO);
        solved(&run(&built, SEED), SCENARIO)
    })
}

fn problem() -> Problem {
    build(SCENARIO).problem
}

/// The validator's spacing of check points.
fn check_step(problem: &Problem) -> f64 {
    problem.resolution / ValidationOptions::default().refine
}

fn violation(problem: &Problem, plan: &Trajectory) -> Violation {
    match validate(problem, plan, &ValidationOptions::default()) {
        Ok(r) => panic!("the corrupted plan was accepted: {r:?}"),
        Err(v) => v,
    }
}

/// Distance from `p` to the segment `a`–`b`, in the floor plane.
fn distance_to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let s = if len2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    (p.0 - a.0 - s * dx).hypot(p.1 - a.1 - s * dy)
}

/// Whether the robot can drive along the polyline `legs` from the plan's end without touching
/// a package there (fixed obstacles are avoided by the choice of the legs).
fn clear_of_packages(end: &Config, legs: &[(f64, f64)]) -> bool {
    let mut from = (end.robot[0], end.robot[1]);
    legs.iter().all(|&to| {
        let clear = end
            .objects
            .iter()
            .all(|o| distance_to_segment((o.x, o.y), from, to) > 2.0 * RADIUS + 0.02);
        from = to;
        clear
    })
}

/// The plan with the robot driving out along `points` at its end and back the same way, so
/// it still ends in the goal: the waypoints are appended to the final transit segment.
fn with_detour(plan: &Trajectory, points: &[(f64, f64)]) -> Trajectory {
    let mut p = plan.clone();
    let last = p.segments.last_mut().expect("a plan has segments");
    assert_eq!(
        last.contact,
        Contact::FREE,
        "precondition: the plan ends with the robot driving to the centre"
    );
    let end = last.end().clone();
    let at = |&(x, y): &(f64, f64)| Config {
        robot: vec![x, y],
        objects: end.objects.clone(),
    };
    let out: Vec<Config> = points.iter().map(at).collect();
    last.waypoints.extend(out.iter().cloned());
    last.waypoints.extend(out.iter().rev().skip(1).cloned());
    last.waypoints.push(end);
    p
}

#[test]
fn the_untouched_plan_is_accepted() {
    let plan = plan();
    let r = validate(&problem(), plan, &ValidationOptions::default()).unwrap_or_else(|v| {
        panic!("the real plan is rejected, so the tests below would pass vacuously: {v}")
    });
    assert_eq!(r.segments, plan.segments.len());
    // The mutations below need at least one transit with a later waypoint, a push and a
    // middle segment.
    assert!(plan.segments.len() >= 3, "{} segments", plan.segments.len());
    assert!(plan.contact_counts(&problem().contact_kinds)["push"] >= 1);
}

#[test]
fn waypoint_inside_a_box_is_a_collision_naming_both_bodies() {
    // From the goal at the centre, a line to (−1, y) with |y| ≤ 0.3 runs into box_west's east
    // face (x = −0.5), one to (x, −1) into box_south's north face (y = −0.5), clear of the other
    // box; the robot's sphere touches the face 0.3 of the way along.
    let problem = problem();
    let plan = plan();
    let end = plan.end().unwrap();
    assert_eq!(
        end.robot,
        [0.0, 0.0],
        "precondition: the plan ends at the centre"
    );
    let (target, body) = [-0.3, 0.0, 0.3]
        .into_iter()
        .flat_map(|o| [((-1.0, o), "box_west"), ((o, -1.0), "box_south")])
        .find(|&(t, _)| clear_of_packages(end, &[(t.0 * 0.3, t.1 * 0.3)]))
        .expect("precondition: packages block every approach to the boxes");
    let m = plan.segments.last().unwrap().waypoints.len();
    let corrupted = with_detour(plan, &[target]);

    let v = violation(&problem, &corrupted);
    assert_eq!(v.segment, plan.segments.len() - 1, "{v}");
    assert_eq!(v.primitive, "transit", "{v}");
    assert_eq!(
        v.kind,
        ViolationKind::Collision {
            a: "base".into(),
            b: body.into()
        },
        "{v}"
    );
    // The detour's first piece is piece m − 1 of m + 1; contact 0.3 of the way along it, caught
    // at the first check point from there (80 check points over its 1 m).
    let pieces = (m + 1) as f64;
    let first = (m as f64 - 1.0 + 0.3) / pieces;
    let step = check_step(&problem);
    assert!(
        v.t >= first - 1e-9 && v.t <= first + step / pieces + 1e-9,
        "t = {}, expected about {first}: {v}",
        v.t
    );
    assert!(
        v.to_string()
            .ends_with(&format!("`base` collides with `{body}`"))
    );
}

#[test]
fn object_teleporting_during_a_transit_is_rejected() {
    let problem = problem();
    let plan = plan();
    // A transit segment; its last waypoint is a later one (index ≥ 1).
    let (si, seg) = plan
        .segments
        .iter()
        .enumerate()
        .find(|(_, s)| s.contact.is_free() && s.waypoints.len() >= 3)
        .or_else(|| (plan.segments.iter().enumerate()).find(|(_, s)| s.contact.is_free()))
        .expect("the plan has a transit");
    let k = seg.waypoints.len() - 1;
    // The package furthest from the robot where the changed piece begins, jumped 1 m towards
    // the centre of the room: its first check point then moves it by no more than a check step,
    // away from the walls and far from the robot, so nothing collides before the move is seen.
    let before = &seg.waypoints[k - 1];
    let robot = (before.robot[0], before.robot[1]);
    let (oi, _) = before
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| (i, (o.x - robot.0).hypot(o.y - robot.1)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let mut corrupted = plan.clone();
    let o = &mut corrupted.segments[si].waypoints[k].objects[oi];
    let r = o.x.hypot(o.y).max(1e-9);
    o.x -= o.x / r;
    o.y -= o.y / r;

    let v = violation(&problem, &corrupted);
    assert_eq!(v.segment, si, "{v}");
    let name = &problem.objects[oi].name;
    match &v.kind {
        ViolationKind::ObjectMoved { object, delta } => {
            assert_eq!(object, name, "{v}");
            assert!(
                *delta > 1e-9 && *delta <= check_step(&problem) + 1e-12,
                "{v}"
            );
        }
        _ => panic!("expected ObjectMoved of `{name}`, got: {v}"),
    }
    let pieces = k as f64;
    assert!(v.t > (k - 1) as f64 / pieces && v.t <= 1.0, "{v}");
}

#[test]
fn skipped_segment_is_a_discontinuity() {
    let problem = problem();
    let plan = plan();
    let i = plan.segments.len() / 2;
    assert!(i >= 1 && i + 1 < plan.segments.len());
    let mut corrupted = plan.clone();
    let removed = corrupted.segments.remove(i);

    let v = violation(&problem, &corrupted);
    assert_eq!((v.segment, v.t), (i, 0.0), "{v}");
    // The gap is the largest coordinate change the removed segment made.
    let gap = removed.start().max_delta(removed.end());
    assert!(
        gap > 0.05,
        "precondition: the removed segment moves something"
    );
    assert_eq!(
        v.kind,
        ViolationKind::Discontinuity {
            gap,
            after: Some(i - 1)
        },
        "{v}"
    );
    assert!(
        v.to_string()
            .contains(&format!("where segment {} ended", i - 1)),
        "{v}"
    );
}

#[test]
fn pushed_object_leaving_its_line_is_rejected() {
    let problem = problem();
    let plan = plan();
    let (si, seg) = plan
        .segments
        .iter()
        .enumerate()
        .find(|(_, s)| problem.contact_name(&s.contact) == "push")
        .expect("the plan has a push");
    let object = seg.contact.object.expect("a push has its object");
    let (a, b) = (seg.start().objects[object], seg.end().objects[object]);
    let len = (b.x - a.x).hypot(b.y - a.y);
    assert!(len > 0.01, "precondition: the push moves its object");
    // Robot and object together 3 cm sideways at the first interior waypoint (inserted
    // halfway when there is none), so the contact holds and only the line is broken.
    let side = (-(b.y - a.y) / len * 0.03, (b.x - a.x) / len * 0.03);
    let mut corrupted = plan.clone();
    let w = &mut corrupted.segments[si].waypoints;
    if w.len() == 2 {
        let mid = w[0].lerp(&w[1], 0.5);
        w.insert(1, mid);
    }
    let m = w.len();
    let q = &mut w[1];
    q.robot[0] += side.0;
    q.robot[1] += side.1;
    q.objects[object].x += side.0;
    q.objects[object].y += side.1;

    let v = violation(&problem, &corrupted);
    assert_eq!(v.segment, si, "{v}");
    let name = &problem.objects[object].name;
    match &v.kind {
        ViolationKind::OffLine {
            object, deviation, ..
        } => {
            assert_eq!(object, name, "{v}");
            let tol = ValidationOptions::default().line_tolerance;
            assert!(*deviation > tol && *deviation <= 0.03, "{v}");
        }
        _ => panic!("expected OffLine of `{name}`, got: {v}"),
    }
    assert!(v.t > 0.0 && v.t <= 1.0 / (m - 1) as f64, "{v}");
}

#[test]
fn last_waypoint_off_the_goal_is_rejected() {
    let problem = problem();
    let mut corrupted = plan().clone();
    let last = corrupted.segments.last_mut().unwrap();
    // 1 cm east: far beyond the goal tolerance (1e-6), too little to hit anything.
    last.waypoints.last_mut().unwrap().robot[0] += 0.01;

    let v = violation(&problem, &corrupted);
    assert_eq!((v.segment, v.t), (corrupted.segments.len() - 1, 1.0), "{v}");
    match &v.kind {
        ViolationKind::GoalNotReached { what } => {
            assert!(what.starts_with("joint 0 = 0.010000, goal Fixed(0"), "{v}")
        }
        _ => panic!("expected GoalNotReached, got: {v}"),
    }
}

/// A detour from the centre that crosses a joint limit: its legs, the joint, and the wall that
/// stands at that limit.
struct LimitDetour {
    legs: Vec<(f64, f64)>,
    joint: usize,
    wall: &'static str,
}

/// Detours from the centre through the lanes that the boxes leave free in both bundled rooms:
/// north along x ∈ [−0.25, 0.95], east along y ∈ [−0.25, −0.05], south along x ∈ [0.75, 1.0]
/// after the east lane, west along y ≥ 0.75 after the north lane. Several per direction, so
/// that one is clear of the packages wherever the plan left them.
fn limit_detours() -> Vec<LimitDetour> {
    let mut d = Vec::new();
    for x in [0.0, 0.3, 0.6, 0.9, -0.2] {
        d.push(LimitDetour {
            legs: vec![(x, 0.0), (x, 2.7)],
            joint: 1,
            wall: "wall_north",
        });
    }
    for y in [-0.2, -0.1] {
        d.push(LimitDetour {
            legs: vec![(0.0, y), (2.7, y)],
            joint: 0,
            wall: "wall_east",
        });
    }
    for x in [0.8, 0.95] {
        d.push(LimitDetour {
            legs: vec![(0.0, -0.2), (x, -0.2), (x, -2.7)],
            joint: 1,
            wall: "wall_south",
        });
    }
    for y in [0.8, 1.2, 1.6, 2.0] {
        d.push(LimitDetour {
            legs: vec![(0.0, y), (-2.7, y)],
            joint: 0,
            wall: "wall_west",
        });
    }
    d
}

fn limit_detour(end: &Config) -> LimitDetour {
    limit_detours()
        .into_iter()
        .find(|d| clear_of_packages(end, &d.legs))
        .expect("precondition: packages block every detour to the walls")
}

#[test]
fn joint_limit_is_rejected() {
    // The walls' inner faces lie exactly at the joint limits (±2.5), so in the scenario itself
    // the robot's body hits a wall 0.2 m before its centre reaches a limit. Without the walls
    // the limits are what stops it; the real plan stays valid there, having fewer obstacles.
    let text = mopl_scenarios::bundled::get(SCENARIO).unwrap();
    let walls = text
        .lines()
        .filter(|l| l.contains("(name: \"wall_"))
        .count();
    assert_eq!(walls, 4, "precondition: the scenario has four walls");
    let no_walls: String = text
        .lines()
        .filter(|l| !l.contains("(name: \"wall_"))
        .map(|l| format!("{l}\n"))
        .collect();
    let open = build_str(&no_walls, "no_walls.ron").problem;
    assert_eq!(open.world.obstacle_count(), 3);
    let plan = plan();
    validate(&open, plan, &ValidationOptions::default())
        .unwrap_or_else(|v| panic!("the real plan is rejected without walls: {v}"));

    let LimitDetour { legs, joint, .. } = limit_detour(plan.end().unwrap());
    let corrupted = with_detour(plan, &legs);
    let v = violation(&open, &corrupted);
    assert_eq!(v.segment, plan.segments.len() - 1, "{v}");
    match v.kind {
        ViolationKind::JointLimit {
            joint: j,
            value,
            min,
            max,
        } => {
            assert_eq!((j, min, max), (joint, -2.5, 2.5), "{v}");
            assert!(
                value.abs() > 2.5 && value.abs() <= 2.5 + check_step(&open),
                "{v}"
            );
        }
        _ => panic!("expected JointLimit of joint {joint}, got: {v}"),
    }
}

#[test]
fn with_the_walls_the_same_detour_hits_a_wall_first() {
    let problem = problem();
    let plan = plan();
    let LimitDetour { legs, wall, .. } = limit_detour(plan.end().unwrap());
    let v = violation(&problem, &with_detour(plan, &legs));
    assert_eq!(
        v.kind,
        ViolationKind::Collision {
            a: "base".into(),
            b: wall.into()
        },
        "{v}"
    );
}
