//! Grasps of upright objects by an arm's tool: the tool's pose relative to the object, its free
//! turn about the vertical, and the approach and lift distances shared by `Pickup` and
//! `TransferRigid`.

use mopl_core::robot::{IkGoal, Orientation};
use mopl_core::{Iso3, ObjectPose, Point3, Problem, Vec3};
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

/// Largest error (m or rad) of a configuration said to hold an object in a given grasp.
pub const HOLD_TOLERANCE: f64 = 1e-5;

impl GraspParams {
    /// Checks every value.
    pub fn check(&self) -> Result<(), String> {
        self.cartesian.check()?;
        if !self.height.is_finite() || !self.rpy.iter().all(|v| v.is_finite()) {
            return Err("grasp height and rpy must be finite".into());
        }
        for (n, v) in [("approach", self.approach), ("lift", self.lift)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{n} must be a finite number >= 0, got {v}"));
            }
        }
        Ok(())
    }

    /// The tool orientation grasping an object at `pose` with grasp yaw 0.
    fn nominal(&self, pose: &ObjectPose) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vec3::z_axis(), pose.yaw)
            * UnitQuaternion::from_euler_angles(self.rpy[0], self.rpy[1], self.rpy[2])
    }

    /// The 5-D IK goal of grasping an object at `pose`: the tool at the grasp point, its turn
    /// about the vertical free.
    pub fn goal(&self, pose: &ObjectPose) -> IkGoal {
        IkGoal {
            position: Point3::new(pose.x, pose.y, pose.z + self.height),
            orientation: Orientation::FreeAbout {
                axis: Vec3::z_axis(),
                nominal: self.nominal(pose),
            },
        }
    }

    /// Does the tool pose `tool` grasp an object at `pose` (any grasp yaw)?
    pub fn grasps(&self, tool: &Iso3, pose: &ObjectPose) -> bool {
        let g = self.goal(pose);
        let dp = (tool.translation.vector - g.position.coords).norm();
        // A turn about the vertical leaves the vertical fixed.
        let rel = tool.rotation * self.nominal(pose).inverse();
        let tilt = (rel * Vec3::z() - Vec3::z()).norm();
        dp <= HOLD_TOLERANCE && tilt <= HOLD_TOLERANCE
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
pub fn grasp_of(tool: &Iso3, pose: &ObjectPose) -> Iso3 {
    tool.inverse() * pose.isometry()
}

/// The tool pose that holds an object at `pose` with grasp `grasp`.
pub fn tool_for(pose: &ObjectPose, grasp: &Iso3) -> Iso3 {
    pose.isometry() * grasp.inverse()
}
