//! Grasps of upright objects by an arm's tool, in the shared grasp model
//! ([`mopl_core::grasp`]): one family, the tool's orientation relative to the object and its
//! free turn about the object's axis; and the approach and lift distances shared by `Pickup`
//! and `TransferRigid`.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{
    Finding, Grasp, GraspFamily, Iso3, ObjectPose, ParamError, Problem, Rng, Subject, Vec3,
};
use nalgebra::{Translation3, UnitQuaternion};
use serde::Deserialize;

use crate::cartesian::CartesianParams;

/// How an arm grasps an object; shared by [`Pickup`](crate::Pickup) and
/// [`TransferRigid`](crate::TransferRigid).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraspParams {
    /// Height of the tool frame above the object's centre when grasped (m).
    pub height: f64,
    /// The tool's orientation (roll, pitch, yaw, rad) when grasping an object of yaw 0; any turn
    /// about the vertical is allowed (the grasp's free degree of freedom: the upright object's
    /// own axis). The default, (0, π, 0), grasps from above: the tool's z axis points down.
    pub rpy: [f64; 3],
    /// Straight approach along the tool's z axis to the grasp, and retreat after a placement (m)
    /// (from above and back up, for the default grasp).
    pub approach: f64,
    /// Straight vertical lift after grasping, and descent before placing (m).
    pub lift: f64,
    /// How finely the straight tool motions are followed.
    pub cartesian: CartesianParams,
}

impl Default for GraspParams {
    fn default() -> Self {
        GraspParams {
            height: 0.0,
            rpy: [0.0, std::f64::consts::PI, 0.0],
            approach: 0.08,
            lift: 0.05,
            cartesian: CartesianParams::default(),
        }
    }
}

/// The contact kind of a held object ([`ContactKind::hold`](mopl_core::ContactKind::hold)).
pub const HOLD: &str = "hold";

/// Largest error (m or rad) of a configuration said to hold an object in a given grasp.
pub const HOLD_TOLERANCE: f64 = 1e-5;

impl GraspParams {
    /// Checks every value.
    pub fn check(&self) -> Result<(), ParamError> {
        self.cartesian.check().map_err(|e| e.within("cartesian"))?;
        if !self.height.is_finite() {
            return Err(ParamError::new("height", "grasp height must be finite"));
        }
        if !self.rpy.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("rpy", "grasp rpy must be finite"));
        }
        ParamError::non_negative("approach", self.approach)?;
        ParamError::non_negative("lift", self.lift)
    }

    /// The grasps these parameters describe: the tool `height` above the object's centre along
    /// its axis, oriented by `rpy` relative to the object, free to turn about the object's
    /// axis (an upright object's axis is the vertical).
    pub fn family(&self) -> GraspFamily {
        GraspFamily {
            rotation: UnitQuaternion::from_euler_angles(self.rpy[0], self.rpy[1], self.rpy[2]),
            centre: Vec3::new(0.0, 0.0, self.height),
            offsets: Vec::new(),
            free_turn: Some(Vec3::z_axis()),
        }
    }

    /// The 5-D IK goal of grasping an object at `pose`: the tool at the grasp point, its turn
    /// about the object's axis free.
    pub fn goal(&self, pose: &ObjectPose) -> IkGoal {
        self.family().ik_goal(pose)
    }

    /// Does the tool pose `tool` grasp an object at `pose` (any turn about its axis)?
    pub fn grasps(&self, tool: &Iso3, pose: &ObjectPose) -> bool {
        self.family().holds(tool, pose, HOLD_TOLERANCE)
    }

    /// The tool pose `along` metres back along its own z axis from `tool`.
    pub fn retreat(tool: &Iso3, along: f64) -> Iso3 {
        let z = tool.rotation * Vec3::z();
        Translation3::from(-along * z) * tool
    }
}

/// The object held in `c`: the only one not resting on a support (objects are released only
/// on supports, so an unsupported object is in the hand).
pub fn held_object(c: &mopl_core::Config, problem: &Problem) -> Option<usize> {
    let mut held = c
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| problem.support_of(o).is_none())
        .map(|(i, _)| i);
    match (held.next(), held.next()) {
        (Some(i), None) => Some(i),
        _ => None,
    }
}

/// The grasp of `pose` by the tool at `tool`: the object's pose in the tool frame.
pub fn grasp_of(tool: &Iso3, pose: &ObjectPose) -> Grasp {
    Grasp::of(tool, pose)
}

/// The tool pose that holds an object at `pose` with grasp `grasp`.
pub fn tool_for(pose: &ObjectPose, grasp: &Grasp) -> Iso3 {
    grasp.tool_pose(pose)
}

/// Why no grasp of `params` reaches an object at `pose` by inverse kinematics from the
/// problem's start, or `None` when one does (or the robot has no IK, which the planner's own
/// checks report): the tool reaches the grasp point in no orientation, and how far the point
/// is from the robot's base, or only in orientations the grasp does not allow.
pub(crate) fn unreachable_grasp(
    params: &GraspParams,
    problem: &Problem,
    pose: &ObjectPose,
    rng: &mut Rng,
) -> Option<String> {
    let robot = &*problem.robot;
    let ik = robot.ik()?;
    let seed = &problem.start.robot;
    let goal = params.goal(pose);
    if ik.solve(&goal, seed, rng).is_some() {
        return None;
    }
    let p = goal.position;
    let point = IkGoal {
        position: p,
        orientation: Orientation::Free,
    };
    if ik.solve(&point, seed, rng).is_some() {
        return Some(format!(
            "the tool reaches the grasp point ({:.3}, {:.3}, {:.3}) only in orientations the \
             grasp's `rpy` does not allow",
            p.x, p.y, p.z
        ));
    }
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(seed, &mut poses);
    let base = poses
        .first()
        .map_or(Vec3::zeros(), |b| b.translation.vector);
    Some(format!(
        "the tool cannot reach the grasp point ({:.3}, {:.3}, {:.3}), {:.3} m from the robot's \
         base, in any orientation",
        p.x,
        p.y,
        p.z,
        (p.coords - base).norm()
    ))
}

/// Findings of a grasping primitive called `name`: each object `poses` gives (its index and
/// the pose to grasp it at, `at_goal` telling start from goal) that no grasp reaches.
pub(crate) fn grasp_findings(
    name: &str,
    params: &GraspParams,
    problem: &Problem,
    poses: impl Iterator<Item = (usize, ObjectPose)>,
    at_goal: bool,
    rng: &mut Rng,
) -> Vec<Finding> {
    poses
        .filter_map(|(i, pose)| {
            let why = unreachable_grasp(params, problem, &pose, rng)?;
            let (subject, place) = if at_goal {
                (Subject::ObjectGoal(i), "at its goal")
            } else {
                (Subject::ObjectStart(i), "at its start")
            };
            Some(Finding::warning(
                subject,
                format!(
                    "`{name}` cannot grasp `{}` {place}: {why}",
                    problem.objects[i].name
                ),
            ))
        })
        .collect()
}
