//! The independent plan validator: re-derives from the problem alone that a trajectory is well
//! formed, continuous, within joint limits, collision-free, faithful to the contact state each
//! segment claims, and ends in the goal.
//!
//! It shares no checking code with the planners or primitives (only the collision world itself),
//! so a bug there cannot hide behind the same bug here.

use std::fmt;

use crate::Iso3;
use crate::collision::{BodyId, CheckScope, CollisionWorld};
use crate::primitive::PrimitiveKind;
use crate::problem::Problem;
use crate::space::{Config, angle_diff};
use crate::trajectory::{Contact, Segment, Trajectory};

/// Tolerance of the joint-limit test, as `Problem::new` uses for the start.
const LIMIT_TOLERANCE: f64 = 1e-9;
/// A piece needing more check points than this is refused rather than checked: it cannot come
/// from a sensible plan and would stall the validator.
const MAX_CHECKS_PER_PIECE: f64 = 1e7;

/// How strictly [`validate`] checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidationOptions {
    /// Check points are spaced so that no coordinate changes by more than
    /// `problem.resolution / refine` between two of them; finer than the planners by default, so
    /// a planner that skips a thin obstacle at its own resolution is caught. Positive, finite.
    pub refine: f64,
    /// Largest gap (m) between a pushed object and the nearest of the robot's tool links.
    pub contact_tolerance: f64,
    /// Largest coordinate difference between configurations that must be equal (segment joints,
    /// objects that must not move).
    pub continuity_tolerance: f64,
    /// Largest distance (m) of a pushed object from its straight line (and backwards motion
    /// along it).
    pub line_tolerance: f64,
    /// Largest drift of a held object in the grasp at any check point, in metres and in
    /// radians. Arms carry objects along straight tool paths by IK at closely spaced
    /// waypoints; between two of them the joints move on a straight line, so the tool strays
    /// from the path by a second-order amount.
    pub grasp_tolerance: f64,
    /// Whether to test collisions at all. True (the default) for plans; false checks only a
    /// motion's own rules (limits, contact semantics, supports), for motions made in empty
    /// space such as a primitive's output before a planner has checked it against obstacles.
    pub check_collisions: bool,
}

impl Default for ValidationOptions {
    fn default() -> Self {
        Self {
            refine: 4.0,
            contact_tolerance: 0.02,
            continuity_tolerance: 1e-9,
            line_tolerance: 1e-6,
            grasp_tolerance: 5e-4,
            check_collisions: true,
        }
    }
}

/// What a successful validation looked at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    /// Number of segments.
    pub segments: usize,
    /// Number of configurations checked (segment joints count once per segment).
    pub checks: u64,
}

/// The first thing wrong with a plan, in path order.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Index of the segment.
    pub segment: usize,
    /// Name of the primitive that made the segment (empty for an empty plan).
    pub primitive: String,
    /// Where along the segment, in [0, 1]: waypoint `k` of `m` sits at `k / (m − 1)` and each
    /// piece between waypoints is parameterised linearly.
    pub t: f64,
    /// What is wrong.
    pub kind: ViolationKind,
}

/// The ways a plan can be wrong.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ViolationKind {
    /// The plan has no segments.
    EmptyPlan,
    /// A segment has fewer than two waypoints.
    TooFewWaypoints {
        /// How many it has.
        count: usize,
    },
    /// A waypoint has the wrong number of coordinates.
    Dimension {
        /// Index of the waypoint in the segment.
        waypoint: usize,
        /// `"robot"` or `"objects"`.
        subspace: &'static str,
        /// What the problem has.
        expected: usize,
        /// What the waypoint has.
        got: usize,
    },
    /// A waypoint has a NaN or infinite coordinate.
    NotFinite {
        /// Index of the waypoint in the segment.
        waypoint: usize,
    },
    /// A segment does not start where the previous one ended (or, for the first, at the
    /// problem's start).
    Discontinuity {
        /// Largest coordinate difference.
        gap: f64,
    },
    /// The segment's kind does not match its contact state.
    KindMismatch {
        /// The kind it claims.
        kind: PrimitiveKind,
        /// The contact it claims.
        contact: Contact,
    },
    /// The contact names an object the problem does not have.
    ObjectOutOfRange {
        /// The index named.
        object: usize,
        /// Number of objects in the problem.
        objects: usize,
    },
    /// A piece is too long to be checked at the resolution.
    TooLong {
        /// Its largest coordinate change.
        delta: f64,
    },
    /// A joint leaves its limits.
    JointLimit {
        /// Index of the joint.
        joint: usize,
        /// Its value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// Two bodies that must not touch do.
    Collision {
        /// One body.
        a: String,
        /// The other.
        b: String,
    },
    /// An object that is neither pushed nor held moves.
    ObjectMoved {
        /// The object.
        object: String,
        /// Largest coordinate change from its pose at the segment's start.
        delta: f64,
    },
    /// A pushed object changes its height or yaw.
    PushLeftPlane {
        /// The object.
        object: String,
        /// Change of height (m).
        dz: f64,
        /// Turn (rad): of the yaw, or of the attitude where that is larger.
        dyaw: f64,
    },
    /// A pushed object leaves the straight line from its start to its end position.
    PushOffLine {
        /// The object.
        object: String,
        /// Distance from the line (m).
        deviation: f64,
    },
    /// A pushed object moves back along its line.
    PushBackwards {
        /// The object.
        object: String,
        /// How far back from the furthest point reached (m).
        by: f64,
    },
    /// A pushed object does not rest on one and the same support surface throughout.
    PushOffSupport {
        /// The object.
        object: String,
    },
    /// The robot's tool links are too far from the object they push.
    LostContact {
        /// The object.
        object: String,
        /// Gap between the object and the nearest tool link (m).
        gap: f64,
    },
    /// The robot touches the pushed object from the wrong side: the nearest point of its tool
    /// links is not behind the object's centre along the push direction.
    PushWrongSide {
        /// The object.
        object: String,
        /// How far the object's centre is ahead of that point along the push (m); ≤ 0.
        lead: f64,
    },
    /// A held segment starts with the object out of the hand's reach.
    GraspOutOfReach {
        /// The object.
        object: String,
        /// Gap between the object and the nearest tool link (m).
        gap: f64,
    },
    /// A held object moves relative to the tool.
    GraspSlipped {
        /// The object.
        object: String,
        /// Drift of its position in the tool frame (m).
        offset: f64,
        /// Change of its orientation relative to the tool (rad).
        angle: f64,
    },
    /// At the end of a segment an object that is not held rests on no support surface.
    NotSupported {
        /// The object.
        object: String,
    },
    /// The final configuration is not in the goal set.
    GoalNotReached {
        /// The first coordinate that misses, in words.
        what: String,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ViolationKind as K;
        if self.kind == K::EmptyPlan {
            return f.write_str("the plan has no segments");
        }
        write!(
            f,
            "segment {} ({}, t = {:.3}): ",
            self.segment, self.primitive, self.t
        )?;
        match &self.kind {
            K::EmptyPlan => unreachable!("handled above"),
            K::TooFewWaypoints { count } => {
                write!(f, "has {count} waypoint(s), at least 2 are needed")
            }
            K::Dimension {
                waypoint,
                subspace,
                expected,
                got,
            } => write!(
                f,
                "waypoint {waypoint} has {got} {subspace} coordinates, the problem has {expected}"
            ),
            K::NotFinite { waypoint } => {
                write!(f, "waypoint {waypoint} has a coordinate that is not finite")
            }
            K::Discontinuity { gap } if self.segment == 0 => {
                write!(f, "starts {gap:.3e} away from the problem's start")
            }
            K::Discontinuity { gap } => write!(
                f,
                "starts {gap:.3e} away from where segment {} ended",
                self.segment - 1
            ),
            K::KindMismatch { kind, contact } => {
                write!(f, "a {kind:?} segment cannot have contact {contact:?}")
            }
            K::ObjectOutOfRange { object, objects } => write!(
                f,
                "the contact names object {object}, the problem has {objects} object(s)"
            ),
            K::TooLong { delta } => write!(
                f,
                "a piece changes a coordinate by {delta:.3e}, too far to check at the resolution"
            ),
            K::JointLimit {
                joint,
                value,
                min,
                max,
            } => write!(f, "joint {joint} = {value:.6} is outside [{min}, {max}]"),
            K::Collision { a, b } => write!(f, "`{a}` collides with `{b}`"),
            K::ObjectMoved { object, delta } => write!(
                f,
                "`{object}` moves by {delta:.3e} without being pushed or held"
            ),
            K::PushLeftPlane { object, dz, dyaw } => write!(
                f,
                "pushed `{object}` changes height by {dz:.3e} m and turns by {dyaw:.3e} rad"
            ),
            K::PushOffLine { object, deviation } => write!(
                f,
                "pushed `{object}` is {deviation:.3e} m off its straight line"
            ),
            K::PushBackwards { object, by } => {
                write!(f, "pushed `{object}` moves {by:.3e} m back along its line")
            }
            K::PushOffSupport { object } => {
                write!(f, "pushed `{object}` does not stay on one support surface")
            }
            K::LostContact { object, gap } => write!(
                f,
                "the tool lost contact with pushed `{object}` (gap {gap:.4} m)"
            ),
            K::PushWrongSide { object, lead } => write!(
                f,
                "the tool is not behind pushed `{object}` (object leads by {lead:.4} m)"
            ),
            K::GraspOutOfReach { object, gap } => write!(
                f,
                "held `{object}` is out of the hand's reach (gap {gap:.4} m)"
            ),
            K::GraspSlipped {
                object,
                offset,
                angle,
            } => write!(
                f,
                "held `{object}` slips in the grasp by {offset:.3e} m and {angle:.3e} rad"
            ),
            K::NotSupported { object } => {
                write!(f, "`{object}` is left resting on no support surface")
            }
            K::GoalNotReached { what } => {
                write!(f, "the final configuration is not in the goal: {what}")
            }
        }
    }
}

impl std::error::Error for Violation {}

/// Checks `plan` against `problem`; the first violation in path order wins.
///
/// Per segment, in this order: at least two waypoints of the right dimensions with finite
/// numbers; it starts where the previous segment ended (the first at `problem.start`); its kind
/// matches its contact (Transit ⇔ Free) and the contact's object exists. Then, at check points
/// spaced `problem.resolution / opts.refine` apart (both ends included): joint limits; no
/// collision except between the tool links and the object in contact (unless
/// `opts.check_collisions` is off); the contact's semantics
/// (free: no object moves; push: the object slides on one support along the straight line from
/// its start to its end position, never backwards, keeping height and yaw (within
/// `problem.tolerance`, the problem's own "unchanged" tolerance), with a tool link
/// within `contact_tolerance` and the tool behind it; hold: the object is fixed in the tool
/// frame, the others do not move). At its end every object not held rests on a support. Last,
/// the final configuration must be in the goal.
///
/// The collision queries go through `problem.world`, so they add to its counters.
///
/// # Panics
///
/// When `opts.refine` is not a finite number > 0.
pub fn validate(
    problem: &Problem,
    plan: &Trajectory,
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    let report = check_segments(problem, Some(&problem.start), &plan.segments, opts)?;
    let last = plan
        .segments
        .last()
        .expect("check_segments rejects an empty plan");
    if !problem.goal.contains(last.end()) {
        return Err(Violation {
            segment: plan.segments.len() - 1,
            primitive: last.primitive.clone(),
            t: 1.0,
            kind: ViolationKind::GoalNotReached {
                what: goal_miss(problem, last.end()),
            },
        });
    }
    Ok(report)
}

/// Checks `segments` as a motion that starts wherever its first segment starts and may end
/// anywhere: every rule of [`validate`] except that the first segment starts at
/// `problem.start` and that the last one ends in the goal. For pieces of plans, such as one
/// primitive application (with `opts.check_collisions` off when it was made in empty space).
/// No segments at all is [`ViolationKind::EmptyPlan`].
///
/// # Panics
///
/// When `opts.refine` is not a finite number > 0.
pub fn validate_motion(
    problem: &Problem,
    segments: &[Segment],
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    check_segments(problem, None, segments, opts)
}

/// The segment rules of [`validate`]; the first segment must start at `from` when given.
fn check_segments(
    problem: &Problem,
    from: Option<&Config>,
    segments: &[Segment],
    opts: &ValidationOptions,
) -> Result<Report, Violation> {
    assert!(
        opts.refine.is_finite() && opts.refine > 0.0,
        "ValidationOptions::refine must be a finite number > 0, got {}",
        opts.refine
    );
    if segments.is_empty() {
        return Err(Violation {
            segment: 0,
            primitive: String::new(),
            t: 0.0,
            kind: ViolationKind::EmptyPlan,
        });
    }
    let mut v = Validator {
        problem,
        opts,
        step: problem.resolution / opts.refine,
        links: vec![Iso3::identity(); problem.robot.links().len()],
        allowed: Vec::new(),
        supports: vec![false; problem.supports.len()],
        held: None,
        checks: 0,
    };
    let mut buf = problem.start.clone();
    let mut previous_end = from;
    for (i, seg) in segments.iter().enumerate() {
        v.segment(seg, previous_end, &mut buf)
            .map_err(|(t, kind)| Violation {
                segment: i,
                primitive: seg.primitive.clone(),
                t,
                kind,
            })?;
        previous_end = Some(seg.end());
    }
    Ok(Report {
        segments: segments.len(),
        checks: v.checks,
    })
}

/// What a segment's contact requires, with the state the checks carry along it.
enum Mode {
    Free,
    Push {
        object: usize,
        /// Start position (x, y) of the object.
        from: (f64, f64),
        /// Unit push direction; meaningless unless `moves`.
        dir: (f64, f64),
        /// Whether the object's end position differs from its start position.
        moves: bool,
        /// Furthest progress along the line so far.
        reached: f64,
        z: f64,
        yaw: f64,
        /// A push turns nothing: the attitude stays too.
        attitude: nalgebra::UnitQuaternion<f64>,
    },
    Hold {
        object: usize,
        /// The object's pose in the tool frame at the segment's start.
        grasp: Iso3,
    },
}

/// Buffers and counters reused over the whole plan.
struct Validator<'a> {
    problem: &'a Problem,
    opts: &'a ValidationOptions,
    step: f64,
    links: Vec<Iso3>,
    allowed: Vec<(BodyId, BodyId)>,
    /// For a push: the supports that have held the object at every check point so far.
    supports: Vec<bool>,
    /// The object held at the end of the previous segment and its grasp: a carry continued
    /// over several segments keeps the grasp it was picked up with, so drift cannot add up.
    held: Option<(usize, Iso3)>,
    checks: u64,
}

type Failure = (f64, ViolationKind);

impl Validator<'_> {
    /// Checks one segment; it must start at `previous_end` when given (a motion checked by
    /// [`validate_motion`] starts wherever its first segment does).
    fn segment(
        &mut self,
        seg: &Segment,
        previous_end: Option<&Config>,
        buf: &mut Config,
    ) -> Result<(), Failure> {
        let p = self.problem;
        let m = seg.waypoints.len();
        if m < 2 {
            return Err((0.0, ViolationKind::TooFewWaypoints { count: m }));
        }
        let pieces = (m - 1) as f64;
        for (k, w) in seg.waypoints.iter().enumerate() {
            let at = k as f64 / pieces;
            let dim = |subspace, expected, got| {
                (
                    at,
                    ViolationKind::Dimension {
                        waypoint: k,
                        subspace,
                        expected,
                        got,
                    },
                )
            };
            if w.robot.len() != p.robot.dof() {
                return Err(dim("robot", p.robot.dof(), w.robot.len()));
            }
            if w.objects.len() != p.objects.len() {
                return Err(dim("objects", p.objects.len(), w.objects.len()));
            }
            let finite = w.robot.iter().all(|v| v.is_finite())
                && w.objects
                    .iter()
                    .all(|o| [o.x, o.y, o.z, o.yaw].iter().all(|v| v.is_finite()));
            if !finite {
                return Err((at, ViolationKind::NotFinite { waypoint: k }));
            }
        }
        let start = seg.start();
        if let Some(previous_end) = previous_end {
            let gap = previous_end.max_delta(start);
            if gap > self.opts.continuity_tolerance {
                return Err((0.0, ViolationKind::Discontinuity { gap }));
            }
        }
        let consistent = matches!(
            (seg.kind, seg.contact),
            (PrimitiveKind::Transit, Contact::Free)
                | (
                    PrimitiveKind::Transfer,
                    Contact::Push { .. } | Contact::Hold { .. }
                )
        );
        if !consistent {
            return Err((
                0.0,
                ViolationKind::KindMismatch {
                    kind: seg.kind,
                    contact: seg.contact,
                },
            ));
        }
        if let Some(object) = seg.contact.object().filter(|&o| o >= p.objects.len()) {
            return Err((
                0.0,
                ViolationKind::ObjectOutOfRange {
                    object,
                    objects: p.objects.len(),
                },
            ));
        }

        self.allowed = CollisionWorld::allowed_pairs(&*p.robot, &seg.contact);
        let mut mode = self.mode(seg);
        if let Mode::Hold { object, .. } = &mode {
            self.hold_start(seg, *object).map_err(|k| (0.0, k))?;
        }
        self.held = match &mode {
            Mode::Hold { object, grasp } => Some((*object, *grasp)),
            _ => None,
        };
        for (k, w) in seg.waypoints.windows(2).enumerate() {
            let delta = w[0].max_delta(&w[1]);
            let steps = (delta / self.step).ceil();
            if steps.is_nan() || steps > MAX_CHECKS_PER_PIECE {
                return Err((k as f64 / pieces, ViolationKind::TooLong { delta }));
            }
            let n = (steps as usize).max(1);
            // A piece's first point is the previous piece's last, already checked.
            for j in usize::from(k > 0)..=n {
                let s = j as f64 / n as f64;
                let t = (k as f64 + s) / pieces;
                w[0].lerp_into(&w[1], s, buf);
                self.point(seg, &mut mode, buf).map_err(|kind| (t, kind))?;
            }
        }

        let held = match seg.contact {
            Contact::Hold { object } => Some(object),
            _ => None,
        };
        for (i, o) in seg.end().objects.iter().enumerate() {
            if Some(i) != held && p.support_of(o).is_none() {
                let object = p.objects[i].name.clone();
                return Err((1.0, ViolationKind::NotSupported { object }));
            }
        }
        Ok(())
    }

    /// A held segment starts with the object in the hand's reach. That it starts from a resting
    /// pose (a pickup) or from the previous segment's hold (a carry continued) needs no check
    /// here: every segment ends with each object it does not hold on a support.
    fn hold_start(&mut self, seg: &Segment, i: usize) -> Result<(), ViolationKind> {
        let p = self.problem;
        let start = seg.start();
        let name = || p.objects[i].name.clone();
        p.robot.link_poses(&start.robot, &mut self.links);
        let gap = self.tool_gap(&start.objects, i);
        if gap.is_nan() || gap > self.opts.contact_tolerance {
            return Err(ViolationKind::GraspOutOfReach {
                object: name(),
                gap,
            });
        }
        Ok(())
    }

    /// The gap between object `i` and the nearest tool link, the links at `self.links`.
    fn tool_gap(&self, objects: &[crate::ObjectPose], i: usize) -> f64 {
        let p = self.problem;
        p.robot
            .tool_links()
            .iter()
            .map(|&l| {
                p.world
                    .distance(&self.links, objects, BodyId::Link(l), BodyId::Object(i))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The mode of `seg`, its state initialised from the segment's ends.
    fn mode(&mut self, seg: &Segment) -> Mode {
        let p = self.problem;
        let (start, end) = (seg.start(), seg.end());
        match seg.contact {
            Contact::Free => Mode::Free,
            Contact::Push { object } => {
                let (a, b) = (start.objects[object], end.objects[object]);
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                let len = dx.hypot(dy);
                let moves = len > self.opts.line_tolerance;
                for (c, s) in self.supports.iter_mut().zip(&p.supports) {
                    *c = s.holds(&a, p.tolerance);
                }
                Mode::Push {
                    object,
                    from: (a.x, a.y),
                    dir: if moves {
                        (dx / len, dy / len)
                    } else {
                        (0.0, 0.0)
                    },
                    moves,
                    reached: 0.0,
                    z: a.z,
                    yaw: a.yaw,
                    attitude: a.attitude,
                }
            }
            Contact::Hold { object } => Mode::Hold {
                object,
                grasp: match self.held {
                    Some((o, grasp)) if o == object => grasp,
                    _ => {
                        p.robot.tool_pose(&start.robot).inverse() * start.objects[object].isometry()
                    }
                },
            },
        }
    }

    /// All checks at one configuration `q` of `seg`.
    fn point(&mut self, seg: &Segment, mode: &mut Mode, q: &Config) -> Result<(), ViolationKind> {
        let p = self.problem;
        let robot = &*p.robot;
        self.checks += 1;
        for (joint, (l, &value)) in robot.limits().iter().zip(&q.robot).enumerate() {
            if !l.contains(value, LIMIT_TOLERANCE) {
                return Err(ViolationKind::JointLimit {
                    joint,
                    value,
                    min: l.min,
                    max: l.max,
                });
            }
        }
        robot.link_poses(&q.robot, &mut self.links);
        let scope = CheckScope {
            moving_objects: None,
            allowed: &self.allowed,
            only_object: None,
        };
        let contact = if self.opts.check_collisions {
            p.world.first_contact(&self.links, &q.objects, scope)
        } else {
            None
        };
        if let Some((a, b)) = contact {
            return Err(ViolationKind::Collision {
                a: p.world.name(a).to_owned(),
                b: p.world.name(b).to_owned(),
            });
        }
        let start = seg.start();
        let in_contact = seg.contact.object();
        for (i, (o, o0)) in q.objects.iter().zip(&start.objects).enumerate() {
            if Some(i) != in_contact && !o.approx_eq(o0, self.opts.continuity_tolerance) {
                return Err(ViolationKind::ObjectMoved {
                    object: p.objects[i].name.clone(),
                    delta: o.max_delta(o0),
                });
            }
        }
        match mode {
            Mode::Free => Ok(()),
            Mode::Push {
                object,
                from,
                dir,
                moves,
                reached,
                z,
                yaw,
                attitude,
            } => {
                let i = *object;
                let o = q.objects[i];
                let name = || p.objects[i].name.clone();
                // `problem.tolerance` is the problem's own "unchanged" tolerance: the Push
                // primitive accepts goals whose height and yaw differ by that much.
                let (dz, dyaw) = (
                    o.z - *z,
                    angle_diff(o.yaw, *yaw)
                        .abs()
                        .max(o.attitude.angle_to(attitude)),
                );
                if dz.abs() > p.tolerance || dyaw.abs() > p.tolerance {
                    return Err(ViolationKind::PushLeftPlane {
                        object: name(),
                        dz,
                        dyaw,
                    });
                }
                let (rx, ry) = (o.x - from.0, o.y - from.1);
                let tol = self.opts.line_tolerance;
                if *moves {
                    let along = rx * dir.0 + ry * dir.1;
                    let deviation = (rx * dir.1 - ry * dir.0).abs();
                    if deviation > tol {
                        return Err(ViolationKind::PushOffLine {
                            object: name(),
                            deviation,
                        });
                    }
                    if along < *reached - tol {
                        return Err(ViolationKind::PushBackwards {
                            object: name(),
                            by: *reached - along,
                        });
                    }
                    *reached = reached.max(along);
                } else {
                    // Start and end coincide, so any motion leaves the (degenerate) line.
                    let deviation = rx.hypot(ry);
                    if deviation > tol {
                        return Err(ViolationKind::PushOffLine {
                            object: name(),
                            deviation,
                        });
                    }
                }
                let mut on_one = false;
                for (c, s) in self.supports.iter_mut().zip(&p.supports) {
                    *c = *c && s.holds(&o, p.tolerance);
                    on_one |= *c;
                }
                if !on_one {
                    return Err(ViolationKind::PushOffSupport { object: name() });
                }
                let gap = self.tool_gap(&q.objects, i);
                if gap.is_nan() || gap > self.opts.contact_tolerance {
                    return Err(ViolationKind::LostContact {
                        object: name(),
                        gap,
                    });
                }
                if *moves {
                    // The tool's point nearest to the object must be behind its centre.
                    let margin = self.opts.contact_tolerance;
                    let lead = robot
                        .tool_links()
                        .iter()
                        .filter_map(|&l| {
                            p.world.closest_points(
                                &self.links,
                                &q.objects,
                                BodyId::Link(l),
                                BodyId::Object(i),
                                margin,
                            )
                        })
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .map_or(f64::NAN, |(_, on_tool, _)| {
                            (o.x - on_tool.x) * dir.0 + (o.y - on_tool.y) * dir.1
                        });
                    if lead.is_nan() || lead <= 0.0 {
                        return Err(ViolationKind::PushWrongSide {
                            object: name(),
                            lead,
                        });
                    }
                }
                Ok(())
            }
            Mode::Hold { object, grasp } => {
                let i = *object;
                let now = robot.tool_pose(&q.robot).inverse() * q.objects[i].isometry();
                let offset = (now.translation.vector - grasp.translation.vector).norm();
                let angle = if p.objects[i].shape.is_round() {
                    // The hand may twist about a round object's axis: only a tilt slips.
                    crate::robot::swing(
                        &(grasp.rotation.inverse() * now.rotation),
                        &crate::Vec3::z_axis(),
                    )
                } else {
                    grasp.rotation.angle_to(&now.rotation)
                };
                if offset > self.opts.grasp_tolerance || angle > self.opts.grasp_tolerance {
                    return Err(ViolationKind::GraspSlipped {
                        object: p.objects[i].name.clone(),
                        offset,
                        angle,
                    });
                }
                Ok(())
            }
        }
    }
}

/// The first coordinate of `c` that misses `goal`, in words.
fn goal_miss(problem: &Problem, c: &Config) -> String {
    let goal = &problem.goal;
    let tol = goal.tolerance;
    for (j, (g, v)) in goal.robot.iter().zip(&c.robot).enumerate() {
        if !g.accepts(*v, tol, false) {
            return format!("joint {j} = {v:.6}, goal {g:?}");
        }
    }
    for (i, (g, o)) in goal.objects.iter().zip(&c.objects).enumerate() {
        let coords = [("x", o.x), ("y", o.y), ("z", o.z), ("yaw", o.yaw)];
        for (k, (g, (axis, v))) in g.coords.iter().zip(coords).enumerate() {
            if !g.accepts(v, tol, k == 3) {
                let name = &problem.objects[i].name;
                return format!("`{name}` {axis} = {v:.6}, goal {g:?}");
            }
        }
    }
    "no single coordinate misses, yet the goal set rejects it".into()
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::collision::Shape;
    use crate::goal::{CoordGoal, Goal, ObjectGoal};
    use crate::problem::{Object, ProblemParts, Support};
    use crate::space::ObjectPose;
    use crate::test_ball::Ball;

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
            primitives: Vec::new(),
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

    fn seg(primitive: &str, kind: PrimitiveKind, contact: Contact, w: Vec<Config>) -> Segment {
        Segment {
            primitive: primitive.into(),
            kind,
            contact,
            waypoints: w,
        }
    }

    fn transit(w: Vec<Config>) -> Segment {
        seg("transit", PrimitiveKind::Transit, Contact::Free, w)
    }

    fn push(w: Vec<Config>) -> Segment {
        let contact = Contact::Push { object: 0 };
        seg("push", PrimitiveKind::Transfer, contact, w)
    }

    fn hold(w: Vec<Config>) -> Segment {
        let contact = Contact::Hold { object: 0 };
        seg("carry", PrimitiveKind::Transfer, contact, w)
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
            matches!(&v.kind, ViolationKind::PushOffLine { deviation, .. } if *deviation > 1e-6),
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
            matches!(&v.kind, ViolationKind::PushWrongSide { lead, .. } if *lead < 0.0),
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
        assert!(matches!(v.kind, ViolationKind::PushBackwards { .. }), "{v}");
        assert!(v.t > 1.0 / 3.0 && v.t < 0.4, "{v}");
    }

    #[test]
    fn push_off_the_floor_is_rejected() {
        let v = violation(vec![
            transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
            push(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(1.29, 0.0, 1.7, 0.0)]),
        ]);
        assert!(
            matches!(v.kind, ViolationKind::PushOffSupport { .. }),
            "{v}"
        );
        assert!((v.t - 1.5 / 1.7).abs() < 0.01, "{v}");
    }

    #[test]
    fn skipped_piece_is_a_discontinuity() {
        let mut s = valid_segments();
        s[0] = transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.5, 0.0, 0.0, 0.0)]);
        let v = violation(s);
        assert_eq!((v.segment, v.t), (1, 0.0));
        assert!(
            matches!(v.kind, ViolationKind::Discontinuity { gap } if (gap - 0.09).abs() < 1e-9),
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
    fn push_contact_on_a_transit_segment_is_rejected() {
        let mut s = valid_segments();
        s[1].kind = PrimitiveKind::Transit;
        let v = violation(s);
        assert_eq!(v.segment, 1);
        assert_eq!(
            v.kind,
            ViolationKind::KindMismatch {
                kind: PrimitiveKind::Transit,
                contact: Contact::Push { object: 0 },
            }
        );
    }

    #[test]
    fn free_contact_on_a_transfer_segment_is_rejected() {
        let mut s = valid_segments();
        s[0].kind = PrimitiveKind::Transfer;
        let v = violation(s);
        assert!(matches!(v.kind, ViolationKind::KindMismatch { .. }), "{v}");
    }

    #[test]
    fn contact_with_a_missing_object_is_rejected() {
        let mut s = valid_segments();
        s[1].contact = Contact::Push { object: 3 };
        let v = violation(s);
        assert_eq!(
            v.kind,
            ViolationKind::ObjectOutOfRange {
                object: 3,
                objects: 1
            }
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

    #[test]
    fn slipping_grasp_is_rejected() {
        let v = violation(vec![
            transit(vec![cfg(-1.0, 0.0, 0.0, 0.0), cfg(-0.41, 0.0, 0.0, 0.0)]),
            hold(vec![cfg(-0.41, 0.0, 0.0, 0.0), cfg(0.59, 0.0, 1.1, 0.0)]),
        ]);
        assert_eq!(v.segment, 1);
        assert!(
            matches!(&v.kind, ViolationKind::GraspSlipped { object, .. } if object == "can"),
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
            matches!(&v.kind, ViolationKind::GraspSlipped { angle, .. } if *angle > opts.grasp_tolerance),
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
            matches!(&v.kind, ViolationKind::GraspOutOfReach { object, gap } if object == "can" && (gap - 0.6).abs() < 1e-9),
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
            matches!(&v.kind, ViolationKind::GraspSlipped { offset, .. } if *offset > 5e-4),
            "{v}"
        );
    }
}
