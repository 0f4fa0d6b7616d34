//! The validator's rules: one segment's form, its label and contact, then every check point's
//! limits, collisions and contact rules, as its contact kind declares them.

use nalgebra::UnitQuaternion;

use super::{ValidationOptions, ViolationKind};
use crate::Iso3;
use crate::collision::{BodyId, CheckScope, CollisionWorld};
use crate::contact::{Contact, ContactKind, Motion, ObjectRules, Side, When};
use crate::problem::Problem;
use crate::space::{Config, ObjectPose, angle_diff};
use crate::trajectory::Segment;

/// Tolerance of the joint-limit test, as `Problem::new` uses for the start.
const LIMIT_TOLERANCE: f64 = 1e-9;
/// A piece needing more check points than this is refused rather than checked: it cannot come
/// from a sensible plan and would stall the validator.
const MAX_CHECKS_PER_PIECE: f64 = 1e7;

/// A failure at a position along the segment.
pub(super) type Failure = (f64, ViolationKind);

/// Below this displacement (m) an object counts as not moving, for the side rule.
const STILL: f64 = 1e-12;

/// The state a slide's rules carry along its segment.
struct Slide {
    /// Start position (x, y) of the object.
    from: (f64, f64),
    /// Unit direction of a straight slide; meaningless unless `moves`.
    dir: (f64, f64),
    /// Whether a straight slide's end position differs from its start.
    moves: bool,
    /// Furthest progress along the line so far.
    reached: f64,
    z: f64,
    yaw: f64,
    attitude: UnitQuaternion<f64>,
}

/// What one segment's contact requires, with the state its checks carry along it.
struct Mode<'k> {
    /// The object in contact and its kind's rules, when the kind has any.
    object: Option<(usize, ObjectRules)>,
    kind: &'k ContactKind,
    /// For a slide.
    slide: Option<Slide>,
    /// For an attachment: the object's pose in the tool frame when it began.
    grasp: Option<Iso3>,
    /// The object's position at the previous check point, for the side of a motion that is
    /// not one straight line.
    last: Option<(f64, f64)>,
}

/// Buffers and counters reused over the whole plan.
pub(super) struct Validator<'a> {
    problem: &'a Problem,
    opts: &'a ValidationOptions,
    step: f64,
    links: Vec<Iso3>,
    allowed: Vec<(BodyId, BodyId)>,
    /// For a slide: the supports that have held the object at every check point so far.
    supports: Vec<bool>,
    /// The object attached at the end of the previous segment and its grasp: an attachment
    /// continued over several segments keeps the grasp it began with, so drift cannot add up.
    attached: Option<(usize, Iso3)>,
    checks: u64,
}

impl<'a> Validator<'a> {
    pub(super) fn new(problem: &'a Problem, opts: &'a ValidationOptions) -> Self {
        Validator {
            problem,
            opts,
            step: problem.resolution / opts.refine,
            links: vec![Iso3::identity(); problem.robot.links().len()],
            allowed: Vec::new(),
            supports: vec![false; problem.supports.len()],
            attached: None,
            checks: 0,
        }
    }

    /// Configurations checked so far.
    pub(super) fn checks(&self) -> u64 {
        self.checks
    }

    fn name(&self, i: usize) -> String {
        self.problem.objects[i].name.clone()
    }

    /// Checks one segment; it must start at `previous_end` when given (segment `after`'s end,
    /// or the start for the first). A motion checked by `validate_motion` starts wherever its
    /// first segment does.
    pub(super) fn segment(
        &mut self,
        seg: &Segment,
        previous_end: Option<&Config>,
        after: Option<usize>,
        buf: &mut Config,
    ) -> Result<(), Failure> {
        let p = self.problem;
        self.form(seg)?;
        if let Some(previous_end) = previous_end {
            let gap = previous_end.max_delta(seg.start());
            if gap > self.opts.continuity_tolerance {
                return Err((0.0, ViolationKind::Discontinuity { gap, after }));
            }
        }
        if !p.knows_label(&seg.primitive) {
            return Err((
                0.0,
                ViolationKind::UnknownPrimitive {
                    label: seg.primitive.clone(),
                    known: p.labels.clone(),
                },
            ));
        }
        let mut mode = self.mode(seg).map_err(|k| (0.0, k))?;
        self.allowed = CollisionWorld::allowed_pairs(&*p.robot, &seg.contact);
        self.attached = match (&mode.object, mode.grasp) {
            (Some((i, _)), Some(grasp)) => Some((*i, grasp)),
            _ => None,
        };
        if let Some((i, rules)) = mode.object {
            if let Some(touch) = rules.touch.filter(|t| t.when == When::AtStart) {
                self.touch_at_start(seg, &mode, i, touch.side)
                    .map_err(|k| (0.0, k))?;
            }
        }
        let pieces = (seg.waypoints.len() - 1) as f64;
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
        let attached = mode.object.filter(|_| mode.kind.attaches()).map(|o| o.0);
        for (i, o) in seg.end().objects.iter().enumerate() {
            if Some(i) != attached && p.support_of(o).is_none() {
                let object = self.name(i);
                return Err((1.0, ViolationKind::NotSupported { object }));
            }
        }
        Ok(())
    }

    /// At least two waypoints of the problem's dimensions, every number finite.
    fn form(&self, seg: &Segment) -> Result<(), Failure> {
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
        Ok(())
    }

    /// The segment's contact resolved against the problem's kinds, its state initialised from
    /// the segment's ends.
    fn mode(&mut self, seg: &Segment) -> Result<Mode<'a>, ViolationKind> {
        let p = self.problem;
        let Contact { kind, object } = seg.contact;
        let k = p
            .contact_kinds
            .get(kind)
            .ok_or(ViolationKind::UnknownContactKind {
                index: kind.index(),
                count: p.contact_kinds.len(),
            })?;
        let object = match (k.object, object) {
            (None, None) => None,
            (Some(rules), Some(i)) if i < p.objects.len() => Some((i, rules)),
            (Some(_), Some(i)) => {
                return Err(ViolationKind::ObjectOutOfRange {
                    object: i,
                    objects: p.objects.len(),
                });
            }
            (_, object) => {
                return Err(ViolationKind::ContactObject {
                    contact: k.name.clone(),
                    object,
                });
            }
        };
        let mut mode = Mode {
            object,
            kind: k,
            slide: None,
            grasp: None,
            last: None,
        };
        let Some((i, rules)) = object else {
            return Ok(mode);
        };
        let (a, b) = (seg.start().objects[i], seg.end().objects[i]);
        mode.last = Some((a.x, a.y));
        match rules.motion {
            Motion::Still => {}
            Motion::Slides { straight } => {
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                let len = dx.hypot(dy);
                let moves = straight && len > self.opts.line_tolerance;
                for (c, s) in self.supports.iter_mut().zip(&p.supports) {
                    *c = s.holds(&a, p.tolerance);
                }
                mode.slide = Some(Slide {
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
                });
            }
            Motion::Attached { .. } => {
                mode.grasp = Some(match self.attached {
                    Some((o, grasp)) if o == i => grasp,
                    _ => p.robot.tool_pose(&seg.start().robot).inverse() * a.isometry(),
                });
            }
        }
        Ok(mode)
    }

    /// A contact that needs the tool at the object when it begins: in reach at the segment's
    /// start, on `side` of the object's motion over the segment.
    fn touch_at_start(
        &mut self,
        seg: &Segment,
        mode: &Mode,
        i: usize,
        side: Side,
    ) -> Result<(), ViolationKind> {
        let start = seg.start();
        self.problem.robot.link_poses(&start.robot, &mut self.links);
        let gap = self.tool_gap(&start.objects, i);
        if gap.is_nan() || gap > self.opts.contact_tolerance {
            return Err(ViolationKind::OutOfReach {
                object: self.name(i),
                contact: mode.kind.name.clone(),
                gap,
            });
        }
        let (a, b) = (start.objects[i], seg.end().objects[i]);
        self.side(mode, i, &start.objects, side, (b.x - a.x, b.y - a.y))
    }

    /// The gap between object `i` and the nearest tool link, the links at `self.links`.
    fn tool_gap(&self, objects: &[ObjectPose], i: usize) -> f64 {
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

    /// The tool's point nearest to object `i` lies on `side` of its centre along `motion` (a
    /// horizontal displacement); nothing to check where the object does not move.
    fn side(
        &self,
        mode: &Mode,
        i: usize,
        objects: &[ObjectPose],
        side: Side,
        motion: (f64, f64),
    ) -> Result<(), ViolationKind> {
        let len = motion.0.hypot(motion.1);
        if side == Side::Any || len <= STILL {
            return Ok(());
        }
        let dir = (motion.0 / len, motion.1 / len);
        let p = self.problem;
        let o = objects[i];
        let margin = self.opts.contact_tolerance;
        let lead = p
            .robot
            .tool_links()
            .iter()
            .filter_map(|&l| {
                p.world.closest_points(
                    &self.links,
                    objects,
                    BodyId::Link(l),
                    BodyId::Object(i),
                    margin,
                )
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(f64::NAN, |(_, on_tool, _)| {
                (o.x - on_tool.x) * dir.0 + (o.y - on_tool.y) * dir.1
            });
        let ok = match side {
            Side::Behind => lead > 0.0,
            Side::Ahead => lead < 0.0,
            Side::Any => true,
        };
        if ok {
            Ok(())
        } else {
            Err(ViolationKind::WrongSide {
                object: self.name(i),
                contact: mode.kind.name.clone(),
                side,
                lead,
            })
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
            p.world.first_collision(&self.links, &q.objects, scope)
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
        let moving = mode
            .object
            .filter(|(_, r)| r.motion != Motion::Still)
            .map(|o| o.0);
        for (i, (o, o0)) in q.objects.iter().zip(&start.objects).enumerate() {
            if Some(i) != moving && !o.approx_eq(o0, self.opts.continuity_tolerance) {
                return Err(ViolationKind::ObjectMoved {
                    object: self.name(i),
                    delta: o.max_delta(o0),
                });
            }
        }
        let Some((i, rules)) = mode.object else {
            return Ok(());
        };
        match rules.motion {
            Motion::Still => {}
            Motion::Slides { .. } => self.slides(mode, i, q)?,
            Motion::Attached { round_twist } => self.attached(mode, i, q, round_twist)?,
        }
        let o = q.objects[i];
        if let Some(touch) = rules.touch.filter(|t| t.when == When::Throughout) {
            let gap = self.tool_gap(&q.objects, i);
            if gap.is_nan() || gap > self.opts.contact_tolerance {
                return Err(ViolationKind::LostContact {
                    object: self.name(i),
                    contact: mode.kind.name.clone(),
                    gap,
                });
            }
            // A straight slide's motion is its line; any other that of the last step.
            let motion = match &mode.slide {
                Some(s) if s.moves => s.dir,
                Some(_) => (0.0, 0.0),
                None => mode.last.map_or((0.0, 0.0), |l| (o.x - l.0, o.y - l.1)),
            };
            self.side(mode, i, &q.objects, touch.side, motion)?;
        }
        mode.last = Some((o.x, o.y));
        Ok(())
    }

    /// A slide's rules at `q`: height and orientation kept (within the problem's "unchanged"
    /// tolerance, which the primitives' goals use too), on the line and never back when it is
    /// straight, on one support throughout.
    fn slides(&mut self, mode: &mut Mode, i: usize, q: &Config) -> Result<(), ViolationKind> {
        let p = self.problem;
        let contact = || mode.kind.name.clone();
        let s = mode.slide.as_mut().expect("a slide's mode has its state");
        let o = q.objects[i];
        let dz = o.z - s.z;
        let dyaw = angle_diff(o.yaw, s.yaw)
            .abs()
            .max(o.attitude.angle_to(&s.attitude));
        if dz.abs() > p.tolerance || dyaw > p.tolerance {
            return Err(ViolationKind::LeftPlane {
                object: self.name(i),
                contact: contact(),
                dz,
                dyaw,
            });
        }
        let straight = matches!(
            mode.object,
            Some((
                _,
                ObjectRules {
                    motion: Motion::Slides { straight: true },
                    ..
                }
            ))
        );
        let (rx, ry) = (o.x - s.from.0, o.y - s.from.1);
        let tol = self.opts.line_tolerance;
        if straight {
            let deviation = if s.moves {
                (rx * s.dir.1 - ry * s.dir.0).abs()
            } else {
                // Start and end coincide, so any motion leaves the (degenerate) line.
                rx.hypot(ry)
            };
            if deviation > tol {
                return Err(ViolationKind::OffLine {
                    object: self.name(i),
                    contact: contact(),
                    deviation,
                });
            }
            if s.moves {
                let along = rx * s.dir.0 + ry * s.dir.1;
                if along < s.reached - tol {
                    return Err(ViolationKind::Backwards {
                        object: self.name(i),
                        contact: contact(),
                        by: s.reached - along,
                    });
                }
                s.reached = s.reached.max(along);
            }
        }
        let mut on_one = false;
        for (c, sup) in self.supports.iter_mut().zip(&p.supports) {
            *c = *c && sup.holds(&o, p.tolerance);
            on_one |= *c;
        }
        if !on_one {
            return Err(ViolationKind::OffSupport {
                object: self.name(i),
                contact: contact(),
            });
        }
        Ok(())
    }

    /// An attachment's rule at `q`: the object where the grasp puts it in the tool frame; a
    /// round object may twist about its own axis when the kind allows it.
    fn attached(
        &self,
        mode: &Mode,
        i: usize,
        q: &Config,
        round_twist: bool,
    ) -> Result<(), ViolationKind> {
        let p = self.problem;
        let grasp = mode.grasp.expect("an attachment's mode has its grasp");
        let now = p.robot.tool_pose(&q.robot).inverse() * q.objects[i].isometry();
        let offset = (now.translation.vector - grasp.translation.vector).norm();
        let angle = if round_twist && p.objects[i].shape.is_round() {
            crate::robot::swing(
                &(grasp.rotation.inverse() * now.rotation),
                &crate::Vec3::z_axis(),
            )
        } else {
            grasp.rotation.angle_to(&now.rotation)
        };
        if offset > self.opts.grasp_tolerance || angle > self.opts.grasp_tolerance {
            return Err(ViolationKind::Slipped {
                object: self.name(i),
                contact: mode.kind.name.clone(),
                offset,
                angle,
            });
        }
        Ok(())
    }
}
