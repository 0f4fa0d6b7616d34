//! `TransferRigid` for arms: the held object moves rigidly with the tool, carried upright along a
//! straight line to its target; on a support it is lowered, released and the tool retreats, in
//! free space it stays in the hand.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Config, Contact, CoordGoal, Finding, Grasp, ObjectPose, ParamError, Point3, Primitive,
    PrimitiveKind, Problem, PropagateCtx, Propagation, Rng, Segment, Vec3,
};
use serde::Deserialize;

use crate::cartesian::{self, follow, max_joint_delta, straight_segment};
use crate::grasp::{GraspParams, HOLD, grasp_findings, grasp_of, held_object, tool_for};

/// Parameters of [`TransferRigid`].
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TransferRigidParams {
    /// The grasp (its lift and approach distances are used when placing).
    pub grasp: GraspParams,
}

/// Carries the held object and places it.
#[derive(Debug, Clone)]
pub struct TransferRigid {
    name: String,
    p: TransferRigidParams,
}

impl TransferRigid {
    /// The primitive, registered as `name`.
    pub fn new(name: impl Into<String>, p: TransferRigidParams) -> Result<Self, ParamError> {
        p.grasp.check().map_err(|e| e.within("grasp"))?;
        Ok(TransferRigid {
            name: name.into(),
            p,
        })
    }
}

/// One straight carry: the object from `a` to `b` with the grasp fixed; the poses and joint
/// vectors reached. With `twist_free` (a round object) the tool may also twist about the
/// vertical as IK finds best: a round object looks the same at any twist, so its poses are
/// still those of the straight line, while the arm gains a degree of freedom all along (the
/// grasp's free turn, which otherwise only its ends use).
fn carry(
    ctx: &mut PropagateCtx,
    q0: &[f64],
    a: &ObjectPose,
    b: &ObjectPose,
    grasp: &Grasp,
    p: &GraspParams,
    twist_free: bool,
) -> Vec<(ObjectPose, Vec<f64>)> {
    let (ta, tb) = (tool_for(a, grasp), tool_for(b, grasp));
    let n = cartesian::points(&ta, &tb, &p.cartesian);
    let goal = |s: f64| {
        let t = tool_for(&a.lerp(b, s), grasp);
        if twist_free {
            IkGoal {
                position: Point3::from(t.translation.vector),
                orientation: Orientation::FreeAbout {
                    axis: Vec3::z_axis(),
                    nominal: t.rotation,
                },
            }
        } else {
            cartesian::pose_goal(&t)
        }
    };
    follow(ctx, q0, n, &p.cartesian, goal)
        .into_iter()
        .map(|(s, q)| (a.lerp(b, s), q))
        .collect()
}

impl Primitive for TransferRigid {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transport
    }

    fn contact_kinds(&self) -> Vec<&str> {
        vec![HOLD]
    }

    /// Each object whose goal fixes its position and that no grasp reaches there.
    fn diagnose(&self, problem: &Problem, rng: &mut Rng) -> Vec<Finding> {
        let goals = (0..problem.objects.len()).filter_map(|i| {
            let g = &problem.goal.objects[i];
            let fixed = g.coords[..3]
                .iter()
                .all(|c| matches!(c, CoordGoal::Fixed(_)));
            fixed.then(|| (i, g.project(&problem.start.objects[i])))
        });
        grasp_findings(&self.name, &self.p.grasp, problem, goals, true, rng)
    }

    /// Useful when an object is held and must move.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        held_object(from, problem)
            .is_some_and(|i| !from.objects[i].approx_eq(&towards.objects[i], problem.tolerance))
    }

    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let problem = ctx.problem;
        let robot = &*problem.robot;
        let (Some(i), Some(kind)) = (held_object(from, problem), problem.contact_kinds.id(HOLD))
        else {
            return Propagation::default();
        };
        let g = &self.p.grasp;
        let (obj, target) = (from.objects[i], towards.objects[i]);
        let grasp = grasp_of(&robot.tool_pose(&from.robot), &obj);
        let on_support = problem.support_of(&target).is_some();
        let config = |q: Vec<f64>, o: ObjectPose| {
            let mut c = Config {
                robot: q,
                objects: from.objects.clone(),
            };
            c.objects[i] = o;
            c
        };
        let mut held = vec![from.clone()];
        let push = |path: Vec<(ObjectPose, Vec<f64>)>, held: &mut Vec<Config>| {
            held.extend(path.into_iter().map(|(o, q)| config(q, o)));
        };
        let done =
            |held: &[Config], o: &ObjectPose| held.last().is_some_and(|c| c.objects[i] == *o);
        // Carries into free space end exactly at the target's hold, so they keep the twist.
        let round = problem.objects[i].shape.is_round();
        let hold_segment = |waypoints: Vec<Config>| Segment {
            primitive: self.name.clone(),
            contact: Contact::with(kind, i),
            waypoints,
        };
        if !on_support {
            let path = carry(ctx, &from.robot, &obj, &target, &grasp, g, false);
            push(path, &mut held);
            let mut reached = false;
            if done(&held, &target) {
                // End exactly in `towards` when it holds the object the same way nearby.
                let last = held.last().expect("not empty");
                let t_goal = tool_for(&target, &grasp);
                let there = robot.tool_pose(&towards.robot);
                let same = (there.translation.vector - t_goal.translation.vector).norm() <= 1e-5
                    && there.rotation.angle_to(&t_goal.rotation) <= 1e-5;
                if same
                    && max_joint_delta(&last.robot, &towards.robot) <= g.cartesian.max_joint_step
                {
                    let end = config(towards.robot.clone(), target);
                    held.push(end);
                    reached = held.last().is_some_and(|c| c.approx_eq(towards, 0.0));
                }
            }
            let segments = if held.len() > 1 {
                vec![hold_segment(held)]
            } else {
                vec![]
            };
            return Propagation { segments, reached };
        }
        let above = ObjectPose::new(target.x, target.y, target.z + g.lift, target.yaw);
        let path = carry(ctx, &from.robot, &obj, &above, &grasp, g, round);
        push(path, &mut held);
        if done(&held, &above) {
            let q = held.last().expect("not empty").robot.clone();
            let path = carry(ctx, &q, &above, &target, &grasp, g, round);
            push(path, &mut held);
        }
        let mut segments = Vec::new();
        let placed = done(&held, &target);
        let last = held.last().expect("not empty").clone();
        if held.len() > 1 {
            segments.push(hold_segment(held));
        }
        if placed {
            // Released: the tool backs off along its axis, the object left on the support.
            let t0 = robot.tool_pose(&last.robot);
            let t1 = GraspParams::retreat(&t0, g.approach);
            let (back, _) = straight_segment(
                ctx,
                &self.name,
                Contact::FREE,
                &last.robot,
                &t0,
                &t1,
                &g.cartesian,
                |_, q| config(q, target),
            );
            segments.extend(back);
        }
        let reached = segments
            .last()
            .is_some_and(|s: &Segment| s.end().approx_eq(towards, 0.0));
        Propagation { segments, reached }
    }

    /// A grasp of `object` at `pose` by IK from `seed`, the grasp's turn about the vertical
    /// free.
    fn hold_config(
        &self,
        _object: usize,
        pose: &ObjectPose,
        seed: &[f64],
        ctx: &mut PropagateCtx,
    ) -> Option<Vec<f64>> {
        ctx.solve_ik(&self.p.grasp.goal(pose), seed)
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::conformance::{UniformSampler, check_primitive};

    use super::*;
    use crate::fixtures::{
        TABLE_Z, can_at, grasp, pickup, rng, table, table_with_primitives, transfer,
    };

    /// The arm holding the can lifted, after a pickup towards `towards`.
    fn holding(p: &Problem, towards: &Config) -> Config {
        let out = pickup().propagate(&p.start, towards, &mut PropagateCtx::new(p, &mut rng(1)));
        out.segments.last().expect("a pickup").end().clone()
    }

    #[test]
    fn a_transfer_carries_lowers_and_releases_the_can_where_asked() {
        let p = table(Vec::new());
        let towards = can_at(&p.start, 0.45, -0.1, TABLE_Z);
        let from = holding(&p, &towards);
        let tr = transfer();
        assert!(tr.is_useful(&from, &towards, &p));
        let out = tr.propagate(&from, &towards, &mut PropagateCtx::new(&p, &mut rng(2)));
        let hold = p.contact_kinds.id(HOLD).unwrap();
        let contacts: Vec<Contact> = out.segments.iter().map(|s| s.contact).collect();
        assert_eq!(
            contacts,
            [Contact::with(hold, 0), Contact::FREE],
            "carry, retreat"
        );
        // Placed exactly where asked, and left there by the retreat.
        let placed = out.segments[0].end().objects[0];
        assert_eq!(placed, towards.objects[0]);
        assert!(
            out.segments[1]
                .waypoints
                .iter()
                .all(|c| c.objects[0] == placed)
        );
        // The tool backs off by the approach distance.
        let robot = &*p.robot;
        let (a, b) = (
            robot.tool_pose(&out.segments[1].start().robot),
            robot.tool_pose(&out.segments[1].end().robot),
        );
        let d = (b.translation.vector - a.translation.vector).norm();
        assert!((d - grasp().approach).abs() < 1e-3, "retreat of {d}");
    }

    #[test]
    fn a_transfer_needs_a_held_can_that_must_move() {
        let p = table(Vec::new());
        let towards = can_at(&p.start, 0.45, -0.1, TABLE_Z);
        // At rest on the table: nothing is held.
        assert!(!transfer().is_useful(&p.start, &towards, &p));
        let from = holding(&p, &towards);
        assert!(!transfer().is_useful(&from, &from, &p));
    }

    #[test]
    fn a_transfer_obeys_the_primitive_laws() {
        let p = table_with_primitives();
        let report = check_primitive(&transfer(), &p, &UniformSampler, &mut rng(5), 6).unwrap();
        assert!(report.moved > 0, "{report:?}");
    }
}
