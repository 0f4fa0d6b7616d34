//! `Pickup` for arms: reach a pre-grasp pose by a nested `Transit`, approach the object on its
//! support along the tool axis, close the grasp (its turn about the vertical free) and lift.

use mopl_core::{
    Config, Contact, Finding, ObjectPose, ParamError, Point3, Primitive, PrimitiveKind, Problem,
    PropagateCtx, Propagation, Rng, Segment, Vec3,
};
use nalgebra::Translation3;
use serde::Deserialize;

use crate::Transit;
use crate::cartesian::{pose_goal, straight_segment};
use crate::grasp::{GraspParams, HOLD, grasp_findings, grasp_of, tool_for};

/// Parameters of [`Pickup`].
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PickupParams {
    /// The grasp.
    pub grasp: GraspParams,
}

/// Grasps an object resting on a support and lifts it; `TransferRigid` carries it on.
#[derive(Debug, Clone)]
pub struct Pickup {
    name: String,
    p: PickupParams,
    transit: Transit,
}

impl Pickup {
    /// The primitive, registered as `name`; `transit` reaches the pre-grasp pose.
    pub fn new(
        name: impl Into<String>,
        p: PickupParams,
        transit: Transit,
    ) -> Result<Self, ParamError> {
        p.grasp.check().map_err(|e| e.within("grasp"))?;
        Ok(Pickup {
            name: name.into(),
            p,
            transit,
        })
    }
}

impl Primitive for Pickup {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> PrimitiveKind {
        PrimitiveKind::Transport
    }

    fn contact_kinds(&self) -> Vec<&str> {
        vec![HOLD]
    }

    /// Useful when every object rests on a support and some object must move.
    fn is_useful(&self, from: &Config, towards: &Config, problem: &Problem) -> bool {
        from.objects.iter().all(|o| problem.support_of(o).is_some())
            && from
                .moved_objects(towards, problem.tolerance)
                .next()
                .is_some()
    }

    /// Each object with a goal that no grasp reaches at its start.
    fn diagnose(&self, problem: &Problem, rng: &mut Rng) -> Vec<Finding> {
        let starts = (0..problem.objects.len())
            .filter(|&i| !problem.goal.objects[i].is_free())
            .map(|i| (i, problem.start.objects[i]));
        grasp_findings(&self.name, &self.p.grasp, problem, starts, false, rng)
    }

    /// Picks up the object nearest to the tool among those that must move. When `towards`
    /// holds that object, its grasp is used, so a carry can end exactly there.
    fn propagate(&self, from: &Config, towards: &Config, ctx: &mut PropagateCtx) -> Propagation {
        let problem = ctx.problem;
        let robot = &*problem.robot;
        let tool = Point3::from(robot.tool_pose(&from.robot).translation.vector);
        let nearest = from.nearest_moved_object(towards, problem.tolerance, &tool, |_| true);
        let (Some(i), Some(hold)) = (nearest, problem.contact_kinds.id(HOLD)) else {
            return Propagation::default();
        };
        let g = &self.p.grasp;
        let obj = from.objects[i];
        let target = towards.objects[i];
        let target_tool = robot.tool_pose(&towards.robot);
        let goal = if problem.support_of(&target).is_none() && g.grasps(&target_tool, &target) {
            pose_goal(&tool_for(&obj, &grasp_of(&target_tool, &target)))
        } else {
            g.goal(&obj)
        };
        let Some(q_grasp) = ctx.solve_ik(&goal, &from.robot) else {
            return Propagation::default();
        };
        let t_grasp = robot.tool_pose(&q_grasp);
        let t_pre = GraspParams::retreat(&t_grasp, g.approach);
        let Some(q_pre) = ctx.solve_ik(&pose_goal(&t_pre), &q_grasp) else {
            return Propagation::default();
        };
        let mut segments: Vec<Segment> = self.transit.line_to(from, &q_pre).into_iter().collect();
        let at = |q: Vec<f64>, o: Option<ObjectPose>| {
            let mut c = Config {
                robot: q,
                objects: from.objects.clone(),
            };
            if let Some(o) = o {
                c.objects[i] = o;
            }
            c
        };
        let (approach, complete) = straight_segment(
            ctx,
            &self.name,
            Contact::FREE,
            &q_pre,
            &t_pre,
            &t_grasp,
            &g.cartesian,
            |_, q| at(q, None),
        );
        let Some(approach) = approach else {
            return Propagation {
                segments,
                reached: false,
            };
        };
        let q_at = approach.end().robot.clone();
        segments.push(approach);
        if !complete {
            return Propagation {
                segments,
                reached: false,
            };
        }
        let t_at = robot.tool_pose(&q_at);
        let t_up = Translation3::from(Vec3::new(0.0, 0.0, g.lift)) * t_at;
        // The object rises with the tool; IK meets each tool pose to within its tolerance.
        let (lift, _) = straight_segment(
            ctx,
            &self.name,
            Contact::with(hold, i),
            &q_at,
            &t_at,
            &t_up,
            &g.cartesian,
            |s, q| {
                let up = ObjectPose {
                    z: obj.z + s * g.lift,
                    ..obj
                };
                at(q, Some(up))
            },
        );
        segments.extend(lift);
        Propagation {
            segments,
            reached: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use mopl_core::conformance::{UniformSampler, check_primitive};

    use super::*;
    use crate::fixtures::{TABLE_Z, can_at, grasp, pickup, rng, table, table_with_primitives};

    #[test]
    fn a_pickup_reaches_approaches_grasps_and_lifts_the_can() {
        let p = table(Vec::new());
        let from = p.start.clone();
        let towards = can_at(&from, 0.4, -0.1, TABLE_Z);
        let pk = pickup();
        assert!(pk.is_useful(&from, &towards, &p));
        let mut g = rng(1);
        let mut ctx = PropagateCtx::new(&p, &mut g);
        let out = pk.propagate(&from, &towards, &mut ctx);
        assert!(ctx.ik_calls > 0);
        let hold = p.contact_kinds.id(HOLD).unwrap();
        let contacts: Vec<Contact> = out.segments.iter().map(|s| s.contact).collect();
        assert_eq!(
            contacts,
            [Contact::FREE, Contact::FREE, Contact::with(hold, 0)],
            "reach, approach, lift"
        );
        // The can rises by the lift with the tool, from where it stood.
        let lifted = out.segments.last().unwrap().end().objects[0];
        let start = from.objects[0];
        assert!(
            (lifted.z - (start.z + grasp().lift)).abs() < 1e-3,
            "{lifted:?}"
        );
        assert!(
            (lifted.x - start.x).hypot(lifted.y - start.y) < 1e-3,
            "{lifted:?}"
        );
        // Before the lift the can has not moved.
        for s in &out.segments[..2] {
            assert!(s.waypoints.iter().all(|c| c.objects == from.objects));
        }
    }

    #[test]
    fn a_pickup_is_of_no_use_when_nothing_must_move_or_the_can_is_held() {
        let p = table(Vec::new());
        let from = p.start.clone();
        assert!(!pickup().is_useful(&from, &from, &p));
        // In the air the can rests on no support.
        let held = can_at(&from, 0.6, 0.1, TABLE_Z + 0.2);
        assert!(!pickup().is_useful(&held, &from, &p));
    }

    #[test]
    fn a_pickup_obeys_the_primitive_laws() {
        let p = table_with_primitives();
        let report = check_primitive(&pickup(), &p, &UniformSampler, &mut rng(4), 6).unwrap();
        assert!(report.moved > 0, "{report:?}");
    }
}
