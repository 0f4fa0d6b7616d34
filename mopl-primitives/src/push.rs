//! `Push`: stand behind the object at a stand-off along the push direction, reach that pose by a
//! nested `Transit` (and for arms a short straight approach), then push straight; the object
//! slides on its support. A round base pushes along one joint-space line; an arm holds its hand
//! at a set orientation and follows the push as a Cartesian line by IK.

use mopl_core::primitive::Approach;
use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Config, Contact, ObjectPose, ParamError, Point3, Primitive, PrimitiveKind, Problem,
    PropagateCtx, Propagation, Segment,
};
use nalgebra::{Translation3, UnitQuaternion};
use rand::RngExt;
use serde::Deserialize;

use crate::Transit;
use crate::cartesian::{
    self, CartesianParams, follow, max_joint_delta, pose_goal, straight_segment,
};

fn default_max_length() -> f64 {
    f64::INFINITY
}

/// Parameters of [`Push`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushParams {
    /// Horizontal distance from the tool frame to the object's centre while pushing (m).
    pub stand_off: f64,
    /// Height of the tool frame above the object's centre while pushing (m).
    #[serde(default)]
    pub height_offset: f64,
    /// Longest push one application makes (m); longer pushes are partial.
    #[serde(default = "default_max_length")]
    pub max_length: f64,
    /// For arms: the hand's orientation relative to the push direction, which decides the hand
    /// surface that touches (fingertips, palm, the back of a finger). `None` lets IK choose (a
    /// round base has no orientation).
    #[serde(default)]
    pub hand: Option<HandParams>,
    /// For arms: follow the push as a straight Cartesian line by IK at these settings. `None`
    /// pushes along one straight joint-space line (right for a base whose joints are x and y).
    #[serde(default)]
    pub cartesian: Option<CartesianParams>,
    /// Largest motion of any joint during one push (rad or m); the push stops there.
    #[serde(default = "default_max_length")]
    pub max_joint_motion: f64,
    /// The pushing pose is approached in a straight line from this far behind it along the push
    /// direction (m); 0 goes there directly.
    #[serde(default)]
    pub approach: f64,
    /// ... and from this far above it (m), for hands that close around the object.
    #[serde(default)]
    pub approach_height: f64,
}

impl PushParams {
    /// A round body's push: `stand_off` behind the object's centre, level with it, unlimited.
    pub fn new(stand_off: f64) -> PushParams {
        PushParams {
            stand_off,
            height_offset: 0.0,
            max_length: f64::INFINITY,
            hand: None,
            cartesian: None,
            max_joint_motion: f64::INFINITY,
            approach: 0.0,
            approach_height: 0.0,
        }
    }
}

/// The hand's orientation while pushing: its tool z axis turned `yaw` from the push direction
/// and tilted `tilt` below the horizontal, then turned `roll` about itself (all rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandParams {
    /// Turn of the tool axis from the push direction about the vertical.
    pub yaw: f64,
    /// Tilt of the tool axis below the horizontal.
    pub tilt: f64,
    /// Turn of the hand about its own axis.
    pub roll: f64,
    /// The hand may also push mirrored across the vertical plane of the push (yaw and roll
    /// negated), used where the first side is out of reach: an arm pushing across itself
    /// reaches only one side of an object near its base.
    pub either_side: bool,
}

impl HandParams {
    /// The tool orientation for pushing along the horizontal direction `dir`, mirrored or not.
    fn orientation(&self, dir: (f64, f64), mirrored: bool) -> UnitQuaternion<f64> {
        let heading = dir.1.atan2(dir.0);
        let sign = if mirrored { -1.0 } else { 1.0 };
        UnitQuaternion::from_euler_angles(0.0, 0.0, heading + sign * self.yaw)
            * UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2 + self.tilt, 0.0)
            * UnitQuaternion::from_euler_angles(0.0, 0.0, sign * self.roll)
    }
}

/// Pushes one object in a straight line on its support.
#[derive(Debug, Clone)]
pub struct Push {
    name: String,
    params: PushParams,
    transit: Transit,
}

/// Shortest push worth making (m): below this, pushing is numerical noise.
const MIN_PUSH: f64 = 1e-6;

/// The contact kind of a push ([`ContactKind::push`](mopl_core::ContactKind::push)).
pub const CONTACT: &str = "push";

impl Push {
    /// The primitive, registered as `name`; `transit` reaches the pushing pose.
    pub fn new(
        name: impl Into<String>,
        params: PushParams,
        transit: Transit,
    ) -> Result<Self, ParamError> {
        // A hand may hold its tool frame level with or past the object's centre (a palm push
        // with the fingers around the object); a round body must stand behind it.
        let stand_ok = match params.hand {
            Some(_) => params.stand_off.is_finite(),
            None => params.stand_off.is_finite() && params.stand_off > 0.0,
        };
        if !stand_ok {
            return Err(ParamError::new(
                "stand_off",
                format!(
                    "stand_off must be a finite number{}, got {}",
                    if params.hand.is_some() { "" } else { " > 0" },
                    params.stand_off
                ),
            ));
        }
        if let Some(c) = &params.cartesian {
            c.check().map_err(|e| e.within("cartesian"))?;
        }
        if params.max_joint_motion.is_nan() || params.max_joint_motion <= 0.0 {
            return Err(ParamError::new(
                "max_joint_motion",
                format!(
                    "max_joint_motion must be > 0, got {}",
                    params.max_joint_motion
                ),
            ));
        }
        ParamError::non_negative("approach", params.approach)?;
        ParamError::non_negative("approach_height", params.approach_height)?;
        if let Some(h) = &params.hand
            && ![h.yaw, h.tilt, h.roll].iter().all(|v| v.is_finite())
        {
            return Err(ParamError::new(
                "hand",
                "hand yaw, tilt and roll must be finite",
            ));
        }
        if params.max_length.is_nan() || params.max_length <= 0.0 {
            return Err(ParamError::new(
                "max_length",
                format!("max_length must be > 0, got {}", params.max_length),
            ));
        }
        if !params.height_offset.is_finite() {
            return Err(ParamError::new(
                "height_offset",
                "height_offset must be finite",
            ));
        }
        Ok(Push {
            name: name.into(),
            params,
            transit,
        })
    }

    /// Can object `i` be pushed from its pose in `from` to its pose in `towards`? Pushing keeps
    /// height and yaw and stays on one support.
    fn pushable(&self, from: &ObjectPose, to: &ObjectPose, problem: &Problem) -> bool {
        let tol = problem.tolerance;
        (from.z - to.z).abs() <= tol
            && (mopl_core::space::angle_diff(from.yaw, to.yaw)).abs() <= tol
            && problem
                .supports
                .iter()
                .any(|s| s.holds(from, tol) && s.holds(to, tol))
    }

    fn tool_goal(&self, at: &ObjectPose, dir: (f64, f64), mirrored: bool) -> IkGoal {
        IkGoal {
            position: Point3::new(
                at.x - self.params.stand_off * dir.0,
                at.y - self.params.stand_off * dir.1,
                at.z + self.params.height_offset,
            ),
            orientation: match &self.params.hand {
                Some(h) => Orientation::Fixed(h.orientation(dir, mirrored)),
                None => Orientation::Free,
            },
        }
    }
}

impl Primitive for Push {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transport
    }

    fn contact_kinds(&self) -> Vec<&str> {
        vec![CONTACT]
    }

    /// The tool stands `stand_off` behind the object along the push.
    fn approach(&self) -> Option<Approach> {
        Some(Approach {
            ahead: -self.params.stand_off,
        })
    }

    /// A push that can move none of the objects: none rests on a support to slide along. (An
    /// object whose goal is elsewhere may still be pushed out of the way, so goals are not
    /// asked.)
    fn diagnose(&self, problem: &Problem, _rng: &mut mopl_core::Rng) -> Vec<mopl_core::Finding> {
        let some = problem
            .start
            .objects
            .iter()
            .any(|o| problem.support_of(o).is_some());
        if some || problem.objects.is_empty() {
            return Vec::new();
        }
        vec![mopl_core::Finding::warning(
            mopl_core::Subject::Primitive(usize::MAX),
            format!(
                "`{}` can push none of the objects: none rests on a support at its start",
                self.name
            ),
        )]
    }

    /// Useful when every object rests on a support and some object must slide to another point
    /// of its support.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.objects.iter().all(|o| problem.support_of(o).is_some())
            && from
                .moved_objects(towards, problem.tolerance)
                .any(|i| self.pushable(&from.objects[i], &towards.objects[i], problem))
    }

    /// Pushes the pushable object nearest to the tool towards its pose in `towards`.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let problem = ctx.problem;
        let tool = Point3::from(problem.robot.tool_pose(&from.robot).translation.vector);
        let nearest = from.nearest_moved_object(towards, problem.tolerance, &tool, |i| {
            self.pushable(&from.objects[i], &towards.objects[i], problem)
        });
        let (Some(i), Some(kind)) = (nearest, problem.contact_kinds.id(CONTACT)) else {
            return Propagation::default();
        };
        let contact = Contact::with(kind, i);
        let (a, b) = (from.objects[i], towards.objects[i]);
        let full = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        if full < MIN_PUSH {
            return Propagation::default();
        }
        let dir = ((b.x - a.x) / full, (b.y - a.y) / full);
        let length = full.min(self.params.max_length);
        let end = if length >= full {
            b
        } else {
            ObjectPose {
                x: a.x + dir.0 * length,
                y: a.y + dir.1 * length,
                ..a
            }
        };
        // With either side allowed, the side is drawn at random and the other tried when IK
        // fails: a side that is reachable but blocked must not shut out the other for good.
        let either = self.params.hand.is_some_and(|h| h.either_side);
        let first = either && ctx.rng.random_bool(0.5);
        let sides: &[bool] = match (either, first) {
            (false, _) => &[false],
            (true, false) => &[false, true],
            (true, true) => &[true, false],
        };
        let Some((q_stand, mirrored)) = sides.iter().find_map(|&m| {
            ctx.solve_ik(&self.tool_goal(&a, dir, m), &from.robot)
                .map(|q| (q, m))
        }) else {
            return Propagation::default();
        };
        let mut segments: Vec<Segment> = Vec::new();
        let objects_at = |q: Vec<f64>| Config {
            robot: q,
            objects: from.objects.clone(),
        };
        let Some(c) = self.params.cartesian else {
            // One joint-space line: the base's joints are its position, so this is straight.
            let Some(q_end) = ctx.solve_ik(&self.tool_goal(&end, dir, mirrored), &q_stand) else {
                return Propagation::default();
            };
            segments.extend(self.transit.line_to(from, &q_stand));
            let mut pushed = objects_at(q_end);
            pushed.objects[i] = end;
            let reached = pushed.approx_eq(towards, 0.0);
            segments.push(Segment::line(
                &self.name,
                contact,
                objects_at(q_stand),
                pushed,
            ));
            return Propagation { segments, reached };
        };
        let robot = &*problem.robot;
        let t_stand = robot.tool_pose(&q_stand);
        // The hand comes in from `back` of the pushing pose and, after a whole push, leaves by
        // the same offset.
        let approaches = self.params.approach > 0.0 || self.params.approach_height > 0.0;
        let back = Translation3::new(
            -self.params.approach * dir.0,
            -self.params.approach * dir.1,
            self.params.approach_height,
        );
        let q_at = if approaches {
            let t_pre = back * t_stand;
            let Some(q_pre) = ctx.solve_ik(&pose_goal(&t_pre), &q_stand) else {
                return Propagation::default();
            };
            segments.extend(self.transit.line_to(from, &q_pre));
            let (approach, complete) = straight_segment(
                ctx,
                &self.name,
                Contact::FREE,
                &q_pre,
                &t_pre,
                &t_stand,
                &c,
                |_, q| objects_at(q),
            );
            let q_at = approach.as_ref().map_or(q_pre, |a| a.end().robot.clone());
            segments.extend(approach);
            if !complete {
                return Propagation {
                    segments,
                    reached: false,
                };
            }
            q_at
        } else {
            segments.extend(self.transit.line_to(from, &q_stand));
            q_stand
        };
        let t0 = robot.tool_pose(&q_at);
        let t1 = Translation3::new(dir.0 * length, dir.1 * length, 0.0) * t0;
        let n = cartesian::points(&t0, &t1, &c);
        let path = follow(ctx, &q_at, n, &c, |s| {
            cartesian::pose_goal(&cartesian::interpolate(&t0, &t1, s))
        });
        let mut waypoints = vec![objects_at(q_at.clone())];
        let mut pushed_all = false;
        for (s, q) in path {
            if max_joint_delta(&q_at, &q) > self.params.max_joint_motion {
                break;
            }
            let mut w = objects_at(q);
            w.objects[i] = if s >= 1.0 {
                end
            } else {
                ObjectPose {
                    x: a.x + dir.0 * length * s,
                    y: a.y + dir.1 * length * s,
                    ..a
                }
            };
            waypoints.push(w);
            pushed_all = s >= 1.0;
        }
        if waypoints.len() < 2 {
            return Propagation {
                segments,
                reached: false,
            };
        }
        let last = waypoints[waypoints.len() - 1].clone();
        segments.push(Segment {
            primitive: self.name.clone(),
            contact,
            waypoints,
        });
        // The hand leaves the way it came: from right behind the object, a joint-space line
        // to wherever the arm goes next would mostly sweep through the object or, in a
        // cabinet, through its walls.
        if pushed_all && approaches {
            let t_end = robot.tool_pose(&last.robot);
            let (retreat, _) = straight_segment(
                ctx,
                &self.name,
                Contact::FREE,
                &last.robot,
                &t_end,
                &(back * t_end),
                &c,
                |_, q| Config {
                    robot: q,
                    objects: last.objects.clone(),
                },
            );
            segments.extend(retreat);
        }
        let reached = segments
            .last()
            .is_some_and(|s| s.end().approx_eq(towards, 0.0));
        Propagation { segments, reached }
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::conformance::{UniformSampler, check_primitive};

    use super::*;
    use crate::fixtures::{can_at, floor, rng};

    fn push(max_length: f64) -> Push {
        let transit = Transit::new("transit", crate::TransitParams::default());
        let params = PushParams {
            max_length,
            ..PushParams::new(0.41)
        };
        Push::new("push", params, transit).unwrap()
    }

    #[test]
    fn a_push_walks_behind_the_can_and_pushes_it_along_its_line() {
        let p = floor(Vec::new());
        let from = p.start.clone();
        let towards = can_at(&from, 0.8, 0.0, 0.5);
        let pr = push(2.0);
        assert!(pr.is_useful(&from, &towards, &p));
        let out = pr.propagate(&from, &towards, &mut PropagateCtx::new(&p, &mut rng(1)));
        assert!(!out.segments.is_empty(), "no motion");
        let last = out.segments.last().unwrap();
        let push_kind = p.contact_kinds.id(CONTACT).unwrap();
        assert_eq!(last.contact, Contact::with(push_kind, 0));
        assert_eq!(last.primitive, "push");
        // The can ends at the target, the base the stand-off behind it on the line.
        let end = last.end();
        assert!(
            end.objects[0].approx_eq(&towards.objects[0], 1e-9),
            "{end:?}"
        );
        assert!((end.robot[0] - (0.8 - 0.41)).abs() < 1e-9 && end.robot[1].abs() < 1e-9);
        // Every waypoint of the push keeps the can on the line from its start.
        for c in &last.waypoints {
            assert!(c.objects[0].y.abs() < 1e-9 && c.objects[0].x >= -1e-9);
        }
        // Segments before the push move only the robot.
        for s in &out.segments[..out.segments.len() - 1] {
            assert_eq!(s.contact, Contact::FREE);
            assert!(s.waypoints.iter().all(|c| c.objects == from.objects));
        }
    }

    #[test]
    fn a_push_stops_at_its_longest_push_and_says_it_did_not_reach() {
        let p = floor(Vec::new());
        let from = p.start.clone();
        let towards = can_at(&from, 1.0, 0.0, 0.5);
        let out = push(0.25).propagate(&from, &towards, &mut PropagateCtx::new(&p, &mut rng(1)));
        assert!(!out.reached);
        let end = out.segments.last().unwrap().end();
        assert!(
            (end.objects[0].x - 0.25).abs() < 1e-9,
            "{:?}",
            end.objects[0]
        );
    }

    #[test]
    fn a_push_is_of_no_use_off_its_support_or_when_nothing_moves() {
        let p = floor(Vec::new());
        let from = p.start.clone();
        let pr = push(2.0);
        assert!(!pr.is_useful(&from, &from, &p));
        // Lifted: pushes keep an object's height.
        assert!(!pr.is_useful(&from, &can_at(&from, 0.5, 0.0, 0.7), &p));
        // Turned: pushes keep its yaw.
        let mut turned = from.clone();
        turned.objects[0].yaw = 0.5;
        assert!(!pr.is_useful(&from, &turned, &p));
    }

    #[test]
    fn bad_push_parameters_name_themselves() {
        let transit = || Transit::new("transit", crate::TransitParams::default());
        let bad = |params: PushParams| Push::new("push", params, transit()).unwrap_err().param;
        assert_eq!(bad(PushParams::new(0.0)).as_deref(), Some("stand_off"));
        let long = PushParams {
            max_length: 0.0,
            ..PushParams::new(0.4)
        };
        assert_eq!(bad(long).as_deref(), Some("max_length"));
        let joints = PushParams {
            max_joint_motion: f64::NAN,
            ..PushParams::new(0.4)
        };
        assert_eq!(bad(joints).as_deref(), Some("max_joint_motion"));
    }

    #[test]
    fn a_push_obeys_the_primitive_laws() {
        let transit = Transit::new("transit", crate::TransitParams::default());
        let p = floor(vec![Box::new(transit), Box::new(push(0.5))]);
        let report = check_primitive(&push(0.5), &p, &UniformSampler, &mut rng(3), 20).unwrap();
        assert!(report.moved > 0, "{report:?}");
    }
}
