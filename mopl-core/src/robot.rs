//! The `Robot` trait (joint limits, forward kinematics of links and tool, collision shapes per
//! link) and the optional inverse-kinematics capability.

use std::fmt::Debug;

use serde::{Deserialize, Serialize};

use crate::shape::Shape;
use crate::{Iso3, Point3, Rng, Vec3};

/// Bounds of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

impl JointLimit {
    /// Does `v` lie within the limit (with tolerance `tol`)?
    pub fn contains(&self, v: f64, tol: f64) -> bool {
        v >= self.min - tol && v <= self.max + tol
    }

    /// Width of the interval.
    pub fn span(&self) -> f64 {
        self.max - self.min
    }
}

/// A rigid link of a robot and its collision geometry, given in the link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Link name, for messages.
    pub name: String,
    /// Collision shapes with their poses in the link frame.
    pub shapes: Vec<(Iso3, Shape)>,
}

/// Orientation requirement of an IK goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Only the position matters.
    Free,
    /// The tool frame must have exactly this orientation.
    Fixed(nalgebra::UnitQuaternion<f64>),
    /// As `nominal`, but any rotation about the world `axis` is allowed (5-D target).
    FreeAbout {
        /// Axis of the free rotation (world frame).
        axis: nalgebra::Unit<Vec3>,
        /// One acceptable orientation.
        nominal: nalgebra::UnitQuaternion<f64>,
    },
}

/// A target for the tool frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkGoal {
    /// Where the tool frame's origin must be.
    pub position: Point3,
    /// How it must be turned.
    pub orientation: Orientation,
}

/// The swing of rotation `r` away from `axis`: the angle by which it tilts the axis (rad). A
/// pure twist about the axis has none.
pub fn swing(r: &nalgebra::UnitQuaternion<f64>, axis: &nalgebra::Unit<Vec3>) -> f64 {
    (r * axis.into_inner()).dot(axis).clamp(-1.0, 1.0).acos()
}

impl IkGoal {
    /// How far the tool pose `tool` is from meeting the goal: the distance of its origin from
    /// the goal's position (m) and its turn from the nearest acceptable orientation (rad).
    /// Under `FreeAbout` that turn is the swing of the axis: a twist about it costs nothing.
    pub fn error(&self, tool: &crate::Iso3) -> (f64, f64) {
        let dp = (tool.translation.vector - self.position.coords).norm();
        let angle = match self.orientation {
            Orientation::Free => 0.0,
            Orientation::Fixed(r) => tool.rotation.angle_to(&r),
            Orientation::FreeAbout { axis, nominal } => {
                swing(&(tool.rotation * nominal.inverse()), &axis)
            }
        };
        (dp, angle)
    }
}

/// Inverse kinematics: a capability some robots offer.
pub trait InverseKinematics: Send + Sync {
    /// A joint vector inside the limits that puts the tool at `goal`, starting the search from
    /// `seed`; `None` when none was found.
    fn solve(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>>;
    /// As `solve`, but only from `seed` (no random restarts): a solution near the seed, for
    /// following a path in small steps. Solvers without restarts keep the default.
    fn solve_near(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>> {
        self.solve(goal, seed, rng)
    }
}

/// A robot: kinematics and collision geometry. Object safe; optional powers default to `None`.
pub trait Robot: Send + Sync + Debug {
    /// Name, for messages.
    fn name(&self) -> &str;
    /// One limit per degree of freedom.
    fn limits(&self) -> &[JointLimit];
    /// Degrees of freedom.
    fn dof(&self) -> usize {
        self.limits().len()
    }
    /// The name of degree of freedom `dof` (a URDF joint's name), for messages, plan files
    /// and pictures; `None` where the robot has no names.
    fn joint_name(&self, dof: usize) -> Option<&str> {
        let _ = dof;
        None
    }
    /// Does degree of freedom `dof` turn (its values are angles in radians)? Messages use it
    /// to recognise values written in degrees; `false` where the robot does not say.
    fn joint_turns(&self, dof: usize) -> bool {
        let _ = dof;
        false
    }
    /// The links, in the order `link_poses` fills.
    fn links(&self) -> &[Link];
    /// World pose of every link for joint vector `q`, written into `out` (`out.len()` equals the
    /// number of links). Called in the hot loop: implementations must not allocate.
    fn link_poses(&self, q: &[f64], out: &mut [Iso3]);
    /// World pose of the tool frame (the grasp or contact centre).
    fn tool_pose(&self, q: &[f64]) -> Iso3;
    /// The links that make up the end effector: the only ones allowed to touch the object in
    /// contact, and those a contact kind's touch rule measures.
    fn tool_links(&self) -> &[usize];
    /// An upper bound on how far any point of any link travels along the straight joint-space
    /// motion from `a` to `b`. Continuous collision checking rests on it, so it must never be
    /// an underestimate.
    fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64;
    /// Pairs of links checked against each other for self-collision.
    fn self_collision_pairs(&self) -> &[(usize, usize)] {
        &[]
    }
    /// Joints of the robot's model that it does not plan for (fingers, a second arm, a head)
    /// and the values they are held at, for reports; none by default.
    fn held_joints(&self) -> &[(String, f64)] {
        &[]
    }
    /// Link pairs the model leaves out of the self-collision checks because they always
    /// touch, for reports; none by default.
    fn self_collision_exclusions(&self) -> &[(usize, usize)] {
        &[]
    }
    /// Inverse kinematics, where the robot has it.
    fn ik(&self) -> Option<&dyn InverseKinematics> {
        None
    }
    /// Is `q` inside the joint limits?
    fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.dof()
            && self
                .limits()
                .iter()
                .zip(q)
                .all(|(l, v)| l.contains(*v, tol))
    }
}
